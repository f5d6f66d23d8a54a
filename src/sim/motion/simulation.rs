//! One running sleigh: the model, how its mass moves, and the stepper that advances
//! it. The command line's whole runs and the app's frames both go through
//! [`Simulation::advance_to`], so they integrate identically.
//!
//! The stepper is allowed to run ahead of the time asked for, up to one step; the
//! state at that time comes from the dense output. Steps are cut only where the
//! right-hand side changes (a switch of the actuator target), so the step size
//! survives from frame to frame and sample to sample.

use crate::sim::integrate::dop853::{Stats, StepError, Tolerance};
use crate::sim::model::actuator::{Segment, TargetPath};
use crate::sim::model::additions::Gait;
use crate::sim::model::dynamics::{Drive, Model, Motion, Observables, Vector};
use crate::sim::model::params::Params;
use crate::sim::motion::stepper::Stepper;
use crate::sim::scenario::{Initial, Mode, Scenario};

mod lever;
pub use lever::Lever;

/// Which way time runs for this simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Forward,
    Backward,
}

impl Direction {
    fn sign(self) -> f64 {
        match self {
            Direction::Forward => 1.0,
            Direction::Backward => -1.0,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Simulation {
    model: Model,
    drive: Drive,
    /// The actuator's target ahead (driven mode, forward only): the scenario's
    /// schedule, or a plan the controller set. None: the target stays put.
    path: Option<TargetPath>,
    /// The piece of `path` the stepper is on; the right-hand side reads the target
    /// from it, so a ramping target is exact within each step.
    segment: Option<Segment>,
    /// The mass's gait (driven mode, forward only), in place of a path: the
    /// target moves smoothly, so no step is ever cut for it.
    gait: Option<Gait>,
    /// A knot the stepper has reached but not yet applied: the step before it
    /// stays valid for dense output until the stepper must go past it.
    pending_knot: Option<f64>,
    stepper: Stepper,
    direction: Direction,
    /// Free mode (the spring moves the mass whenever m > 0).
    free: bool,
    /// Farthest time the stepper may reach (t_end or t_start; infinite for the app).
    horizon: f64,
    /// Most steps (accepted and rejected) this simulation may take in all.
    max_steps: u64,
    /// The time last asked for and the state there.
    t_now: f64,
    y_now: Vector,
}

/// Why [`Simulation::advance_to`] could not deliver a state.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AdvanceError {
    #[error(transparent)]
    Step(#[from] StepError),
    #[error("time {t} lies behind the simulation's current time {now}")]
    Behind { t: f64, now: f64 },
    #[error("time {t} lies beyond the simulation's horizon {horizon}")]
    BeyondHorizon { t: f64, horizon: f64 },
    #[error(
        "integration stopped at t = {t} after {steps} steps, the most allowed: the motion is too stiff \
         (a stiff spring on a light mass, params.k / params.m, or a fast actuator, mode.driven.wn)"
    )]
    TooManySteps { t: f64, steps: u64 },
}

/// What [`Simulation::advance_to_observed`] calls after each step: the step's
/// start and end, and the observables anywhere within it.
pub type StepObserver<'a> = dyn FnMut(f64, f64, &mut dyn FnMut(f64) -> Observables) + 'a;

/// The actuator's target at `t` from the level a path gives there and the
/// gait: the gait's swing about the path's level (a swimmer steered by its
/// mean), the gait alone, or the path alone; None for neither.
fn target_at(level: Option<f64>, gait: &Option<Gait>, t: f64) -> Option<f64> {
    match (level, gait) {
        (Some(l), Some(g)) => Some(l + g.wave(t)),
        (None, Some(g)) => Some(g.at(t)),
        (l, None) => l,
    }
}

impl Simulation {
    /// A scenario's sleigh from t = 0 forward, open-ended: the app's running
    /// sleigh, an ensemble's member, a steering run.
    pub fn forward(s: &Scenario, tol: Tolerance) -> Self {
        Self::of(s, Direction::Forward, f64::INFINITY, tol)
    }

    /// A scenario's sleigh from t = 0, running `direction` up to `horizon`, its
    /// rotor driven as the scenario says.
    pub fn of(s: &Scenario, direction: Direction, horizon: f64, tol: Tolerance) -> Self {
        Self::build(Model::with_rotor(s.params, s.rotor_drive), &s.initial, &s.mode, direction, horizon, tol)
    }

