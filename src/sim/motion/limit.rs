//! Where the running sleigh's held-mass motion settles in the plane: the circle
//! (or line) of [`crate::sim::model::held_mass::heading`], placed by running a
//! copy of the sleigh ahead.

use glam::DVec2;

use crate::sim::integrate::dop853::Tolerance;
use crate::sim::model::dynamics::Drive;
use crate::sim::model::held_mass::{Heading, HeldMotion, heading};
use crate::sim::motion::simulation::Simulation;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Params;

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
        use crate::sim::motion::simulation::Direction;
        use crate::sim::scenario::{Initial, Mode};
        let initial = Initial { p1: 0.4, p2: 1.0, r: 0.3, r_dot: 0.2, ..Initial::REST };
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
