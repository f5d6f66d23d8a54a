//! Whole runs: a scenario integrated forward and backward from t = 0 and reported
//! at its sample times, through the same [`Simulation`] the app steps every frame.

use crate::sim::FieldError;
use crate::sim::integrate::dop853::{Stats, Tolerance};
use crate::sim::model::dynamics::Observables;
use crate::sim::motion::csv::Columns;
use crate::sim::motion::simulation::{AdvanceError, Direction, Simulation};
use crate::sim::scenario::{Mode, Scenario};

/// The state at one sample time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub obs: Observables,
    /// The actuator's target (driven mode): for t < 0 the held position r(0).
    pub r_target: Option<f64>,
}

impl Sample {
    /// A sample of `s`'s run: in driven mode the actuator's target `r_target`,
    /// or the held r(0) where there is none (t < 0).
    pub fn of(s: &Scenario, t: f64, obs: Observables, r_target: Option<f64>) -> Self {
        let driven = matches!(s.mode, Mode::Driven(_));
        Sample { t, obs, r_target: driven.then(|| r_target.unwrap_or(s.initial.r)) }
    }
}

/// A run's samples in increasing time, with the stepper's counters (both halves).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub samples: Vec<Sample>,
    /// The CSV's optional columns (the mass driven, a rotor, work, dissipation).
    pub columns: Columns,
    pub stats: Stats,
}

/// Most steps one half (forward or backward) of a whole run may take: about ten
/// seconds of work, far beyond any preset (fig-3.4.14 over [0, 2000] takes ~6,000).
pub const MAX_STEPS: u64 = 20_000_000;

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

/// How a whole run is integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    pub tol: Tolerance,
    pub sampling: Sampling,
    /// Most steps per half of the run (see [`MAX_STEPS`]).
    pub max_steps: u64,
}

impl RunOptions {
    pub fn new(tol: Tolerance) -> Self {
        Self { tol, sampling: Sampling::default(), max_steps: MAX_STEPS }
    }
}

/// Validates and integrates a scenario at the given tolerance.
pub fn run(scenario: &Scenario, tol: Tolerance) -> Result<Trajectory, RunError> {
    run_with(scenario, &RunOptions::new(tol))
}

pub fn run_with(scenario: &Scenario, opts: &RunOptions) -> Result<Trajectory, RunError> {
    let RunOptions { tol, sampling, max_steps } = *opts;
    scenario.validate()?;
    tol.validate()?;
    let times = scenario.sample_times();
    let split = times.partition_point(|&t| t < 0.0);
    let mut samples = Vec::with_capacity(times.len());
    let mut stats = Stats::default();
    let halves = [
        (Direction::Backward, scenario.t_start, &times[..split]),
        (Direction::Forward, scenario.t_end, &times[split..]),
    ];
    for (direction, horizon, ts) in halves {
        let mut sim = Simulation::of(scenario, direction, horizon, tol);
        sim.set_max_steps(max_steps);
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
            half.push(Sample::of(scenario, t, sim.observe(), sim.r_target()));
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
    Ok(Trajectory { samples, columns: Columns::of(scenario), stats })
}

/// Integrates a scenario forward from t = 0 to `t_end` with no samples in between:
/// the benchmark's workload, run the same way natively, on wasm32 and (in Python)
/// under SciPy. Returns the final state and the stepper's counters.
pub fn integrate_forward(
    s: &Scenario,
    t_end: f64,
    tol: Tolerance,
) -> Result<(crate::sim::model::dynamics::Vector, Stats), AdvanceError> {
    let mut sim = Simulation::of(s, Direction::Forward, t_end, tol);
    let y = *sim.advance_to(t_end)?;
    Ok((y, sim.stats()))
}

/// A point of the contact point's path and when it was there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    pub p: glam::DVec2,
    pub t: f64,
}

/// The contact point's path backward from t = 0 to `scenario.t_start` (the past
/// the dissertation's figures draw), `points` evenly spaced times, from 0 down.
/// Driven runs hold the mass at r(0) for t < 0, as whole runs do.
pub fn past_path(scenario: &Scenario, tol: Tolerance, points: usize) -> Result<Vec<PathPoint>, RunError> {
    scenario.validate()?;
    tol.validate()?;
    let t_start = scenario.t_start;
    if t_start >= 0.0 || points < 2 {
        return Ok(Vec::new());
    }
    let mut sim = Simulation::of(scenario, Direction::Backward, t_start, tol);
    sim.set_max_steps(MAX_STEPS / 100);
    let mut path = Vec::with_capacity(points);
    for k in 0..points {
        let t = t_start * k as f64 / (points - 1) as f64;
        sim.advance_to(t)?;
        path.push(PathPoint { p: sim.observe().position(), t });
    }
    Ok(path)
}
