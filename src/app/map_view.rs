//! The parameter map window: choose two of the scenario's numbers, their ranges,
//! an observable and T; the map fills in coarse to fine within the frame budget
//! (`sim::map`), coloured with a perceptual colour map (diverging about 0 for
//! signed values) and a legend; hovering reads a cell, clicking loads its sleigh,
//! the running sleigh's place is marked. It reads the app and returns actions.

use eframe::egui;

use super::SleighApp;
use super::actions::Action;
use crate::sim::map::{Axis, Grid, MapSpec};
use crate::sim::params::PARAMS;
use crate::sim::scenario::{INITIAL, Scenario, WN};
use crate::sim::sweep::{Observable, Target};

/// The observables a map offers (the sweep's, by name).
const OBSERVABLES: &[&str] = &["R_limit", "u", "omega", "energy", "net", "turning", "mean_speed", "distance", "ftle"];
/// The map's side on screen, points.
const SIDE: f32 = 320.0;

/// The form's defaults: the blade's angle across, its offset a up, the limit radius.
pub fn default_spec() -> MapSpec {
    let target = |n: &str| Target::parse(n).unwrap_or(Target::Param(&PARAMS[0]));
    MapSpec {
        x: Axis { target: target("alpha"), from: -std::f64::consts::PI, to: std::f64::consts::PI },
        y: Axis { target: target("a"), from: -1.0, to: 1.0 },
        observe: Observable::RLimit,
        t_end: 200.0,
    }
}

/// Every number a map can vary, as targets.
fn targets() -> Vec<Target> {
    let mut t: Vec<Target> = PARAMS.iter().map(Target::Param).collect();
    t.extend(INITIAL.iter().filter(|f| f.slider.is_some()).map(Target::Initial));
    t.push(Target::Wn);
    t
}

pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let mut out = Vec::new();
    if !app.ui.show_map {
        return out;
    }
    let mut open = true;
    egui::Window::new("Parameter map").open(&mut open).default_width(SIDE + 40.0).resizable(false).show(ctx, |ui| {
        form(app, ui, &mut out);
        ui.separator();
        match app.lab.map() {
            None => {
                ui.label("Choose two numbers and what to show, then Compute.");
            }
            Some(map) => {
                let text = if map.complete() {
                    "done (64 × 64)".to_string()
                } else {
                    format!("computing … {:.0}%", 100.0 * map.progress())
                };
                ui.label(format!(
                    "{} over {} × {}: {text}",
                    map.spec.observe.name(),
                    map.spec.x.target.key(),
                    map.spec.y.target.key()
                ));
                if let Some(g) = map.shown() {
                    picture(app, ui, &map.spec, g, &mut out);
                    if let Some((why, n)) = &g.failed {
                        ui.label(egui::RichText::new(format!("{n} cells failed (grey): {why}")).small());
                    }
                    if ui.button("Export map CSV").on_hover_text("The cells as `sleigh sweep` rows").clicked() {
                        out.push(Action::ExportMapCsv);
                    }
                }
            }
        }
    });
    if !open {
        out.push(Action::ShowMap(false));
    }
    out
}

fn form(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let before = app.ui.map_form;
    let mut f = before;
    for (label, axis) in [("across", &mut f.x), ("up", &mut f.y)] {
        ui.horizontal(|ui| {
            egui::ComboBox::new(label, label).width(70.0).selected_text(axis.target.key()).show_ui(ui, |ui| {
                for t in targets() {
                    if ui.selectable_label(t.path() == axis.target.path(), t.key()).clicked() {
                        axis.target = t;
                    }
                }
            });
            ui.add(egui::DragValue::new(&mut axis.from).speed(0.01).prefix("from "));
            ui.add(egui::DragValue::new(&mut axis.to).speed(0.01).prefix("to "));
        });
    }
    ui.horizontal(|ui| {
        egui::ComboBox::new("map observable", "show").selected_text(f.observe.name()).show_ui(ui, |ui| {
            for name in OBSERVABLES {
                if let Ok(o) = Observable::parse_list(name) {
                    ui.selectable_value(&mut f.observe, o[0], *name);
                }
            }
        });
        ui.add(egui::DragValue::new(&mut f.t_end).range(1.0..=1e4).speed(1.0).prefix("T "));
    });
    if f != before {
        out.push(Action::SetMapForm(f));
    }
    ui.horizontal(|ui| {
        if ui.button("Compute").on_hover_text("Over the current scenario, coarse to fine").clicked() {
            out.push(Action::OpenMap(f));
        }
        if ui.add_enabled(app.lab.map().is_some(), egui::Button::new("Clear")).clicked() {
            out.push(Action::CloseMap);
        }
    });
}

