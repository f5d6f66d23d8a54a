//! The scenario file: one contract for the command line, the presets and the app's
//! links. Parsing rejects unknown fields; validation names the bad field by its path
//! and gives the allowed range.

mod checks;
pub mod explanations;
pub mod extra;
pub mod presets;
pub mod target;
pub mod texts;
pub mod whatif;

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

use crate::sim::FieldError;
use crate::sim::model::actuator::Schedule;
use crate::sim::model::additions::{Gait, RotorDrive};
use crate::sim::model::field::Meta;
use crate::sim::model::params::{Allowed, Field, FieldId, Params, Range, field};

/// A whole run: parameters, initial conditions, how the mass moves, the time span
/// and the times at which to report the state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub params: Params,
    pub initial: Initial,
    #[serde(default)]
    pub mode: Mode,
    /// How the rotor turns (`params.rotor`): free unless driven.
    #[serde(default, skip_serializing_if = "RotorDrive::is_free")]
    pub rotor_drive: RotorDrive,
    #[serde(default)]
    pub t_start: f64,
    pub t_end: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Samples>,
}

/// Initial conditions at t = 0: the momenta p1, p2 of MODEL.md (as the dissertation's
/// captions give them), the mass position and rate, and the pose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    pub p1: f64,
    pub p2: f64,
    #[serde(default)]
    pub r: f64,
    #[serde(default)]
    pub r_dot: f64,
    #[serde(default)]
    pub x: f64,
    #[serde(default)]
    pub y: f64,
    #[serde(default)]
    pub theta: f64,
    /// The rotor's angle and rate (a rate-driven rotor starts at its gait's rate).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub psi: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub psi_dot: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Initial {
    /// At rest at the origin, the mass at r = 0.
    pub const REST: Initial =
        Initial { p1: 0.0, p2: 0.0, r: 0.0, r_dot: 0.0, x: 0.0, y: 0.0, theta: 0.0, psi: 0.0, psi_dot: 0.0 };
}

/// How the internal mass moves: `"free"` (on its spring) or
/// `{"driven": {"wn": 5, "schedule": [[0, 1], [10, 0.4]]}}`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    #[default]
    Free,
    Driven(Driven),
}

/// The actuator: response rate `wn > 0` and the target, a schedule or a gait
/// (`{"driven": {"wn": 5, "gait": {"mean": 0, "amplitude": 1, "period": 2}}}`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Driven {
    pub wn: f64,
    #[serde(default, skip_serializing_if = "Schedule::is_empty")]
    pub schedule: Schedule,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gait: Option<Gait>,
}

impl Driven {
    /// The actuator following a schedule.
    pub fn scheduled(wn: f64, schedule: Schedule) -> Self {
        Driven { wn, schedule, gait: None }
    }
}

/// Sample times: a list, or a regular grid `{"from": 800, "to": 2000, "every": 0.5}`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Samples {
    Times(Vec<f64>),
    Grid(Grid),
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    pub from: f64,
    pub to: f64,
    pub every: f64,
}

/// A list or a grid, told apart by the JSON type so each keeps its own error messages
/// (an untagged enum would only say "did not match any variant").
impl<'de> Deserialize<'de> for Samples {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct SamplesVisitor;
        impl<'de> Visitor<'de> for SamplesVisitor {
            type Value = Samples;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of times or {\"from\": .., \"to\": .., \"every\": ..}")
            }
            fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<Samples, S::Error> {
                let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 16));
                while let Some(t) = seq.next_element::<f64>()? {
                    v.push(t);
                }
                Ok(Samples::Times(v))
            }
            fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<Samples, M::Error> {
                Grid::deserialize(de::value::MapAccessDeserializer::new(map)).map(Samples::Grid)
            }
        }
        deserializer.deserialize_any(SamplesVisitor)
    }
}

