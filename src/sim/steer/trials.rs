//! Steering runs as the command line and the tests make them: one goal, or a
//! route of waypoints, from a scenario's start, with the actuator's limits and
//! work recorded ([`Outcome`]); seeded goal sets and their median time.

use glam::DVec2;

use crate::sim::integrate::dop853::Tolerance;
use crate::sim::motion::simulation::Simulation;
use crate::sim::steer::{Config, Controller, Event, Limits, check_steerable};
use crate::sim::{FieldError, Scenario};

/// One goal's run from a scenario's initial state (or one waypoint of a route).
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub goal: DVec2,
    /// Time the contact point entered the capture radius, if it did by `t_max`.
    pub reached: Option<f64>,
    /// Closest the contact point came (sampled every [`CHECK_DT`]).
    pub closest: f64,
    pub plan_ms: Vec<f64>,
    /// Range and fastest rate of the target actually played, and range of r.
    pub target_range: (f64, f64),
    pub target_rate: f64,
    pub r_range: (f64, f64),
    /// Fastest |r'| seen.
    pub r_dot_max: f64,
    /// The actuator's work on the sleigh from the start of the run to the end of
    /// this goal: net, ∫F r' dt (the state's own integral, exact to the
    /// tolerance), and gross, ∫|F r'| dt, as Σ|ΔW| over the [`CHECK_DT`] samples
    /// (a lower bound, exact wherever F r' keeps its sign within a sample).
    pub work_net: f64,
    pub work_gross: f64,
    /// When the gross work reached the `max_work` budget and the mass was held.
    pub budget_spent: Option<f64>,
    /// Until when the controller pumped energy in before steering, if it did.
    pub pumped_until: Option<f64>,
    /// Windows of that pump played with searched strokes.
    pub stroke_windows: usize,
}

/// How often a steering run checks the goal and the controller.
pub const CHECK_DT: f64 = 0.05;

/// The scenario with its mass actuated: a free-mode scenario gets the presets'
/// actuator (wn = [`crate::sim::scenario::presets::PRESET_WN`]) holding r at its initial value.
/// A swimmer is steered by its gait's mean: its drive stays as it is.
pub fn actuated(scenario: &Scenario) -> Scenario {
    use crate::sim::scenario::{Driven, Mode};
    let mut s = scenario.clone();
    if matches!(s.mode, Mode::Free) && !rotor_gait(&s) {
        s.mode = Mode::Driven(Driven::scheduled(
            crate::sim::scenario::presets::PRESET_WN,
            crate::sim::Schedule::constant(s.initial.r),
        ));
        s.initial.r_dot = 0.0;
    }
    s
}

/// Whether a rotor driven by a gait is there to steer by (its mean), so a
/// free mass is left on its spring.
pub fn rotor_gait(s: &Scenario) -> bool {
    s.rotor_drive.gait_on(&s.params.rotor).is_some()
}

/// The limits a scenario is steered within unless told otherwise
/// ([`Limits::for_lever`]: the mass's, or a rotor gait's mean's).
pub fn default_limits(scenario: &Scenario) -> Limits {
    Limits::for_lever(&Simulation::forward(&actuated(scenario), Tolerance::default()))
}

/// Steers the scenario's sleigh (actuated, from its initial state at t = 0) to
/// `goal`, for at most `t_max` seconds; the running sleigh integrates at `tol`.
pub fn steer_to(
    scenario: &Scenario,
    goal: DVec2,
    config: Config,
    t_max: f64,
    tol: Tolerance,
) -> Result<Outcome, FieldError> {
    let mut route = steer_route(scenario, &[goal], config, t_max, tol, None)?;
    Ok(route.remove(0))
}

