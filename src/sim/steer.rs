//! Steering by the internal mass alone: a receding-horizon controller that moves
//! the actuator's target, within bounds and a rate limit, to bring the contact
//! point to a goal.
//!
//! Why it works (MODEL.md's last section): with the mass held at r every motion
//! tends to a circle of radius `-I13(r) / I23`, or a line when `I23 = 0`; moving
//! the mass changes where that limit lies, and moving it across `I13 = 0`
//! reverses the direction of travel. Which limit a given move leads to depends on
//! the transient, which has no useful closed form once the mass moves, so the
//! controller asks the simulation: every re-plan it predicts, on clones of the
//! running [`Simulation`], what each candidate command sequence does over a
//! horizon, scores the predicted path by how soon it reaches the goal (or how
//! close it gets, and when), and starts the best one. Re-planning every fraction
//! of a second turns this one-step choice into a feedback law: the moment a
//! switch aims the sleigh at the goal is found to within the re-plan interval.

use glam::DVec2;

use super::FieldError;
#[cfg(test)]
use crate::sim::integrate::dop853::Tolerance;
use crate::sim::model::additions::RotorDrive;
use crate::sim::motion::simulation::{Lever, Simulation};

// The search links argmin, and through its clock (web-time) the page's
// JavaScript bindings: the bare wasm32 core, which the Node benchmark loads
// with no JavaScript at hand, plans without it (it has no clock either).
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
mod search;
#[cfg(all(target_arch = "wasm32", not(feature = "app")))]
#[path = "steer/no_search.rs"]
mod search;
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
mod strokes;
#[cfg(all(target_arch = "wasm32", not(feature = "app")))]
use search as strokes;
use strokes::StrokeSearch;
mod candidates;
mod config;
mod controller;
mod horizon;
mod pump;
pub mod request;
mod trials;
mod walk;
pub use candidates::T_REF;
use candidates::{PREDICTION_STEPS, SAMPLE_DT};
pub use config::{CAPTURE_RANGE, Config, Limits, Planner, R_LIMIT, RATE_RANGE};
use controller::Planning;
pub use horizon::locked_kinetic_energy;
use pump::PumpSearch;
pub use trials::{
    CHECK_DT, Outcome, actuated, default_limits, median, median_time, random_goals, rotor_gait, steer_route, steer_to,
};
use walk::Circles;

/// One candidate's predicted outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// The command sequence `[[t, r], ...]` (rate-limited when played).
    pub commands: Vec<[f64; 2]>,
    /// Predicted contact points every `SAMPLE_DT`, from now.
    pub points: Vec<DVec2>,
    /// Estimated seconds to the goal (lower is better).
    pub cost: f64,
    /// Closest predicted approach and when.
    pub closest: f64,
    pub closest_t: f64,
    /// When the prediction enters the capture radius, if it does.
    pub hit: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status {
    Steering,
    /// Reached at time t; the mass then goes where I13 = 0 (clamped to the
    /// bounds): a rotated blade then circles by the goal as tightly as the bounds
    /// allow (radius 0 inside them), a straight one freezes its current circle.
    Reached {
        t: f64,
    },
}

/// What one [`Controller::update`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    Nothing,
    Replanned,
    Reached,
}

#[derive(Clone, Debug)]
pub struct Controller {
    pub goal: DVec2,
    pub config: Config,
    pub status: Status,
    /// The plan being played, as predicted when it was chosen.
    pub prediction: Option<Prediction>,
    next_plan: f64,
    /// CPU milliseconds of every re-plan so far (NaN where there is no clock),
    /// summed over the frames a spread-out plan took.
    pub plan_ms: Vec<f64>,
    /// Calls of [`Controller::update_within`] that predicted candidates, per
    /// re-plan: the frames it was spread over (1 where it ran at once).
    pub plan_frames: Vec<usize>,
    /// The re-plan in progress, when a frame budget spreads it over frames.
    planning: Option<Box<Planning>>,
    /// Whether [`Planner::Pump`] has chosen whether to pump (at the first update).
    pump_chosen: bool,
    /// That choice under way, when a frame budget spreads it over frames.
    pump_search: Option<Box<PumpSearch>>,
    /// Until when the pump plays (the chosen swing, then searched strokes,
    /// which may end it sooner); then steering starts.
    pub pump_until: Option<f64>,
    /// Pump windows played with searched strokes, and the CPU milliseconds
    /// the searches took in all (NaN where there is no clock).
    pub stroke_windows: usize,
    pub stroke_ms: f64,
    /// While it pumps: the search for the strokes of its next window, and
    /// that window's start (the swing plays the first).
    strokes: Option<Box<StrokeSearch>>,
    next_window: f64,
    /// When the choice to pump expected the goal to be reached.
    pump_arrival: f64,
    /// Whether the goal was near when steering began ([`Controller::is_near`]):
    /// decided at the first update.
    near: Option<bool>,
    /// [`Controller::walks`]' circles for the model and limits they were
    /// found for: finding the walking cycle searches pairs of levels, and
    /// every prediction asks.
    walk_cache: std::cell::RefCell<Option<(crate::sim::model::dynamics::Model, Limits, Option<Circles>)>>,
}

