use glam::DVec2;
use web_time::Instant;

use super::*;
use crate::sim::{Params, scenario::presets};

#[test]
fn frames_advance_by_speed_and_sample_the_trail() {
    let mut lab = Lab::from_preset(presets::DEFAULT_PRESET);
    lab.set_speed(10.0);
    let r = lab.frame(1.0 / 60.0, Duration::from_secs(1));
    assert!((r.advanced - 10.0 / 60.0).abs() < 1e-12);
    assert!(r.samples >= 8);
    assert!(lab.main().trail().len() > 1);
    lab.playing = false;
    assert_eq!(lab.frame(1.0 / 60.0, Duration::from_secs(1)).advanced, 0.0);
}

#[test]
fn a_live_change_keeps_velocities_and_marks_the_energy() {
    let mut lab = Lab::from_preset(presets::DEFAULT_PRESET);
    lab.frame(0.05, Duration::from_secs(1));
    let before = lab.observe();
    let p = Params { A: 3.0, ..lab.scenario().params };
    lab.set_params(p).unwrap();
    let after = lab.observe();
    assert!((before.omega - after.omega).abs() < 1e-12 && (before.u - after.u).abs() < 1e-12);
    assert_eq!(lab.change_marks().len(), 1);
    assert!(lab.energy_drift().abs() < 1e-15, "the reference is the energy right after the change");
    let bad = Params { A: -1.0, ..p };
    assert_eq!(lab.set_params(bad).unwrap_err().field, "params.A");
    assert_eq!(lab.sim().model().params.A, 3.0, "the last valid state stays");
}

#[test]
fn a_schedule_marks_its_switches_on_the_trail() {
    let mut lab = Lab::from_preset("fig-4.2.6");
    for _ in 0..400 {
        lab.frame(0.1, Duration::from_secs(1));
    }
    // 40 s: the switches at 10 and 30 have passed, the one at 100 has not.
    let times: Vec<f64> = lab.hints().switch_marks().iter().map(|m| m.t).collect();
    assert_eq!(times.len(), 2, "{times:?}");
    assert!((times[0] - 10.0).abs() <= SAMPLE_DT && (times[1] - 30.0).abs() <= SAMPLE_DT, "{times:?}");
    lab.reset();
    assert!(lab.hints().switch_marks().is_empty());
}

#[test]
fn steering_needs_the_mass_and_moving_it_by_hand_takes_over() {
    let mut lab = Lab::from_preset("fig-4.2.1");
    lab.steer_to(DVec2::new(5.0, 5.0)).unwrap();
    lab.frame(0.1, Duration::from_secs(1));
    assert!(lab.steering().active());
    lab.move_mass(0.5, false);
    assert!(lab.steering().controller.is_none(), "the user took over");
    let p = Params { m: 0.0, ..lab.scenario().params };
    lab.set_params(p).unwrap();
    assert_eq!(lab.steer_to(DVec2::new(5.0, 5.0)).unwrap_err().field, "params.m");
}

/// Click-to-go on a swimmer moves its gait's mean and leaves its drive as
/// it is: rotor-sleigh (m = 0, free mode) is not given an actuator, and its
/// rotor's mean is steered within the rotor's limits; ellipse-rudder keeps
/// its gait. Cancelling holds the mean where it is, and the swing goes on.
#[test]
fn click_to_go_steers_a_swimmer_by_its_gaits_mean() {
    use crate::sim::motion::simulation::Lever;
    for (name, lever, goal) in [
        ("rotor-sleigh", Lever::RotorMean, DVec2::new(1.0, -5.1)),
        ("ellipse-rudder", Lever::MassMean, DVec2::new(3.5, 5.6)),
    ] {
        let mut lab = Lab::from_preset(name);
        lab.steer_to(goal).unwrap();
        assert_eq!(lab.scenario().mode, Lab::from_preset(name).scenario().mode, "{name}: the drive is kept");
        assert_eq!(lab.sim().lever(), Some(lever), "{name}");
        let limits = lab.steering().controller.as_ref().unwrap().config.limits;
        assert_eq!(limits, steer::default_limits(lab.scenario()), "{name}");
        for _ in 0..400 {
            lab.frame(0.05, Duration::from_secs(1));
        }
        let mean = lab.sim().command().unwrap();
        assert!(mean != 0.0 && (limits.r_min..=limits.r_max).contains(&mean), "{name}: the mean {mean} moved");
        lab.cancel_steering();
        assert_eq!(lab.sim().command(), Some(mean), "{name}: held where it was");
        if lever == Lever::MassMean {
            assert!(lab.sim().gait().is_some(), "{name}: the gait goes on");
        }
    }
}

