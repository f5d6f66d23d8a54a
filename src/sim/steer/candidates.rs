//! What a re-plan tries and how it scores them: the candidate command
//! sequences, their predictions on clones of the running sleigh, and the
//! estimated time still to go at a prediction's end.

use super::walk::Circles;
use glam::DVec2;

use super::{Controller, Prediction, position, speed_scale, swim_period, swims, zero_i13};
use crate::sim::math;
use crate::sim::model::actuator::TargetPath;
use crate::sim::motion::simulation::Simulation;

/// Seconds between the predicted points kept for drawing and scoring.
pub(super) const SAMPLE_DT: f64 = 0.25;
/// How much a metre still to go weighs against a second, in units of the time
/// the sleigh needs to cover it: more than 1, since it must still turn.
pub(super) const DISTANCE_WEIGHT: f64 = 2.0;
/// What a sleigh heading straight away from the goal pays for turning round, in
/// seconds (of the order of a reversal's duration on the chapter-4 presets).
pub(super) const TURN_TIME: f64 = 30.0;
/// The kinetic energy the weights above were tuned at: the chapter-4 presets'
/// at their start (fig-4.2.1 0.103, fig-4.4.1 0.094).
pub const T_REF: f64 = 0.1;
/// The least [`Controller::pace`]: a sleigh 5 times as fast as at [`T_REF`] or
/// more keeps a horizon of a fifth.
pub(super) const PACE_MIN: f64 = 0.2;
/// When a two-switch candidate of [`Planner::Pump`] (on a rotated blade)
/// switches to its second level, seconds after the re-plan, times
/// [`Controller::pace`]: a grid over every other of the levels and these
/// delays (60 more candidates at 9 levels, about ten times the re-plan's time;
/// STEERING.md measures it).
pub(super) const SWITCH_DELAYS: [f64; 3] = [3.0, 8.0, 15.0];
/// Steps one prediction may take (a stiff configuration must not stall a frame).
pub(super) const PREDICTION_STEPS: u64 = 20_000;

impl Controller {
    /// The command sequences a re-plan tries: the rest of the plan being played,
    /// then each level held from now on.
    pub(super) fn candidates(&self, sim: &Simulation) -> Vec<Vec<[f64; 2]>> {
        let t = sim.t();
        let lim = self.config.limits;
        let mut levels: Vec<f64> = (0..self.config.levels.max(2))
            .map(|i| lim.r_min + (lim.r_max - lim.r_min) * i as f64 / (self.config.levels.max(2) - 1) as f64)
            .collect();
        let flip = zero_i13(sim);
        if !swims(sim) && flip > lim.r_min && flip < lim.r_max {
            levels.push(flip);
        }
        // Keep the plan being played (its remaining commands) in the running.
        let mut candidates: Vec<Vec<[f64; 2]>> = Vec::with_capacity(levels.len() + 1);
        if let Some(p) = &self.prediction {
            let rest: Vec<[f64; 2]> = p.commands.iter().copied().filter(|c| c[0] > t).collect();
            let current = p.commands.iter().rev().find(|c| c[0] <= t).map(|c| c[1]);
            if let Some(r) = current {
                let mut keep = vec![[t, r]];
                keep.extend(rest);
                candidates.push(keep);
            }
        }
        candidates.extend(levels.iter().map(|&r| vec![[t, r]]));
        let walks = self.walks(sim);
        // Two-switch candidates: one level for a while, then another, on a
        // rotated blade; a pumped sleigh, faster, switches sooner, as its
        // horizon shrinks (STEERING.md: every pumped goal of fig-4.4.1's 32
        // sooner with them; on straight blades they gained less and lost one).
        if walks.is_some() {
            let pace = self.pace(sim);
            let some: Vec<f64> = levels.iter().copied().take(self.config.levels.max(2)).step_by(2).collect();
            for &a in &some {
                for &b in some.iter().filter(|&&b| b != a) {
                    candidates.extend(SWITCH_DELAYS.iter().map(|&delay| vec![[t, a], [t + pace * delay, b]]));
                }
            }
        }
        // A multi-switch candidate: the closed form's walk over the horizon.
        if let Some(c) = walks {
            let horizon = self.horizon() * self.pace(sim);
            let plan: Vec<[f64; 2]> =
                c.walk_plan(sim, self.goal, horizon).into_iter().map(|[t, r]| [t, lim.clamp(r)]).collect();
            if !plan.is_empty() {
                candidates.push(plan);
            }
        }
        candidates
    }

