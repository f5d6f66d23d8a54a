//! Drawn over the GPU scene with egui's painter, reading the lab only: the past
//! (t < 0) dashed, the twin's trail, the circle or line a held mass heads for, the
//! schedule's switch points, the challenge's ring, the steering goal and the path
//! the controller predicts, the scale bar and the "can't keep up" warning.

use crate::sim::model::limits::Range;
use eframe::egui;
use glam::DVec2;

use crate::app::scene::{self, Camera};
use crate::lab::Lab;
use crate::sim::motion::limit::Limit;

/// The past trail (t < 0), dashed as in the dissertation's figures.
pub const PAST_COLOUR: egui::Color32 = egui::Color32::from_rgb(170, 175, 200);
/// The "what if" twin, in the scene and the plots.
pub const TWIN_COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 150, 60);
/// The circle or line a held mass heads for.
pub const HEADING_COLOUR: egui::Color32 = egui::Color32::from_rgb(130, 235, 160);
const SWITCH_COLOUR: egui::Color32 = egui::Color32::from_rgb(240, 200, 80);
const GOAL_COLOUR: egui::Color32 = egui::Color32::from_rgb(120, 200, 255);

/// Screen points closer than this to the last one kept are dropped from overlay
/// lines: the picture is the same, the tessellation much cheaper when zoomed out.
const OVERLAY_STEP_PX: f32 = 1.5;

fn thin(points: impl Iterator<Item = egui::Pos2>) -> Vec<egui::Pos2> {
    let mut out: Vec<egui::Pos2> = Vec::new();
    for p in points {
        if out.last().is_none_or(|l| l.distance(p) >= OVERLAY_STEP_PX) {
            out.push(p);
        }
    }
    out
}

/// A dashed polyline, only where it can be seen: each segment is clipped to
/// the scene (with a margin) first. egui makes a shape per dash along the
/// whole length, and a past that runs far out (drag or a damper, integrated
/// backward, gains energy) once asked it for billions of them.
fn dashed(painter: &egui::Painter, rect: egui::Rect, pts: &[egui::Pos2], stroke: egui::Stroke, dash: f32, gap: f32) {
    for run in clipped(pts, rect.expand(dash + gap)) {
        painter.extend(egui::Shape::dashed_line(&run, stroke, dash, gap));
    }
}

/// The parts of the polyline `pts` inside `r`, each a polyline of its own.
fn clipped(pts: &[egui::Pos2], r: egui::Rect) -> Vec<Vec<egui::Pos2>> {
    let mut runs: Vec<Vec<egui::Pos2>> = Vec::new();
    let mut open = false;
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((a, b, left)) => {
                if !open {
                    runs.push(vec![a]);
                }
                runs.last_mut().expect("a run is open").push(b);
                // Left the box: the next part starts a run of its own.
                open = !left;
            }
            None => open = false,
        }
    }
    runs
}

/// The segment from `a` to `b` cut to the box `r` (Liang-Barsky), if any of it
/// is inside, and whether it leaves the box before `b`. Ends inside are kept
/// exactly, so a run of segments inside stays one polyline.
fn clip_segment(a: egui::Pos2, b: egui::Pos2, r: egui::Rect) -> Option<(egui::Pos2, egui::Pos2, bool)> {
    // In f64: a point a billion pixels out has no pixels left in f32.
    let wide = |p: egui::Pos2| DVec2::new(p.x as f64, p.y as f64);
    let (a64, d) = (wide(a), wide(b) - wide(a));
    let at = |t: f64| egui::pos2((a64.x + t * d.x) as f32, (a64.y + t * d.y) as f32);
    let (min, max) = (wide(r.min), wide(r.max));
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-d.x, a64.x - min.x), (d.x, max.x - a64.x), (-d.y, a64.y - min.y), (d.y, max.y - a64.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    let from = if t0 > 0.0 { at(t0) } else { a };
    let (to, left) = if t1 < 1.0 { (at(t1), true) } else { (b, false) };
    (t0 <= t1 && a.is_finite() && b.is_finite()).then_some((from, to, left))
}