/// With no planning budget left a frame predicts one candidate of a re-plan, so
/// a re-plan takes as many frames as it has candidates, and the plan it starts is
/// the one a whole re-plan at once chooses from the same state; with the default
/// budget the sleigh arrives (how many frames a re-plan takes then depends on
/// the machine: the frame benchmark prints it). The choice whether to pump is
/// spread over frames the same way, a step a frame.
#[test]
fn steering_spreads_a_re_plan_over_frames_within_the_planning_budget() {
    use crate::sim::steer::{Controller, Planner};
    let goal = DVec2::new(4.0, 3.0);
    let mut lab = Lab::from_preset("fig-4.2.1");
    lab.plan_budget = Duration::ZERO;
    lab.set_steer_config(steer::Config { planner: Planner::Steer, ..lab.steering().config }).unwrap();
    lab.steer_to(goal).unwrap();
    let snapshot = lab.sim().clone();
    let whole = Controller::new(goal, lab.steering().config).unwrap().plan(&snapshot);
    let mut frames = 0;
    while lab.steering().controller.as_ref().unwrap().prediction.is_none() {
        assert!(lab.steering().controller.as_ref().unwrap().planning() || frames == 0);
        lab.frame(1.0 / 600.0, Duration::from_secs(1));
        frames += 1;
        assert!(frames < 100, "the re-plan finishes");
    }
    let ctl = lab.steering().controller.as_ref().unwrap();
    let candidates = lab.steering().config.levels + 1; // the levels and I13 = 0
    assert_eq!(ctl.plan_frames, vec![candidates], "one candidate a frame");
    assert_eq!(frames, candidates);
    let (planned, over) = (lab.plan_record().frames, lab.plan_record().frames_over);
    assert_eq!(planned, candidates, "every frame that planned is counted");
    assert!(over <= planned);
    assert_eq!(ctl.prediction.as_ref().unwrap().commands, whole.commands, "the same choice");

    // A far goal on the rotated blade: the pumping choice takes many frames, then pumps.
    let mut lab = Lab::from_preset("fig-4.4.1");
    lab.plan_budget = Duration::ZERO;
    lab.steer_to(DVec2::new(-20.9, -4.6)).unwrap();
    let mut frames = 0;
    while lab.steering().controller.as_ref().unwrap().prediction.is_none() {
        lab.frame(1.0 / 600.0, Duration::from_secs(1));
        frames += 1;
        assert!(frames < 100, "the choice finishes");
    }
    assert!(frames > 10, "spread over {frames} frames");
    let ctl = lab.steering().controller.as_ref().unwrap();
    assert!(ctl.pump_until.is_some(), "it pumps");
    assert_eq!(ctl.plan_frames, vec![frames], "the frames it took are counted");

    let mut lab = Lab::from_preset("fig-4.2.1");
    lab.steer_to(goal).unwrap();
    for _ in 0..2000 {
        lab.frame(0.1, Duration::from_secs(1));
    }
    let ctl = lab.steering().controller.as_ref().unwrap();
    assert!(matches!(ctl.status, crate::sim::steer::Status::Reached { .. }), "reached: {:?}", ctl.status);
}

#[test]
fn grabbing_the_mass_holds_it_until_release() {
    let mut lab = Lab::from_preset("fig-3.4.7");
    lab.move_mass(0.5, true);
    lab.frame(0.1, Duration::from_secs(1));
    assert_eq!(lab.observe().r, 0.5);
    lab.release_mass();
    lab.set_speed(10.0);
    lab.frame(0.1, Duration::from_secs(1));
    assert_ne!(lab.observe().r, 0.5, "the spring moves it again");
}

