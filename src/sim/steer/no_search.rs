//! The bare wasm32 core's stand-in for the plan search (`search.rs`): argmin
//! would link the page's JavaScript bindings, which the Node benchmark does not
//! have, so re-plans there end with the candidates.

use super::{Controller, Prediction};
use crate::sim::motion::simulation::Simulation;

#[derive(Clone, Debug)]
pub(super) struct PlanSearch;

impl PlanSearch {
    pub(super) fn predictions(&self) -> usize {
        0
    }

    pub(super) fn run(
        &mut self,
        _: &Controller,
        _: &Simulation,
        _: &mut Option<Prediction>,
        _: &mut dyn FnMut() -> bool,
    ) -> bool {
        true
    }
}

impl Controller {
    pub(super) fn plan_search(&self, _: &Simulation, _: &Prediction) -> Option<PlanSearch> {
        None
    }
}

/// Without the search the pump plays its swing.
pub(super) const STROKE_WINDOW: f64 = f64::INFINITY;
pub(super) const STROKE_WINDOW_MIN: f64 = 0.0;

#[derive(Clone, Debug)]
pub(super) struct StrokeSearch;

pub(super) struct Strokes {
    pub(super) commands: Vec<[f64; 2]>,
    pub(super) points: Vec<glam::DVec2>,
    pub(super) r_end: f64,
    pub(super) arrival: f64,
}

impl StrokeSearch {
    pub(super) fn span(&self) -> (f64, f64) {
        (f64::INFINITY, f64::INFINITY)
    }

    pub(super) fn run(&mut self, _: &Controller, _: &mut dyn FnMut() -> bool) -> bool {
        true
    }

    pub(super) fn better(&self, _: &Controller) -> Option<Strokes> {
        None
    }
}

impl Controller {
    pub(super) fn stroke_search(&self, _: &Simulation, _: f64, _: f64) -> Option<StrokeSearch> {
        None
    }
}
