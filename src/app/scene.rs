//! From the sleigh's state to what the GPU draws: the camera, the body, the blade,
//! the mass, the spring, the centre of mass and the grid spacing.

use serde::{Deserialize, Serialize};

use crate::render::{CameraUniform, SceneFrame, ShapeInstance};
use crate::sim::{Observables, Params};

/// The view: a world point at the centre and a zoom, following the sleigh unless
/// the user pans.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Camera {
    pub center: (f64, f64),
    /// Points (logical pixels) per world unit.
    pub zoom: f64,
    pub follow: bool,
}

impl Default for Camera {
    fn default() -> Self {
        Self { center: (0.0, 0.0), zoom: 40.0, follow: true }
    }
}

pub const ZOOM_RANGE: (f64, f64) = (0.05, 5000.0);

impl Camera {
    pub fn zoom_by(&mut self, factor: f64) {
        if factor.is_finite() && factor > 0.0 {
            self.zoom = (self.zoom * factor).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        }
    }

    /// Pans by a drag of (dx, dy) points; the view stops following.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        self.center.0 -= dx / self.zoom;
        self.center.1 += dy / self.zoom;
        self.follow = false;
    }

    /// Frames a world box `[min x, min y, max x, max y]` in a view of `size` points.
    pub fn fit(&mut self, b: [f64; 4], size: (f64, f64), margin: f64) {
        let w = (b[2] - b[0]).max(1e-3) + 2.0 * margin;
        let h = (b[3] - b[1]).max(1e-3) + 2.0 * margin;
        self.center = (0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
        self.zoom = (size.0 / w).min(size.1 / h).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        self.follow = false;
    }

    /// World point under a position given in points from the view's centre.
    pub fn to_world(&self, from_center: (f64, f64)) -> (f64, f64) {
        (self.center.0 + from_center.0 / self.zoom, self.center.1 - from_center.1 / self.zoom)
    }

    /// Position in points from the view's centre of a world point.
    pub fn to_view(&self, w: (f64, f64)) -> (f64, f64) {
        ((w.0 - self.center.0) * self.zoom, -(w.1 - self.center.1) * self.zoom)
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
}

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
};

/// World-space geometry of the sleigh at one state (f64, for hit tests too).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub p: (f64, f64),
    pub e1: (f64, f64),
    pub centre: (f64, f64),
    /// Angle of the body axis f1.
    pub body_angle: f64,
    pub mass: (f64, f64),
    /// Centre of mass of plate and internal mass.
    pub com: (f64, f64),
}

impl Geometry {
    pub fn new(params: &Params, o: &Observables) -> Self {
        let phi = o.theta - params.alpha;
        let (f1, f2) = ((phi.cos(), phi.sin()), (-phi.sin(), phi.cos()));
        let e1 = (o.theta.cos(), o.theta.sin());
        let p = (o.x, o.y);
        let centre = (p.0 + params.a * f1.0 + params.b * f2.0, p.1 + params.a * f1.1 + params.b * f2.1);
        let mass = (p.0 + o.r * e1.0, p.1 + o.r * e1.1);
        let total = params.M + params.m;
        let com =
            ((params.M * centre.0 + params.m * mass.0) / total, (params.M * centre.1 + params.m * mass.1) / total);
        Self { p, e1, centre, body_angle: phi, mass, com }
    }
}