/// Steers one run through `goals` in order (a route: each reached, the next is
/// steered to from there), for at most `t_max` seconds in all; one outcome per
/// goal (after a miss, the rest are missed too). With a `max_work` budget, once
/// the gross work reaches it the mass is held where it is and the sleigh coasts
/// (a goal it then passes still counts).
pub fn steer_route(
    scenario: &Scenario,
    goals: &[DVec2],
    config: Config,
    t_max: f64,
    tol: Tolerance,
    max_work: Option<f64>,
) -> Result<Vec<Outcome>, FieldError> {
    let s = actuated(scenario);
    s.validate().map_err(|e| FieldError::new("scenario", e.to_string()))?;
    check_steerable(&s.params, &s.rotor_drive)?;
    if let Some(w) = max_work
        && !(w.is_finite() && w >= 0.0)
    {
        return Err(FieldError::new("max_work", "must be a number >= 0"));
    }
    let mut sim = Simulation::forward(&s, tol);
    sim.set_max_steps(crate::sim::motion::trajectory::MAX_STEPS);
    let widen = |range: &mut (f64, f64), v: f64| *range = (range.0.min(v), range.1.max(v));
    let mut step = 0u64;
    let (mut gross, mut last_work) = (0.0, sim.observe().work);
    let mut budget_spent: Option<f64> = None;
    let mut outcomes = Vec::with_capacity(goals.len());
    let mut running = true;
    for &goal in goals {
        let mut ctl = Controller::new(goal, config)?;
        let r0 = sim.command().unwrap_or(sim.observe().r);
        let r = sim.observe().r;
        let mut out = Outcome {
            goal,
            reached: None,
            closest: sim.observe().position().distance(goal),
            plan_ms: Vec::new(),
            target_range: (r0, r0),
            target_rate: 0.0,
            r_range: (r, r),
            r_dot_max: 0.0,
            work_net: 0.0,
            work_gross: 0.0,
            budget_spent: None,
            pumped_until: None,
            stroke_windows: 0,
        };
        while running {
            if budget_spent.is_none() {
                if ctl.update(&mut sim) == Event::Reached {
                    out.reached = Some(sim.t());
                    break;
                }
            } else if sim.observe().position().distance(goal) <= config.capture {
                out.reached = Some(sim.t());
                break;
            }
            if let Some(p) = sim.target_path() {
                // The rate over the part of the path just set (or still in play).
                out.target_rate = out.target_rate.max(p.max_rate());
            }
            let t = (step + 1) as f64 * CHECK_DT;
            if t > t_max || sim.advance_to(t).is_err() {
                running = false;
                break;
            }
            step += 1;
            let o = sim.observe();
            gross += (o.work - last_work).abs();
            last_work = o.work;
            if let Some(w) = max_work
                && budget_spent.is_none()
                && gross >= w
            {
                // The budget is spent: the mass is held where it is from now on.
                budget_spent = Some(t);
                sim.set_target(o.r);
            }
            out.closest = out.closest.min(o.position().distance(goal));
            widen(&mut out.r_range, o.r);
            out.r_dot_max = out.r_dot_max.max(o.r_dot.abs());
            if let Some(rt) = sim.command() {
                widen(&mut out.target_range, rt);
            }
        }
        out.plan_ms = ctl.plan_ms;
        out.work_net = sim.observe().work;
        out.work_gross = gross;
        out.budget_spent = budget_spent;
        out.pumped_until = ctl.pump_until;
        out.stroke_windows = ctl.stroke_windows;
        outcomes.push(out);
    }
    Ok(outcomes)
}

/// The median time to the goals, a missed one counted as `t_max`, so medians of
/// different controllers on the same goals compare.
pub fn median_time(outcomes: &[Outcome], t_max: f64) -> f64 {
    median(&outcomes.iter().map(|o| o.reached.unwrap_or(t_max)).collect::<Vec<_>>())
}

