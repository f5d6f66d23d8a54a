//! The steering controller: it reaches a fixed, seeded set of goals in the
//! cases the issue names (straight-line limit with and without fluid, rotated
//! blade, lateral blade offset), and it keeps the target and the mass within
//! their bounds and rate limit. Nothing here asserts on time.

use chaplygin_sleigh::sim::steer::{self, Config, Limits};
use chaplygin_sleigh::sim::{Scenario, Tolerance, scenario::presets};
use glam::DVec2;

/// Slack on the rate limit: the target's ramps are exact, r' follows them
/// through a critically damped actuator (never faster) up to integration error.
const RATE_SLACK: f64 = 1e-6;
/// Slack on the mass's range: r follows the target through a critically damped
/// actuator, whose response is a weighted average of past targets (its kernel
/// wn^2 t e^(-wn t) is never negative), so it stays within their range up to
/// the integration's global error: 1.4e-9 past r_max was measured on alpha =
/// 0.5's far goal, whose pump's strokes reverse the mass at the bound every
/// second or two (rtol 1e-10).
const R_SLACK: f64 = 1e-8;
/// Relative slack on the target's measured rate: a ramp's slope read back from
/// its knots loses ulp(t) / (its duration), 3e-11 for a 1-ms ramp at t = 200 s.
const TARGET_RATE_SLACK: f64 = 1e-9;

fn scenario(name: &str, edit: impl FnOnce(&mut Scenario)) -> Scenario {
    let mut s = presets::find(name).unwrap().scenario;
    edit(&mut s);
    s
}

fn reach_all(s: &Scenario, goals: &[DVec2], config: Config) -> Vec<steer::Outcome> {
    let mut outcomes = Vec::new();
    for &g in goals {
        let o = steer::steer_to(s, g, config, 600.0, Tolerance::default()).unwrap();
        assert!(o.reached.is_some(), "goal {g:?} missed; closest {}", o.closest);
        within_limits(s, config, &o);
        outcomes.push(o);
    }
    outcomes
}

/// The run kept the target and the mass within their bounds and rate limit,
/// and planned.
fn within_limits(s: &Scenario, config: Config, o: &steer::Outcome) {
    let lim = config.limits;
    let r0 = s.initial.r;
    let (lo, hi) = (lim.r_min.min(r0), lim.r_max.max(r0));
    assert!(o.target_range.0 >= lo && o.target_range.1 <= hi, "target {:?} outside [{lo}, {hi}]", o.target_range);
    assert!(o.r_range.0 >= lo - R_SLACK && o.r_range.1 <= hi + R_SLACK, "r {:?} outside [{lo}, {hi}]", o.r_range);
    assert!(o.target_rate <= lim.rate * (1.0 + TARGET_RATE_SLACK), "target moved at {}", o.target_rate);
    assert!(o.r_dot_max <= lim.rate + RATE_SLACK, "r' reached {}", o.r_dot_max);
    assert!(!o.plan_ms.is_empty());
}

/// One goal steered to by the default planner and by `--planner steer`: the
/// default's outcome and both times (each checked as [`reach_all`] does).
fn new_and_old(s: &Scenario, goal: DVec2) -> (steer::Outcome, f64, f64) {
    let new = reach_all(s, &[goal], Config::default()).remove(0);
    let old = reach_all(s, &[goal], Config { planner: steer::Planner::Steer, ..Config::default() }).remove(0);
    let (a, b) = (new.reached.unwrap(), old.reached.unwrap());
    (new, a, b)
}

fn seeded(s: &Scenario, n: usize) -> Vec<DVec2> {
    steer::random_goals(n, 1, DVec2::new(s.initial.x, s.initial.y))
}

#[test]
fn reaches_seeded_goals_in_vacuum_on_the_straight_line_limit() {
    let s = scenario("fig-4.2.1", |s| s.params.eps = 0.0);
    let goals = seeded(&s, 3);
    reach_all(&s, &goals, Config::default());
}

#[test]
fn reaches_seeded_goals_in_the_fluid_with_a_lateral_offset() {
    let s = scenario("fig-4.2.1", |s| s.params.b = 0.3);
    reach_all(&s, &seeded(&s, 2), Config::default());
}

#[test]
fn reaches_a_goal_with_a_rotated_blade_and_narrow_slow_bounds() {
    // Circles only (I23 != 0): the sleigh walks its circle towards the goal.
    let s = scenario("fig-4.4.1", |_| {});
    let config = Config { limits: Limits { r_min: -2.0, r_max: 2.5, rate: 0.5 }, ..Config::default() };
    reach_all(&s, &[DVec2::new(1.017, -5.142)], config);
}