/// Default spacing of samples when a scenario gives none.
pub const DEFAULT_SAMPLE_EVERY: f64 = 0.5;
/// Longest allowed time span on either side of 0.
pub const TIME_LIMIT: f64 = 1e6;
/// Most samples one run may ask for (10^7 rows is about 2 GB of CSV).
pub const MAX_SAMPLES: usize = 10_000_000;
/// Allowed range of the actuator's response rate.
pub const WN_RANGE: Range = Range::new(1e-6, 1e4);

/// The initial conditions' table (see [`Field`]): their names, ranges and docs.
/// The pose has no slider: the scene's camera follows the sleigh anyway.
pub const INITIAL: &[Field<Initial>] = &[
    field!(
        Initial,
        Initial,
        p1,
        Allowed::Signed,
        Some(Range::new(-5.0, 5.0)),
        "momentum",
        "Angular momentum p1 = ∂T/∂ω at t = 0"
    ),
    field!(
        Initial,
        Initial,
        p2,
        Allowed::Signed,
        Some(Range::new(-5.0, 5.0)),
        "momentum",
        "Momentum along the blade p2 = ∂T/∂u at t = 0"
    ),
    field!(Initial, Initial, r as "r0", Allowed::Signed, Some(R_SLIDER), "length", "Mass position along the blade at t = 0"),
    field!(Initial, Initial, r_dot as "r_dot0", Allowed::Signed, Some(Range::new(-5.0, 5.0)), "length/time", "Mass velocity along the blade at t = 0"),
    field!(Initial, Initial, x, Allowed::Signed, None, "length", "Contact point P at t = 0, x"),
    field!(Initial, Initial, y, Allowed::Signed, None, "length", "Contact point P at t = 0, y"),
    field!(Initial, Initial, theta, Allowed::Signed, None, "rad", "Blade heading at t = 0"),
];

/// An initial condition of [`INITIAL`] by its place.
pub type InitialId = FieldId<Initial>;

/// The handles of [`INITIAL`]: the momenta, the mass's place and velocity along
/// the blade, and the pose.
pub const P1: InitialId = FieldId::named(INITIAL, "p1");
pub const P2: InitialId = FieldId::named(INITIAL, "p2");
pub const R0: InitialId = FieldId::named(INITIAL, "r");
pub const R_DOT0: InitialId = FieldId::named(INITIAL, "r_dot");
pub const X0: InitialId = FieldId::named(INITIAL, "x");
pub const Y0: InitialId = FieldId::named(INITIAL, "y");
pub const THETA0: InitialId = FieldId::named(INITIAL, "theta");

/// The range of every slider that places the mass (r0, the live r and its target):
/// wide enough for every preset, fig-4.4.3's spin point at r = −3√2 included.
pub const R_SLIDER: Range = Range::new(-6.0, 6.0);

/// The actuator's response rate (see [`Field`]).
pub const WN: Field<Driven> = {
    let f = field!(
        Driven,
        Drive,
        wn,
        Allowed::Within(WN_RANGE),
        Some(Range::new(0.1, 50.0)),
        "1/time",
        "Actuator response rate: r'' = wn² (r_target − r) − 2 wn r'"
    );
    Field { meta: Meta { log: true, ..f.meta }, ..f }
};

/// The tables of [`PARAMS`](crate::sim::model::params::PARAMS), [`INITIAL`] and [`WN`] as one
/// Markdown table: what `sleigh params` prints and docs/CLI.md shows.
pub fn fields_markdown() -> String {
    let mut out = String::from("| field | allowed | slider | unit | meaning |\n| --- | --- | --- | --- | --- |\n");
    let mut row = |path: String, allowed: Allowed, slider: Option<Range>, unit: &str, doc: &str| {
        let short = |v: f64| format!("{v:.3}").trim_end_matches('0').trim_end_matches('.').to_string();
        let slider = slider.map_or("—".to_string(), |Range { lo, hi }| format!("{} … {}", short(lo), short(hi)));
        out.push_str(&format!("| `{path}` | {} | {slider} | {unit} | {doc} |\n", allowed.range()));
    };
    for f in crate::sim::model::params::PARAMS {
        row(format!("params.{}", f.name), f.allowed, f.slider, f.unit, f.doc);
    }
    for f in INITIAL {
        row(format!("initial.{}", f.name), f.allowed, f.slider, f.unit, f.doc);
    }
    row(format!("mode.driven.{}", WN.name), WN.allowed, WN.slider, WN.unit, WN.doc);
    for f in extra::EXTRA {
        row(f.name.to_string(), f.allowed, f.slider, f.unit, f.doc);
    }
    for prefix in ["mode.driven.gait", "rotor_drive.torque", "rotor_drive.rate"] {
        for f in extra::GAIT {
            row(format!("{prefix}.{}", f.name), f.allowed, f.slider, f.unit, f.doc);
        }
    }
    out
}

