//! The parameter map window: choose two of the scenario's numbers, their ranges,
//! an observable and T; the map fills in coarse to fine within the frame budget
//! (`sim::explore::map`), coloured with a perceptual colour map (diverging about 0 for
//! signed values) and a legend; hovering reads a cell, clicking loads its sleigh,
//! the running sleigh's place is marked. It reads the app and returns actions.

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::lab::command::LabCommand;
use crate::sim::explore::map::{Grid, MapSpec};
use crate::sim::explore::sweep::{Observable, Target};
use crate::sim::scenario::{Scenario, WN};

/// The observables a map offers (the sweep's, by name).
const OBSERVABLES: &[&str] =
    &["R_limit", "u", "omega", "energy", "net", "turning", "mean_speed", "distance", "ftle", "mean_u", "mean_omega"];
/// The map's side on screen, points.
const SIDE: f32 = 320.0;

/// Every number a map can vary: those with a slider, and the numbers of the
/// gaits `s` has (a swimmer's mean speed over its gait's amplitude and period).
pub(super) fn targets(s: &Scenario) -> Vec<Target> {
    use crate::sim::scenario::extra::{GAIT, GaitId};
    let mass = GaitId::every(GAIT).map(Target::MassGait);
    let rotor = GaitId::every(GAIT).flat_map(|field| [false, true].map(|rate| Target::RotorGait { rate, field }));
    Target::all().filter(|t| t.slider().is_some()).chain(mass.chain(rotor).filter(|t| t.applies(s))).collect()
}

/// A number's name in the menu: its bare key, or a gait's path (their keys,
/// `mean`, `period`, are the mass's and the rotor's alike).
pub(super) fn name(t: Target) -> String {
    match t {
        Target::MassGait(_) | Target::RotorGait { .. } => t.path(),
        _ => t.key().to_string(),
    }
}

/// The map's progress: cells done of all, cells per second, the time left,
/// who computes them, and Cancel.
fn progress(app: &SleighApp, ui: &mut egui::Ui, map: &crate::sim::explore::map::Map, out: &mut Vec<Action>) {
    let (done, total) = map.cells();
    let rate = app.lab.map_rate().filter(|r| *r > 0.0);
    let left = rate.map_or(String::new(), |r| format!(" · {:.0} s left", (total - done) as f64 / r));
    let by = match app.lab.map_workers() {
        0 => "in the frame".to_string(),
        1 => "1 worker".to_string(),
        n => format!("{n} workers"),
    };
    // The bar holds the count and the button's row the rest of the picture's
    // width; the pace goes under them in small type (all of it in the bar was
    // cut off, "· 2 work", and a row of its own pushed the window over a
    // phone's drawer tabs).
    let row = egui::Layout::right_to_left(egui::Align::Center);
    ui.allocate_ui_with_layout(egui::vec2(SIDE, 0.0), row, |ui| {
        if ui.button("Cancel map").on_hover_text("Stop computing; the finest level done stays").clicked() {
            out.push(Action::Lab(LabCommand::CancelMap));
        }
        let bar = egui::ProgressBar::new(map.progress() as f32).text(format!("{done}/{total} cells"));
        ui.add(bar.desired_width(ui.available_width()));
    });
    ui.label(egui::RichText::new(format!("{:.0} cells/s{left} · {by}", rate.unwrap_or(0.0))).small());
}

pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let window =
        crate::app::windows::ToolWindow { title: "Parameter map", slot: 0, width: SIDE + 40.0, resizable: false };
    window.show(app, ctx, app.ui.show_map, UiAction::ShowMap(false), |ui, out| {
        form(app, ui, out);
        ui.separator();
        match app.lab.map() {
            None => {
                ui.label("Choose two numbers and what to show, then Compute.");
            }
            Some(map) => {
                let text = if map.complete() {
                    "done (64 × 64)".to_string()
                } else if map.stopped() {
                    format!("stopped at {:.0}%", 100.0 * map.progress())
                } else {
                    format!("computing … {:.0}%", 100.0 * map.progress())
                };
                ui.label(format!(
                    "{} over {} × {}: {text}",
                    map.spec.observe.name(),
                    name(map.spec.x.target),
                    name(map.spec.y.target)
                ));
                if let (Some(g), Some(digest)) = (map.shown(), map.digest()) {
                    picture(app, ui, &map.spec, (g, digest), out);
                    if let Some((why, n)) = &g.failed {
                        ui.label(egui::RichText::new(format!("{n} cells failed (grey): {why}")).small());
                    }
                    ui.horizontal(|ui| {
                        if ui.button("Export map CSV").on_hover_text("The cells as `sleigh sweep` rows").clicked() {
                            out.push(Action::Ui(UiAction::ExportMapCsv));
                        }
                        let png =
                            "One pixel block per cell and the colour bar; the axes and scale are in its text chunks";
                        if ui.button("Export map PNG").on_hover_text(png).clicked() {
                            out.push(Action::Ui(UiAction::ExportMapPng));
                        }
                        let back = !app.ui.map_history.is_empty();
                        if ui
                            .add_enabled(back, egui::Button::new("Zoom out"))
                            .on_hover_text("Back to the map before the last box")
                            .clicked()
                        {
                            out.push(Action::Ui(UiAction::MapBack));
                        }
                    });
                }
                if map.busy() {
                    progress(app, ui, map, out);
                }
            }
        }
    })
}

