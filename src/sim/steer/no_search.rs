//! The bare wasm32 core's stand-in for the plan search (`search.rs`): argmin
//! would link the page's JavaScript bindings, which the Node benchmark does not
//! have, so re-plans there end with the candidates.

use super::{Controller, Prediction};
use crate::sim::simulation::Simulation;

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
