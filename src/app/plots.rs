//! The bottom panel: live E(t) (with the work and the dissipated energy where
//! they are not zero), p1(t), p2(t), r(t) (and r_target when driven) over
//! the recent window, and the p1–p2 phase plane (for a swimmer, the (u, omega)
//! plane with its limit cycle dashed); a "what if" twin's curves in its own
//! colour. It reads the lab only.

use std::collections::VecDeque;

use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use super::Lab;
use crate::app::scene::overlays::TWIN_COLOUR;
use crate::lab::live_run::HistoryPoint;

type Pick = fn(&HistoryPoint) -> f64;

/// One quantity against time.
fn series(h: &VecDeque<HistoryPoint>, f: Pick) -> PlotPoints<'static> {
    h.iter().map(|p| [p.t, f(p)]).collect::<Vec<_>>().into()
}

/// The p1–p2 phase curve.
fn phase(h: &VecDeque<HistoryPoint>) -> PlotPoints<'static> {
    h.iter().map(|p| [p.p1, p.p2]).collect::<Vec<_>>().into()
}

fn twin_line(name: &str, points: PlotPoints<'static>) -> Line<'static> {
    // Solid: a dashed style costs a shape per dash over thousands of points.
    Line::new(format!("{name} (twin)"), points).color(TWIN_COLOUR)
}

/// The ensemble's 10th and 90th percentiles (thin) and its median.
fn bands(
    plot: &mut egui_plot::PlotUi<'_>,
    name: &str,
    b: &VecDeque<crate::lab::ensemble::Band>,
    f: fn(&crate::lab::ensemble::Band) -> [f64; 3],
) {
    let faint = egui::Color32::from_rgba_unmultiplied(180, 220, 120, 120);
    // The two percentiles share a name: one legend entry for the band.
    for (k, label) in [(0, "10–90%"), (1, "median"), (2, "10–90%")] {
        let pts: PlotPoints<'static> = b.iter().map(|x| [x.t, f(x)[k]]).collect::<Vec<_>>().into();
        let width = if k == 1 { 1.5 } else { 0.8 };
        plot.line(Line::new(format!("{name} ensemble {label}"), pts).color(faint).width(width));
    }
}

/// The energy axis spans at least this fraction of |E|: a conserved energy's
/// rounding (1e-13) would otherwise fill the plot and read as jumps.
pub const ENERGY_FLOOR: f64 = 1e-6;

/// Bounds that give the energy axis its floor, and the note that says how
/// constant E is, when its variation is below the floor.
pub fn energy_floor(h: &VecDeque<HistoryPoint>) -> (Option<(f64, f64)>, Option<String>) {
    let (lo, hi) =
        h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.energy), hi.max(p.energy)));
    if !(lo.is_finite() && hi.is_finite()) {
        return (None, None);
    }
    let mid = 0.5 * (lo + hi);
    let floor = ENERGY_FLOOR * mid.abs().max(1e-300);
    if hi - lo >= floor {
        return (None, None);
    }
    let rel = (hi - lo) / mid.abs().max(1e-300);
    // Before the energy has moved at all (one sample, or exact), say so plainly.
    let note = if rel > 0.0 { format!("E constant to {rel:.0e} (rel.)") } else { "E constant".to_string() };
    (Some((mid - 0.5 * floor, mid + 0.5 * floor)), Some(note))
}