    /// A simulation from t = 0 with the scenario's initial conditions, running
    /// `direction`, up to `horizon` (use an infinite one for open-ended runs).
    ///
    /// Free mode: the spring moves the mass (held when m = 0). Driven mode: the
    /// actuator follows the schedule forward; backward the mass is held at r(0),
    /// since a damped actuator run backward in time would be unstable.
    /// The rotor, if any, is free (see [`Simulation::of`]).
    pub fn new(
        params: Params,
        initial: &Initial,
        mode: &Mode,
        direction: Direction,
        horizon: f64,
        tol: Tolerance,
    ) -> Self {
        Self::build(Model::new(params), initial, mode, direction, horizon, tol)
    }

    fn build(model: Model, initial: &Initial, mode: &Mode, direction: Direction, horizon: f64, tol: Tolerance) -> Self {
        let (drive, path, gait) = match (mode, direction) {
            (Mode::Free, _) if model.params.m > 0.0 => (Drive::Spring, None, None),
            (Mode::Free, _) | (Mode::Driven(_), Direction::Backward) => (Drive::Held, None, None),
            (Mode::Driven(d), Direction::Forward) => match d.gait {
                Some(g) => (Drive::Actuated { wn: d.wn, r_target: g.at(0.0) }, None, Some(g)),
                None => (
                    Drive::Actuated { wn: d.wn, r_target: d.schedule.target_at(0.0) },
                    Some(TargetPath::from_schedule(&d.schedule)),
                    None,
                ),
            },
        };
        let segment = path.as_ref().map(|p| p.segment_at(0.0));
        let y = model.state_from_momenta(
            0.0,
            &drive,
            (initial.x, initial.y, initial.theta),
            (initial.r, initial.r_dot),
            (initial.p1, initial.p2),
            (initial.psi, initial.psi_dot),
        );
        Self {
            model,
            drive,
            path,
            segment,
            gait,
            pending_knot: None,
            stepper: Stepper::new(model.ideal(), 0.0, y, tol),
            direction,
            free: matches!(mode, Mode::Free),
            horizon,
            max_steps: u64::MAX,
            t_now: 0.0,
            y_now: y,
        }
    }