/// A far goal of the rotated blade (the 11th seeded, 20.6 away): the
/// controller pumps energy in first (the mass swung, then moved in searched
/// strokes, within the same bounds and rate) and gets there sooner than
/// steering at once does (392.8 s), and, with its longer horizon and sooner
/// two-switch plans once pumped, in under 186 s (179.7 s; 192.7 s without
/// those plans after the pump). A long trial; `make test` runs the next.
#[test]
#[ignore = "long trial: make bench-steer"]
fn pumps_energy_in_then_reaches_a_far_goal_on_the_rotated_blade_sooner() {
    let s = scenario("fig-4.4.1", |_| {});
    let goal = seeded(&s, 11)[10];
    let pumped = &reach_all(&s, &[goal], Config::default())[0];
    assert!(pumped.pumped_until.is_some(), "it pumps first");
    assert!(pumped.stroke_windows > 0, "with searched strokes after the swing's first window");
    let steer_only = Config { planner: steer::Planner::Steer, ..Config::default() };
    let direct = &reach_all(&s, &[goal], steer_only)[0];
    assert!(direct.pumped_until.is_none());
    let (a, b) = (pumped.reached.unwrap(), direct.reached.unwrap());
    assert!(a < 0.9 * b, "pumping first: {a} s, steering at once: {b} s");
    assert!(a < 186.0, "pumping first: {a} s");
}

/// The same far goal's first 100 s: the controller pumps (until 80 s
/// measured), with searched strokes after the swing's first window, then
/// steers, within the bounds and rate.
#[test]
fn pumps_energy_in_with_searched_strokes_for_a_far_goal_on_the_rotated_blade() {
    let s = scenario("fig-4.4.1", |_| {});
    let goal = seeded(&s, 11)[10];
    let config = Config::default();
    let o = steer::steer_to(&s, goal, config, 100.0, Tolerance::default()).unwrap();
    within_limits(&s, config, &o);
    let until = o.pumped_until.expect("it pumps first");
    assert!(until < 100.0, "then steers: pumped until {until}");
    assert!(o.stroke_windows > 0, "with searched strokes after the swing's first window");
}

/// A mid-range goal on the rotated blade (the last of the first 16 seeded, 17.0
/// away): the walk puts it under 280 s (`PUMP_WALK_MIN` in the controller), so
/// the swings are not tried and the controller steers at once, arriving in
/// 135.3 s (with the swings tried for it, it pumped for 60 s and arrived in
/// 165.2 s; STEERING.md). A long trial; `make test` runs
/// `the_rotated_blades_near_and_mid_range_goals_are_not_pumped_for`.
#[test]
#[ignore = "long trial: make bench-steer"]
fn a_mid_range_goal_on_the_rotated_blade_is_steered_to_at_once() {
    let t = rotated_goal_steered_at_once(15);
    assert!(t < 150.0, "reached in {t} s");
}

/// The `k`-th of fig-4.4.1's first 16 seeded goals, steered to: the time it
/// took, once checked it was not pumped for.
fn rotated_goal_steered_at_once(k: usize) -> f64 {
    let s = scenario("fig-4.4.1", |_| {});
    let goal = seeded(&s, 16)[k];
    let o = &reach_all(&s, &[goal], Config::default())[0];
    assert!(o.pumped_until.is_none(), "not pumped for (pumped until {:?})", o.pumped_until);
    o.reached.unwrap()
}

/// A near goal on the rotated blade (the 14th seeded, 7.3 away, beside the
/// sleigh): within the widest held circle's diameter, so it is planned for
/// with the long horizon (`NEAR_GOAL` in the controller), which sees the loop
/// round to it: 90.8 s measured, 115.0 s with the configured horizon. A long
/// trial; `make test` runs the next.
#[test]
#[ignore = "long trial: make bench-steer"]
fn a_near_goal_beside_the_rotated_blade_is_reached_sooner_with_the_long_horizon() {
    let t = rotated_goal_steered_at_once(13);
    assert!(t < 100.0, "reached in {t} s");
}