/// A parse failure or a validation failure, both naming the field.
pub type ScenarioError = FieldError;

impl Scenario {
    /// Parses and validates JSON text. Errors name the field by its path.
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let scenario: Scenario = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let field = if matches!(path.as_str(), "." | "?" | "") { "scenario".to_string() } else { path };
            FieldError::new(field, e.into_inner().to_string())
        })?;
        de.end().map_err(|e| FieldError::new("scenario", e.to_string()))?;
        scenario.validate()?;
        Ok(scenario)
    }

    pub fn to_json_pretty(&self) -> String {
        // Serializing plain numbers and strings cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every field against its allowed range.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.params.validate("params")?;
        INITIAL.iter().try_for_each(|f| f.validate(&self.initial, "initial"))?;
        if !(self.t_start.is_finite() && (-TIME_LIMIT..=0.0).contains(&self.t_start)) {
            return Err(FieldError::new("t_start", format!("must be in [-{TIME_LIMIT:e}, 0], got {}", self.t_start)));
        }
        if !(self.t_end.is_finite() && (0.0..=TIME_LIMIT).contains(&self.t_end)) {
            return Err(FieldError::new("t_end", format!("must be in [0, {TIME_LIMIT:e}], got {}", self.t_end)));
        }
        if let Mode::Driven(d) = &self.mode {
            self.validate_driven(d)?;
        }
        extra::validate(self)?;
        self.validate_samples()
    }

    /// The sample times in increasing order (call after [`Scenario::validate`]).
    pub fn sample_times(&self) -> Vec<f64> {
        let mut v = match &self.samples {
            None => grid(self.t_start, self.t_end, DEFAULT_SAMPLE_EVERY, true),
            Some(Samples::Times(v)) => v.clone(),
            Some(Samples::Grid(g)) => grid(g.from, g.to, g.every, false),
        };
        v.sort_by(f64::total_cmp);
        v
    }
}

fn grid_len(from: f64, to: f64, every: f64) -> usize {
    let n = ((to - from) / every).floor();
    if n.is_finite() && n < MAX_SAMPLES as f64 { n as usize + 1 } else { usize::MAX }
}