pub fn panel(lab: &Lab, ui: &mut egui::Ui) {
    let h = &lab.main().history;
    let twin = lab.twin().map(|t| &t.run.history);
    let height = ui.available_height();
    let width = ui.available_width();
    ui.horizontal(|ui| {
        let (floor, note) = energy_floor(h);
        let mut energy = Plot::new("energy").legend(Legend::default()).width(width * 0.3).height(height);
        if let Some((lo, hi)) = floor {
            energy = energy.include_y(lo).include_y(hi);
        }
        energy.show(ui, |plot| {
            plot.line(Line::new("E", series(h, |p| p.energy)));
            // Beyond the ideal fluid the energy balance E - E0 = work - dissipated
            // shows: what the actuator and the motor put in, what drag took.
            if h.iter().any(|p| p.work != 0.0) {
                plot.line(Line::new("work", series(h, |p| p.work)));
            }
            if h.iter().any(|p| p.dissipated != 0.0) {
                plot.line(Line::new("dissipated", series(h, |p| p.dissipated)));
            }
            if let (Some(note), Some(last)) = (note, h.back()) {
                // The axis' floor in words, as a legend entry (an empty text at the
                // last point, which leaves the bounds alone).
                plot.text(egui_plot::Text::new(note, egui_plot::PlotPoint::new(last.t, last.energy), " "));
            }
            if let Some(th) = twin {
                plot.line(twin_line("E", series(th, |p| p.energy)));
            }
            if let Some(e) = lab.ensemble() {
                bands(plot, "E", &e.bands, |b| b.energy);
            }
            for &t in lab.change_marks() {
                plot.vline(VLine::new("change", t));
            }
        });
        Plot::new("momenta").legend(Legend::default()).width(width * 0.38).height(height).show(ui, |plot| {
            let picks: [(&str, Pick); 3] = [("p1", |p| p.p1), ("p2", |p| p.p2), ("r", |p| p.r)];
            for (name, f) in picks {
                plot.line(Line::new(name, series(h, f)));
            }
            if let Some(th) = twin {
                for (name, f) in picks {
                    plot.line(twin_line(name, series(th, f)));
                }
            }
            if let Some(e) = lab.ensemble() {
                bands(plot, "p1", &e.bands, |b| b.p1);
                bands(plot, "p2", &e.bands, |b| b.p2);
                bands(plot, "r", &e.bands, |b| b.r);
            }
            if h.iter().any(|p| p.r_target.is_some()) {
                plot.line(Line::new("r_target", series(h, |p| p.r_target.unwrap_or(f64::NAN))));
            }
            if let Some(steps) = schedule_steps(lab) {
                plot.line(Line::new("schedule", PlotPoints::from(steps)).style(egui_plot::LineStyle::dashed_loose()));
                for m in lab.hints().switch_marks() {
                    plot.vline(VLine::new("switch", m.t));
                }
            }
        });
        let swim = match lab.hints().swim() {
            Some(Ok(s)) => Some(s),
            _ => None,
        };
        Plot::new("phase").legend(Legend::default()).data_aspect(1.0).height(height).show(ui, |plot| {
            // A swimmer's plane is (u, omega), where its limit cycle is a loop.
            if let Some(s) = swim {
                let running: PlotPoints<'static> = h.iter().map(|p| [p.u, p.omega]).collect::<Vec<_>>().into();
                plot.line(Line::new("u–ω", running));
                let mut loop_: Vec<[f64; 2]> = s.orbit.clone();
                loop_.extend(s.orbit.first().copied());
                plot.line(
                    Line::new("limit cycle", PlotPoints::from(loop_))
                        .style(egui_plot::LineStyle::dashed_loose())
                        .width(2.0),
                );
                return;
            }
            plot.line(Line::new("p1–p2", phase(h)));
            if let Some(th) = twin {
                plot.line(twin_line("p1–p2", phase(th)));
            }
        });
    });
}

/// The scenario's schedule as steps over the plotted window and a quarter of
/// it ahead, so the next switch shows before it comes.
fn schedule_steps(lab: &Lab) -> Option<Vec<[f64; 2]>> {
    let d = lab.driven()?;
    if lab.steering().controller.is_some() {
        return None; // click-to-go has taken over from the schedule
    }
    let e = &d.schedule.0;
    if e.len() < 2 {
        return None;
    }
    let h = &lab.main().history;
    let start = h.front().map_or(0.0, |p| p.t);
    let end = lab.t() + 0.25 * crate::lab::HISTORY_SPAN;
    let mut pts = vec![[start, d.schedule.target_at(start)]];
    for w in e.windows(2).filter(|w| w[1].t > start && w[1].t < end) {
        pts.push([w[1].t, w[0].level]);
        pts.push([w[1].t, w[1].level]);
    }
    pts.push([end, d.schedule.target_at(end)]);
    Some(pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(energies: &[f64]) -> VecDeque<HistoryPoint> {
        energies
            .iter()
            .enumerate()
            .map(|(k, &energy)| HistoryPoint {
                t: k as f64,
                energy,
                p1: 0.0,
                p2: 0.0,
                r: 0.0,
                r_target: None,
                work: 0.0,
                dissipated: 0.0,
                u: 0.0,
                omega: 0.0,
            })
            .collect()
    }

    #[test]
    fn a_conserved_energy_gets_a_floor_and_a_note_a_changing_one_does_not() {
        let e = 0.594463290581;
        let (bounds, note) = energy_floor(&history(&[e, e + 3e-14, e - 2e-14]));
        let (lo, hi) = bounds.expect("a floor");
        assert!(((hi - lo) / e - ENERGY_FLOOR).abs() < 1e-12 && lo < e && hi > e);
        assert_eq!(note.as_deref(), Some("E constant to 8e-14 (rel.)"));
        assert_eq!(energy_floor(&history(&[e, e])).1.as_deref(), Some("E constant"), "not \"to 0e0\"");
        assert_eq!(energy_floor(&history(&[1.0, 1.1, 0.9])), (None, None), "a driven energy keeps its own scale");
        assert_eq!(energy_floor(&history(&[])), (None, None));
    }
}
