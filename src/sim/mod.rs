//! The simulation core: MODEL.md's physics, its integrator and the scenario contract.
//! No egui or wgpu here: the app and the `sleigh` command line share this module.
//!
//! The data path reads one way: [`Params`] → [`Inertia`] → [`Model::rhs`] →
//! [`Dop853`] stepper → [`Simulation`] (drives, schedule switches, samples) →
//! [`run()`] for whole runs.

pub mod clock;
pub mod explore;
pub mod integrate;
pub mod link;
pub mod math;
pub mod model;
pub mod motion;
pub mod range;
pub mod scenario;
pub mod steer;

pub use integrate::dop853::{Dop853, StepError, Tolerance};
pub use model::actuator::Schedule;
pub use model::dynamics::{Drive, Model, Observables};
pub use model::params::{Inertia, Params};
pub use motion::simulation::Simulation;
pub use motion::trajectory::{PathPoint, RunError, Sample, Trajectory, run};
pub use scenario::{Initial, Mode, Scenario};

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

/// The data behind a lock, even if a holder panicked: it holds what that holder
/// last wrote, which every user here (trails, the table of bodies, a screenshot
/// slot) can go on with.
pub fn locked<T>(m: &std::sync::Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
