//! The bottom panel: live E(t), p1(t), p2(t), r(t) (and r_target when driven) over
//! the recent window, and the p1–p2 phase plane.

use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use super::Lab;

pub fn panel(lab: &Lab, ui: &mut egui::Ui) {
    let h = &lab.history;
    let series = |f: &dyn Fn(&super::lab::HistoryPoint) -> f64| -> PlotPoints<'static> {
        h.iter().map(|p| [p.t, f(p)]).collect::<Vec<_>>().into()
    };
    let height = ui.available_height();
    let width = ui.available_width();
    ui.horizontal(|ui| {
        Plot::new("energy").legend(Legend::default()).width(width * 0.3).height(height).show(ui, |plot| {
            plot.line(Line::new("E", series(&|p| p.energy)));
            for &t in &lab.change_marks {
                plot.vline(VLine::new("change", t));
            }
        });
        Plot::new("momenta").legend(Legend::default()).width(width * 0.38).height(height).show(ui, |plot| {
            plot.line(Line::new("p1", series(&|p| p.p1)));
            plot.line(Line::new("p2", series(&|p| p.p2)));
            plot.line(Line::new("r", series(&|p| p.r)));
            if h.iter().any(|p| p.r_target.is_some()) {
                plot.line(Line::new("r_target", series(&|p| p.r_target.unwrap_or(f64::NAN))));
            }
        });
        Plot::new("phase").legend(Legend::default()).data_aspect(1.0).height(height).show(ui, |plot| {
            let pts: Vec<[f64; 2]> = h.iter().map(|p| [p.p1, p.p2]).collect();
            plot.line(Line::new("p1–p2", PlotPoints::from(pts)));
        });
    });
}
