//! The held-mass circles of a rotated blade in closed form, and the walk on
//! them ([`Circles`]): the controller's long-range estimate, one of its
//! candidates, and where the circles turn both ways its score.

use glam::DVec2;

use super::{Limits, locked_kinetic_energy};
use crate::sim::math;
use crate::sim::model::dynamics::Model;
use crate::sim::model::held_mass::{self, Heading};
use crate::sim::motion::simulation::Simulation;

/// Longest a walk of [`Circles::walk_time`] is followed, seconds.
const WALK_LIMIT: f64 = 3000.0;
/// Its time step, seconds.
const WALK_DT: f64 = 0.5;
/// Half-widths phi tried for the walking cycle, in (0, pi/2].
const WALK_PHIS: usize = 45;

/// The circles a held mass runs on, for every level the bounds allow, in
/// closed form (MODEL.md's relative equilibria): the signed radius
/// R(r) = -I13(r) / I23 is linear in r, and at kinetic energy T the speed on
/// the circle of radius R is |u| = sqrt(2T / (I11/R^2 + 2 I12/R + I22)).
#[derive(Clone, Copy, Debug)]
pub(super) struct Circles {
    model: Model,
    /// The radii at the bounds, lower first.
    pub(super) ra: f64,
    pub(super) rb: f64,
    /// The walking cycle: its tight and wide radius and half-width phi.
    tight: f64,
    wide: f64,
    phi: f64,
}

impl Circles {
    /// `None` for a straight-line sleigh (I23 = 0).
    pub(super) fn new(model: &Model, lim: &Limits) -> Option<Self> {
        let (Heading::Circle { radius: r0 }, Heading::Circle { radius: r1 }) =
            (held_mass::heading(model, lim.r_min), held_mass::heading(model, lim.r_max))
        else {
            return None;
        };
        let mut c = Self { model: *model, ra: r0.min(r1), rb: r0.max(r1), tight: r0, wide: r1, phi: 1.0 };
        // The best walking cycle over pairs of levels turning the same way: it
        // gains 2 (R_w - R_t) sin(phi) a cycle, in 2 phi R_w / u_w + (2 pi - 2 phi) R_t / u_t.
        let levels: Vec<f64> = (0..=8).map(|k| lim.r_min + (lim.r_max - lim.r_min) * k as f64 / 8.0).collect();
        let mut best = 0.0;
        for &lt in &levels {
            for &lw in &levels {
                let (rt, rw) = (c.radius(lt), c.radius(lw));
                if rt * rw <= 0.0 || rt.abs() >= rw.abs() {
                    continue;
                }
                let (ht, hw) = (rt.abs() / c.speed(rt, 1.0), rw.abs() / c.speed(rw, 1.0));
                for k in 1..=WALK_PHIS {
                    let phi = std::f64::consts::FRAC_PI_2 * k as f64 / WALK_PHIS as f64;
                    let rate = 2.0 * (rw.abs() - rt.abs()) * math::sin(phi)
                        / (2.0 * phi * hw + (std::f64::consts::TAU - 2.0 * phi) * ht);
                    if rate > best {
                        best = rate;
                        (c.tight, c.wide, c.phi) = (rt, rw, phi);
                    }
                }
            }
        }
        Some(c)
    }

    /// Whether the bounds hold circles of both senses (I13 = 0 inside them, as
    /// at alpha = 0.5 in the fluid). There every circle is small (|R| <= 3.2
    /// at alpha = 0.5), every held level misses a far goal, and the osculating
    /// score flips between the senses and thrashes the mass (gross work 17
    /// times the net on a missed goal); the walk prices the way round. Where
    /// all circles turn one way (fig-4.4.1) the osculating score did better
    /// (STEERING.md has both).
    pub(super) fn both_senses(&self) -> bool {
        self.ra < 0.0 && self.rb > 0.0
    }

    /// The signed radius of the circle with the mass held at `r`.
    fn radius(&self, r: f64) -> f64 {
        match held_mass::heading(&self.model, r) {
            Heading::Circle { radius } => radius,
            Heading::Line => f64::INFINITY,
        }
    }

    /// |u| on the circle of signed radius `radius` at kinetic energy `t_kin`.
    fn speed(&self, radius: f64, t_kin: f64) -> f64 {
        let i = self.model.inertia.locked(self.level(radius));
        (2.0 * t_kin / (i.I11 / (radius * radius) + 2.0 * i.I12 / radius + i.I22)).max(0.0).sqrt()
    }

