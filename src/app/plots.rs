//! The bottom panel: live E(t), p1(t), p2(t), r(t) (and r_target when driven) over
//! the recent window, and the p1–p2 phase plane; a "what if" twin's curves in
//! its own colour.

use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use super::Lab;

pub fn panel(lab: &Lab, ui: &mut egui::Ui) {
    let h = &lab.history;
    let series = |f: &dyn Fn(&super::lab::HistoryPoint) -> f64| -> PlotPoints<'static> {
        h.iter().map(|p| [p.t, f(p)]).collect::<Vec<_>>().into()
    };
    let twin = lab.twin.as_ref().map(|t| &t.history);
    let twin_series = |f: &dyn Fn(&super::twin::TwinPoint) -> f64| -> Option<PlotPoints<'static>> {
        twin.map(|h| h.iter().map(|p| [p.t, f(p)]).collect::<Vec<_>>().into())
    };
    let twin_line = |name: &str, points: PlotPoints<'static>| {
        // Solid: a dashed style costs a shape per dash over thousands of points.
        Line::new(format!("{name} (twin)"), points).color(super::TWIN_COLOUR)
    };
    let height = ui.available_height();
    let width = ui.available_width();
    ui.horizontal(|ui| {
        Plot::new("energy").legend(Legend::default()).width(width * 0.3).height(height).show(ui, |plot| {
            plot.line(Line::new("E", series(&|p| p.energy)));
            if let Some(pts) = twin_series(&|p| p.energy) {
                plot.line(twin_line("E", pts));
            }
            for &t in &lab.change_marks {
                plot.vline(VLine::new("change", t));
            }
        });
        Plot::new("momenta").legend(Legend::default()).width(width * 0.38).height(height).show(ui, |plot| {
            plot.line(Line::new("p1", series(&|p| p.p1)));
            plot.line(Line::new("p2", series(&|p| p.p2)));
            plot.line(Line::new("r", series(&|p| p.r)));
            type Pick = fn(&super::twin::TwinPoint) -> f64;
            let picks: [(&str, Pick); 3] = [("p1", |p| p.p1), ("p2", |p| p.p2), ("r", |p| p.r)];
            for (name, f) in picks {
                if let Some(pts) = twin_series(&f) {
                    plot.line(twin_line(name, pts));
                }
            }
            if h.iter().any(|p| p.r_target.is_some()) {
                plot.line(Line::new("r_target", series(&|p| p.r_target.unwrap_or(f64::NAN))));
            }
            if let Some(steps) = schedule_steps(lab) {
                plot.line(Line::new("schedule", PlotPoints::from(steps)).style(egui_plot::LineStyle::dashed_loose()));
                for &t in &lab.switch_marks {
                    plot.vline(VLine::new("switch", t[2]));
                }
            }
        });
        Plot::new("phase").legend(Legend::default()).data_aspect(1.0).height(height).show(ui, |plot| {
            let pts: Vec<[f64; 2]> = h.iter().map(|p| [p.p1, p.p2]).collect();
            plot.line(Line::new("p1–p2", PlotPoints::from(pts)));
            if let Some(h) = twin {
                let pts: Vec<[f64; 2]> = h.iter().map(|p| [p.p1, p.p2]).collect();
                plot.line(twin_line("p1–p2", PlotPoints::from(pts)));
            }
        });
    });
}

/// The scenario's schedule as steps over the plotted window and a quarter of
/// it ahead, so the next switch shows before it comes.
fn schedule_steps(lab: &Lab) -> Option<Vec<[f64; 2]>> {
    let d = lab.driven()?;
    if lab.steer.is_some() {
        return None; // click-to-go has taken over from the schedule
    }
    let e = &d.schedule.0;
    if e.len() < 2 {
        return None;
    }
    let start = lab.history.front().map_or(0.0, |p| p.t);
    let end = lab.t() + 0.25 * lab.history_span;
    let mut pts = vec![[start, d.schedule.target_at(start)]];
    for w in e.windows(2).filter(|w| w[1][0] > start && w[1][0] < end) {
        pts.push([w[1][0], w[0][1]]);
        pts.push([w[1][0], w[1][1]]);
    }
    pts.push([end, d.schedule.target_at(end)]);
    Some(pts)
}