/// `n` goals at distances 5 to 30 from `start`, in random directions (seeded).
pub fn random_goals(n: usize, seed: u64, start: DVec2) -> Vec<DVec2> {
    let mut rng = fastrand::Rng::with_seed(seed);
    (0..n)
        .map(|_| {
            let d = 5.0 + 25.0 * rng.f64();
            let a = std::f64::consts::TAU * rng.f64();
            start + d * DVec2::from_angle(a)
        })
        .collect()
}
/// The median of some numbers (NaN if there are none).
pub fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 { s[n / 2] } else { 0.5 * (s[n / 2 - 1] + s[n / 2]) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    /// The gross work's Σ|ΔW| over the check samples against ∫|F r'| dt from
    /// each step's dense output (Gauss–Legendre between the sign changes), on a
    /// run whose target swings: within 1%, and never above it.
    #[test]
    fn gross_work_sampled_matches_the_dense_integral() {
        use crate::sim::motion::simulation::Direction;
        let mut s = actuated(&presets::find("fig-4.2.1").unwrap().scenario);
        s.mode = crate::sim::Mode::Driven(crate::sim::scenario::Driven::scheduled(
            presets::PRESET_WN,
            crate::sim::Schedule::of(&[[0.0, 2.0], [3.0, -2.0], [7.0, 1.5], [12.0, -2.5], [18.0, 2.0]]),
        ));
        let t_end = 25.0;
        let tol = Tolerance::default();
        let mut dense = Simulation::of(&s, Direction::Forward, t_end, tol);
        let mut exact = 0.0;
        let mut on_step = |t0: f64, t1: f64, at: &mut dyn FnMut(f64) -> crate::sim::Observables| {
            exact += crate::sim::explore::sweep::integral_of_abs(
                &mut |t| {
                    let o = at(t);
                    o.force * o.r_dot
                },
                t0,
                t1,
            );
        };
        dense.advance_to_observed(t_end, &mut on_step).unwrap();
        let mut sampled_sim = Simulation::of(&s, Direction::Forward, t_end, tol);
        let (mut sampled, mut last) = (0.0, 0.0);
        for k in 1..=(t_end / CHECK_DT).round() as usize {
            sampled_sim.advance_to(k as f64 * CHECK_DT).unwrap();
            let w = sampled_sim.observe().work;
            sampled += (w - last).abs();
            last = w;
        }
        assert!(exact > 0.1, "the swings do work: {exact}");
        assert!(sampled <= exact * (1.0 + 1e-9), "a lower bound: {sampled} vs {exact}");
        assert!((exact - sampled) / exact < 0.01, "within 1%: {sampled} vs {exact}");
        assert!(sampled >= last.abs(), "gross >= |net|");
    }

    /// Once the gross work reaches the budget the mass is held: the target stops
    /// moving and the gross work stops growing (but for the actuator settling).
    #[test]
    fn a_work_budget_holds_the_mass_once_spent() {
        let s = presets::find("fig-4.2.1").unwrap().scenario;
        let goal = DVec2::new(20.0, 15.0);
        let free = steer_route(&s, &[goal], Config::default(), 200.0, Tolerance::default(), None).unwrap();
        let spent = free[0].work_gross;
        let budget = 0.25 * spent;
        let capped = steer_route(&s, &[goal], Config::default(), 200.0, Tolerance::default(), Some(budget)).unwrap();
        let o = &capped[0];
        let t = o.budget_spent.expect("the budget is spent");
        assert!(
            o.work_gross >= budget && o.work_gross < budget * 1.2 + 0.05,
            "{} for a budget of {budget}",
            o.work_gross
        );
        assert!(t < free[0].reached.unwrap_or(200.0));
        assert!(steer_route(&s, &[goal], Config::default(), 10.0, Tolerance::default(), Some(f64::NAN)).is_err());
    }

    /// A route's outcomes come in order, each reached later than the one before,
    /// and the work only adds up.
    #[test]
    fn a_route_reaches_its_waypoints_in_order() {
        let s = presets::find("fig-4.2.1").unwrap().scenario;
        let route = [DVec2::new(4.0, 2.0), DVec2::new(6.0, -2.0), DVec2::new(2.0, -5.0)];
        let out = steer_route(&s, &route, Config::default(), 900.0, Tolerance::default(), None).unwrap();
        let times: Vec<f64> = out.iter().map(|o| o.reached.expect("reached")).collect();
        assert!(times.windows(2).all(|w| w[0] < w[1]), "{times:?}");
        assert!(out.windows(2).all(|w| w[0].work_gross <= w[1].work_gross));
    }
}