pub fn draw(lab: &Lab, camera: &Camera, painter: &egui::Painter, rect: egui::Rect) {
    let at = |w: DVec2| camera.to_screen(rect, w);
    let px = |d: f64| (d * camera.zoom) as f32;
    let past = lab.hints().past();
    if past.len() > 1 {
        let pts = thin(past.iter().map(|p| at(p.p)));
        dashed(painter, rect, &pts, egui::Stroke::new(1.5, PAST_COLOUR), 6.0, 5.0);
    }
    if let Some(t) = lab.twin() {
        let mut pts = thin(t.run.trail().points().map(at));
        pts.push(at(t.run.observe().position()));
        painter.add(egui::Shape::line(pts, egui::Stroke::new(2.0, TWIN_COLOUR)));
    }
    if let Some(limit) = lab.hints().heading() {
        heading(painter, rect, camera, &at, limit);
    }
    for m in lab.hints().switch_marks() {
        let c = at(m.p);
        painter.circle_stroke(c, 5.0, egui::Stroke::new(1.5, SWITCH_COLOUR));
        let font = egui::FontId::proportional(11.0);
        painter.text(
            c + egui::vec2(7.0, -7.0),
            egui::Align2::LEFT_BOTTOM,
            format!("t={:.0}", m.t),
            font,
            SWITCH_COLOUR,
        );
    }
    let steering = lab.steering();
    let capture = steering.config.capture;
    if let Some(ch) = &steering.challenge {
        let colour = if ch.done.is_some() {
            egui::Color32::from_rgb(120, 220, 120)
        } else {
            egui::Color32::from_rgb(255, 120, 200)
        };
        painter.circle_stroke(at(ch.goal), px(capture).max(4.0), egui::Stroke::new(2.5, colour));
    }
    if let Some(ctl) = &steering.controller {
        if let Some(p) = &ctl.prediction {
            let faint = egui::Color32::from_rgba_unmultiplied(120, 200, 255, 90);
            painter.add(egui::Shape::line(p.points.iter().map(|&w| at(w)).collect(), egui::Stroke::new(1.5, faint)));
        }
        let g = at(ctl.goal);
        let stroke = egui::Stroke::new(2.0, GOAL_COLOUR);
        // The estimated arrival, from the plan being played.
        if let (Some(p), crate::sim::steer::Status::Steering) = (&ctl.prediction, ctl.status) {
            let text = format!("~{:.0} s", p.cost);
            painter.text(
                g + egui::vec2(10.0, 8.0),
                egui::Align2::LEFT_TOP,
                text,
                egui::FontId::proportional(13.0),
                GOAL_COLOUR,
            );
        }
        painter.circle_stroke(g, px(capture).max(4.0), stroke);
        painter.line_segment([g - egui::vec2(6.0, 0.0), g + egui::vec2(6.0, 0.0)], stroke);
        painter.line_segment([g - egui::vec2(0.0, 6.0), g + egui::vec2(0.0, 6.0)], stroke);
        // The route's waypoints still to come, numbered, joined in order.
        let mut from = g;
        let route_stroke = egui::Stroke::new(1.5, GOAL_COLOUR.gamma_multiply(0.6));
        for (k, &w) in steering.route.iter().enumerate() {
            let p = at(w);
            dashed(painter, rect, &[from, p], route_stroke, 6.0, 5.0);
            painter.circle_stroke(p, px(capture).max(4.0), stroke);
            let label = format!("{}", k + 2);
            painter.text(
                p + egui::vec2(8.0, -8.0),
                egui::Align2::LEFT_BOTTOM,
                label,
                egui::FontId::proportional(13.0),
                GOAL_COLOUR,
            );
            from = p;
        }
    }
    if let Some(race) = &steering.race {
        race_course(painter, race, &at, px(capture).max(6.0));
    }
    scale_bar(painter, rect, camera);
    if let Some(ens) = lab.ensemble() {
        legend(painter, rect, ens);
    }
    if lab.lagging() {
        painter.text(
            rect.right_top() + egui::vec2(-10.0, 10.0),
            egui::Align2::RIGHT_TOP,
            "can't keep up: running slower than the set speed",
            egui::FontId::proportional(14.0),
            egui::Color32::from_rgb(255, 180, 60),
        );
    }
}

/// The circle or line a held mass heads for, dashed and named.
fn heading(painter: &egui::Painter, rect: egui::Rect, camera: &Camera, at: &dyn Fn(DVec2) -> egui::Pos2, limit: Limit) {
    let stroke = egui::Stroke::new(1.5, HEADING_COLOUR);
    let font = egui::FontId::proportional(12.0);
    match limit {
        Limit::Circle { center, radius } => {
            let pts: Vec<egui::Pos2> = (0..=180)
                .map(|k| at(center + radius.abs() * DVec2::from_angle(std::f64::consts::TAU * k as f64 / 180.0)))
                .collect();
            dashed(painter, rect, &pts, stroke, 8.0, 6.0);
            painter.circle_filled(at(center), 2.5, HEADING_COLOUR);
            let label = at(center + DVec2::new(0.0, radius.abs())) - egui::vec2(0.0, 4.0);
            let text = format!("heading: circle R = {:.2}", radius.abs());
            painter.text(label, egui::Align2::CENTER_BOTTOM, text, font, HEADING_COLOUR);
        }
        Limit::Line { point, direction } => {
            let reach = 4.0 * (rect.width() + rect.height()) as f64 / camera.zoom;
            let ends = [at(point - reach * direction), at(point + reach * direction)];
            dashed(painter, rect, &ends, stroke, 8.0, 6.0);
            let ahead = at(point + 3.0 * direction);
            painter.text(ahead, egui::Align2::LEFT_BOTTOM, "heading: straight line", font, HEADING_COLOUR);
        }
    }
}

