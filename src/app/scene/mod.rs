//! From the sleigh's state to what the GPU draws: the camera, the body, the blade,
//! the mass, the spring, the centre of mass and the grid spacing.

pub mod outline_edit;
pub mod overlays;
pub mod viewport;

use eframe::egui;
use glam::{DVec2, Vec2};
use serde::{Deserialize, Serialize};

use crate::render::{CameraUniform, SceneFrame, ShapeInstance};
use crate::sim::link::View;
use crate::sim::{Observables, Params};

/// egui's points as the f64 vectors the lab works in.
pub fn to_dvec2(v: egui::Vec2) -> DVec2 {
    DVec2::new(v.x as f64, v.y as f64)
}

/// The lab's f64 vectors as egui's points.
pub fn to_egui(v: DVec2) -> egui::Vec2 {
    egui::vec2(v.x as f32, v.y as f32)
}

/// The view: a world point at the centre and a zoom, following the sleigh unless
/// the user pans.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Camera {
    pub center: DVec2,
    /// Points (logical pixels) per world unit.
    pub zoom: f64,
    pub follow: bool,
}

impl Default for Camera {
    fn default() -> Self {
        Self { center: DVec2::ZERO, zoom: 40.0, follow: true }
    }
}

impl Camera {
    /// Where a link's view looks: at its zoom, or at the default one zoomed in
    /// on a body (its reach `extent`) too small to see there.
    pub fn of_view(v: View, extent: f64) -> Self {
        let mut c = Camera { center: v.center, zoom: v.zoom.unwrap_or(Camera::default().zoom), follow: v.follow };
        if v.zoom.is_none() {
            c.show_body(extent);
        }
        c
    }

    /// The link's view of this camera at the lab's `speed`.
    pub fn view(self, speed: f64) -> View {
        View { speed, center: self.center, zoom: Some(self.zoom), follow: self.follow }
    }

    /// Where the world point `w` is drawn in the scene's `rect`.
    pub fn to_screen(&self, rect: egui::Rect, w: DVec2) -> egui::Pos2 {
        rect.center() + to_egui(self.to_view(w))
    }
}

pub use crate::sim::link::ZOOM_RANGE;

/// The least a body reaches from its centre on screen when a preset opens, points.
pub const MIN_BODY_POINTS: f64 = 30.0;

/// How far the body reaches from its centre, world units: its outline's
/// farthest point, or the larger semi-axis of the ellipse that stands for it.
pub fn body_extent(params: &Params) -> f64 {
    match params.body.shaped().filter(|s| s.outline.len() >= 3) {
        Some(s) => s.outline.iter().map(|p| DVec2::new(p[0], p[1]).length()).fold(0.0, f64::max),
        None => params.A.max(params.B),
    }
}

/// Screen y points down, the world's y up.
const FLIP_Y: DVec2 = DVec2::new(1.0, -1.0);

impl Camera {
    pub fn zoom_by(&mut self, factor: f64) {
        if factor.is_finite() && factor > 0.0 {
            self.zoom = (self.zoom * factor).clamp(ZOOM_RANGE.lo, ZOOM_RANGE.hi);
        }
    }

    /// Pans by a drag of `d` points; the view stops following.
    pub fn pan(&mut self, d: DVec2) {
        self.center -= FLIP_Y * d / self.zoom;
        self.follow = false;
    }

    /// Zooms in on a body drawn smaller than [`MIN_BODY_POINTS`] at this zoom
    /// (its reach from the centre, in world units, `extent`): rotor-sleigh's
    /// plate, 0.25 long a side, was a speck at the default zoom.
    pub fn show_body(&mut self, extent: f64) {
        if extent > 0.0 && extent * self.zoom < MIN_BODY_POINTS {
            self.zoom = (MIN_BODY_POINTS / extent).clamp(ZOOM_RANGE.lo, ZOOM_RANGE.hi);
        }
    }

