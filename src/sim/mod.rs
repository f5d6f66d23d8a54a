//! The simulation core: MODEL.md's physics, its integrator and the scenario contract.
//! No egui or wgpu here: the app and the `sleigh` command line share this module.
//!
//! The data path reads one way: [`Params`] → [`Inertia`] → [`Model::rhs`] →
//! [`Dop853`] stepper → [`Simulation`] (drives, schedule switches, samples) →
//! [`run()`] for whole runs.

pub mod actuator;
pub mod csv;
pub mod dop853;
mod dop853_tableau;
pub mod dynamics;
pub mod ensemble;
pub mod explanations;
pub mod held;
pub mod link;
pub mod map;
pub mod orbit;
pub mod panel;
pub mod params;
pub mod presets;
pub mod run;
pub mod scenario;
pub mod section;
pub mod shape;
pub mod simulation;
pub mod steer;
pub mod sweep;
pub mod texts;
pub mod views;
pub mod whatif;

pub use actuator::Schedule;
pub use dop853::{Dop853, StepError, Tolerance};
pub use dynamics::{Drive, Model, Observables};
pub use params::{Inertia, Params};
pub use run::{PathPoint, RunError, Sample, Trajectory, run};
pub use scenario::{Initial, Mode, Scenario};
pub use simulation::Simulation;

/// A bad value in a scenario, a link or a control: which field (by its path, as in
/// `params.A` or `mode.driven.schedule[1][0]`) and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: field.into(), message: message.into() }
    }
}