    /// Seconds a sleigh at `p` with body heading angle `theta`, moving forward
    /// (`sense` > 0) or back at kinetic energy `t_kin`, needs to reach `goal`
    /// when it may run any of these circles, switched at once: a rollout of the
    /// walking cycle — the wide circle while the direction of travel is within
    /// phi of the goal's bearing, the tight one otherwise — until the goal lies
    /// on a circle tangent to the path, then round that arc. A unicycle stepped
    /// every [`WALK_DT`], no integration; it ignores the transients after a
    /// switch, and agrees with what the controller takes at the start's energy
    /// (STEERING.md).
    pub(super) fn walk_time(&self, p: DVec2, theta: f64, sense: f64, t_kin: f64, goal: DVec2) -> f64 {
        self.walk(p, theta, sense, t_kin, goal, WALK_LIMIT, &mut |_, _| {})
    }

    /// The walk of [`Circles::walk_time`] as commands from `t0` for `horizon`
    /// seconds: the level of each circle it runs, from when it starts running
    /// it, and the level of the final arc once the goal is on one.
    pub(super) fn walk_plan(&self, s: &Simulation, goal: DVec2, horizon: f64) -> Vec<[f64; 2]> {
        let t_kin = locked_kinetic_energy(s).max(1e-12);
        let o = s.observe();
        let t0 = s.t();
        let mut commands: Vec<[f64; 2]> = Vec::new();
        self.walk(o.position(), o.heading().to_angle(), o.u.signum(), t_kin, goal, horizon, &mut |t, radius| {
            let r = self.level(radius);
            if commands.last().is_none_or(|c| c[1] != r) {
                commands.push([t0 + t, r]);
            }
        });
        commands
    }

    /// The mass position whose circle has this signed radius (R is linear in r).
    fn level(&self, radius: f64) -> f64 {
        let (r0, r1) = (self.radius(0.0), self.radius(1.0));
        (radius - r0) / (r1 - r0)
    }

    /// The rollout behind [`Circles::walk_time`], for at most `limit` seconds:
    /// `on(t, radius)` hears the circle run from `t` (every step, and the
    /// final arc's); returns the time to the goal, `limit` if not there by then.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        mut p: DVec2,
        mut theta: f64,
        sense: f64,
        t_kin: f64,
        goal: DVec2,
        limit: f64,
        on: &mut dyn FnMut(f64, f64),
    ) -> f64 {
        let (u_tight, u_wide) = (self.speed(self.tight, t_kin), self.speed(self.wide, t_kin));
        let mut t = 0.0;
        while t < limit {
            let e1 = DVec2::from_angle(theta);
            let g = goal - p;
            let across = g.dot(e1.perp());
            // The tangent circle through the goal: |g - R n| = |R|.
            let through = if across.abs() > 1e-12 { g.length_squared() / (2.0 * across) } else { f64::INFINITY };
            if (self.ra..=self.rb).contains(&through) {
                on(t, through);
                return t + arc_time(p, e1, sense, through, goal, self.speed(through, t_kin).max(1e-9));
            }
            let travel = (e1 * sense).to_angle();
            let off =
                (travel - g.to_angle() + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            let (radius, u) = if off.abs() <= self.phi { (self.wide, u_wide) } else { (self.tight, u_tight) };
            on(t, radius);
            // The unicycle's exact arc over one step.
            let dtheta = sense * u * WALK_DT / radius;
            let centre = p + radius * e1.perp();
            p = centre + DVec2::from_angle(dtheta).rotate(p - centre);
            theta += dtheta;
            t += WALK_DT;
        }
        limit
    }
}