/// `from, from + every, ...` up to `to`. The default grid is aligned on multiples of
/// `every` (so t = 0 is a sample) and includes both ends.
fn grid(from: f64, to: f64, every: f64, aligned: bool) -> Vec<f64> {
    let mut v = Vec::new();
    if aligned {
        let (k0, k1) = ((from / every).ceil() as i64, (to / every).floor() as i64);
        if from < k0 as f64 * every {
            v.push(from);
        }
        v.extend((k0..=k1).map(|k| k as f64 * every));
        if to > k1 as f64 * every {
            v.push(to);
        }
    } else {
        let n = grid_len(from, to, every);
        v.extend((0..n).map(|k| from + k as f64 * every));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"{ "params":  {"M": 2, "A": 2, "B": 1, "a": 0.2, "b": 0, "alpha": 0, "m": 1, "k": 1, "eps": 1},
      "initial": {"p1": 1, "p2": 1, "r": 1, "r_dot": 0, "x": 0, "y": 0, "theta": 0},
      "mode": "free",
      "t_start": -200, "t_end": 200,
      "samples": [-200, -199.5, 0, 0.5] }"#;

    fn field_of(text: &str) -> String {
        Scenario::from_json(text).unwrap_err().field
    }

    #[test]
    fn the_issue_example_parses_and_round_trips() {
        let s = Scenario::from_json(EXAMPLE).unwrap();
        assert_eq!(s.params, Params::default());
        assert_eq!(s.sample_times(), vec![-200.0, -199.5, 0.0, 0.5]);
        assert_eq!(Scenario::from_json(&s.to_json_pretty()).unwrap(), s);
        let driven = EXAMPLE.replace(r#""free""#, r#"{"driven": {"wn": 5, "schedule": [[0, 1], [10, 0.4]]}}"#);
        let d = Scenario::from_json(&driven).unwrap();
        assert!(matches!(d.mode, Mode::Driven(Driven { wn: 5.0, .. })));
    }

    #[test]
    fn errors_name_the_field() {
        assert_eq!(field_of(&EXAMPLE.replace(r#""A": 2"#, r#""A": -2"#)), "params.A");
        assert_eq!(field_of(&EXAMPLE.replace(r#""A": 2"#, r#""A": "two""#)), "params.A");
        assert_eq!(field_of(&EXAMPLE.replace(r#""eps": 1"#, r#""epsilon": 1"#)), "params.epsilon");
        assert_eq!(field_of(&EXAMPLE.replace(r#""p1": 1, "#, "")), "initial");
        assert_eq!(field_of(&EXAMPLE.replace(r#""free""#, r#""fre""#)), "mode");
        assert_eq!(field_of(&EXAMPLE.replace("0.5]", "300]")), "samples[3]");
        assert_eq!(field_of(&EXAMPLE.replace("-200, \"t_end\"", "20, \"t_end\"")), "t_start");
        assert_eq!(field_of("{"), "scenario");
        let e = Scenario::from_json(&EXAMPLE.replace(r#""m": 1"#, r#""m": -1"#)).unwrap_err();
        assert_eq!(e.to_string(), "params.m: must be in [0, 1e6], got -1");
    }

    #[test]
    fn driven_rules_for_negative_time() {
        let base = EXAMPLE.replace(r#""free""#, r#"{"driven": {"wn": 5, "schedule": SCHED}}"#);
        let with = |s: &str| base.replace("SCHED", s);
        assert!(Scenario::from_json(&with("[[0, 2]]")).is_ok(), "fig 4.2.5: r = 1 before 0, 2 after");
        assert!(Scenario::from_json(&with("[[-10, 1], [0, 2]]")).is_ok());
        assert_eq!(field_of(&with("[[-10, 3], [0, 2]]")), "mode.driven.schedule[0][1]");
        assert_eq!(field_of(&with("[]")), "mode.driven.schedule");
        assert_eq!(field_of(&with("[[0, 1], [0, 2]]")), "mode.driven.schedule[1][0]");
        assert_eq!(field_of(&with("[[0, 1]]").replace(r#""wn": 5"#, r#""wn": 0"#)), "mode.driven.wn");
        assert_eq!(field_of(&with("[[0, 1]]").replace(r#""r_dot": 0"#, r#""r_dot": 0.5"#)), "initial.r_dot");
    }

    #[test]
    fn default_and_grid_samples() {
        let s = Scenario::from_json(&EXAMPLE.replace(r#","samples": [-200, -199.5, 0, 0.5]"#, "").replace(
            r#"
      "samples": [-200, -199.5, 0, 0.5]"#,
            r#" "samples": {"from": -1, "to": 1, "every": 0.25}"#,
        ))
        .unwrap();
        assert_eq!(s.sample_times().len(), 9);
        assert_eq!(grid(-1.2, 1.1, 0.5, true), vec![-1.2, -1.0, -0.5, 0.0, 0.5, 1.0, 1.1]);
    }
}
