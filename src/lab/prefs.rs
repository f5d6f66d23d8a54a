//! The lab's stored part: the scenario and how it runs (the app stores it beside
//! the view's, flat, in one JSON object).

use serde::{Deserialize, Serialize};

use crate::sim::{scenario::presets, steer};

/// The lab's part: the scenario and how it runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LabPrefs {
    pub scenario: Option<crate::sim::Scenario>,
    pub preset: Option<String>,
    pub speed: f64,
    pub rtol: f64,
    /// Click-to-go bounds and rate, capture radius.
    pub steer_limits: steer::Limits,
    pub capture: f64,
    /// Best "steer by hand" challenge times.
    pub best_times: Vec<f64>,
}

impl Default for LabPrefs {
    fn default() -> Self {
        Self {
            scenario: None,
            preset: Some(presets::DEFAULT_PRESET.to_string()),
            speed: 1.0,
            rtol: 1e-10,
            steer_limits: steer::Limits::default(),
            capture: steer::Config::default().capture,
            best_times: Vec::new(),
        }
    }
}
