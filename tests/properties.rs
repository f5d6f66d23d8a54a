//! Property tests over random valid parameters and initial conditions.

use chaplygin_sleigh::sim::model::actuator::Knot;
use chaplygin_sleigh::sim::motion::trajectory::{RunOptions, run_with};
use chaplygin_sleigh::sim::scenario::{Driven, Grid, Samples};
use chaplygin_sleigh::sim::{Initial, Mode, Params, Scenario, Schedule, Tolerance, run};
use proptest::prelude::*;

mod common;

/// Relative energy drift allowed over t in [-20, 20] at rtol 1e-10.
const DRIFT: f64 = 1e-7;
/// |E - E0 - W| relative to the energy scale in driven mode.
const BALANCE: f64 = 1e-7;

fn params() -> impl Strategy<Value = Params> {
    common::params(
        (0.2f64..5.0, 0.3f64..3.0, 0.3f64..3.0),
        (-1.0f64..1.0, -1.0f64..1.0, -3.2f64..3.2),
        (prop_oneof![Just(0.0), 0.01f64..2.0], 0.0f64..4.0, prop_oneof![Just(0.0), 0.0f64..2.0]),
    )
}

fn initial() -> impl Strategy<Value = Initial> {
    (-1.5f64..1.5, -1.5f64..1.5, -1.5f64..1.5, -1.0f64..1.0, -3.0f64..3.0)
        .prop_map(|(p1, p2, r, r_dot, theta)| Initial { p1, p2, r, r_dot, theta, ..Initial::REST })
}

fn samples() -> Option<Samples> {
    Some(Samples::Grid(Grid { from: -20.0, to: 20.0, every: 1.0 }))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn free_runs_stay_finite_on_the_blade_and_conserve_energy(p in params(), i in initial()) {
        let s = Scenario {
            params: p,
            initial: i,
            mode: Mode::Free,
            rotor_drive: Default::default(),
            t_start: -20.0,
            t_end: 20.0,
            samples: samples(),
        };
        let traj = run(&s, Tolerance::default()).unwrap();
        let e0 = traj.samples.iter().find(|x| x.t == 0.0).unwrap().obs.energy;
        for x in &traj.samples {
            let o = &x.obs;
            for v in [o.x, o.y, o.theta, o.r, o.r_dot, o.omega, o.u, o.p1, o.p2, o.energy] {
                prop_assert!(v.is_finite());
            }
            prop_assert!(o.constraint.abs() <= 1e-14 * (1.0 + o.u.abs()));
            prop_assert!((o.energy - e0).abs() <= DRIFT * e0.abs().max(1e-3), "t = {}: E {} vs {}", x.t, o.energy, e0);
        }
    }

    #[test]
    fn driven_runs_balance_energy_and_work(
        p in params(),
        i in initial(),
        wn in 0.5f64..8.0,
        targets in proptest::collection::vec(-2.0f64..2.0, 1..5),
    ) {
        let schedule = Schedule(targets.iter().enumerate().map(|(k, &r)| Knot::new(k as f64 * 5.0, r)).collect());
        let i = Initial { r_dot: 0.0, ..i };
        let s = Scenario {
            params: p,
            initial: i,
            mode: Mode::Driven(Driven::scheduled(wn, schedule)),
            rotor_drive: Default::default(),
            t_start: -20.0,
            t_end: 20.0,
            samples: samples(),
        };
        let traj = run(&s, Tolerance::default()).unwrap();
        let e0 = traj.samples.iter().find(|x| x.t == 0.0).unwrap().obs.energy;
        let scale = traj.samples.iter().map(|x| x.obs.energy.abs()).fold(1e-3, f64::max);
        for x in &traj.samples {
            let o = &x.obs;
            prop_assert!(o.energy.is_finite() && o.force.is_finite() && o.work.is_finite());
            prop_assert!((o.energy - e0 - o.work).abs() <= BALANCE * scale, "t = {}", x.t);
            if x.t < 0.0 {
                prop_assert_eq!(o.r, i.r, "held for t < 0");
            }
        }
    }

    /// Any JSON text at all: parsing never panics, and an error names a field.
    #[test]
    fn arbitrary_text_never_panics(text in ".{0,200}") {
        if let Err(e) = Scenario::from_json(&text) {
            prop_assert!(!e.field.is_empty());
        }
    }

    /// Numbers anywhere in a valid file: either valid, or an error naming the field.
    #[test]
    fn any_number_in_any_field_is_valid_or_named(field in 0usize..9, value in prop_oneof![any::<f64>(), -1e7f64..1e7]) {
        let names = ["M", "A", "B", "a", "b", "alpha", "m", "k", "eps"];
        let mut json = serde_json::json!({
            "params": {"M": 2, "A": 2, "B": 1, "a": 0.2, "b": 0, "alpha": 0, "m": 1, "k": 1, "eps": 1},
            "initial": {"p1": 1, "p2": 1, "r": 1},
            "t_start": -5, "t_end": 5
        });
        let Some(number) = serde_json::Number::from_f64(value) else { return Ok(()) };
        json["params"][names[field]] = serde_json::Value::Number(number);
        match Scenario::from_json(&json.to_string()) {
            Ok(s) => {
                // Extreme values may be too stiff to finish: then a clear error, after
                // a step budget kept small so the test stays quick.
                let opts = RunOptions { max_steps: 200_000, ..RunOptions::new(Tolerance::default()) };
                let traj = run_with(&s, &opts);
                prop_assert!(traj.is_ok() || matches!(traj, Err(chaplygin_sleigh::sim::RunError::Advance(_))));
            }
            Err(e) => prop_assert_eq!(e.field, format!("params.{}", names[field])),
        }
    }
}