/// Times a re-plan in milliseconds: natively and in the app (whose wasm-bindgen
/// gives the browser's clock); the bare wasm32 core (the benchmark under Node)
/// imports nothing from JavaScript, so it has no clock and reports NaN.
/// Steering needs a control: the internal mass, or a rotor driven by a gait
/// (whose mean the controller then moves).
pub fn check_steerable(params: &super::Params, rotor_drive: &RotorDrive) -> Result<(), FieldError> {
    if params.m > 0.0 || rotor_drive.gait_on(&params.rotor).is_some() {
        Ok(())
    } else {
        Err(FieldError::new(
            "params.m",
            "must be > 0 to steer: moving the internal mass is the only control (or drive a rotor, \
             params.rotor.J > 0, by a torque or rate gait)",
        ))
    }
}

/// Whether the sleigh swims under the controller: it moves a gait's mean
/// while the gait's swing goes on ([`Lever::swims`]).
fn swims(sim: &Simulation) -> bool {
    sim.lever().is_some_and(Lever::swims)
}

/// The period of the gait a swimmer's lever moves the mean of.
fn swim_period(sim: &Simulation) -> Option<f64> {
    match sim.lever()? {
        Lever::Target => None,
        Lever::MassMean => sim.gait().map(|g| g.period),
        Lever::RotorMean => sim.model().rotor_drive.gait().map(|g| g.period),
    }
}

/// The mass position where I13 = 0: there the sleigh's direction of travel flips.
pub fn zero_i13(sim: &Simulation) -> f64 {
    let model = sim.model();
    let m = model.params.m;
    if m <= 0.0 {
        return 0.0;
    }
    -model.inertia.locked(0.0).I13 / m
}

/// The speed the sleigh has at its energy on a straight line: the scale that
/// turns distances into times in the score.
fn speed_scale(s: &Simulation) -> f64 {
    if swims(s) {
        // Its energy is mostly the gait's (a rotor spinning at 100 rad/s):
        // the body's own motion is what covers distance.
        let i22 = s.model().inertia.locked(s.observe().r).I22;
        return (2.0 * locked_kinetic_energy(s) / i22).sqrt().max(1e-3);
    }
    let o = s.observe();
    let i22 = s.model().inertia.locked(o.r).I22;
    (2.0 * o.energy.max(0.0) / i22).sqrt().max(1e-3)
}

/// The contact point P of a simulation's state.
fn position(sim: &Simulation) -> DVec2 {
    let y = sim.state();
    DVec2::new(y[0], y[1])
}

/// A preset's sleigh, actuated and then changed by `edit`, from its initial
/// state at the default tolerance: where the controller's tests start.
#[cfg(test)]
fn test_start(name: &str, edit: impl FnOnce(&mut super::Scenario)) -> Simulation {
    let mut s = actuated(&crate::sim::scenario::presets::find(name).unwrap().scenario);
    edit(&mut s);
    let dir = crate::sim::motion::simulation::Direction::Forward;
    Simulation::of(&s, dir, f64::INFINITY, Tolerance::default())
}

#[cfg(test)]
mod tests {
    use super::candidates::SWITCH_DELAYS;
    use super::horizon::LONG_HORIZON;
    use super::search::SEARCH_SEGMENTS;
    use super::*;

    /// A preset's sleigh, actuated, from its initial state at the default tolerance.
    fn start(name: &str) -> Simulation {
        test_start(name, |_| {})
    }

