//! The mass held still: the closed-form motion of MODEL.md's last section and the
//! circle (or line) every such motion tends to. Tests check the integrator against
//! it; the app can draw the limit live.
#![allow(non_snake_case)]

use glam::{DMat2, DVec2};

use super::dop853::Tolerance;
use super::dynamics::{Drive, Model};
use super::simulation::Simulation;

/// Where a motion with the mass held at r ends up as t -> +inf.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heading {
    /// A uniform circle of this signed radius `R = u / omega = -I13 / I23`
    /// (positive: turning left, counter-clockwise, when u > 0).
    Circle { radius: f64 },
    /// A straight line (I23 = 0: no fluid, or a blade along a principal axis).
    Line,
}

/// The limiting heading with the mass held at `r`.
pub fn heading(model: &Model, r: f64) -> Heading {
    let i = model.inertia.locked(r);
    let scale = i.I22.max(i.I11.abs()).max(f64::MIN_POSITIVE);
    if i.I23.abs() <= 1e-14 * scale { Heading::Line } else { Heading::Circle { radius: -i.I13 / i.I23 } }
}

/// The circle or line a held-mass motion ends on, placed in the plane: where the
/// contact point will run if the mass stays where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// Centre and signed radius (positive: counter-clockwise when u > 0).
    Circle { center: DVec2, radius: f64 },
    /// A point on the line and the direction of travel.
    Line { point: DVec2, direction: DVec2 },
}

/// How far ahead [`predict_limit`] looks for the motion to settle.
pub const LIMIT_HORIZON: f64 = 600.0;
/// Settled: the osculating circle's centre (or the line's offset) moves less than
/// this, relative to max(1, |R|), between two looks.
pub const LIMIT_SETTLED: f64 = 1e-5;

/// Where the running sleigh ends up if the mass is held at `r` from now on.
///
/// The closed form gives the body-frame velocities and the radius, not where the
/// circle lies: that depends on the path on the way. So a copy of the simulation
/// runs ahead, one settling time `1/kappa` at a time, until the osculating circle
/// (centre `P + (u/omega) n`) or the heading line stops moving. `None` when the
/// sleigh is at rest or has not settled within [`LIMIT_HORIZON`].
pub fn predict_limit(sim: &Simulation, r: f64) -> Option<Limit> {
    let mut s = sim.clone();
    if matches!(s.drive(), Drive::Actuated { .. }) {
        s.set_target(r);
    } else {
        s.place_mass(r, true);
    }
    s.set_tolerance(Tolerance::new(1e-9, 1e-11));
    let model = *s.model();
    let o = s.observe();
    let motion = HeldMotion::new(&model, r, o.omega, o.u);
    if motion.energy.is_nan() || motion.energy <= 1e-300 {
        return None;
    }
    let line = heading(&model, r) == Heading::Line;
    let radius = match heading(&model, r) {
        Heading::Circle { radius } => radius,
        Heading::Line => f64::INFINITY,
    };
    let chunk = if motion.kappa > 0.0 { (1.0 / motion.kappa).clamp(0.05, 20.0) } else { 1.0 };
    let scale = if line { 1.0 } else { radius.abs().max(1.0) };
    // What must stop moving: the osculating centre P + (u/omega) n, or the line's
    // offset and heading.
    let estimate = |s: &Simulation| {
        let o = s.observe();
        let (e1, p) = (o.heading(), o.position());
        if line {
            (p, e1, DVec2::new(e1.perp().dot(p), o.theta))
        } else {
            let c = p + o.u / o.omega * e1.perp();
            (c, DVec2::ZERO, c)
        }
    };
    let mut last = estimate(&s).2;
    let mut calm = 0;
    let t0 = s.t();
    let mut t = t0;
    while t - t0 < LIMIT_HORIZON {
        t += chunk;
        s.advance_to(t).ok()?;
        let (point, direction, key) = estimate(&s);
        let moved = (key - last).abs().max_element();
        last = key;
        calm = if moved.is_finite() && moved < LIMIT_SETTLED * scale { calm + 1 } else { 0 };
        if calm >= 2 {
            return Some(if line { Limit::Line { point, direction } } else { Limit::Circle { center: point, radius } });
        }
    }
    None
}

/// `xi(t) = s X_perp sech(kappa (t - t0)) + X_inf tanh(kappa (t - t0))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldMotion {
    pub energy: f64,
    pub kappa: f64,
    pub t0: f64,
    pub s: f64,
    pub x_perp: DVec2,
    pub x_inf: DVec2,
    /// Set when the motion is uniform from the start (c = 0, or already at a
    /// relative equilibrium): then xi(t) = xi(0).
    pub uniform: Option<DVec2>,
}