    /// Frames the world box from `min` to `max` in a view of `size` points.
    pub fn fit(&mut self, (min, max): (DVec2, DVec2), size: DVec2, margin: f64) {
        let extent = (max - min).max(DVec2::splat(1e-3)) + 2.0 * margin;
        self.center = 0.5 * (min + max);
        self.zoom = (size / extent).min_element().clamp(ZOOM_RANGE.lo, ZOOM_RANGE.hi);
        self.follow = false;
    }

    /// World point under a position given in points from the view's centre.
    pub fn to_world(&self, from_center: DVec2) -> DVec2 {
        self.center + FLIP_Y * from_center / self.zoom
    }

    /// Position in points from the view's centre of a world point.
    pub fn to_view(&self, w: DVec2) -> DVec2 {
        FLIP_Y * (w - self.center) * self.zoom
    }
}

/// A "nice" grid spacing (1, 2 or 5 times a power of ten) with minor lines at
/// least `min_px` apart.
pub fn grid_spacing(points_per_unit: f64, min_px: f64) -> f64 {
    let raw = min_px / points_per_unit.max(1e-12);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * p).find(|&s| s >= raw).unwrap_or(10.0 * p)
}

/// Colours (premultiplied by the shader), chosen to read on a dark background.
pub struct Palette {
    pub body: [f32; 4],
    pub outline: [f32; 4],
    pub axes: [f32; 4],
    pub blade: [f32; 4],
    pub mass: [f32; 4],
    pub spring: [f32; 4],
    pub com: [f32; 4],
    pub grid: [f32; 4],
    pub trail: [f32; 4],
    /// Under the grid: the scene's own background, drawn in the grid's pass
    /// (none for the palettes drawn over another's scene).
    pub background: [f32; 4],
}

/// The scene's background: its grid pass paints it ([`Palette::background`]),
/// and the viewport fills it where the scene cannot be drawn.
pub const BACKGROUND_RGB: [u8; 3] = [14, 17, 24];
const BACKGROUND: [f32; 4] =
    [BACKGROUND_RGB[0] as f32 / 255.0, BACKGROUND_RGB[1] as f32 / 255.0, BACKGROUND_RGB[2] as f32 / 255.0, 1.0];

pub const DARK: Palette = Palette {
    body: [0.25, 0.45, 0.75, 0.55],
    outline: [0.75, 0.85, 1.0, 1.0],
    axes: [0.75, 0.85, 1.0, 0.35],
    blade: [1.0, 0.85, 0.3, 1.0],
    mass: [0.95, 0.35, 0.3, 1.0],
    spring: [0.85, 0.85, 0.85, 0.9],
    com: [0.3, 1.0, 0.5, 1.0],
    grid: [0.6, 0.65, 0.7, 0.25],
    trail: [0.35, 0.85, 1.0, 0.9],
    background: BACKGROUND,
};

/// Presenter mode: saturated, opaque colours and a stronger grid, which survive
/// a washed-out projector.
pub const BRIGHT: Palette = Palette {
    body: [0.2, 0.5, 1.0, 0.85],
    outline: [1.0, 1.0, 1.0, 1.0],
    axes: [1.0, 1.0, 1.0, 0.6],
    blade: [1.0, 0.9, 0.0, 1.0],
    mass: [1.0, 0.2, 0.2, 1.0],
    spring: [1.0, 1.0, 1.0, 1.0],
    com: [0.2, 1.0, 0.3, 1.0],
    grid: [0.8, 0.85, 0.9, 0.45],
    trail: [0.2, 1.0, 1.0, 1.0],
    background: BACKGROUND,
};