/// The two trials above at their first re-plan: neither the near goal (the
/// 14th seeded) nor the mid-range one (the 16th) is pumped for, while the far
/// 11th is; the near one is planned farther ahead (the long horizon: 241
/// points against the configured horizon's 161 measured).
#[test]
fn the_rotated_blades_near_and_mid_range_goals_are_not_pumped_for() {
    use chaplygin_sleigh::sim::motion::simulation::Simulation;
    let s = steer::actuated(&scenario("fig-4.4.1", |_| {}));
    let first_plan = |goal: DVec2| {
        let mut sim = Simulation::forward(&s, Tolerance::default());
        let mut ctl = steer::Controller::new(goal, Config::default()).unwrap();
        ctl.update(&mut sim);
        ctl
    };
    let goals = seeded(&s, 16);
    let (near, mid, far) = (first_plan(goals[13]), first_plan(goals[15]), first_plan(goals[10]));
    assert_eq!(near.pump_until, None, "the near goal is not pumped for");
    assert_eq!(mid.pump_until, None, "the mid-range goal is not pumped for");
    assert!(far.pump_until.is_some(), "the far goal is");
    let ahead = |c: &steer::Controller| c.prediction.as_ref().expect("a plan").points.len();
    assert!(ahead(&near) > ahead(&mid), "near {} points ahead, mid-range {}", ahead(&near), ahead(&mid));
}

/// A near goal on the rotated blade, which does not pay to pump for: the
/// two-switch candidates (one level, then another) and the search over them
/// get there much sooner than held levels alone (40.0 s against 77 s
/// measured), within the same limits.
#[test]
fn two_switch_plans_reach_a_near_goal_on_the_rotated_blade_sooner() {
    let (new, a, b) = new_and_old(&scenario("fig-4.4.1", |_| {}), DVec2::new(3.375, -3.866));
    assert!(new.pumped_until.is_none(), "a near goal is not pumped for");
    assert!(a < 0.8 * b, "two-switch plans: {a} s, held levels: {b} s");
}

/// The search over switch times and levels on a straight blade (fluid off): a
/// near seeded goal (6.6 away) in 40.5 s against 52.7 s with held levels
/// alone, within the same limits.
#[test]
fn the_plan_search_reaches_a_straight_blade_goal_sooner() {
    let (_, a, b) = new_and_old(&scenario("fig-4.2.1", |s| s.params.eps = 0.0), DVec2::new(3.533, 5.564));
    assert!(a < 0.85 * b, "with the search: {a} s, held levels: {b} s");
}

/// The far straight-blade goal (30 away) that a search started afresh each
/// re-plan missed (closest 9.1, gross work 331 in 600 s: the mass thrashed,
/// then the sleigh cruised past, unable to turn); warm-started from the plan
/// being played it is reached (238 s, gross work 91; held levels alone 148 s).
/// A long trial; `make test` runs the next.
#[test]
#[ignore = "long trial: make bench-steer"]
fn a_warm_started_search_reaches_a_far_straight_blade_goal() {
    let s = scenario("fig-4.2.1", |s| s.params.eps = 0.0);
    let o = &reach_all(&s, &[DVec2::new(23.076, 19.062)], Config::default())[0];
    assert!(o.work_gross < 200.0, "gross work {}: the mass thrashed", o.work_gross);
}

/// A nearer straight-blade goal (the first seeded, 21.4 away), re-planned
/// with the warm-started search all the way: reached (78.0 s measured) with
/// little work (gross 15.0 measured).
#[test]
fn a_warm_started_search_reaches_a_straight_blade_goal_without_thrashing() {
    let s = scenario("fig-4.2.1", |s| s.params.eps = 0.0);
    let o = &reach_all(&s, &seeded(&s, 1), Config::default())[0];
    assert!(o.work_gross < 40.0, "gross work {}: the mass thrashed", o.work_gross);
}

/// A rotated blade in the fluid with I13 = 0 inside the bounds (alpha = 0.5):
/// circles of both senses, none wider than 3.2. The far seeded goal is reached
/// when predictions are scored by the closed form's walk; the osculating score
/// of `--planner steer` misses it (closest 11.8 in 600 s, STEERING.md). A
/// long trial; `make test` runs the next.
#[test]
#[ignore = "long trial: make bench-steer"]
fn circles_of_both_senses_walk_to_a_far_goal() {
    let s = scenario("fig-4.2.1", |s| s.params.alpha = 0.5);
    let goal = seeded(&s, 1)[0];
    assert!(goal.length() > 20.0);
    reach_all(&s, &[goal], Config::default());
}

