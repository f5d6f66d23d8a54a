//! Page links: every valid scenario (and view) survives scenario -> link ->
//! scenario unchanged, bit for bit; every malformed link opens the default with a
//! message naming a key, and never panics.

use chaplygin_sleigh::sim::link::{Link, View};
use chaplygin_sleigh::sim::model::actuator::Knot;
use chaplygin_sleigh::sim::model::params::PARAMS;
use chaplygin_sleigh::sim::scenario::INITIAL;
use chaplygin_sleigh::sim::scenario::whatif::{Change, ParamId};
use chaplygin_sleigh::sim::scenario::{Driven, Grid, Samples};
use chaplygin_sleigh::sim::{Initial, Mode, Params, Scenario, Schedule};
use proptest::prelude::*;

mod common;

/// Any finite value in [-lim, lim], with round and awkward ones (0.1, 1e-7, 1/3)
/// mixed in, so the shortest-form printing is exercised.
fn value(lim: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (-100i64..100).prop_map(|n| n as f64),
        -lim..lim,
        (-12i32..6, -9.0f64..9.0).prop_map(move |(e, m)| (m * 10f64.powi(e)).clamp(-lim, lim)),
    ]
}

/// The parameters' and initial conditions' link keys, from their tables.
fn numeric_keys() -> Vec<&'static str> {
    PARAMS.iter().map(|f| f.name).chain(INITIAL.iter().map(|f| f.name)).collect()
}

fn positive() -> impl Strategy<Value = f64> {
    prop_oneof![1e-6f64..1e6, 0.1f64..10.0, (1i32..50).prop_map(|n| n as f64 / 3.0)]
}

fn params() -> impl Strategy<Value = Params> {
    common::params(
        (positive(), positive(), positive()),
        (value(1e6), value(1e6), value(1e6)),
        (prop_oneof![Just(0.0), 1e-6f64..1e6], prop_oneof![Just(0.0), 0.0f64..1e6], 0.0f64..1e6),
    )
}

fn initial() -> impl Strategy<Value = Initial> {
    [value(1e6), value(1e6), value(1e6), value(1e6), value(1e6), value(1e6), value(1e6)]
        .prop_map(|[p1, p2, r, r_dot, x, y, theta]| Initial { p1, p2, r, r_dot, x, y, theta, ..Initial::REST })
}

fn mode() -> impl Strategy<Value = Mode> {
    prop_oneof![
        Just(Mode::Free),
        (1e-6f64..1e4, prop::collection::vec((0.001f64..50.0, value(1e6)), 1..6)).prop_map(|(wn, steps)| {
            let mut t = -1.0;
            let schedule = steps
                .into_iter()
                .map(|(dt, r)| {
                    t += dt;
                    Knot::new(t, r)
                })
                .collect();
            Mode::Driven(Driven::scheduled(wn, Schedule(schedule)))
        }),
    ]
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (params(), initial(), mode(), -1e3f64..=0.0, 0.0f64..1e3, 0u8..4, 0.0f64..1.0, 0.0f64..1.0).prop_map(
        |(params, mut initial, mut mode, t_start, t_end, kind, u, w)| {
            if t_start < 0.0 && matches!(mode, Mode::Driven(_)) {
                // The scenario rules for driven runs reaching back before 0.
                initial.r_dot = 0.0;
                if let Mode::Driven(d) = &mut mode {
                    for e in &mut d.schedule.0 {
                        if e.t < 0.0 {
                            e.level = initial.r;
                        }
                    }
                }
            }
            let span = t_end - t_start;
            let samples = match kind {
                0 => None,
                1 => Some(Samples::Times(vec![t_start + u * span, t_start + w * span, t_end])),
                2 => Some(Samples::Times(Vec::new())),
                _ => Some(Samples::Grid(Grid { from: t_start + u * span, to: t_end, every: span.max(1.0) / 7.0 })),
            };
            Scenario { params, initial, mode, t_start, t_end, samples, rotor_drive: Default::default() }
        },
    )
}

fn view() -> impl Strategy<Value = View> {
    (0.1f64..=1000.0, value(1e9), value(1e9), proptest::option::of(0.05f64..=5000.0), any::<bool>())
        .prop_map(|(speed, cx, cy, zoom, follow)| View { speed, center: glam::DVec2::new(cx, cy), zoom, follow })
}

/// No twin, or any "what if" change a link can carry.
fn twin() -> impl Strategy<Value = Option<Change>> {
    prop_oneof![
        Just(None),
        Just(Some(Change::FluidOff)),
        value(1e6).prop_map(|d| Some(Change::MassMoved(d))),
        (0..PARAMS.len(), value(1e6))
            .prop_map(|(k, by)| Some(Change::Nudge(ParamId::param(PARAMS[k].name).unwrap(), by))),
    ]
}

/// A valid link, then one of its characters replaced, removed or doubled.
fn mutated() -> impl Strategy<Value = String> {
    (scenario(), view(), twin(), any::<prop::sample::Index>(), 0u8..3, prop::char::any()).prop_map(
        |(s, v, twin, at, op, c)| {
            let mut chars: Vec<char> = Link {
                scenario: s,
                preset: None,
                twin,
                views: Default::default(),
                ensemble: None,
                view: v,
                page_mode: Default::default(),
            }
            .to_query()
            .chars()
            .collect();
            let i = at.index(chars.len());
            match op {
                0 => chars[i] = c,
                1 => {
                    chars.remove(i);
                }
                _ => chars.insert(i, chars[i]),
            }
            chars.into_iter().collect()
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn every_valid_scenario_survives_a_link(s in scenario(), v in view(), twin in twin()) {
        prop_assume!(s.validate().is_ok());
        let link = Link { scenario: s, preset: None, twin, views: Default::default(), ensemble: None, view: v, page_mode: Default::default() };
        let q = link.to_query();
        let back = Link::from_query(&q);
        prop_assert_eq!(back.as_ref(), Ok(&link), "{}", q);
        // Bit for bit, not only == (which takes -0 for 0): Debug shows every bit of a finite f64.
        prop_assert_eq!(format!("{:?}", back.unwrap()), format!("{link:?}"));
    }

    #[test]
    fn malformed_links_open_the_default_and_say_why(q in mutated()) {
        let (link, problem) = Link::open(&q);
        match problem {
            None => prop_assert!(link.scenario.validate().is_ok()),
            Some(e) => {
                prop_assert_eq!(link, Link::default());
                prop_assert!(!e.field.is_empty() && !e.message.is_empty(), "{:?}", e);
            }
        }
    }

    #[test]
    fn arbitrary_text_never_panics(q in "[?&=a-zA-Z_0-9.:,%+-]{0,120}", noise in ".{0,60}") {
        for text in [q.clone(), format!("{q}{noise}"), format!("{noise}&{q}")] {
            let (link, problem) = Link::open(&text);
            if let Some(e) = problem {
                prop_assert_eq!(&link, &Link::default());
                prop_assert!(!e.field.is_empty(), "{:?}", e);
            }
        }
    }

    #[test]
    fn out_of_range_values_are_named_by_their_key(key in prop::sample::select(numeric_keys()), v in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(2e6), Just(-2e6)]) {
        let (link, problem) = Link::open(&format!("{key}={v}"));
        let e = problem.expect("out of range");
        // M, A, B, m, k, eps reject ±2e6 and non-finite; so do the initial values.
        prop_assert_eq!(e.field.as_str(), key);
        prop_assert_eq!(link, Link::default());
    }
}