/// The "what if" twin: the same shapes in warm colours, lighter.
pub const TWIN: Palette = Palette {
    body: [0.85, 0.45, 0.15, 0.35],
    outline: [1.0, 0.7, 0.4, 0.9],
    axes: [1.0, 0.7, 0.4, 0.3],
    blade: [1.0, 0.6, 0.2, 0.9],
    mass: [1.0, 0.5, 0.8, 0.9],
    spring: [1.0, 0.8, 0.6, 0.7],
    com: [1.0, 0.9, 0.4, 0.9],
    grid: [0.0; 4],
    trail: [1.0, 0.6, 0.25, 0.9],
    background: [0.0; 4],
};

/// An ensemble member's faint body, tinted by its colour value's `rgb`.
pub fn faint(rgb: [f32; 3]) -> Palette {
    let [r, g, b] = rgb;
    Palette {
        body: [r, g, b, 0.10],
        outline: [r, g, b, 0.45],
        axes: [0.0; 4],
        blade: [r, g, b, 0.6],
        mass: [r, g, b, 0.5],
        spring: [0.0; 4],
        com: [0.0; 4],
        grid: [0.0; 4],
        trail: [0.0; 4],
        background: [0.0; 4],
    }
}

/// World-space geometry of the sleigh at one state (f64, for hit tests too).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub p: DVec2,
    pub e1: DVec2,
    pub centre: DVec2,
    /// Angle of the body axis f1.
    pub body_angle: f64,
    pub mass: DVec2,
    /// Centre of mass of plate and internal mass.
    pub com: DVec2,
    /// The mass's track: where r = 0 lies and which way r grows (the blade line
    /// itself, P and e1, unless the scenario gives a track).
    pub track_start: DVec2,
    pub track_dir: DVec2,
}

impl Geometry {
    /// MODEL.md's geometry: C = P + a f1 + b f2, the mass at
    /// P + (d1 + r cos beta) e1 + (d2 + r sin beta) e2 (P + r e1 on the blade line).
    pub fn new(params: &Params, o: &Observables) -> Self {
        let phi = o.theta - params.alpha;
        let f1 = DVec2::from_angle(phi);
        let (p, e1) = (o.position(), o.heading());
        let e2 = e1.perp();
        let centre = p + params.a * f1 + params.b * f1.perp();
        let t = params.track;
        let (sb, cb) = t.angle.sin_cos();
        let track_dir = cb * e1 + sb * e2;
        let track_start = p + t.along * e1 + t.across * e2;
        let mass = track_start + o.r * track_dir;
        let com = (params.M * centre + params.m * mass) / (params.M + params.m);
        Self { p, e1, centre, body_angle: phi, mass, com, track_start, track_dir }
    }

    /// Where the mass would be at `w` projected on its track: its r.
    pub fn r_at(&self, w: DVec2) -> f64 {
        (w - self.track_start).dot(self.track_dir)
    }
}

