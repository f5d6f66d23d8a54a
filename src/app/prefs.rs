//! What persists between visits (eframe storage): one struct, serialized whole,
//! every field defaulted when missing and [`Prefs::sanitized`] once when read, so
//! stored settings from an older version or damaged ones never break the app.

use crate::sim::model::limits::Range;
use serde::{Deserialize, Serialize};

use super::scene::{Camera, ZOOM_RANGE};
use crate::lab::prefs::LabPrefs;
use crate::sim::link::SPEED_RANGE;
use crate::sim::scenario::whatif::Change;
use crate::sim::{Tolerance, scenario::presets, steer};

/// The key under which eframe stores [`Prefs`].
pub const KEY: &str = "chaplygin-sleigh";

/// Range of the trail's fade time, simulated seconds.
pub const TRAIL_FADE_RANGE: Range = Range::new(1.0, 5000.0);

/// The stored preferences: the lab's and the view's, written flat (one JSON object).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Prefs {
    #[serde(flatten)]
    pub lab: LabPrefs,
    #[serde(flatten)]
    pub view: ViewPrefs,
}

/// The view's part, used live by the app.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewPrefs {
    pub camera: Camera,
    pub show_plots: bool,
    /// Simulated seconds over which the trail fades.
    pub trail_fade: f64,
    /// The preset's teaching note is shown over the scene.
    pub show_figure_note: bool,
    /// The "what if" change last chosen.
    pub twin_change: Change,
}

impl Default for ViewPrefs {
    fn default() -> Self {
        Self {
            camera: Camera::default(),
            show_plots: true,
            trail_fade: 200.0,
            show_figure_note: true,
            twin_change: Change::FluidOff,
        }
    }
}

impl Prefs {
    /// Every value in its range: out-of-range ones clamped, non-finite or invalid
    /// ones replaced by their defaults.
    pub fn sanitized(self) -> Self {
        let (lab0, view0) = (LabPrefs::default(), ViewPrefs::default());
        let within = |v: f64, range: Range, default: f64| if v.is_finite() { range.clamp(v) } else { default };
        let Prefs { mut lab, mut view } = self;
        lab.speed = within(lab.speed, SPEED_RANGE, lab0.speed);
        if Tolerance::new(lab.rtol, lab.rtol * 1e-2).validate().is_err() {
            lab.rtol = lab0.rtol;
        }
        let steer = steer::Config { limits: lab.steer_limits, capture: lab.capture, ..steer::Config::default() };
        if steer.validate().is_err() {
            (lab.steer_limits, lab.capture) = (lab0.steer_limits, lab0.capture);
        }
        lab.best_times.retain(|t| t.is_finite() && *t >= 0.0);
        if lab.scenario.as_ref().is_some_and(|s| s.validate().is_err()) {
            lab.scenario = None;
        }
        if lab.preset.as_deref().is_some_and(|p| presets::find(p).is_none()) {
            lab.preset = if lab.scenario.is_some() { None } else { lab0.preset };
        }
        view.camera.zoom = within(view.camera.zoom, ZOOM_RANGE, view0.camera.zoom);
        if !view.camera.center.is_finite() {
            view.camera.center = view0.camera.center;
        }
        view.trail_fade = within(view.trail_fade, TRAIL_FADE_RANGE, view0.trail_fade);
        if crate::sim::scenario::whatif::Change::params(view.twin_change, crate::sim::Params::default())
            .validate("")
            .is_err()
            || !view.twin_change.mass_offset().is_finite()
        {
            view.twin_change = view0.twin_change;
        }
        Prefs { lab, view }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damaged_values_fall_back_field_by_field() {
        let mut p = Prefs::default();
        p.lab.speed = f64::NAN;
        p.lab.rtol = -1.0;
        p.lab.preset = Some("no-such-figure".into());
        p.lab.best_times = vec![3.0, f64::NAN, -1.0];
        p.view.trail_fade = -3.0;
        p.view.camera.zoom = f64::INFINITY;
        let s = p.sanitized();
        assert_eq!(s.lab.speed, 1.0);
        assert_eq!(s.lab.rtol, 1e-10);
        assert_eq!(s.lab.preset.as_deref(), Some(presets::DEFAULT_PRESET));
        assert_eq!(s.lab.best_times, vec![3.0]);
        assert_eq!(s.view.trail_fade, 1.0);
        assert_eq!(s.view.camera.zoom, ViewPrefs::default().camera.zoom);
    }

    #[test]
    fn stored_json_round_trips_flat_and_fills_what_is_missing() {
        let p = Prefs::default();
        let json = serde_json::to_value(&p).unwrap();
        assert!(json.get("speed").is_some() && json.get("camera").is_some(), "one flat object: {json}");
        assert_eq!(serde_json::from_value::<Prefs>(json).unwrap(), p);
        let partial: Prefs = serde_json::from_str(r#"{"speed": 4, "show_plots": false}"#).unwrap();
        assert_eq!((partial.lab.speed, partial.view.show_plots, partial.view.trail_fade), (4.0, false, 200.0));
    }
}