/// Seconds along the circle of signed radius `radius` tangent at `p` (heading
/// `e1`, moving forward when `u > 0`) from `p` to `goal`, at `speed`.
fn arc_time(p: DVec2, e1: DVec2, u: f64, radius: f64, goal: DVec2, speed: f64) -> f64 {
    let centre = p + radius * e1.perp();
    let a_now = (p - centre).to_angle();
    let a_goal = (goal - centre).to_angle();
    // omega = u / R: the sense the contact point runs round the centre.
    let sense = u.signum() * radius.signum();
    let swept = ((a_goal - a_now) * sense).rem_euclid(std::f64::consts::TAU);
    swept * radius.abs() / speed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;
    use crate::sim::steer::actuated;
    use crate::sim::steer::test_start;

    /// The closed form the pump planner estimates with: with the mass held at r
    /// the integrated sleigh settles on a circle of radius R(r) and runs it at
    /// sqrt(2T / (I11/R^2 + 2 I12/R + I22)), T its kinetic energy (kept).
    #[test]
    fn held_circles_match_the_closed_form() {
        let sim = test_start("fig-4.4.1", |_| {});
        let c = Circles::new(sim.model(), &Limits::default()).expect("a rotated blade has circles");
        assert!(c.ra < c.rb && c.ra * c.rb > 0.0, "all one way round: {} {}", c.ra, c.rb);
        assert!(c.tight.abs() < c.wide.abs() && c.phi > 0.0 && c.phi <= std::f64::consts::FRAC_PI_2);
        // Relative, after 400 s: the tight circle is approached slowly.
        const SETTLED: f64 = 1e-3;
        for r in [-3.0, -1.0, 0.0, 1.5, 3.0] {
            let mut s = sim.clone();
            s.set_target(r);
            s.advance_to(400.0).unwrap();
            let o = s.observe();
            let radius = c.radius(r);
            assert!(
                (o.u / o.omega - radius).abs() < SETTLED * radius.abs(),
                "r = {r}: u/omega {} vs R {radius}",
                o.u / o.omega
            );
            let speed = c.speed(radius, locked_kinetic_energy(&s));
            assert!((o.u.abs() - speed).abs() < SETTLED * speed, "r = {r}: |u| {} vs {speed}", o.u.abs());
        }
        let straight = Model::new(presets::find("fig-4.2.1").unwrap().scenario.params);
        assert!(Circles::new(&straight, &Limits::default()).is_none(), "a straight blade has lines, not circles");
    }

    /// The closed form's walk: a goal on a circle tangent to the path costs the
    /// arc round it; a far one at least the distance over the fastest circle's
    /// speed, and more the farther it is.
    #[test]
    fn the_closed_form_walk_takes_the_arc_or_walks() {
        let sc = actuated(&presets::find("fig-4.4.1").unwrap().scenario);
        let c = Circles::new(&Model::new(sc.params), &Limits::default()).unwrap();
        let (p, theta, t_kin) = (DVec2::ZERO, 0.0, 0.1);
        // A quarter of the way round the circle of radius -3 (clockwise, u > 0).
        let radius = -3.0;
        let centre = DVec2::new(0.0, radius);
        let goal = centre + DVec2::from_angle(std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4) * radius.abs();
        let arc = std::f64::consts::FRAC_PI_4 * radius.abs() / c.speed(radius, t_kin);
        let walk = c.walk_time(p, theta, 1.0, t_kin, goal);
        assert!((walk - arc).abs() < 1e-9 * arc, "{walk} vs {arc}");
        let fastest = (0..=12).map(|k| c.speed(c.radius(-3.0 + 0.5 * k as f64), t_kin)).fold(0.0, f64::max);
        let mut last = 0.0;
        for d in [10.0, 20.0, 40.0] {
            let goal = DVec2::new(-d, 0.0);
            let walk = c.walk_time(p, theta, 1.0, t_kin, goal);
            assert!(walk >= d / fastest && walk < WALK_LIMIT && walk > last, "{d}: {walk}");
            last = walk;
        }
    }

    /// The walk as commands: from now, switching between the cycle's two levels
    /// (each a level whose circle has the cycle's radius), then the final arc's
    /// level, all within the bounds; cut at the horizon.
    #[test]
    fn the_walk_plan_switches_between_the_cycles_levels_then_takes_the_arc() {
        let sim = test_start("fig-4.4.1", |_| {});
        let lim = Limits::default();
        let c = Circles::new(sim.model(), &lim).unwrap();
        let goal = DVec2::new(-20.0, 5.0);
        let plan = c.walk_plan(&sim, goal, WALK_LIMIT);
        assert!(plan.len() > 4, "it walks: {plan:?}");
        assert_eq!(plan[0][0], sim.t());
        assert!(plan.windows(2).all(|w| w[1][0] > w[0][0] && w[1][1] != w[0][1]), "one command a switch");
        let (tight, wide) = (c.level(c.tight), c.level(c.wide));
        for &[_, r] in &plan[..plan.len() - 1] {
            assert!(r == tight || r == wide, "{r} is one of the cycle's levels {tight}, {wide}");
        }
        for radius in [c.tight, c.wide] {
            assert!((c.radius(c.level(radius)) - radius).abs() < 1e-9 * radius.abs());
        }
        let last = plan.last().unwrap()[1];
        assert!(
            last >= lim.r_min - 1e-9 && last <= lim.r_max + 1e-9 && last != tight && last != wide,
            "the arc at {last}"
        );
        let short = c.walk_plan(&sim, goal, 10.0);
        assert!(short.last().unwrap()[0] < sim.t() + 10.0 && short.len() < plan.len());
    }
}