/// Everything but the trail, in coordinates relative to `origin` (f32 on the GPU).
pub fn sleigh_shapes(
    params: &Params,
    o: &Observables,
    free: bool,
    origin: DVec2,
    zoom: f64,
    pal: &Palette,
) -> Vec<ShapeInstance> {
    let g = Geometry::new(params, o);
    let rel = |w: DVec2| (w - origin).as_vec2();
    let f1 = DVec2::from_angle(g.body_angle);
    let f2 = f1.perp();
    let mut v = body_shapes(params, &g, &rel, pal);
    v.push(ShapeInstance::capsule(rel(g.centre - params.A * f1), rel(g.centre + params.A * f1), 1.0, pal.axes));
    v.push(ShapeInstance::capsule(rel(g.centre - params.B * f2), rel(g.centre + params.B * f2), 1.0, pal.axes));
    // The blade: a thick segment along e1 at P with an arrow head pointing forward.
    let half = 0.3 * params.A.min(params.B).max(0.05);
    let tip = g.p + half * g.e1;
    v.push(ShapeInstance::capsule(rel(g.p - half * g.e1), rel(tip), 5.0, pal.blade));
    let n = g.e1.perp();
    let head = 0.4 * half;
    for side in [-1.0, 1.0] {
        let back = tip - head * g.e1 + 0.6 * head * side * n;
        v.push(ShapeInstance::capsule(rel(tip), rel(back), 3.0, pal.blade));
    }
    if params.m > 0.0 && !params.track.is_zero() {
        // The track, a rail in the body, its length the body's size.
        let half = params.A.max(params.B);
        v.push(ShapeInstance::capsule(
            rel(g.track_start - half * g.track_dir),
            rel(g.track_start + half * g.track_dir),
            2.0,
            pal.axes,
        ));
    }
    if params.rotor.J > 0.0 {
        rotor_shapes(params, o, &g, &rel, pal, &mut v);
    }
    if params.m > 0.0 {
        if free && o.r.abs() > 1e-9 {
            // A zigzag spring from the track's origin to the mass.
            let turns = 8;
            let amp = 0.08 * params.B.min(params.A);
            let across = g.track_dir.perp();
            let mut prev = g.track_start;
            for k in 1..=2 * turns {
                let s = o.r * k as f64 / (2 * turns) as f64;
                let off = if k == 2 * turns {
                    0.0
                } else if k % 2 == 0 {
                    -amp
                } else {
                    amp
                };
                let q = g.track_start + s * g.track_dir + off * across;
                v.push(ShapeInstance::capsule(rel(prev), rel(q), 1.5, pal.spring));
                prev = q;
            }
        }
        // Disk area grows with m; never smaller than a few pixels.
        let radius = (0.12 * params.m.sqrt() * params.A.min(params.B).max(0.1)).max(4.0 / zoom) as f32;
        v.push(ShapeInstance::ellipse(rel(g.mass), Vec2::splat(radius), 0.0, pal.mass));
    }
    let c = (3.0 / zoom) as f32;
    v.push(ShapeInstance::ellipse(rel(g.com), Vec2::splat(c), 0.0, pal.com));
    v
}

/// The rotor: a wheel at the body's centre whose spoke turns with psi (the
/// rotor's angle to the body), so its spin reads at a glance.
fn rotor_shapes(
    params: &Params,
    o: &Observables,
    g: &Geometry,
    rel: &dyn Fn(DVec2) -> Vec2,
    pal: &Palette,
    v: &mut Vec<ShapeInstance>,
) {
    let radius = 0.35 * params.A.min(params.B).max(0.05);
    let segments = 20;
    let at = |k: usize| g.centre + radius * DVec2::from_angle(std::f64::consts::TAU * k as f64 / segments as f64);
    for k in 0..segments {
        v.push(ShapeInstance::capsule(rel(at(k)), rel(at(k + 1)), 1.5, pal.spring));
    }
    let spoke = DVec2::from_angle(g.body_angle + o.psi);
    v.push(ShapeInstance::capsule(rel(g.centre - radius * spoke), rel(g.centre + radius * spoke), 2.5, pal.mass));
}

/// The plate: the ellipse (filled and outlined on the GPU), or another body's
/// outline, triangulated (earcut) and outlined with capsules. A tensor body has
/// no outline: the ellipse of its `A`, `B` stands for it.
fn body_shapes(params: &Params, g: &Geometry, rel: &dyn Fn(DVec2) -> Vec2, pal: &Palette) -> Vec<ShapeInstance> {
    let shaped = params.body.shaped().filter(|s| s.outline.len() >= 3);
    let Some(shaped) = shaped else {
        let axes = Vec2::new(params.A as f32, params.B as f32);
        return vec![
            ShapeInstance::ellipse(rel(g.centre), axes, g.body_angle as f32, pal.body),
            ShapeInstance::outline(rel(g.centre), axes, g.body_angle as f32, 2.0, pal.outline),
        ];
    };
    let (f1, f2) = (DVec2::from_angle(g.body_angle), DVec2::from_angle(g.body_angle).perp());
    let world: Vec<Vec2> = shaped.outline.iter().map(|p| rel(g.centre + p[0] * f1 + p[1] * f2)).collect();
    let mut v: Vec<ShapeInstance> = triangles(params.body.id(), &shaped.outline)
        .chunks_exact(3)
        .map(|t| ShapeInstance::triangle(world[t[0]], world[t[1]], world[t[2]], pal.body))
        .collect();
    for k in 0..world.len() {
        v.push(ShapeInstance::capsule(world[k], world[(k + 1) % world.len()], 2.0, pal.outline));
    }
    v
}