    /// A goal within the widest held circle's diameter on a rotated blade
    /// (9.7 on fig-4.4.1) is planned for with the long horizon from the first
    /// update on; a farther goal, a straight blade and `--planner steer` keep
    /// the configured one.
    #[test]
    fn a_near_goal_on_a_rotated_blade_is_planned_with_the_long_horizon() {
        let horizon = |name: &str, goal: DVec2, planner: Planner| {
            let mut s = start(name);
            let mut ctl = Controller::new(goal, Config { planner, ..Config::default() }).unwrap();
            ctl.update(&mut s);
            assert!(ctl.pump_until.is_none());
            ctl.horizon()
        };
        let h = Config::default().horizon;
        let (near, mid) = (DVec2::new(5.039, 5.3), DVec2::new(-0.211, 11.536));
        assert_eq!(horizon("fig-4.4.1", near, Planner::Pump), h * LONG_HORIZON);
        assert_eq!(horizon("fig-4.4.1", mid, Planner::Pump), h);
        assert_eq!(horizon("fig-4.2.1", near, Planner::Pump), h);
        assert_eq!(horizon("fig-4.4.1", near, Planner::Steer), h);
    }

    /// The candidates of a re-plan: on a rotated blade, the held levels, 60
    /// two-switch plans (every other level, then another, after each of
    /// [`SWITCH_DELAYS`]; once pumped, after those times the pace, here a
    /// sleigh three times as fast) and the walk; on a straight blade, and for
    /// [`Planner::Steer`], the held levels only.
    #[test]
    fn two_switch_plans_are_tried_on_a_rotated_blade_sooner_once_pumped() {
        let two = |c: &Vec<Vec<[f64; 2]>>, t: f64, k: f64| {
            c.iter()
                .filter(|p| {
                    p.len() == 2 && p[0][0] == t && SWITCH_DELAYS.iter().any(|d| (k * d - (p[1][0] - t)).abs() < 1e-12)
                })
                .count()
        };
        let goal = DVec2::new(3.0, -4.0);
        let rotated = start("fig-4.4.1");
        let mut ctl = Controller::new(goal, Config::default()).unwrap();
        let c = ctl.candidates(&rotated);
        assert_eq!(two(&c, rotated.t(), 1.0), 60);
        let lim = Limits::default();
        assert!(c.iter().flatten().all(|&[_, r]| (lim.r_min..=lim.r_max).contains(&r)), "within the bounds");
        ctl.pump_until = Some(10.0);
        assert_eq!(two(&ctl.candidates(&rotated), rotated.t(), 1.0), 60, "at the tuned speed, as before pumping");
        let fast = test_start("fig-4.4.1", |s| (s.initial.p1, s.initial.p2) = (3.0 * s.initial.p1, 3.0 * s.initial.p2));
        let pace = ctl.pace(&fast);
        assert!(pace > 0.3 && pace < 0.4, "three times as fast: pace {pace}");
        assert_eq!(two(&ctl.candidates(&fast), fast.t(), pace), 60, "sooner once pumped");
        let steer_only = Controller::new(goal, Config { planner: Planner::Steer, ..Config::default() }).unwrap();
        assert_eq!(two(&steer_only.candidates(&rotated), rotated.t(), 1.0), 0);
        let straight = start("fig-4.2.1");
        assert_eq!(two(&Controller::new(goal, Config::default()).unwrap().candidates(&straight), straight.t(), 1.0), 0);
    }