/// The colour of `v` on the map's scale: viridis from `lo` to `hi`, or red-blue
/// about 0 when the values have both signs; grey where a cell failed.
fn colour(v: f64, (lo, hi): (f64, f64), diverging: bool) -> egui::Color32 {
    if !v.is_finite() && v.is_nan() {
        return egui::Color32::from_gray(90);
    }
    let c = if diverging {
        let m = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
        colorous::RED_BLUE.eval_continuous((0.5 - 0.5 * v.clamp(-m, m) / m).clamp(0.0, 1.0))
    } else {
        let t = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
        colorous::VIRIDIS.eval_continuous(t)
    };
    egui::Color32::from_rgb(c.r, c.g, c.b)
}

/// The scale: the 2nd to 98th percentile of the finite values, so one cell near
/// a blow-up (R_limit where I23 → 0) does not wash the rest out.
pub fn scale(g: &Grid) -> ((f64, f64), bool) {
    let mut v: Vec<f64> = g.values.iter().copied().filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return ((0.0, 1.0), false);
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    let (lo, hi) = (at(0.02), at(0.98));
    ((lo, hi), lo < 0.0 && hi > 0.0)
}

fn picture(app: &SleighApp, ui: &mut egui::Ui, spec: &MapSpec, g: &Grid, out: &mut Vec<Action>) {
    let (rect, response) = ui.allocate_exact_size(egui::vec2(SIDE, SIDE), egui::Sense::click());
    super::hook::track("map", rect);
    let (range, diverging) = scale(g);
    let cell = SIDE / g.n as f32;
    let mut mesh = egui::Mesh::default();
    for j in 0..g.n {
        for i in 0..g.n {
            let min = egui::pos2(rect.left() + i as f32 * cell, rect.bottom() - (j + 1) as f32 * cell);
            let r = egui::Rect::from_min_size(min, egui::vec2(cell, cell));
            mesh.add_colored_rect(r, colour(g.at(i, j), range, diverging));
        }
    }
    let painter = ui.painter_at(rect);
    painter.add(egui::Shape::mesh(mesh));
    // The running sleigh's place, if it lies on the map.
    let s: &Scenario = app.lab.scenario();
    let value_of = |t: &Target| match t {
        Target::Param(f) => (f.get)(&s.params),
        Target::Initial(f) => (f.get)(&s.initial),
        Target::Wn => app.lab.driven().map_or(f64::NAN, |d| (WN.get)(d)),
    };
    let fx = (value_of(&spec.x.target) - spec.x.from) / (spec.x.to - spec.x.from);
    let fy = (value_of(&spec.y.target) - spec.y.from) / (spec.y.to - spec.y.from);
    if (0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy) {
        let p = egui::pos2(rect.left() + fx as f32 * SIDE, rect.bottom() - fy as f32 * SIDE);
        painter.circle_stroke(p, 5.0, egui::Stroke::new(2.0, egui::Color32::WHITE));
    }
    let under = |p: egui::Pos2| {
        let i = ((p.x - rect.left()) / cell).floor() as isize;
        let j = ((rect.bottom() - p.y) / cell).floor() as isize;
        (0..g.n as isize).contains(&i).then_some(())?;
        (0..g.n as isize).contains(&j).then_some((i as usize, j as usize))
    };
    let legend = format!(
        "{}: {:.4} … {:.4}{}",
        spec.observe.name(),
        range.0,
        range.1,
        if diverging { " (red < 0 < blue)" } else { "" }
    );
    ui.label(egui::RichText::new(legend).small());
    if let Some((i, j)) = response.hover_pos().and_then(under) {
        let (x, y) = (
            spec.x.from + (i as f64 + 0.5) * (spec.x.to - spec.x.from) / g.n as f64,
            spec.y.from + (j as f64 + 0.5) * (spec.y.to - spec.y.from) / g.n as f64,
        );
        ui.label(format!(
            "{} = {x:.4}, {} = {y:.4}: {} = {:.6}",
            spec.x.target.key(),
            spec.y.target.key(),
            spec.observe.name(),
            g.at(i, j)
        ));
    } else {
        ui.label("Hover to read a cell; click to load its sleigh.");
    }
    if response.clicked()
        && let Some((i, j)) = response.interact_pointer_pos().and_then(under)
    {
        out.push(Action::LoadMapCell { i, j });
    }
}
