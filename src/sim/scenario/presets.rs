//! Presets: one scenario for every figure of the dissertation's list of figures
//! (sections 3.4, 4.2 and 4.4) whose caption gives the parameters, named by figure
//! number. The caption (with the minus signs and fractions the extracted text lost
//! put back) is the description; what it leaves out is taken as MODEL.md says, and
//! the description says so.

use std::f64::consts::FRAC_PI_4;

use crate::sim::model::actuator::Schedule;
use crate::sim::model::params::Params;
use crate::sim::scenario::whatif::Change;
use crate::sim::scenario::{Driven, Grid, Initial, Mode, Samples, Scenario};

/// A named scenario with its figure's caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    pub name: String,
    /// The caption, then what was taken from MODEL.md or another figure.
    pub description: String,
    pub scenario: Scenario,
    /// A second future the figure draws beside the first, opened as a "what if"
    /// twin (the scenario file holds the first only).
    pub twin: Option<Change>,
}

/// The actuator response rate used for the chapter-4 presets: the dissertation
/// moves the mass instantly, the actuator needs a finite rate.
pub const PRESET_WN: f64 = 5.0;

/// The preset the app opens with: a sleigh that visibly moves within a second.
pub const DEFAULT_PRESET: &str = "fig-3.4.15";

/// Caption parameters: only those given; the rest default as MODEL.md says.
#[derive(Clone, Copy, Default)]
struct Given {
    m_body: f64,
    a_axis: f64,
    b_axis: f64,
    circular: bool,
    m: Option<f64>,
    a: Option<f64>,
    b: Option<f64>,
    alpha: Option<(f64, &'static str)>,
    r0: Option<f64>,
    p1: f64,
    p2: f64,
}

struct Fig {
    number: &'static str,
    caption: &'static str,
    given: Given,
    /// The figure's time window.
    window: (f64, f64),
    /// Actuator schedule for chapter 4 (`None`: the free oscillator).
    schedule: Option<&'static [[f64; 2]]>,
    /// Anything else the description must say.
    note: &'static str,
    /// The figure's second future, as a twin.
    twin: Option<Change>,
}

fn circular(m_body: f64) -> Given {
    Given { m_body, a_axis: 1.0, b_axis: 1.0, circular: true, p1: 1.0, p2: 1.0, ..Given::default() }
}

fn elliptic(m_body: f64, a_axis: f64, b_axis: f64, p1: f64, p2: f64) -> Given {
    Given { m_body, a_axis, b_axis, p1, p2, ..Given::default() }
}

const R1_TO_2: &[[f64; 2]] = &[[0.0, 2.0]];
const R1: &[[f64; 2]] = &[[0.0, 1.0]];
/// fig-4.4.3's target after t = 0: where I13 = 0 in this model (−3√2; see its note).
const FIG_4_4_3: &[[f64; 2]] = &[[0.0, -3.0 * std::f64::consts::SQRT_2]];
const FIG_4_2_6: &[[f64; 2]] = &[[0.0, 1.0], [10.0, 0.4], [30.0, 2.0], [100.0, 0.4], [250.0, 4.0]];

fn figures() -> Vec<Fig> {
    let osc = |g: Given, m: f64| Given { m: Some(m), r0: Some(1.0), ..g };
    let g_3_4_8 = Given { a: Some(0.2), ..osc(elliptic(2.6, 1.5, 1.0, 0.5, 0.5), 0.4) };
    let g_3_4_11 = Given { alpha: Some((0.2, "0.2")), ..osc(elliptic(2.6, 1.5, 1.0, 0.5, 0.5), 0.6) };
    let g_3_4_15 = Given { alpha: Some((1.0, "1")), ..osc(elliptic(2.0, 2.0, 1.0, 1.0, 2.0), 1.0) };
    let g_3_4_18 = Given {
        a: Some(1.0),
        b: Some(0.0),
        alpha: Some((FRAC_PI_4, "π/4")),
        ..osc(elliptic(2.0, 2.0, 1.0, 1.0, 1.0), 1.0)
    };
    let g_4_2 = Given { a: Some(0.2), alpha: Some((0.0, "0")), ..osc(elliptic(2.0, 2.0, 1.0, 1.0, 0.0), 1.0) };
    let g_4_2_6 = Given { p2: 1.0, ..g_4_2 };
    let g_4_4 = Given { a: Some(1.0), alpha: Some((FRAC_PI_4, "π/4")), ..osc(elliptic(2.0, 2.0, 1.0, 1.0, 1.0), 1.0) };
    let from_3_4_10 = "a = 0.2 is taken from fig 3.4.10 (this caption's value of a is lost in the extracted text).";
    let future_overlay = "The figure draws two futures: this scenario is the first, with the mass left at r = 1; the \
                          app opens the other, the actuator moving the mass to r = 2 from t = 0, as an orange what-if \
                          twin beside it.";
    vec![
        Fig {
            number: "3.4.1",
            caption: "Motion of the blade contact point for a circular sleigh",
            given: circular(2.0),
            window: (-2.0, 2.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.2",
            caption: "Motion of the blade contact point for a circular sleigh",
            given: circular(2.0),
            window: (-4.0, 4.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.3",
            caption: "Motion of the blade contact point for an elliptical sleigh",
            given: elliptic(2.0, 1.5, 1.0, 1.0, 1.0),
            window: (-10.0, 10.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.4",
            caption: "Motion of the blade contact point for a circular sleigh with oscillating mass",
            given: osc(circular(2.0), 0.2),
            window: (-200.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.5",
            caption: "Motion of the blade contact point for a circular sleigh with blade translation offset",
            given: Given { a: Some(0.1), b: Some(0.2), ..circular(2.0) },
            window: (-200.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.6",
            caption: "Motion of the blade contact point for a circular sleigh with oscillating mass and blade translational offset",
            given: Given { a: Some(0.3), ..osc(circular(2.6), 0.3) },
            window: (-300.0, 300.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.7",
            caption: "Motion of the blade contact point for an elliptical sleigh with oscillating mass",
            given: osc(elliptic(2.6, 1.5, 1.0, 1.0, 1.0), 0.3),
            window: (-400.0, 400.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.8",
            caption: "Motion of the blade contact point for an elliptical sleigh with oscillating mass and translational blade offset",
            given: g_3_4_8,
            window: (-500.0, 500.0),
            schedule: None,
            note: from_3_4_10,
            twin: None,
        },
        Fig {
            number: "3.4.9",
            caption: "Angular momentum of the blade contact point for an elliptical sleigh with oscillating mass and translational blade offset",
            given: g_3_4_8,
            window: (-500.0, 500.0),
            schedule: None,
            note: from_3_4_10,
            twin: None,
        },
        Fig {
            number: "3.4.10",
            caption: "Translational momentum of the blade contact point for an elliptical sleigh with oscillating mass and translational blade offset",
            given: g_3_4_8,
            window: (-500.0, 500.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.11",
            caption: "Motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset",
            given: g_3_4_11,
            window: (-200.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.12",
            caption: "Motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset (future trajectory only)",
            given: g_3_4_11,
            window: (0.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.13",
            caption: "Further future motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset",
            given: g_3_4_11,
            window: (-200.0, 400.0),
            schedule: None,
            note: "The extracted caption reads \"T [ 200, 400]\": a space after \"[\" is where the text lost a minus sign in all 21 windows that lost one, and no window that starts at 0 or above has it, so the window is read as [-200, 400]; it contains [200, 400], the \"further future\" after fig 3.4.12's [0, 200].",
            twin: None,
        },
        Fig {
            number: "3.4.14",
            caption: "Large time motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset",
            given: g_3_4_11,
            window: (800.0, 2000.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.15",
            caption: "Motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset",
            given: g_3_4_15,
            window: (-200.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.16",
            caption: "Positive time motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset",
            given: g_3_4_15,
            window: (0.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.17",
            caption: "Large time motion of the blade contact point for an elliptical sleigh with oscillating mass and rotational blade offset",
            given: g_3_4_15,
            window: (200.0, 1000.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.18",
            caption: "Motion of the blade contact point for an elliptical sleigh with oscillating mass and translational as well as rotational blade offset",
            given: g_3_4_18,
            window: (-200.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "3.4.19",
            caption: "Positive time motion of the blade contact point for an elliptical sleigh with oscillating mass and translational as well as rotational blade offset",
            given: g_3_4_18,
            window: (0.0, 200.0),
            schedule: None,
            note: "",
            twin: None,
        },
        Fig {
            number: "4.2.1",
            caption: "Motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset",
            given: g_4_2,
            window: (-200.0, 200.0),
            schedule: Some(R1),
            note: "",
            twin: None,
        },
        Fig {
            number: "4.2.2",
            caption: "Large time motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset",
            given: g_4_2,
            window: (-2000.0, 2000.0),
            schedule: Some(R1),
            note: "",
            twin: None,
        },
        Fig {
            number: "4.2.3",
            caption: "Evolution of the momenta of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset",
            given: g_4_2,
            window: (-200.0, 200.0),
            schedule: Some(R1),
            note: "",
            twin: None,
        },
        Fig {
            number: "4.2.4",
            caption: "Motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset, and additional possible future motion with r0 = 2",
            given: g_4_2,
            window: (-200.0, 200.0),
            schedule: Some(R1),
            note: future_overlay,
            twin: Some(Change::MassMoved(1.0)),
        },
        Fig {
            number: "4.2.5",
            caption: "Complete motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset; r = 1 for t < 0, r = 2 for t > 0",
            given: g_4_2,
            window: (-200.0, 200.0),
            schedule: Some(R1_TO_2),
            note: "",
            twin: None,
        },
        Fig {
            number: "4.2.6",
            caption: "Dynamically controlled complete motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset; r = 1 for 0 < t < 10, r = 0.4 for 10 < t < 30, r = 2 for 30 < t < 100, r = 0.4 for 100 < t < 250 and r = 4 for 250 < t < 300",
            given: g_4_2_6,
            window: (0.0, 300.0),
            schedule: Some(FIG_4_2_6),
            note: "",
            twin: None,
        },
        Fig {
            number: "4.2.7",
            caption: "Dynamically controlled evolution of momenta of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset; r = 1 for 0 < t < 10, r = 0.4 for 10 < t < 30, r = 2 for 30 < t < 100, r = 0.4 for 100 < t < 250 and r = 4 for 250 < t < 300",
            given: g_4_2_6,
            window: (0.0, 800.0),
            schedule: Some(FIG_4_2_6),
            note: "The schedule's last target, r = 4, holds on to t = 800.",
            twin: None,
        },
        Fig {
            number: "4.4.1",
            caption: "Motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset",
            given: g_4_4,
            window: (-200.0, 200.0),
            schedule: Some(R1),
            note: "",
            twin: None,
        },
        Fig {
            number: "4.4.2",
            caption: "Motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset as well as alternate future trajectory; r = 1, r(t > 0) = 2",
            given: g_4_4,
            window: (-200.0, 200.0),
            schedule: Some(R1),
            note: future_overlay,
            twin: Some(Change::MassMoved(1.0)),
        },
        Fig {
            number: "4.4.3",
            caption: "Dynamically controlled motion of the blade contact point for an elliptical sleigh with adjustable mass and translational blade offset; r = 1, r(t > 0) = −2 − 2√2",
            given: Given { p1: 0.0, ..g_4_4 },
            window: (-200.0, 200.0),
            schedule: Some(FIG_4_4_3),
            note: "The extracted caption reads \"r(t > 0) = 2 2 2\": two minus signs and a root lost, −2 − 2√2 ≈ −4.83, where the dissertation's body tensor gives I13 = 0 and the sleigh spins in place (\"dynamically controlled\"). In this model (MODEL.md's corrected tensor) I13 = 0 at r = −3√2 ≈ −4.24, so the preset moves the mass there, to show what the figure shows.",
            twin: None,
        },
    ]
}

fn fmt(v: f64) -> String {
    format!("{v}")
}

impl Fig {
    fn preset(&self) -> Preset {
        let g = &self.given;
        let mut taken = Vec::new();
        let mut default = |v: Option<f64>, d: f64, what: &str| {
            v.unwrap_or_else(|| {
                taken.push(what.to_string());
                d
            })
        };
        let m = default(g.m, 0.0, "m = 0 (no internal mass)");
        let a = default(g.a, 0.0, "a = 0");
        let b = default(g.b, 0.0, "b = 0");
        let alpha = g.alpha.map(|(v, _)| v);
        let alpha = default(alpha, 0.0, "alpha = 0");
        let r0 = if m > 0.0 { default(g.r0, 0.0, "r0 = 0") } else { 0.0 };
        taken.push("k = 1".into());
        taken.push("eps = 1 (the dissertation's fluid)".into());
        if m > 0.0 {
            taken.push("r'(0) = 0".into());
        }
        taken.push("x = y = theta = 0 at t = 0".into());
        let params = Params {
            M: g.m_body,
            A: g.a_axis,
            B: g.b_axis,
            a,
            b,
            alpha,
            m,
            k: 1.0,
            eps: 1.0,
            body: Default::default(),
        };
        let mode = match self.schedule {
            None => Mode::Free,
            Some(s) => {
                taken.push(format!(
                    "the actuator's response rate wn = {PRESET_WN} (the dissertation moves the mass instantly)"
                ));
                Mode::Driven(Driven { wn: PRESET_WN, schedule: Schedule(s.to_vec()) })
            }
        };
        let (w0, w1) = self.window;
        let (t_start, t_end, samples) = if w0 > 0.0 {
            let grid = Grid { from: w0, to: w1, every: 0.5 };
            (0.0, w1, Some(Samples::Grid(grid)))
        } else {
            (w0, w1, None)
        };

        let mut body = if g.circular {
            format!("M = {}, R = {}", fmt(g.m_body), fmt(g.a_axis))
        } else {
            format!("M = {}, A = {}, B = {}", fmt(g.m_body), fmt(g.a_axis), fmt(g.b_axis))
        };
        for (name, v) in [("m", g.m), ("a", g.a), ("b", g.b)] {
            if let Some(v) = v {
                body.push_str(&format!(", {name} = {}", fmt(v)));
            }
        }
        if let Some((_, text)) = g.alpha {
            body.push_str(&format!(", α = {text}"));
        }
        let mut ic = String::new();
        if let Some(r0) = g.r0 {
            ic.push_str(&format!("r0 = {}, ", fmt(r0)));
        }
        ic.push_str(&format!("p1 = {}, p2 = {}", fmt(g.p1), fmt(g.p2)));
        let mut description = format!(
            "Fig {}: {}. {body}. Initial conditions: {ic}. T in [{}, {}].",
            self.number,
            self.caption,
            fmt(w0),
            fmt(w1)
        );
        if !self.note.is_empty() {
            description.push(' ');
            description.push_str(self.note);
        }
        description.push_str(&format!(" Not in the caption, taken as MODEL.md says: {}.", taken.join(", ")));
        if w0 > 0.0 {
            description.push_str(&format!(" Integrated from t = 0; samples from t = {}.", fmt(w0)));
        }
        Preset {
            name: format!("fig-{}", self.number),
            description,
            scenario: Scenario {
                params,
                initial: Initial { p1: g.p1, p2: g.p2, r: r0, r_dot: 0.0, x: 0.0, y: 0.0, theta: 0.0 },
                mode,
                t_start,
                t_end,
                samples,
            },
            twin: self.twin,
        }
    }
}

/// Every preset, in figure order (built once: the app looks them up every frame).
pub fn all() -> &'static [Preset] {
    static ALL: std::sync::OnceLock<Vec<Preset>> = std::sync::OnceLock::new();
    ALL.get_or_init(|| figures().iter().map(Fig::preset).collect())
}

/// The preset of that name (`fig-3.4.7`), if any.
pub fn find(name: &str) -> Option<Preset> {
    all().iter().find(|p| p.name == name).cloned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_named_by_figure() {
        let all = all();
        assert_eq!(all.len(), 29);
        for p in all {
            p.scenario.validate().unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert!(p.name.starts_with("fig-"));
            assert!(p.description.contains("Not in the caption"));
            assert_eq!(find(&p.name).as_ref(), Some(p));
        }
        assert!(find(DEFAULT_PRESET).is_some());
    }

    #[test]
    fn captions_are_carried_over() {
        let p = find("fig-3.4.14").unwrap();
        let s = &p.scenario;
        assert_eq!((s.params.M, s.params.A, s.params.B, s.params.m, s.params.alpha), (2.6, 1.5, 1.0, 0.6, 0.2));
        assert_eq!((s.initial.p1, s.initial.p2, s.initial.r), (0.5, 0.5, 1.0));
        assert_eq!(s.sample_times().first(), Some(&800.0));
        let d = find("fig-4.2.6").unwrap().scenario;
        let Mode::Driven(drv) = d.mode else { panic!("fig 4.2.6 is driven") };
        assert_eq!(drv.schedule.0.len(), 5);
        assert_eq!(drv.schedule.target_at(260.0), 4.0);
        assert!(find("fig-3.4.1").unwrap().description.contains("m = 0 (no internal mass)"));
    }

    /// The corrections found in review: fig-3.4.13's lost minus, the figures that
    /// draw two futures, fig-4.4.3's spin point.
    #[test]
    fn review_corrections() {
        assert_eq!(find("fig-3.4.13").unwrap().scenario.t_start, -200.0);
        for name in ["fig-4.2.4", "fig-4.4.2"] {
            let p = find(name).unwrap();
            let Mode::Driven(d) = &p.scenario.mode else { panic!("{name} is driven") };
            assert_eq!(d.schedule.0, R1, "{name}: the first future keeps r = 1");
            assert_eq!(p.twin, Some(Change::MassMoved(1.0)), "{name}: the twin holds r = 2");
        }
        assert_ne!(find("fig-4.2.4").unwrap().scenario, find("fig-4.2.5").unwrap().scenario);
        let p = find("fig-4.4.3").unwrap();
        let Mode::Driven(d) = &p.scenario.mode else { panic!("driven") };
        let r = d.schedule.target_at(1.0);
        let i13 = crate::sim::model::params::Inertia::new(&p.scenario.params).locked(r).I13;
        assert!(i13.abs() < 1e-12, "the mass goes where I13 = 0: {i13}");
    }

    /// The sliders that place the mass reach every value a preset uses.
    #[test]
    fn the_r_sliders_reach_every_preset() {
        use crate::sim::scenario::{INITIAL, R_SLIDER};
        let r0 = INITIAL.iter().find(|f| f.name == "r").and_then(|f| f.slider).unwrap();
        for p in all() {
            let mut values = vec![p.scenario.initial.r];
            if let Mode::Driven(d) = &p.scenario.mode {
                values.extend(d.schedule.0.iter().map(|e| e[1]));
            }
            for v in values {
                let within = |(lo, hi): (f64, f64)| lo <= v && v <= hi;
                assert!(within(r0) && within(R_SLIDER), "{}: r = {v}", p.name);
            }
        }
    }
}