impl HeldMotion {
    /// The motion from (omega, u) at t = 0 with the mass held at `r`.
    pub fn new(model: &Model, r: f64, omega: f64, u: f64) -> Self {
        let i = model.inertia.locked(r);
        // K: the kinetic energy's matrix on (omega, u); c: p3 = c · xi.
        let k = DMat2::from_cols(DVec2::new(i.I11, i.I12), DVec2::new(i.I12, i.I22));
        let kq = |a: DVec2, b: DVec2| a.dot(k * b);
        let xi0 = DVec2::new(omega, u);
        let two_e = kq(xi0, xi0);
        let det = k.determinant();
        let c = DVec2::new(i.I13, i.I23);
        let kinv_c = k.inverse() * c;
        let q = c.dot(kinv_c);
        let raw_inf = c.perp();
        let n_inf = kq(raw_inf, raw_inf);
        let mut m = Self {
            energy: 0.5 * two_e,
            kappa: 0.0,
            t0: 0.0,
            s: 1.0,
            x_perp: DVec2::ZERO,
            x_inf: DVec2::ZERO,
            uniform: Some(xi0),
        };
        if two_e <= 0.0 || q <= 0.0 || n_inf <= 0.0 {
            return m;
        }
        let sp = (two_e / q).sqrt();
        let si = (two_e / n_inf).sqrt();
        m.x_perp = kinv_c * sp;
        m.x_inf = raw_inf * si;
        m.kappa = (two_e * q / det).sqrt();
        let beta = kq(xi0, m.x_inf) / two_e;
        if beta.abs() >= 1.0 - 1e-15 {
            return m; // at a relative equilibrium (stable or unstable): stays there
        }
        m.t0 = -beta.atanh() / m.kappa;
        let p3 = c.dot(xi0);
        m.s = if p3 < 0.0 { -1.0 } else { 1.0 };
        m.uniform = None;
        m
    }

    /// (omega, u) at time t.
    pub fn at(&self, t: f64) -> DVec2 {
        if let Some(xi) = self.uniform {
            return xi;
        }
        let z = self.kappa * (t - self.t0);
        self.s * self.x_perp / z.cosh() + self.x_inf * z.tanh()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Params;

    #[test]
    fn heading_is_a_line_without_fluid_and_a_circle_with_it() {
        let vacuum = Model::new(Params { eps: 0.0, ..Params::default() });
        assert_eq!(heading(&vacuum, 1.0), Heading::Line);
        let p = Params { alpha: 0.3, ..Params::default() };
        let model = Model::new(p);
        let Heading::Circle { radius } = heading(&model, 1.0) else {
            panic!("a rotated blade in a fluid has I23 != 0");
        };
        let i = model.inertia.locked(1.0);
        assert_eq!(radius, -i.I13 / i.I23);
    }

    /// The closed form conserves energy and tends to X_inf, where p3 = 0.
    #[test]
    fn closed_form_conserves_energy_and_settles() {
        let model = Model::new(Params { alpha: 0.4, b: 0.1, ..Params::default() });
        let h = HeldMotion::new(&model, 0.5, 0.3, -0.7);
        let i = model.inertia.locked(0.5);
        for t in [-30.0, -1.0, 0.0, 2.5, 40.0] {
            let DVec2 { x: w, y: u } = h.at(t);
            let e = 0.5 * (i.I11 * w * w + 2.0 * i.I12 * w * u + i.I22 * u * u);
            assert!((e / h.energy - 1.0).abs() < 1e-13, "t = {t}");
        }
        let DVec2 { x: w, y: u } = h.at(1e3);
        assert!((i.I13 * w + i.I23 * u).abs() < 1e-12);
        assert_eq!((h.at(0.0) * 1e12).round(), DVec2::new(0.3e12, -0.7e12));
    }

    /// Distance from a limit: off the circle, or off the line.
    fn off(limit: &Limit, p: DVec2) -> f64 {
        match *limit {
            Limit::Circle { center, radius } => (p.distance(center) - radius.abs()).abs(),
            Limit::Line { point, direction } => (p - point).perp_dot(direction).abs(),
        }
    }

    /// The predicted circle (or line) is where the sleigh, with its mass held,
    /// really runs a long time later; moving the mass moves it.
    #[test]
    fn the_predicted_limit_is_where_the_sleigh_ends_up() {
        use crate::sim::scenario::{Initial, Mode};
        use crate::sim::simulation::Direction;
        let initial = Initial { p1: 0.4, p2: 1.0, r: 0.3, r_dot: 0.2, x: 0.0, y: 0.0, theta: 0.0 };
        let tol = Tolerance::new(1e-11, 1e-13);
        for (params, line) in
            [(Params { alpha: 0.5, ..Params::default() }, false), (Params { eps: 0.0, ..Params::default() }, true)]
        {
            let mut sim = Simulation::new(params, &initial, &Mode::Free, Direction::Forward, f64::INFINITY, tol);
            sim.advance_to(3.0).unwrap();
            let limit = predict_limit(&sim, 0.8).expect("settles");
            assert_eq!(matches!(limit, Limit::Line { .. }), line);
            let other = predict_limit(&sim, -0.8).expect("settles");
            let moved = match (limit, other) {
                (Limit::Circle { center: a, .. }, Limit::Circle { center: b, .. }) => a.distance(b),
                (Limit::Line { direction: a, .. }, Limit::Line { direction: b, .. }) => a.distance(b),
                _ => panic!("same kind"),
            };
            assert!(moved > 1e-2, "moving the mass moves the limit ({moved})");
            sim.place_mass(0.8, true);
            for t in [300.0, 320.0, 345.0] {
                sim.advance_to(t).unwrap();
                let o = sim.observe();
                let d = off(&limit, o.position());
                assert!(d < 1e-3, "t = {t}: {d} off {limit:?}");
            }
        }
    }
}