/// Dragging the mass moves it every frame: the heading is predicted at most once
/// per throttle period meanwhile, and as soon as the mass stops.
#[test]
fn the_heading_is_predicted_at_most_once_per_period_during_a_drag() {
    let mut lab = Lab::from_preset("fig-3.4.15");
    let t0 = Instant::now();
    let frame = Duration::from_millis(16);
    let frames = 90u32;
    lab.move_mass(0.2, true);
    lab.frame_at(1.0 / 60.0, Duration::from_secs(5), t0);
    let start = lab.hints().heading_predictions();
    for k in 1..=frames {
        lab.move_mass(0.2 + 0.01 * k as f64, true);
        lab.frame_at(1.0 / 60.0, Duration::from_secs(5), t0 + frame * k);
    }
    let during = lab.hints().heading_predictions() - start;
    let periods = (frame * frames).as_secs_f64() / crate::lab::hints::RECOMPUTE_EVERY.as_secs_f64();
    assert!((during as f64) <= periods.ceil() + 1.0, "{during} predictions in {frames} frames of a drag");
    assert!(during >= 2, "the drawn circle keeps up with the drag: {during}");
    // The mass stops: the next frame predicts for where it is.
    lab.frame_at(1.0 / 60.0, Duration::from_secs(5), t0 + frame * (frames + 1));
    let held = lab.held_r().expect("held");
    use crate::sim::motion::limit::{Limit, predict_limit};
    // Predicted from a state on the same held-mass path: the same circle.
    let (Some(Limit::Circle { center: shown, .. }), Some(Limit::Circle { center: fresh, .. })) =
        (lab.hints().heading(), predict_limit(lab.sim(), held))
    else {
        panic!("fig-3.4.15 with the mass held heads for a circle")
    };
    assert!(shown.distance(fresh) < 1e-3, "for where the mass is now: {shown} vs {fresh}");
}

/// The figures that draw two futures open with both: the twin holds the other r.
#[test]
fn presets_with_two_futures_open_with_a_twin() {
    let lab = Lab::from_preset("fig-4.4.2");
    let twin = lab.twin().expect("a twin");
    assert_eq!(twin.change, crate::sim::scenario::whatif::Change::MassMoved(1.0));
    assert_eq!(twin.run.sim().r_target(), Some(2.0));
    assert_eq!(lab.sim().r_target(), Some(1.0));
}

/// An ensemble member is `sleigh run` of its own scenario (to the dense
/// output's accuracy: the lab interpolates at its samples, a whole run steps
/// onto them); live edits reach every member, each keeping its spread value.
#[test]
fn ensemble_members_are_runs_of_their_own_scenarios() {
    use crate::sim::explore::ensemble::{EnsembleSpec, Spread};
    let mut lab = Lab::from_preset("fig-3.4.15");
    let spec = EnsembleSpec { n: 7, spread: EnsembleSpec::spread_from_link("alpha:0.3").unwrap() };
    lab.start_ensemble(spec).unwrap();
    for _ in 0..50 {
        lab.frame(0.1, Duration::from_secs(5));
    }
    let t = lab.t();
    let ens = lab.ensemble().unwrap();
    assert_eq!(ens.len(), 7);
    assert!(ens.bands.len() > 100 && ens.bands.back().unwrap().spread > 0.0);
    for k in [0, 3, 6] {
        let (mut s, _) = spec.member(lab.scenario(), k);
        s.t_start = 0.0;
        s.t_end = t;
        s.samples = Some(crate::sim::scenario::Samples::Times(vec![t]));
        let run = crate::sim::run(&s, lab.tol()).unwrap();
        let (want, got) = (run.samples[0].obs, ens.rows()[k]);
        const DENSE: f64 = 1e-7;
        assert!(want.position().distance(got.position()) < DENSE, "member {k}: {want:?} vs {got:?}");
    }
    let Spread::Along(_, _) = spec.spread else { unreachable!() };
    let p = Params { A: 2.5, ..lab.scenario().params };
    lab.set_params(p).unwrap();
    let ens = lab.ensemble().unwrap();
    let members = ens.members().expect("7 members run in the frame");
    let alphas: Vec<f64> = members.iter().map(|m| m.sim.model().params.alpha).collect();
    assert!(members.iter().all(|m| m.sim.model().params.A == 2.5), "the edit reached every member");
    assert!(
        (alphas[0] - (1.0 - 0.3)).abs() < 1e-12 && (alphas[6] - 1.3).abs() < 1e-12,
        "each kept its alpha: {alphas:?}"
    );
}

