//! The scene's rectangle: pointer and wheel input turned into actions (drag the
//! mass along the blade, drag empty space to pan, click to steer, wheel or pinch
//! to zoom), and the frame the GPU draws (also built by the frame benchmark).

use crate::sim::model::limits::Range;
use eframe::egui;
use glam::{DVec2, Vec2};

use crate::app::actions::{Action, UiAction};
use crate::app::scene::{self, Camera, Geometry};
use crate::app::{SleighApp, scene::overlays};
use crate::lab::Lab;
use crate::lab::command::LabCommand;
use crate::lab::ensemble::{FAINT_BODIES, colour_value};
use crate::render::{SceneCallback, SceneFrame, ShapeInstance};
use crate::sim::{Drive, Mode};

/// A press within this many points of the mass grabs it.
const GRAB_PX: f64 = 14.0;

/// Points from the rectangle's centre, as the camera reads them.
fn from_center(rect: egui::Rect, p: egui::Pos2) -> DVec2 {
    scene::to_dvec2(p - rect.center())
}

/// Draws the scene into `rect` and returns what the pointer asked for.
pub fn show(app: &SleighApp, ui: &mut egui::Ui, rect: egui::Rect) -> Vec<Action> {
    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let mut actions = input(&app.lab, &app.view.camera, app.ui.edit_outline, ui, rect, &response);
    // The first click or drag on the scene folds the figure note out of the way.
    if (response.clicked() || response.drag_started()) && app.view.show_figure_note && app.ui.figure_note_open {
        actions.push(Action::Ui(UiAction::FoldFigureNote(true)));
    }
    let painter = ui.painter_at(rect);
    if app.gpu.available() {
        let ppp = ui.ctx().pixels_per_point();
        let size_px = Vec2::new(rect.width() * ppp, rect.height() * ppp);
        let pal = if app.ui.page_mode.present { &scene::BRIGHT } else { &scene::DARK };
        let mut frame = scene_frame_in(&app.lab, &app.view.camera, app.view.trail_fade, size_px, ppp, pal);
        frame.clock = Some(app.gpu.clock.clone());
        painter.add(eframe::egui_wgpu::Callback::new_paint_callback(rect, SceneCallback(frame)));
    } else {
        let [r, g, b] = scene::BACKGROUND_RGB;
        painter.rect_filled(rect, 0.0, egui::Color32::from_rgb(r, g, b));
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "No GPU graphics (WebGPU or WebGL2) are available, so the scene cannot be drawn.",
            egui::FontId::proportional(16.0),
            egui::Color32::LIGHT_RED,
        );
    }
    overlays::draw(&app.lab, &app.view.camera, &painter, rect);
    if app.ui.edit_outline {
        let at = |w: glam::DVec2| app.view.camera.to_screen(rect, w);
        crate::app::scene::outline_edit::draw(&app.lab, &at, &painter, rect);
    }
    actions
}

/// The pointer over the scene. Whether a drag holds the mass is the drag's own
/// state, kept in egui's memory for this widget.
fn input(
    lab: &Lab,
    camera: &Camera,
    editing: bool,
    ui: &egui::Ui,
    rect: egui::Rect,
    response: &egui::Response,
) -> Vec<Action> {
    let mut out = Vec::new();
    let params = lab.sim().model().params;
    let g = Geometry::new(&params, &lab.observe());
    let world = |p: egui::Pos2| camera.to_world(from_center(rect, p));
    wheel(ui, response, &mut out);
    if editing && crate::app::scene::outline_edit::input(lab, camera, &world, ui, response, &mut out) {
        return out;
    }
    // Two fingers: the pinch zooms (in `wheel`) and their middle pans; neither
    // grabs the mass nor steers.
    if let Some(touch) = ui.input(|i| i.multi_touch()) {
        let d = touch.translation_delta;
        if d != egui::Vec2::ZERO {
            out.push(Action::Ui(UiAction::Pan(scene::to_dvec2(d))));
        }
        return out;
    }
    let id = response.id.with("dragging mass");
    let mut dragging_mass = ui.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    if response.drag_started()
        && let Some(pos) = response.interact_pointer_pos()
    {
        dragging_mass = params.m > 0.0 && world(pos).distance(g.mass) * camera.zoom < GRAB_PX;
    }
    if response.dragged() {
        if dragging_mass {
            if let Some(pos) = response.interact_pointer_pos() {
                out.push(Action::Lab(LabCommand::MoveMass { r: g.r_at(world(pos)), hold: true }));
            }
        } else {
            let d = response.drag_delta();
            out.push(Action::Ui(UiAction::Pan(scene::to_dvec2(d))));
        }
    }
    if response.drag_stopped() && dragging_mass {
        dragging_mass = false;
        out.push(Action::Lab(LabCommand::ReleaseMass));
    }
    ui.data_mut(|d| d.insert_temp(id, dragging_mass));
    // A click or tap (not a drag) is a goal for click-to-go; with shift, the
    // next waypoint of a route (route mode does this for taps, in `apply`).
    if response.clicked()
        && let Some(pos) = response.interact_pointer_pos()
    {
        let shift = ui.input(|i| i.modifiers.shift);
        out.push(if shift {
            Action::Lab(LabCommand::AddWaypoint(world(pos)))
        } else {
            Action::Lab(LabCommand::SteerTo(world(pos)))
        });
    }
    out
}

/// The wheel or a pinch over the scene zooms.
fn wheel(ui: &egui::Ui, response: &egui::Response, out: &mut Vec<Action>) {
    if response.hovered() {
        let (zoom, scroll) = ui.ctx().input(|i| (i.zoom_delta() as f64, i.smooth_scroll_delta().y as f64));
        let factor = zoom * (scroll * 0.0015).exp();
        if factor != 1.0 {
            out.push(Action::Ui(UiAction::ZoomBy(factor)));
        }
    }
}