fn form(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let before = app.ui.map_form;
    let mut f = before;
    for (label, axis) in [("across", &mut f.x), ("up", &mut f.y)] {
        ui.horizontal(|ui| {
            egui::ComboBox::new(label, label).width(70.0).selected_text(name(axis.target)).show_ui(ui, |ui| {
                for t in targets(app.lab.scenario()) {
                    if ui.selectable_label(t.path() == axis.target.path(), name(t)).clicked() {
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
        out.push(Action::Ui(UiAction::SetMapForm(f)));
    }
    ui.horizontal(|ui| {
        if ui.button("Compute").on_hover_text("Over the current scenario, coarse to fine").clicked() {
            out.push(Action::Lab(LabCommand::OpenMap(f)));
        }
        if ui.add_enabled(app.lab.map().is_some(), egui::Button::new("Clear")).clicked() {
            out.push(Action::Lab(LabCommand::CloseMap));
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

/// A level's picture as a texture, made once when the level is done: a
/// frame then draws one image, not a rectangle a cell (4,096 of them cost the
/// page's main thread milliseconds a frame, rebuilt and uploaded every frame).
#[derive(Clone)]
struct Picture {
    key: (usize, u64),
    texture: egui::TextureHandle,
    range: (f64, f64),
    diverging: bool,
}

fn picture(app: &SleighApp, ui: &mut egui::Ui, spec: &MapSpec, (g, digest): (&Grid, u64), out: &mut Vec<Action>) {
    let (rect, response) = ui.allocate_exact_size(egui::vec2(SIDE, SIDE), egui::Sense::click_and_drag());
    crate::app::platform::test_hook::track("map", rect);
    let id = egui::Id::unique("map picture");
    let key = (g.n, digest);
    let cached = ui.data(|d| d.get_temp::<Picture>(id)).filter(|p| p.key == key);
    let Picture { texture, range, diverging, .. } = cached.unwrap_or_else(|| {
        let (range, diverging) = scale(g);
        let (w, _, rgba) = image(g, 1);
        let cells = egui::ColorImage::from_rgba_unmultiplied([w, w], &rgba[..w * w * 4]);
        let texture = ui.ctx().load_texture("map", cells, egui::TextureOptions::NEAREST);
        let p = Picture { key, texture, range, diverging };
        ui.data_mut(|d| d.insert_temp(id, p.clone()));
        p
    });
    let cell = SIDE / g.n as f32;
    let painter = ui.painter_at(rect);
    let whole = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
    painter.image(texture.id(), rect, whole, egui::Color32::WHITE);
    // The running sleigh's place, if it lies on the map.
    let s: &Scenario = app.lab.scenario();
    let value_of = |t: &Target| match t {
        Target::Wn => app.lab.driven().map_or(f64::NAN, |d| (WN.get)(d)),
        t => t.get(s),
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
        ui.label("Hover to read a cell; click to load its sleigh; drag a box to zoom in.");
    }
    if response.clicked()
        && let Some((i, j)) = response.interact_pointer_pos().and_then(under)
    {
        out.push(Action::Lab(LabCommand::LoadMapCell { i, j }));
    }
    if let Some(zoom) = dragged_box(ui, &response, rect, &painter) {
        out.push(Action::Ui(UiAction::ZoomMap(spec.zoomed(zoom.0, zoom.1))));
    }
}

/// A box dragged on the map, drawn while it is dragged; when it is let go (and
/// is more than a few points wide and high), its corners as fractions of the
/// ranges across and up.
type Fractions = ((f64, f64), (f64, f64));
fn dragged_box(
    ui: &egui::Ui,
    response: &egui::Response,
    rect: egui::Rect,
    painter: &egui::Painter,
) -> Option<Fractions> {
    let id = response.id.with("box");
    if response.drag_started()
        && let Some(p) = ui.input(|i| i.pointer.press_origin())
    {
        ui.data_mut(|d| d.insert_temp(id, p));
    }
    let start: egui::Pos2 = ui.data(|d| d.get_temp(id))?;
    let now = response.interact_pointer_pos().or(response.hover_pos())?;
    let boxed = egui::Rect::from_two_pos(start, now).intersect(rect);
    painter.rect_stroke(boxed, 0.0, egui::Stroke::new(1.5, egui::Color32::WHITE), egui::StrokeKind::Middle);
    if !response.drag_stopped() {
        return None;
    }
    ui.data_mut(|d| d.remove::<egui::Pos2>(id));
    let fx = |x: f32| ((x - rect.left()) / rect.width()) as f64;
    let fy = |y: f32| ((rect.bottom() - y) / rect.height()) as f64;
    (boxed.width() >= 6.0 && boxed.height() >= 6.0)
        .then(|| ((fx(boxed.left()), fx(boxed.right())), (fy(boxed.bottom()), fy(boxed.top()))))
}

/// The map as an image: `px` pixels a cell, and under it a colour bar from the
/// scale's low end to its high end; RGBA rows, top first.
pub fn image(g: &Grid, px: usize) -> (usize, usize, Vec<u8>) {
    let (range, diverging) = scale(g);
    let (w, bar) = (g.n * px, 3 * px.max(4));
    let h = w + bar;
    let mut rgba = Vec::with_capacity(w * h * 4);
    for y in 0..h {
        for x in 0..w {
            let c = if y < w {
                colour(g.at(x / px, g.n - 1 - y / px), range, diverging)
            } else {
                let f = x as f64 / (w - 1).max(1) as f64;
                colour(range.0 + f * (range.1 - range.0), range, diverging)
            };
            rgba.extend_from_slice(&[c.r(), c.g(), c.b(), 255]);
        }
    }
    (w, h, rgba)
}

/// What the map's PNG says about itself (its text chunks).
pub fn description(spec: &MapSpec, g: &Grid) -> String {
    let ((lo, hi), _) = scale(g);
    format!(
        "{} over {} from {} to {} (across) and {} from {} to {} (up), {}x{} cells, T = {}; colour bar {} to {}",
        spec.observe.name(),
        spec.x.target.path(),
        spec.x.from,
        spec.x.to,
        spec.y.target.path(),
        spec.y.from,
        spec.y.to,
        g.n,
        g.n,
        spec.t_end,
        lo,
        hi
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exported picture: a block of pixels per cell, row 0 at the bottom,
    /// the colour bar from the scale's low end to its high end under it; its
    /// PNG decodes with the description in its text chunk.
    #[test]
    fn the_map_png_shows_the_cells_the_right_way_up_with_its_scale() {
        let n = 16;
        let values: Vec<f64> = (0..n * n).map(|k| (k / n) as f64).collect(); // grows upwards
        let g = Grid { n, values, failed: None };
        let (w, h, rgba) = image(&g, 4);
        assert_eq!((w, h, rgba.len()), (64, 64 + 12, 64 * 76 * 4));
        let px = |x: usize, y: usize| [rgba[4 * (y * w + x)], rgba[4 * (y * w + x) + 1], rgba[4 * (y * w + x) + 2]];
        let (range, diverging) = scale(&g);
        let top = colour(g.at(0, n - 1), range, diverging);
        assert_eq!(px(0, 0), [top.r(), top.g(), top.b()], "the top row is the last row up");
        assert_ne!(px(0, 0), px(0, 63));
        assert_eq!(px(0, 70), px(0, 63), "the bar starts at the low end");
        assert_eq!(px(63, 70), px(63, 0), "and ends at the high end");
        let text = description(&MapSpec::default(), &g);
        let bytes = crate::app::platform::share::encode_png(w, h, &rgba, &[("Description", &text)]).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let reader = decoder.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (64, 76));
        let chunk = &reader.info().uncompressed_latin1_text[0];
        assert!(chunk.text.contains("params.alpha from") && chunk.text.contains("16x16"), "{}", chunk.text);
    }
}