/// The ensemble's colour key, at the scene's lower right: what the colour is,
/// and the viridis bar from its lowest to its highest value.
fn legend(painter: &egui::Painter, rect: egui::Rect, ens: &crate::lab::ensemble::Ensemble) {
    let Range { lo, hi } = ens.value_range();
    let (w, h) = (140.0, 10.0);
    let bar = egui::Rect::from_min_size(rect.right_bottom() + egui::vec2(-w - 16.0, -30.0), egui::vec2(w, h));
    let steps = 28;
    for k in 0..steps {
        let f = (k as f64 + 0.5) / steps as f64;
        let [r, g, b] = crate::app::scene::viewport::viridis(f);
        let x0 = bar.left() + bar.width() * k as f32 / steps as f32;
        let cell = egui::Rect::from_min_max(
            egui::pos2(x0, bar.top()),
            egui::pos2(x0 + bar.width() / steps as f32 + 0.5, bar.bottom()),
        );
        painter.rect_filled(
            cell,
            0.0,
            egui::Color32::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8),
        );
    }
    let font = egui::FontId::proportional(12.0);
    let text = egui::Color32::from_gray(220);
    let title = format!("ensemble of {}, coloured by {}", ens.len(), ens.colour_label());
    painter.text(bar.right_top() - egui::vec2(0.0, 3.0), egui::Align2::RIGHT_BOTTOM, title, font.clone(), text);
    painter.text(
        bar.left_bottom() + egui::vec2(0.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("{lo:.4}"),
        font.clone(),
        text,
    );
    painter.text(bar.right_bottom() + egui::vec2(0.0, 2.0), egui::Align2::RIGHT_TOP, format!("{hi:.4}"), font, text);
}

fn scale_bar(painter: &egui::Painter, rect: egui::Rect, camera: &Camera) {
    let len = scene::grid_spacing(camera.zoom, 80.0);
    let px = (len * camera.zoom) as f32;
    let y = rect.bottom() - 18.0;
    let x0 = rect.left() + 16.0;
    let stroke = egui::Stroke::new(2.0, egui::Color32::from_gray(220));
    painter.line_segment([egui::pos2(x0, y), egui::pos2(x0 + px, y)], stroke);
    for x in [x0, x0 + px] {
        painter.line_segment([egui::pos2(x, y - 5.0), egui::pos2(x, y + 5.0)], stroke);
    }
    painter.text(
        egui::pos2(x0 + px / 2.0, y - 6.0),
        egui::Align2::CENTER_BOTTOM,
        format!("{len}"),
        egui::FontId::proportional(13.0),
        egui::Color32::from_gray(220),
    );
}

/// Colours of a race's two paths: the hand's and the controller's.
pub const HAND_COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 150, 60);
pub const CONTROLLER_COLOUR: egui::Color32 = egui::Color32::from_rgb(90, 180, 255);

/// A race's gates (numbered; passed ones dimmed) and both paths so far.
fn race_course(painter: &egui::Painter, race: &crate::lab::race::Race, at: &dyn Fn(DVec2) -> egui::Pos2, radius: f32) {
    for (leg, colour) in [(&race.hand, HAND_COLOUR), (&race.controller, CONTROLLER_COLOUR)] {
        if leg.path.len() > 1 {
            painter.add(egui::Shape::line(leg.path.iter().map(|&w| at(w)).collect(), egui::Stroke::new(2.0, colour)));
        }
    }
    let passed = match race.phase {
        crate::lab::race::Phase::ByHand => race.hand.passed,
        crate::lab::race::Phase::Controller => race.controller.passed,
        crate::lab::race::Phase::Done => race.gates.len(),
    };
    for (k, &g) in race.gates.iter().enumerate() {
        let colour = if k < passed { GOAL_COLOUR.gamma_multiply(0.4) } else { egui::Color32::from_rgb(255, 220, 80) };
        let p = at(g);
        painter.circle_stroke(p, radius, egui::Stroke::new(2.5, colour));
        painter.text(p, egui::Align2::CENTER_CENTER, format!("{}", k + 1), egui::FontId::proportional(14.0), colour);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path far outside is cut to the box; inside, it stays one polyline.
    #[test]
    fn a_dashed_path_is_cut_to_what_can_be_seen() {
        let r = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(100.0, 100.0));
        let p = |x: f32, y: f32| egui::pos2(x, y);
        let inside = [p(10.0, 10.0), p(10.1, 10.3), p(50.0, 50.0)];
        assert_eq!(clipped(&inside, r), vec![inside.to_vec()]);
        // Out to 1e9 pixels and back: two runs, each within the box.
        let runs = clipped(&[p(50.0, 50.0), p(1e9, 50.0), p(1e9, 60.0), p(50.0, 60.0)], r);
        assert_eq!(runs, vec![vec![p(50.0, 50.0), p(100.0, 50.0)], vec![p(100.0, 60.0), p(50.0, 60.0)]]);
        assert!(clipped(&[p(-1e9, -5.0), p(1e9, -5.0)], r).is_empty(), "passes outside");
        assert_eq!(clipped(&[p(-1e9, 5.0), p(1e9, 5.0)], r), vec![vec![p(0.0, 5.0), p(100.0, 5.0)]]);
        assert!(clipped(&[p(f32::NAN, 5.0), p(5.0, 5.0)], r).is_empty());
    }
}