    /// Plays `commands` on a clone of `sim` over the horizon and scores the path.
    pub fn predict(&self, sim: &Simulation, commands: Vec<[f64; 2]>) -> Prediction {
        let cfg = &self.config;
        let t0 = sim.t();
        let mut s = self.ahead(sim, PREDICTION_STEPS);
        let now = s.command().unwrap_or(0.0);
        s.set_command_path(TargetPath::rate_limited(t0, now, &commands, cfg.limits.rate));
        let speed = speed_scale(&s);
        let pace = self.pace(&s);
        let walk_score = self.walks(&s).filter(Circles::both_senses);
        let mut points = vec![position(&s)];
        let d0 = self.distance(&s);
        let (mut closest, mut closest_t, mut hit) = (d0, t0, None);
        let n = (self.horizon() * pace / SAMPLE_DT).ceil() as usize;
        for i in 1..=n {
            let t = t0 + i as f64 * SAMPLE_DT;
            if s.advance_to(t).is_err() {
                break;
            }
            points.push(position(&s));
            let d = self.distance(&s);
            if d < closest {
                (closest, closest_t) = (d, t);
            }
            if d <= cfg.capture {
                hit = Some(t);
                break;
            }
        }
        let cost = match hit {
            Some(th) => th - t0,
            None => {
                s.t() - t0
                    + match (&walk_score, swim_period(&s)) {
                        (Some(c), _) => self.walk_to_go(c, &s),
                        (None, Some(period)) => self.swim_to_go(&mut s, period, pace),
                        (None, None) => self.cost_to_go(&s, speed, pace),
                    }
            }
        };
        Prediction { commands, points, cost, closest, closest_t, hit }
    }

    /// A clone of `sim` to predict on: at the controller's tolerance, and
    /// allowed `steps` more integrator steps (a prediction that stalls fails
    /// instead of hanging the frame).
    pub(super) fn ahead(&self, sim: &Simulation, steps: u64) -> Simulation {
        let mut s = sim.clone();
        s.set_tolerance(self.config.tol);
        let st = s.stats();
        s.set_max_steps(st.accepted + st.rejected + steps);
        s
    }

    /// Estimated seconds to come back to the goal after passing it at distance `d`.
    pub(super) fn miss(&self, d: f64, speed: f64, pace: f64) -> f64 {
        TURN_TIME * pace + DISTANCE_WEIGHT * (d - self.config.capture).max(0.0) / speed
    }

    /// Estimated seconds from the end of a prediction to the goal. The motion
    /// there is continued along its osculating circle (or line) to the point
    /// nearest the goal: if that point is within the capture radius, the time to
    /// it is the cost; else the sleigh will have to come back, which costs
    /// [`TURN_TIME`] plus the distance left at [`DISTANCE_WEIGHT`] times the
    /// straight-line speed. A sleigh heading away pays up to a second turn.
    pub(super) fn cost_to_go(&self, s: &Simulation, speed: f64, pace: f64) -> f64 {
        let o = s.observe();
        self.cost_along(o.position(), o.heading(), o.u, o.omega, speed, pace)
    }

    /// A swimmer's [`Controller::cost_to_go`]: its motion averaged over one
    /// more gait period played ahead (the swing makes omega / u at an
    /// instant meaningless), as a circle or line through where that period
    /// ends, with the period's mean speed as the scale.
    fn swim_to_go(&self, s: &mut Simulation, period: f64, pace: f64) -> f64 {
        let (a, theta_a) = (position(s), s.state()[crate::sim::model::dynamics::slot::THETA]);
        if s.advance_to(s.t() + period).is_err() {
            return self.miss(self.distance(s), 1e-3, pace) + TURN_TIME * pace;
        }
        let (b, theta_b) = (position(s), s.state()[crate::sim::model::dynamics::slot::THETA]);
        let chord = b - a;
        let speed = chord.length() / period;
        let dir = chord.try_normalize().unwrap_or(DVec2::from_angle(theta_b));
        self.cost_along(b, dir, speed, (theta_b - theta_a) / period, speed.max(1e-3), pace) + period
    }

    /// [`Controller::cost_to_go`] for a sleigh at `p` with heading `e1`,
    /// speed `u` along it and turning rate `omega`.
    fn cost_along(&self, p: DVec2, e1: DVec2, u: f64, omega: f64, speed: f64, pace: f64) -> f64 {
        let cfg = &self.config;
        let miss = |d: f64| self.miss(d, speed, pace);
        let g = self.goal - p;
        let d = g.length();
        if u.abs() <= 1e-9 || u.is_nan() {
            return miss(d) + TURN_TIME * pace;
        }
        let dir = e1 * u.signum();
        let curvature = omega / u;
        let (near, time) = if curvature.abs() * d < 1e-3 {
            let along = g.dot(dir);
            let across = g.perp_dot(dir).abs();
            if along < 0.0 {
                // Heading away: a second turn, in proportion to the angle beyond 90 degrees.
                let beyond = math::atan2(across, along) / std::f64::consts::FRAC_PI_2 - 1.0;
                return miss(d) + TURN_TIME * pace * beyond;
            }
            (across, along / u.abs())
        } else {
            // The centre of curvature is P + (u / omega) e2; P turns about it at omega.
            let radius = u / omega;
            let centre = p + radius * e1.perp();
            let dc = self.goal.distance(centre);
            let a_now = (p - centre).to_angle();
            let a_goal = (self.goal - centre).to_angle();
            let swept = ((a_goal - a_now) * omega.signum()).rem_euclid(std::f64::consts::TAU);
            ((dc - radius.abs()).abs(), swept / omega.abs())
        };
        if near <= cfg.capture { time } else { time + miss(near) }
    }
}