/// The same blade's near seeded goal (the 8th, 7.6 away): reached in under
/// half the time `--planner steer` takes (44.3 s against 130.0 s measured).
#[test]
fn circles_of_both_senses_reach_a_near_goal_sooner_than_steering_alone() {
    let s = scenario("fig-4.2.1", |s| s.params.alpha = 0.5);
    let goal = seeded(&s, 8)[7];
    assert!(goal.distance(DVec2::new(s.initial.x, s.initial.y)) < 10.0);
    let (_, a, b) = new_and_old(&s, goal);
    assert!(a < 0.5 * b, "scored by the walk: {a} s, --planner steer: {b} s");
}

/// A straight blade gains little from swings in the time its goals take, and
/// the controller does not pump there.
#[test]
fn a_straight_blade_steers_at_once() {
    use chaplygin_sleigh::sim::motion::simulation::Simulation;
    for eps in [1.0, 0.0] {
        let s = steer::actuated(&scenario("fig-4.2.1", |s| s.params.eps = eps));
        for g in seeded(&s, 4) {
            let mut sim = Simulation::forward(&s, Tolerance::default());
            let mut ctl = steer::Controller::new(g, Config::default()).unwrap();
            ctl.update(&mut sim);
            assert_eq!(ctl.pump_until, None, "eps {eps}, goal {g:?}");
        }
    }
}

#[test]
fn the_goals_are_seeded_and_at_the_promised_distances() {
    let start = DVec2::new(1.0, 2.0);
    let a = steer::random_goals(50, 7, start);
    assert_eq!(a, steer::random_goals(50, 7, start));
    assert_ne!(a, steer::random_goals(50, 8, start));
    for g in a {
        let d = g.distance(start);
        assert!((5.0..=30.0).contains(&d), "{d}");
    }
}

#[test]
fn bad_limits_name_the_field() {
    let bad = |l: Limits| Config { limits: l, ..Config::default() }.validate().unwrap_err().field;
    let ok = Limits::default();
    assert_eq!(bad(Limits { r_max: -5.0, ..ok }), "r_max");
    assert_eq!(bad(Limits { rate: 0.0, ..ok }), "rate");
    assert_eq!(bad(Limits { r_min: f64::NAN, ..ok }), "r_min");
    let c = Config { capture: -1.0, ..Config::default() };
    assert_eq!(c.validate().unwrap_err().field, "capture");
}

/// A swimmer is steered by its gait's mean, the swing going on underneath:
/// rotor-sleigh by its rotor's rate mean (within +-1000 rad/s, moved at
/// 200 rad/s^2: [`steer::default_limits`]), ellipse-rudder by its mass
/// gait's mean (the mass's -3 to 3 at 1/s). Each reaches a seeded goal, the
/// mean moves and stays within its limits and rate, and the ellipse's mass
/// keeps swinging. The eight-goal tables run in `make bench`
/// (docs/SWIMMERS.md).
#[test]
fn a_swimmer_is_steered_by_its_gaits_mean() {
    assert_eq!(
        steer::default_limits(&scenario("rotor-sleigh", |_| {})),
        Limits { r_min: -1000.0, r_max: 1000.0, rate: 200.0 }
    );
    assert_eq!(steer::default_limits(&scenario("ellipse-rudder", |_| {})), Limits::default());
    let goals = seeded(&scenario("rotor-sleigh", |_| {}), 8);
    for (name, goal) in [("rotor-sleigh", goals[2]), ("ellipse-rudder", goals[5])] {
        let s = scenario(name, |_| {});
        let config = Config { limits: steer::default_limits(&s), ..Config::default() };
        let o = steer::steer_to(&s, goal, config, 600.0, Tolerance::default()).unwrap();
        assert!(o.reached.is_some(), "{name}: goal {goal:?} missed; closest {}", o.closest);
        let lim = config.limits;
        let (lo, hi) = o.target_range;
        assert!(lo >= lim.r_min && hi <= lim.r_max, "{name}: the mean {:?} outside its limits", o.target_range);
        assert!(hi - lo > 0.1 * (lim.r_max - lim.r_min), "{name}: the mean moved only over {:?}", o.target_range);
        assert!(o.target_rate <= lim.rate * (1.0 + TARGET_RATE_SLACK), "{name}: the mean moved at {}", o.target_rate);
        assert!(o.pumped_until.is_none(), "{name}: a swimmer does not pump");
        if name == "ellipse-rudder" {
            assert!(o.r_range.1 - o.r_range.0 > 1.6 * 0.8 * 0.9, "the mass kept swinging: r {:?}", o.r_range);
        }
    }
}