    /// The search starts from the re-plan's best candidate and finds a better
    /// plan on a straight blade's near goal: its levels within the bounds at
    /// times that do not go back, and no more predictions than its budget (a
    /// last shrink may score a whole simplex more). `--planner steer` has none.
    #[test]
    fn the_search_refines_the_best_candidate_within_its_budget() {
        let sim = start("fig-4.2.1");
        let ctl = Controller::new(DVec2::new(3.375, -3.866), Config::default()).unwrap();
        let start = ctl
            .candidates(&sim)
            .into_iter()
            .map(|c| ctl.predict(&sim, c))
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .unwrap();
        let mut search = ctl.plan_search(&sim, &start).unwrap();
        let mut best = Some(start.clone());
        assert!(search.run(&ctl, &sim, &mut best, &mut || true), "it finishes when always allowed to go on");
        let n = search.predictions();
        assert!(n <= search.cap(), "{n} predictions");
        let best = best.unwrap();
        assert!(best.cost < start.cost, "searched {} against the best candidate's {}", best.cost, start.cost);
        assert_eq!(best.commands.len(), SEARCH_SEGMENTS);
        let lim = Limits::default();
        assert!(best.commands.iter().all(|&[_, r]| (lim.r_min..=lim.r_max).contains(&r)), "{:?}", best.commands);
        assert!(best.commands.windows(2).all(|w| w[1][0] >= w[0][0]), "{:?}", best.commands);
        assert_eq!(best.commands[0][0], sim.t());
        let old = Controller::new(ctl.goal, Config { planner: Planner::Steer, ..Config::default() }).unwrap();
        assert!(old.plan_search(&sim, &start).is_none());
    }

    /// Spread over frames, one step of planning per call, a re-plan picks the
    /// plan it picks at once: the search keeps its simplex between calls.
    #[test]
    fn a_re_plan_spread_over_calls_picks_the_same_plan() {
        let goal = DVec2::new(3.375, -3.866);
        let (mut at_once, mut spread) = (start("fig-4.4.1"), start("fig-4.4.1"));
        let mut a = Controller::new(goal, Config::default()).unwrap();
        let mut b = a.clone();
        assert_eq!(a.update(&mut at_once), Event::Replanned);
        let mut calls = 0;
        loop {
            calls += 1;
            let mut once = true;
            if b.update_within(&mut spread, &mut || std::mem::take(&mut once)) == Event::Replanned {
                break;
            }
            assert!(calls < 1000);
        }
        assert!(b.plan_frames.len() == 1 && b.plan_frames[0] > 10, "{calls} calls, {:?} frames", b.plan_frames);
        assert_eq!(a.prediction.unwrap().commands, b.prediction.unwrap().commands);
    }

    /// A re-plan spread over so many calls that the sleigh has run on past the
    /// next re-plan's time (the app at high speed) plays its best candidate
    /// without the search, in fewer calls than one on time.
    #[test]
    fn a_late_re_plan_skips_the_search() {
        let frames = |advance: f64| {
            let mut sim = start("fig-4.2.1");
            let mut c = Controller::new(DVec2::new(3.375, -3.866), Config::default()).unwrap();
            for _ in 0..1000 {
                let mut once = true;
                if c.update_within(&mut sim, &mut || std::mem::take(&mut once)) == Event::Replanned {
                    break;
                }
                sim.advance_to(sim.t() + advance).unwrap();
            }
            c.plan_frames.clone()
        };
        let (on_time, late) = (frames(0.0), frames(0.3));
        assert!(on_time.len() == 1 && late.len() == 1, "{on_time:?} {late:?}");
        let levels = Config::default().levels;
        assert!(late[0] <= levels + 2 && on_time[0] > levels + 10, "late {late:?}, on time {on_time:?}");
    }

    /// Walks are planned on a rotated blade's circles, only for
    /// [`Planner::Pump`]; they score predictions where the circles turn both ways.
    #[test]
    fn the_walk_scores_where_circles_turn_both_ways() {
        let sim = |name: &str, alpha: Option<f64>| {
            test_start(name, |s| {
                if let Some(a) = alpha {
                    s.params.alpha = a;
                }
            })
        };
        let ctl = |planner| Controller::new(DVec2::new(20.0, 0.0), Config { planner, ..Config::default() }).unwrap();
        let both = sim("fig-4.2.1", Some(0.5));
        let c = ctl(Planner::Pump).walks(&both).expect("alpha = 0.5 in the fluid has circles");
        assert!(c.both_senses() && c.rb.max(-c.ra) < 3.5, "radii {} .. {}", c.ra, c.rb);
        assert!(ctl(Planner::Steer).walks(&both).is_none());
        let one = ctl(Planner::Pump).walks(&sim("fig-4.4.1", None)).expect("a rotated blade has circles");
        assert!(!one.both_senses(), "fig-4.4.1 turns one way: radii {} .. {}", one.ra, one.rb);
        assert!(ctl(Planner::Pump).walks(&sim("fig-4.2.1", None)).is_none(), "lines");
    }
}
