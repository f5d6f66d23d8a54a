//! Presets: one scenario for every figure of the dissertation's list of figures
//! (sections 3.4, 4.2 and 4.4) whose caption gives the parameters, named by figure
//! number. The caption (with the minus signs and fractions the extracted text lost
//! put back) is the description; what it leaves out is taken as MODEL.md says, and
//! the description says so.
//!
//! The data is `assets/presets.json`, each scenario in the scenario file's form, so
//! it can be read and edited beside the captions; it is compiled in.

use std::sync::OnceLock;

use serde::Deserialize;

use crate::sim::scenario::Scenario;
use crate::sim::scenario::whatif::Change;

/// A named scenario with its figure's caption.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    pub name: String,
    /// The caption, then what was taken from MODEL.md or another figure.
    pub description: String,
    pub scenario: Scenario,
    /// A second future the figure draws beside the first, opened as a "what if"
    /// twin (the scenario file holds the first only).
    #[serde(default)]
    pub twin: Option<Change>,
}

/// The actuator response rate used for the chapter-4 presets: the dissertation
/// moves the mass instantly, the actuator needs a finite rate.
pub const PRESET_WN: f64 = 5.0;

/// The preset the app opens with: a sleigh that visibly moves within a second.
pub const DEFAULT_PRESET: &str = "fig-3.4.15";

/// Fedonyuk and Tallapragada's rotor sleigh (MODEL.md's published limit
/// cycle): what `sleigh cycle` runs unless told.
pub const ROTOR_PRESET: &str = "rotor-sleigh";

const FILE: &str = include_str!("../../../assets/presets.json");

/// Every preset, in figure order (parsed once: the app looks them up every frame).
/// The file is compiled in and the tests below parse it, so a failure here is a
/// build bug, never a user's input.
pub fn all() -> &'static [Preset] {
    static ALL: OnceLock<Vec<Preset>> = OnceLock::new();
    ALL.get_or_init(|| {
        serde_json::from_str(FILE).unwrap_or_else(|e| panic!("assets/presets.json (compiled in) does not parse: {e}"))
    })
}

/// The preset of that name (`fig-3.4.7`), if any.
pub fn find(name: &str) -> Option<Preset> {
    all().iter().find(|p| p.name == name).cloned()
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_4, SQRT_2};

    use super::*;
    use crate::sim::scenario::Mode;

    #[test]
    fn the_file_parses_into_34_valid_presets_with_unique_names() {
        let parsed: Vec<Preset> = serde_json::from_str(FILE).expect("assets/presets.json parses");
        assert_eq!(parsed.len(), 35, "29 figures and six swimmers");
        let names: std::collections::HashSet<&str> = parsed.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names.len(), parsed.len(), "preset names are unique");
        for p in &parsed {
            p.scenario.validate().unwrap_or_else(|e| panic!("{}: {e}", p.name));
        }
    }

    #[test]
    fn every_preset_is_named_by_figure() {
        for p in all().iter().filter(|p| !p.name.starts_with("fig-")) {
            assert!(p.description.contains("Not a figure of the dissertation"), "{}", p.name);
        }
        for p in all().iter().filter(|p| p.name.starts_with("fig-")) {
            assert!(p.description.starts_with(&format!("Fig {}: ", &p.name[4..])), "{}", p.name);
            assert!(p.description.contains("Not in the caption"));
            assert_eq!(find(&p.name).as_ref(), Some(p));
        }
        assert!(find(DEFAULT_PRESET).is_some());
    }

    /// The file's numbers read back to the bit (serde_json's `float_roundtrip`),
    /// and the chapter-4 actuator is [`PRESET_WN`].
    #[test]
    fn numbers_read_back_exactly() {
        assert_eq!(find("fig-3.4.18").unwrap().scenario.params.alpha, FRAC_PI_4);
        assert_eq!(find("fig-3.4.5").unwrap().scenario.params.a, 0.1);
        let Mode::Driven(d) = find("fig-4.4.3").unwrap().scenario.mode else { panic!("fig 4.4.3 is driven") };
        assert_eq!(d.schedule.0, [[0.0, -3.0 * SQRT_2]]);
        for p in all() {
            assert_eq!(Scenario::from_json(&p.scenario.to_json_pretty()).as_ref(), Ok(&p.scenario), "{}", p.name);
            if let Mode::Driven(d) = &p.scenario.mode
                && p.name.starts_with("fig-")
            {
                assert_eq!(d.wn, PRESET_WN, "{}", p.name);
            }
        }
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
            assert_eq!(d.schedule.0, [[0.0, 1.0]], "{name}: the first future keeps r = 1");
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
                values.extend(d.schedule.0.iter().map(|e| e.level));
            }
            for v in values {
                assert!(r0.contains(v) && R_SLIDER.contains(v), "{}: r = {v}", p.name);
            }
        }
    }
}