thread_local! {
    /// Triangulations by body, made once: outlines do not change under a body's id.
    static TRIANGLES: std::cell::RefCell<Vec<(u32, std::rc::Rc<Vec<usize>>)>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The outline's triangles as vertex indices (earcut; empty if it fails).
pub fn triangles(id: u32, outline: &[DVec2]) -> std::rc::Rc<Vec<usize>> {
    TRIANGLES.with(|cache| {
        if let Some((_, t)) = cache.borrow().iter().find(|(k, _)| *k == id) {
            return t.clone();
        }
        let flat: Vec<f64> = outline.iter().flat_map(|p| [p[0], p[1]]).collect();
        let t = std::rc::Rc::new(earcutr::earcut(&flat, &[], 2).unwrap_or_default());
        let mut cache = cache.borrow_mut();
        if cache.len() > 64 {
            cache.remove(0);
        }
        cache.push((id, t.clone()));
        t
    })
}

/// The frame for the GPU: camera, grid, sleigh and trail state.
#[allow(clippy::too_many_arguments)]
pub fn frame(
    camera: &Camera,
    origin: DVec2,
    size_px: Vec2,
    pixels_per_point: f32,
    t_now: f64,
    fade: f64,
    shapes: Vec<ShapeInstance>,
    trail: crate::lab::trail::SharedTrail,
    dots: Option<crate::lab::trail::SharedTrail>,
    pal: &Palette,
) -> SceneFrame {
    let scale = camera.zoom * pixels_per_point as f64;
    SceneFrame {
        camera: CameraUniform {
            center: (camera.center - origin).as_vec2(),
            scale: scale as f32,
            t_now: t_now as f32,
            viewport: size_px,
            fade: fade as f32,
            grid: grid_spacing(camera.zoom, 24.0) as f32,
        },
        background: vec![ShapeInstance::grid(origin.as_vec2(), pal.grid, pal.background)],
        shapes,
        trail_color: pal.trail,
        trail_width_px: 2.5 * pixels_per_point,
        trail,
        dots,
        clock: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_spacing_is_nice_and_wide_enough() {
        for zoom in [0.3, 1.0, 7.0, 40.0, 333.0] {
            let s = grid_spacing(zoom, 24.0);
            assert!(s * zoom >= 24.0 - 1e-9 && s * zoom < 24.0 * 5.0, "zoom {zoom}: {s}");
            let m = s / 10f64.powf(s.log10().floor());
            assert!([1.0, 2.0, 5.0].iter().any(|n| (m - n).abs() < 1e-9), "{s}");
        }
    }

    #[test]
    fn camera_round_trips_and_fits() {
        let mut c = Camera { center: DVec2::new(3.0, -2.0), zoom: 25.0, follow: true };
        let w = c.to_world(DVec2::new(50.0, -10.0));
        assert!(w.x > 3.0 && w.y > -2.0, "right and up of the centre: {w}");
        let v = c.to_view(w);
        assert!((v - DVec2::new(50.0, -10.0)).length() < 1e-9);
        c.pan(DVec2::new(10.0, 0.0));
        assert!(!c.follow);
        c.fit((DVec2::ZERO, DVec2::new(10.0, 5.0)), DVec2::splat(200.0), 0.0);
        assert_eq!(c.center, DVec2::new(5.0, 2.5));
        assert_eq!(c.zoom, 20.0);
    }
}