/// Everything but the trail, in coordinates relative to `origin` (f32 on the GPU).
pub fn sleigh_shapes(
    params: &Params,
    o: &Observables,
    free: bool,
    origin: (f64, f64),
    zoom: f64,
    pal: &Palette,
) -> Vec<ShapeInstance> {
    let g = Geometry::new(params, o);
    let rel = |w: (f64, f64)| [(w.0 - origin.0) as f32, (w.1 - origin.1) as f32];
    let along = |from: (f64, f64), dir: (f64, f64), s: f64| (from.0 + dir.0 * s, from.1 + dir.1 * s);
    let (ca, sa) = (g.body_angle.cos(), g.body_angle.sin());
    let f1 = (ca, sa);
    let f2 = (-sa, ca);
    let mut v = vec![
        ShapeInstance::ellipse(rel(g.centre), [params.A as f32, params.B as f32], g.body_angle as f32, pal.body),
        ShapeInstance::outline(
            rel(g.centre),
            [params.A as f32, params.B as f32],
            g.body_angle as f32,
            2.0,
            pal.outline,
        ),
        ShapeInstance::capsule(rel(along(g.centre, f1, -params.A)), rel(along(g.centre, f1, params.A)), 1.0, pal.axes),
        ShapeInstance::capsule(rel(along(g.centre, f2, -params.B)), rel(along(g.centre, f2, params.B)), 1.0, pal.axes),
    ];
    // The blade: a thick segment along e1 at P with an arrow head pointing forward.
    let half = 0.3 * params.A.min(params.B).max(0.05);
    let tip = along(g.p, g.e1, half);
    v.push(ShapeInstance::capsule(rel(along(g.p, g.e1, -half)), rel(tip), 5.0, pal.blade));
    let n = (-g.e1.1, g.e1.0);
    let head = 0.4 * half;
    for side in [-1.0, 1.0] {
        let back = (tip.0 - g.e1.0 * head + n.0 * head * 0.6 * side, tip.1 - g.e1.1 * head + n.1 * head * 0.6 * side);
        v.push(ShapeInstance::capsule(rel(tip), rel(back), 3.0, pal.blade));
    }
    if params.m > 0.0 {
        if free && o.r.abs() > 1e-9 {
            // A zigzag spring from P to the mass.
            let turns = 8;
            let amp = 0.08 * params.B.min(params.A);
            let mut prev = g.p;
            for k in 1..=2 * turns {
                let s = o.r * k as f64 / (2 * turns) as f64;
                let off = if k == 2 * turns {
                    0.0
                } else if k % 2 == 0 {
                    -amp
                } else {
                    amp
                };
                let q = (g.p.0 + g.e1.0 * s + n.0 * off, g.p.1 + g.e1.1 * s + n.1 * off);
                v.push(ShapeInstance::capsule(rel(prev), rel(q), 1.5, pal.spring));
                prev = q;
            }
        }
        // Disk area grows with m; never smaller than a few pixels.
        let radius = (0.12 * params.m.sqrt() * params.A.min(params.B).max(0.1)).max(4.0 / zoom) as f32;
        v.push(ShapeInstance::ellipse(rel(g.mass), [radius, radius], 0.0, pal.mass));
    }
    let c = (3.0 / zoom) as f32;
    v.push(ShapeInstance::ellipse(rel(g.com), [c, c], 0.0, pal.com));
    v
}

/// The frame for the GPU: camera, grid, sleigh and trail state.
#[allow(clippy::too_many_arguments)]
pub fn frame(
    camera: &Camera,
    origin: (f64, f64),
    size_px: (f32, f32),
    pixels_per_point: f32,
    t_now: f64,
    fade: f64,
    shapes: Vec<ShapeInstance>,
    trail: crate::render::trail::SharedTrail,
) -> SceneFrame {
    let scale = camera.zoom * pixels_per_point as f64;
    SceneFrame {
        camera: CameraUniform {
            center: [(camera.center.0 - origin.0) as f32, (camera.center.1 - origin.1) as f32],
            scale: scale as f32,
            t_now: t_now as f32,
            viewport: [size_px.0, size_px.1],
            fade: fade as f32,
            grid: grid_spacing(camera.zoom, 24.0) as f32,
        },
        background: vec![ShapeInstance::grid([origin.0 as f32, origin.1 as f32], DARK.grid)],
        shapes,
        trail_color: DARK.trail,
        trail_width_px: 2.5 * pixels_per_point,
        trail,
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
        let mut c = Camera { center: (3.0, -2.0), zoom: 25.0, follow: true };
        let w = c.to_world((50.0, -10.0));
        let v = c.to_view(w);
        assert!((v.0 - 50.0).abs() < 1e-9 && (v.1 + 10.0).abs() < 1e-9);
        c.pan(10.0, 0.0);
        assert!(!c.follow);
        c.fit([0.0, 0.0, 10.0, 5.0], (200.0, 200.0), 0.0);
        assert_eq!(c.center, (5.0, 2.5));
        assert_eq!(c.zoom, 20.0);
    }
}