/// What the GPU draws this frame: the twin first, so the sleigh itself is drawn
/// over it, then an ensemble's dots over both; the grid, and the trail the
/// renderer uploads from.
pub fn scene_frame(lab: &Lab, camera: &Camera, trail_fade: f64, size_px: Vec2, ppp: f32) -> SceneFrame {
    scene_frame_in(lab, camera, trail_fade, size_px, ppp, &scene::DARK)
}

/// [`scene_frame`] with the sleigh, its trail and the grid in `pal` (presenter
/// mode's is brighter).
pub fn scene_frame_in(
    lab: &Lab,
    camera: &Camera,
    trail_fade: f64,
    size_px: Vec2,
    ppp: f32,
    pal: &scene::Palette,
) -> SceneFrame {
    let origin = lab.main().trail().origin;
    let shapes_of = |run: &crate::lab::live_run::Run, palette| {
        let sim = run.sim();
        let free = sim.r_target().is_none() && matches!(sim.drive(), Drive::Spring);
        scene::sleigh_shapes(&sim.model().params, &sim.observe(), free, origin, camera.zoom, palette)
    };
    let mut shapes: Vec<ShapeInstance> = lab.twin().map(|t| shapes_of(&t.run, &scene::TWIN)).unwrap_or_default();
    let main_free = matches!(lab.scenario().mode, Mode::Free) && lab.sim().r_target().is_none();
    let sim = lab.sim();
    shapes.extend(scene::sleigh_shapes(&sim.model().params, &sim.observe(), main_free, origin, camera.zoom, pal));
    if let Some(ens) = lab.ensemble() {
        // Over the sleigh, so a tight cloud still shows: a few members as faint
        // bodies, many as dots, coloured by each member's value (viridis).
        let Range { lo, hi } = ens.value_range();
        let dot = glam::Vec2::splat((2.5 / camera.zoom) as f32);
        let bodies = ens.members().filter(|m| m.len() <= FAINT_BODIES).unwrap_or_default();
        for m in bodies {
            let faint = scene::faint(viridis(colour_value(m.value, lo, hi)));
            let shapes_of =
                scene::sleigh_shapes(&m.sim.model().params, &m.sim.observe(), false, origin, camera.zoom, &faint);
            shapes.extend(shapes_of.into_iter().filter(|s| s.color[3] > 0.0));
        }
        for (row, v) in ens.rows().iter().zip(ens.values()) {
            let [r, g, b] = viridis(colour_value(*v, lo, hi));
            shapes.push(ShapeInstance::ellipse((row.position() - origin).as_vec2(), dot, 0.0, [r, g, b, 0.9]));
        }
    }
    let dots = lab.ensemble().map(|e| e.trail_handle());
    scene::frame(camera, origin, size_px, ppp, lab.t(), trail_fade, shapes, lab.main().trail_handle(), dots, pal)
}

/// The viridis colour at `f` in [0, 1] (the scene's dots, the legend).
pub fn viridis(f: f64) -> [f32; 3] {
    let c = colorous::VIRIDIS.eval_continuous(f.clamp(0.0, 1.0));
    [c.r as f32 / 255.0, c.g as f32 / 255.0, c.b as f32 / 255.0]
}

#[cfg(test)]
mod tests {
    use web_time::Duration;

    use super::*;
    use crate::lab::{Lab, SAMPLE_DT};

    /// The members leave trails (dots tagged with their colour value, thinned member
    /// by member); a few are drawn as faint bodies, many as dots only.
    #[test]
    fn ensemble_members_leave_trails_and_few_are_drawn_as_bodies() {
        use crate::sim::explore::ensemble::EnsembleSpec;
        let shapes_with = |n: usize| {
            let mut lab = Lab::from_preset("fig-3.4.15");
            lab.start_ensemble(EnsembleSpec { n, spread: EnsembleSpec::spread_from_link("p1:0.2").unwrap() }).unwrap();
            lab.playing = true;
            for _ in 0..20 {
                lab.frame(0.1, Duration::from_secs(5));
            }
            let camera = Camera::default();
            let frame = scene_frame(&lab, &camera, 30.0, glam::Vec2::splat(500.0), 1.0);
            (lab, frame.shapes.len())
        };
        let (alone, _) = shapes_with(1);
        let (lab, few) = shapes_with(7);
        let (_, many) = shapes_with(100);
        let ens = lab.ensemble().unwrap();
        let trail = ens.trail_handle();
        let trail = trail.lock().unwrap();
        let (points, _) = trail.uploads_since(0);
        let tags: Vec<f32> = points.iter().flat_map(|u| u.points.iter().map(|p| p.tag)).collect();
        let samples = (lab.t() / SAMPLE_DT).round() as usize;
        assert!(trail.len() > 7 * samples / 2 && trail.len() <= 7 * (samples + 1), "{} points", trail.len());
        assert!(tags.iter().all(|t| (0.0..=1.0).contains(t)) && tags.contains(&0.0) && tags.contains(&1.0));
        drop(trail);
        let bare = {
            let camera = Camera::default();
            let mut lab = alone;
            lab.stop_ensemble();
            scene_frame(&lab, &camera, 30.0, glam::Vec2::splat(500.0), 1.0).shapes.len()
        };
        assert!(few > bare + 7 * 5, "7 faint bodies and their dots: {few} shapes, {bare} without");
        assert_eq!(many, bare + 100, "100 members: a dot each");
    }
}