    /// Caps the steps this simulation may take in all (whole runs use
    /// [`crate::sim::motion::trajectory::MAX_STEPS`]; the app budgets time per frame instead).
    pub fn set_max_steps(&mut self, max_steps: u64) {
        self.max_steps = max_steps;
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    pub fn t(&self) -> f64 {
        self.t_now
    }

    pub fn state(&self) -> &Vector {
        &self.y_now
    }

    pub fn stats(&self) -> Stats {
        self.stepper.stats()
    }

    pub fn observe(&self) -> Observables {
        self.model.observe(self.t_now, &self.y_now, &self.drive)
    }

    /// The mass's gait, if it follows one.
    pub fn gait(&self) -> Option<&Gait> {
        self.gait.as_ref()
    }

    /// The actuator's target now, if the mass is actuated.
    pub fn r_target(&self) -> Option<f64> {
        match self.drive {
            Drive::Actuated { r_target, .. } => Some(r_target),
            _ => None,
        }
    }

    /// The actuator's target ahead, if it follows a schedule or a plan.
    pub fn target_path(&self) -> Option<&TargetPath> {
        self.path.as_ref()
    }

    /// The next time at which the right-hand side changes, in the run's direction.
    fn next_switch(&self) -> Option<f64> {
        match self.direction {
            Direction::Forward => self.path.as_ref()?.next_knot_after(self.stepper.t()),
            Direction::Backward => None,
        }
    }

    /// The drive at time `t`: the gait's target, or the target within the
    /// current piece of the path.
    fn drive_at(drive: &Drive, segment: &Option<Segment>, gait: &Option<Gait>, t: f64) -> Drive {
        match (drive, target_at(segment.map(|s| s.at(t)), gait, t)) {
            (Drive::Actuated { wn, .. }, Some(r_target)) => Drive::Actuated { wn: *wn, r_target },
            _ => *drive,
        }
    }

    /// The right-hand side at `(t, y)` with the drive the stepper uses there
    /// (the cycle finder's variational equations evaluate it off the run).
    pub fn rhs_at(&self, t: f64, y: &Vector) -> Vector {
        self.model.rhs(t, y, &Self::drive_at(&self.drive, &self.segment, &self.gait, t))
    }

    /// Advances to time `t` (not behind the current time) and returns the state there.
    pub fn advance_to(&mut self, t: f64) -> Result<&Vector, AdvanceError> {
        self.advance(t, false, None)
    }

    /// Like [`Simulation::advance_to`], and after every step the stepper takes calls
    /// `on_step(t0, t1, at)`, where `at(t)` gives the observables anywhere in the
    /// step from its dense output. The steps are the same as without an observer:
    /// quadratures along the path (the distance a sweep reports) and crossings of
    /// a surface (Poincaré sections) read the run without changing it.
    pub fn advance_to_observed(&mut self, t: f64, on_step: &mut StepObserver<'_>) -> Result<&Vector, AdvanceError> {
        self.advance(t, false, Some(on_step))
    }

    /// Like [`Simulation::advance_to`] but cuts a step at `t` instead of interpolating:
    /// exact to the step's accuracy, at the cost of shorter steps. Kept to measure
    /// what dense output costs in accuracy.
    pub fn advance_to_exactly(&mut self, t: f64) -> Result<&Vector, AdvanceError> {
        self.advance(t, true, None)
    }

    /// Replaces the state now, keeping the drive (a sweep's renormalised FTLE
    /// neighbour); the stepper starts again from here.
    pub fn set_state(&mut self, y: Vector) {
        if self.pending_knot.is_some_and(|k| k != self.t_now) {
            // The stepper had run past now up to a knot: it will be found again.
            self.pending_knot = None;
        }
        self.y_now = y;
        self.stepper.reset(self.t_now, y);
    }

    fn advance(
        &mut self,
        t: f64,
        stop_there: bool,
        mut on_step: Option<&mut StepObserver<'_>>,
    ) -> Result<&Vector, AdvanceError> {
        let dir = self.direction.sign();
        if (t - self.t_now) * dir < 0.0 {
            return Err(AdvanceError::Behind { t, now: self.t_now });
        }
        if (t - self.horizon) * dir > 0.0 {
            return Err(AdvanceError::BeyondHorizon { t, horizon: self.horizon });
        }
        // The stepper may already be past t (it runs up to a step ahead).
        while (t - self.stepper.t()) * dir > 0.0 {
            if let Some(knot) = self.pending_knot.take() {
                // The target's piece changes here (intervals closed on the left):
                // the state is continuous, its derivative is not, so the stepper
                // restarts.
                self.segment = self.path.as_ref().map(|p| p.segment_at(knot));
                self.lever_segment();
                let y = self.stepper.y();
                self.stepper.reset(knot, y);
            }
            let switch = self.next_switch().filter(|s| (s - self.horizon) * dir < 0.0);
            let mut bound = switch.unwrap_or(self.horizon);
            if stop_there && (t - bound) * dir < 0.0 {
                bound = t;
            }
            let stats = self.stepper.stats();
            let steps = stats.accepted + stats.rejected;
            if steps >= self.max_steps {
                return Err(AdvanceError::TooManySteps { t: self.stepper.t(), steps });
            }
            let (model, drive, segment, gait) = (&self.model, &self.drive, &self.segment, &self.gait);
            let mut f = |t: f64, y: &Vector| model.rhs(t, y, &Self::drive_at(drive, segment, gait, t));
            self.stepper.step(&mut f, bound)?;
            if let (Some(observe), Some((t0, t1))) = (on_step.as_mut(), self.stepper.last_step()) {
                let stepper = &mut self.stepper;
                let mut at = |tt: f64| {
                    let d = Self::drive_at(drive, segment, gait, tt);
                    let y = stepper.dense(&mut f, tt);
                    let y = y.unwrap_or_else(|| stepper.y());
                    model.observe(tt, &y, &d)
                };
                observe(t0, t1, &mut at);
            }
            if switch == Some(self.stepper.t()) {
                self.pending_knot = switch;
            }
        }
        let y = if t == self.stepper.t() {
            self.stepper.y()
        } else {
            let (model, drive, segment, gait) = (&self.model, &self.drive, &self.segment, &self.gait);
            self.stepper
                .dense(&mut |t: f64, y: &Vector| model.rhs(t, y, &Self::drive_at(drive, segment, gait, t)), t)
                .unwrap_or_else(|| self.stepper.y())
        };
        self.t_now = t;
        self.y_now = y;
        if let Drive::Actuated { r_target, .. } = &mut self.drive
            // What observers see: the target now (closed on the left at a knot).
            && let Some(r) = target_at(self.path.as_ref().map(|p| p.target_at(t)), &self.gait, t)
        {
            *r_target = r;
        }
        Ok(&self.y_now)
    }

    /// Moves the actuator's target now (the app's slider, keys and controller).
    /// The rest of the schedule is dropped: the user has taken over.
    pub fn set_target(&mut self, r: f64) {
        if let Drive::Actuated { r_target, .. } = &mut self.drive {
            *r_target = r;
            self.path = None;
            self.gait = None;
            self.restart_here();
        }
    }

    /// Replaces the mass's target ahead by `gait` from now on (swimming by hand:
    /// its bias and amplitude change live; the actuator smooths the jump);
    /// ignored unless the mass is actuated and the run goes forward.
    pub fn set_gait(&mut self, gait: Gait) {
        if self.direction == Direction::Backward {
            return;
        }
        if let Drive::Actuated { r_target, .. } = &mut self.drive {
            *r_target = gait.at(self.t_now);
            self.path = None;
            self.gait = Some(gait);
            self.restart_here();
        }
    }

    /// Hands the mass to an actuator of rate `wn` holding it where it is (its
    /// velocity kept), if it is not actuated yet: how steering takes over a
    /// sleigh in free mode without resetting it.
    pub fn actuate(&mut self, wn: f64) {
        if matches!(self.drive, Drive::Actuated { .. }) || self.direction == Direction::Backward {
            return;
        }
        let to = Drive::Actuated { wn, r_target: self.y_now[crate::sim::model::dynamics::slot::R] };
        self.y_now = self.model.convert(self.t_now, &self.y_now, &self.drive, &to);
        self.drive = to;
        self.free = false;
        self.path = None;
        self.restart_here();
    }

    /// Replaces the target ahead with `path` from now on (the steering
    /// controller's plan); ignored unless the mass is actuated.
    pub fn set_target_path(&mut self, path: TargetPath) {
        if let Drive::Actuated { r_target, .. } = &mut self.drive {
            *r_target = path.target_at(self.t_now);
            self.path = Some(path);
            self.gait = None;
            self.restart_here();
        }
    }

    /// Restarts the stepper at the current time and state (after an edit).
    fn restart_here(&mut self) {
        self.pending_knot = None;
        self.segment = self.path.as_ref().map(|p| p.segment_at(self.t_now));
        self.lever_segment();
        self.stepper.reset(self.t_now, self.y_now);
    }

    /// Changes the parameters now, keeping the pose and the velocities
    /// (omega, u, r'); the momenta are recomputed for the new inertia, so the energy
    /// jumps.
    pub fn set_params(&mut self, params: Params) {
        let o = self.observe();
        let drive = match self.drive {
            Drive::Actuated { .. } => self.drive,
            Drive::Spring | Drive::Held if self.free && params.m > 0.0 => Drive::Spring,
            Drive::Spring | Drive::Held => Drive::Held,
        };
        let model = Model::with_rotor(params, self.model.rotor_drive);
        self.y_now = model.state_of(self.t_now, &drive, &Motion::from(&o));
        self.model = model;
        if self.stepper.is_ideal() != model.ideal() {
            // Drag, a damper or a rotor came or went: step the slots it needs.
            self.stepper = Stepper::new(model.ideal(), self.t_now, self.y_now, self.stepper.tolerance());
        }
        self.drive = drive;
        self.restart_here();
    }

    /// Puts the mass at `r` now with r' = 0, keeping (omega, u): held there
    /// (`hold`, the user's grab) or handed back to the spring (free mode, m > 0).
    /// In driven mode it moves the target instead, since the actuator owns r.
    pub fn place_mass(&mut self, r: f64, hold: bool) {
        if matches!(self.drive, Drive::Actuated { .. }) {
            self.set_target(r);
            return;
        }
        let o = self.observe();
        let drive = if !hold && self.free && self.model.params.m > 0.0 { Drive::Spring } else { Drive::Held };
        self.y_now = self.model.state_of(self.t_now, &drive, &Motion { r, r_dot: 0.0, ..Motion::from(&o) });
        self.drive = drive;
        self.restart_here();
    }

    /// Hands a held mass back to the spring where it is (free mode, m > 0).
    pub fn release_mass(&mut self) {
        if self.drive == Drive::Held && self.free && self.model.params.m > 0.0 {
            let r = self.y_now[crate::sim::model::dynamics::slot::R];
            self.place_mass(r, false);
        }
    }

    pub fn set_tolerance(&mut self, tol: Tolerance) {
        self.stepper.set_tolerance(tol);
    }
}
