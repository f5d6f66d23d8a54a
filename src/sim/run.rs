//! Whole runs: a scenario integrated forward and backward from t = 0 and reported
//! at its sample times, through the same [`Simulation`] the app steps every frame.

use super::FieldError;
use super::dop853::{Stats, Tolerance};
use super::dynamics::Observables;
use super::scenario::{Mode, Scenario};
use super::simulation::{AdvanceError, Direction, Simulation};

/// The state at one sample time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub obs: Observables,
    /// The actuator's target (driven mode): for t < 0 the held position r(0).
    pub r_target: Option<f64>,
}

/// A run's samples in increasing time, with the stepper's counters (both halves).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub samples: Vec<Sample>,
    pub driven: bool,
    pub stats: Stats,
}

/// Why a run produced no trajectory.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Invalid(#[from] FieldError),
    #[error(transparent)]
    Advance(#[from] AdvanceError),
}

/// How samples are taken from the stepper.
///
/// Measured (tests `dense_interpolation_error_on_the_sleigh` and
/// `dense_output_error_is_below_the_tolerance`): DOP853's 7th-order interpolant
/// errs by up to ~8 times the step's error scale on the sleigh, while the step ends
/// stay below it; so whole runs stop at every sample, which cost ~10% more
/// evaluations than interpolating on fig-3.4.14's run. The app interpolates, for the
/// picture only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Sampling {
    /// Cut a step at every sample time: each sample is as accurate as a step end.
    #[default]
    StopAtSamples,
    /// Interpolate with the dense output: fewer, longer steps.
    Dense,
}

/// Validates and integrates a scenario at the given tolerance.
pub fn run(scenario: &Scenario, tol: Tolerance) -> Result<Trajectory, RunError> {
    run_with(scenario, tol, Sampling::default())
}

pub fn run_with(scenario: &Scenario, tol: Tolerance, sampling: Sampling) -> Result<Trajectory, RunError> {
    scenario.validate()?;
    tol.validate()?;
    let times = scenario.sample_times();
    let split = times.partition_point(|&t| t < 0.0);
    let driven = matches!(scenario.mode, Mode::Driven(_));
    let mut samples = Vec::with_capacity(times.len());
    let mut stats = Stats::default();
    let halves = [
        (Direction::Backward, scenario.t_start, &times[..split]),
        (Direction::Forward, scenario.t_end, &times[split..]),
    ];
    for (direction, horizon, ts) in halves {
        let mut sim = Simulation::new(scenario.params, &scenario.initial, &scenario.mode, direction, horizon, tol);
        let mut half = Vec::with_capacity(ts.len());
        // Backward samples are taken from 0 down, then put in increasing order.
        let order: Box<dyn Iterator<Item = &f64>> = match direction {
            Direction::Backward => Box::new(ts.iter().rev()),
            Direction::Forward => Box::new(ts.iter()),
        };
        for &t in order {
            match sampling {
                Sampling::Dense => sim.advance_to(t)?,
                Sampling::StopAtSamples => sim.advance_to_exactly(t)?,
            };
            let r_target = driven.then(|| sim.r_target().unwrap_or(scenario.initial.r));
            half.push(Sample { t, obs: sim.observe(), r_target });
        }
        if direction == Direction::Backward {
            half.reverse();
        }
        samples.extend(half);
        let s = sim.stats();
        stats.evaluations += s.evaluations;
        stats.accepted += s.accepted;
        stats.rejected += s.rejected;
    }
    Ok(Trajectory { samples, driven, stats })
}