/// A click on the section starts a sleigh there at the same energy; its orbit's
/// points join the section's.
#[test]
fn seeding_the_section_starts_a_sleigh_of_the_same_energy_there() {
    use crate::lab::live_section::SectionSpec;
    let mut lab = Lab::from_preset("fig-3.4.7");
    lab.record_section(SectionSpec::default());
    for _ in 0..300 {
        lab.frame(0.1, Duration::from_secs(5));
    }
    let e0 = lab.observe().energy;
    let before = lab.section().unwrap().main.xy.len();
    assert!(before >= 3);
    let [p1, p2] = lab.section().unwrap().main.xy[1];
    lab.seed_section(p1 + 0.01, p2).unwrap();
    let i = lab.scenario().initial;
    assert_eq!((i.p1, i.p2, i.r), (p1 + 0.01, p2, 0.0), "on the surface r = 0, at the clicked point");
    assert!(i.r_dot > 0.0, "crossing upwards");
    assert!((lab.observe().energy - e0).abs() < 1e-9 * e0.abs(), "at the same energy");
    for _ in 0..100 {
        lab.frame(0.1, Duration::from_secs(5));
    }
    assert!(lab.section().unwrap().main.xy.len() > before, "the new orbit's points join");
    let far = lab.seed_section(50.0, 50.0).unwrap_err();
    assert!(far.contains("no state of energy"), "{far}");
}

/// A route of three waypoints is visited in order in one run, each counted, and
/// the actuator's target never leaves its bounds on the way.
#[test]
fn a_route_visits_its_waypoints_in_order() {
    let mut lab = Lab::from_preset("fig-4.2.1");
    let start = lab.observe().position();
    let route = [start + DVec2::new(4.0, 2.0), start + DVec2::new(6.0, -2.0), start + DVec2::new(2.0, -5.0)];
    for w in route {
        lab.add_waypoint(w).unwrap();
    }
    assert_eq!(lab.steering().route.len(), 2, "the first is steered to, two wait");
    let limits = lab.steering().config.limits;
    let mut order = Vec::new();
    for _ in 0..12_000 {
        lab.frame(0.1, Duration::from_secs(1));
        let s = lab.steering();
        if order.len() < s.waypoints_reached {
            order.push(lab.observe().position());
        }
        if let Some(r) = lab.sim().r_target() {
            assert!(r >= limits.r_min - 1e-12 && r <= limits.r_max + 1e-12, "target {r} within bounds");
        }
        if s.waypoints_reached == 3 {
            break;
        }
    }
    assert_eq!(order.len(), 3, "all three reached within 1200 s (t = {:.0})", lab.t());
    let capture = lab.steering().config.capture;
    for (k, (at, w)) in order.iter().zip(route).enumerate() {
        assert!(at.distance(w) <= capture + 0.05, "waypoint {} reached in order: at {at}, goal {w}", k + 1);
    }
    assert!(lab.add_waypoint(DVec2::new(f64::NAN, 0.0)).is_err());
}

/// A race: the gates passed "by hand" (here by leaving the mass where it is, on
/// a course laid along the sleigh's own path) hand over to the controller,
/// which starts again from the race's start and passes them in order too.
#[test]
fn a_race_runs_by_hand_then_by_the_controller_from_the_same_start() {
    use crate::lab::race::Phase;
    let mut lab = Lab::from_preset("fig-4.2.1");
    lab.start_race().unwrap();
    let start = lab.observe().position();
    let mut ahead = lab.sim().clone();
    let gates: Vec<DVec2> = [6.0, 12.0, 18.0]
        .iter()
        .map(|&t| {
            ahead.advance_to(t).unwrap();
            ahead.observe().position()
        })
        .collect();
    lab.steering.race.as_mut().unwrap().gates = gates.clone();
    for _ in 0..10_000 {
        lab.frame(0.1, Duration::from_secs(1));
        if lab.steering().race.as_ref().unwrap().phase == Phase::Done {
            break;
        }
    }
    let race = lab.steering().race.as_ref().unwrap();
    assert_eq!(race.phase, Phase::Done, "t = {}", lab.t());
    let hand = race.hand.time.unwrap();
    // Within the capture radius (0.5) of the last gate, laid at t = 18 s.
    assert!(hand > 12.0 && hand <= 18.0, "by hand the last gate before 18 s: {hand}");
    assert!(race.controller.time.unwrap() > 0.0);
    assert!(race.controller.path[0].distance(start) < 1e-9, "the controller starts where the race did");
    assert_eq!(race.controller.passed, gates.len());
}
