//! The running laboratory without any UI: the scenario, the main sleigh and its
//! "what if" twin (both a [`Run`]), advanced by real time and speed within a frame
//! budget, click-to-go and the challenge, and the hints the scene draws. Kept free
//! of egui and of the renderer, so it can be tested and benchmarked on its own.
//! The app changes it only through the methods its action path calls.

pub mod command;
pub mod edits;
pub mod ensemble;
pub mod frame;
pub mod hints;
pub mod live_run;
pub mod live_section;
pub mod pool;
pub mod prefs;
pub mod race;
pub mod steering;
pub mod trail;
pub mod twin;

use web_time::Duration;

use crate::lab::hints::Hints;
use crate::lab::live_run::{Edit, Run};
use crate::lab::steering::Steering;
use crate::lab::trail::DEFAULT_CAPACITY;
use crate::sim::model::dynamics::Drive;
use crate::sim::scenario::Driven;
use crate::sim::scenario::whatif::Change;
use crate::sim::steer;
use crate::sim::{Mode, Observables, Scenario, Simulation, Tolerance, scenario::presets};
pub use frame::FrameReport;
#[cfg(any(test, feature = "test-hook"))]
pub use frame::PlanRecord;
use prefs::LabPrefs;
use twin::Twin;

/// Simulated time between trail and history samples: fine enough to follow the
/// oscillating mass, whatever the speed.
pub const SAMPLE_DT: f64 = 0.02;
/// The mass counts as held still (for the heading) within this of its target,
/// moving slower than this.
pub const HELD_SLACK: f64 = 0.02;
/// Default CPU budget per frame for the integrator.
pub const FRAME_BUDGET: Duration = Duration::from_millis(8);
/// Simulated seconds of history kept for the plots.
pub const HISTORY_SPAN: f64 = 60.0;

pub struct Lab {
    /// The configuration a reset returns to (preset or edited).
    pub(super) scenario: Scenario,
    pub(super) preset: Option<String>,
    pub(super) main: Run,
    pub(super) twin: Option<Twin>,
    pub playing: bool,
    pub(super) speed: f64,
    pub(super) tol: Tolerance,
    /// Times of live parameter changes, marked on the energy plot.
    pub(super) change_marks: Vec<f64>,
    /// Energy and actuator work right after the last change: in driven mode
    /// E - W is what is conserved.
    pub(super) reference: (f64, f64),
    pub(super) lagging: bool,
    /// CPU time the last frame's advance took (the readouts and the page test).
    pub(super) spent: Duration,
    /// CPU time the whole last frame took: the advance, the hints, and the
    /// map's and orbit diagram's part (the pool's answers and jobs, or cells).
    pub(super) frame_cpu: Duration,
    pub(super) next_sample: f64,
    pub(super) steering: Steering,
    /// What a frame may spend on steering's re-plans ([`crate::lab::steering::PLAN_BUDGET`]).
    pub(super) plan_budget: Duration,
    /// What the frames' planning took, for the page test.
    #[cfg(any(test, feature = "test-hook"))]
    pub(super) plan_record: PlanRecord,
    pub(super) hints: Hints,
    /// A parameter map being computed (or done), over the scenario it was opened on.
    pub(super) map: Option<crate::sim::explore::map::Map>,
    /// An orbit diagram being computed (or done).
    pub(super) orbit: Option<crate::sim::explore::orbit::Orbit>,
    /// The workers that compute maps, orbit diagrams and large ensembles off
    /// the frame (none: the frame does).
    pub(super) work: Option<pool::Work>,
    /// Why the workers were given up, until the app has said so.
    pub(super) pool_failure: Option<String>,
    /// When the map opened and its cells then, for its rate.
    pub(super) map_clock: Option<web_time::Instant>,
    /// The running sleigh's Poincaré section, while one is recorded.
    pub(super) section: Option<crate::lab::live_section::LiveSection>,
    /// An ensemble running in lockstep with the sleigh.
    pub(super) ensemble: Option<crate::lab::ensemble::Ensemble>,
}

impl Lab {
    pub fn new(scenario: Scenario, preset: Option<String>) -> Self {
        let tol = Tolerance::default();
        let main = Run::new(Self::simulation(&scenario, tol), DEFAULT_CAPACITY);
        let mut lab = Self {
            scenario,
            preset,
            main,
            twin: None,
            playing: true,
            speed: 1.0,
            tol,
            change_marks: Vec::new(),
            reference: (0.0, 0.0),
            lagging: false,
            spent: Duration::ZERO,
            frame_cpu: Duration::ZERO,
            next_sample: 0.0,
            steering: Steering::default(),
            plan_budget: crate::lab::steering::PLAN_BUDGET,
            #[cfg(any(test, feature = "test-hook"))]
            plan_record: PlanRecord::default(),
            hints: Hints::default(),
            map: None,
            orbit: None,
            work: None,
            pool_failure: None,
            map_clock: None,
            section: None,
            ensemble: None,
        };
        lab.reset();
        lab
    }

    /// The lab on a preset (by name; the default preset if there is none), with
    /// the preset's twin when its figure draws two futures.
    pub fn from_preset(name: &str) -> Self {
        let p = presets::find(name).unwrap_or_else(|| presets::all()[0].clone());
        let mut lab = Self::new(p.scenario, Some(p.name));
        if let Some(c) = p.twin {
            let _ = lab.start_twin(c);
        }
        lab
    }

    /// The lab from stored preferences (sanitized by `Prefs::sanitized`).
    pub fn from_prefs(p: &LabPrefs) -> Self {
        let mut lab = match (&p.scenario, &p.preset) {
            (_, Some(name)) if presets::find(name).is_some() => Lab::from_preset(name),
            (Some(s), _) if s.validate().is_ok() => Lab::new(s.clone(), None),
            _ => Lab::from_preset(presets::DEFAULT_PRESET),
        };
        lab.set_speed(p.speed);
        lab.set_tolerance(p.rtol);
        let steer = steer::Config { limits: p.steer_limits, capture: p.capture, ..steer::Config::default() };
        let _ = lab.steering.set_config(steer);
        lab.steering.set_best_times(&p.best_times);
        lab
    }

    pub fn prefs(&self) -> LabPrefs {
        LabPrefs {
            scenario: Some(self.scenario.clone()),
            preset: self.preset.clone(),
            speed: self.speed,
            rtol: self.tol.rtol,
            steer_limits: self.steering.config.limits,
            capture: self.steering.config.capture,
            best_times: self.steering.best_times.clone(),
        }
    }

    fn simulation(s: &Scenario, tol: Tolerance) -> Simulation {
        Simulation::forward(s, tol)
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    pub fn preset(&self) -> Option<&str> {
        self.preset.as_deref()
    }

    pub fn main(&self) -> &Run {
        &self.main
    }

    pub fn twin(&self) -> Option<&Twin> {
        self.twin.as_ref()
    }

    pub fn sim(&self) -> &Simulation {
        self.main.sim()
    }

    pub fn observe(&self) -> Observables {
        self.main.observe()
    }

    pub fn t(&self) -> f64 {
        self.main.sim().t()
    }

    pub fn speed(&self) -> f64 {
        self.speed
    }

    pub fn tol(&self) -> Tolerance {
        self.tol
    }

    pub fn lagging(&self) -> bool {
        self.lagging
    }

    /// CPU time the last frame's advance (sleigh, twin, ensemble, steering) took.
    pub fn spent(&self) -> Duration {
        self.spent
    }

    /// CPU time the whole last frame took ([`Lab::frame`]).
    pub fn frame_cpu(&self) -> Duration {
        self.frame_cpu
    }

    /// What the frames' planning took so far (the page test prints it).
    #[cfg(any(test, feature = "test-hook"))]
    pub fn plan_record(&self) -> &PlanRecord {
        &self.plan_record
    }

    pub fn steering(&self) -> &Steering {
        &self.steering
    }

    pub fn hints(&self) -> &Hints {
        &self.hints
    }

    pub fn map(&self) -> Option<&crate::sim::explore::map::Map> {
        self.map.as_ref()
    }

    pub fn orbit(&self) -> Option<&crate::sim::explore::orbit::Orbit> {
        self.orbit.as_ref()
    }

    pub fn section(&self) -> Option<&crate::lab::live_section::LiveSection> {
        self.section.as_ref()
    }

    pub fn ensemble(&self) -> Option<&crate::lab::ensemble::Ensemble> {
        self.ensemble.as_ref()
    }

    /// Whether the frame has a map (one no pool computes) or an orbit
    /// diagram still to compute.
    pub fn background_work(&self) -> bool {
        let busy = self.map.as_ref().is_some_and(|m| m.busy()) || self.orbit.as_ref().is_some_and(|o| !o.complete());
        busy && !self.waiting_on_pool()
    }

    pub fn change_marks(&self) -> &[f64] {
        &self.change_marks
    }

    pub fn driven(&self) -> Option<&Driven> {
        match &self.scenario.mode {
            Mode::Driven(d) => Some(d),
            Mode::Free => None,
        }
    }

    /// The runs the lab advances together: the sleigh, then its twin.
    pub(super) fn runs_mut(&mut self) -> impl Iterator<Item = &mut Run> {
        std::iter::once(&mut self.main).chain(self.twin.as_mut().map(|t| &mut t.run))
    }

    /// A live change to the sleigh, its twin (adapted to its change) and the
    /// ensemble's members (each keeping its own spread value).
    pub(super) fn edit(&mut self, e: Edit) {
        self.main.edit(e);
        let t = self.t();
        if let Some(ens) = &mut self.ensemble {
            ens.edit(e, t);
        }
        if let Some(t) = &mut self.twin
            && let Some(e) = twin::adapt(t.change, e)
        {
            t.run.edit(e);
        }
    }

    /// Relative change of the conserved quantity (E, or E - W when driven) since
    /// the last reset or live change: the integrator's drift.
    pub fn energy_drift(&self) -> f64 {
        let o = self.observe();
        let then = self.reference.0 - self.reference.1;
        (o.energy - o.work - then) / then.abs().max(f64::MIN_POSITIVE)
    }

    /// Back to the configured initial conditions; trail, plots, steering and the
    /// twin start anew (the twin from the same state, with its change).
    pub fn reset(&mut self) {
        self.main.restart(Self::simulation(&self.scenario, self.tol));
        self.change_marks.clear();
        let o = self.main.observe();
        self.reference = (o.energy, 0.0);
        self.next_sample = 0.0;
        self.steering.restart();
        self.hints.restart();
        if let Some(change) = self.twin.as_ref().map(|t| t.change) {
            self.twin = Twin::new(self.main.sim(), change).ok();
        }
        if let Some(spec) = self.ensemble.as_ref().map(|e| e.spec) {
            let ens = crate::lab::ensemble::Ensemble::new(&self.scenario, spec, self.tol, self.ensemble_workers());
            self.replace_ensemble(ens.ok());
        }
        self.record();
    }

    /// Picks a preset: the configuration becomes it (with its twin) and the sleigh resets.
    pub fn load_preset(&mut self, name: &str) {
        if let Some(p) = presets::find(name) {
            self.load_scenario(p.scenario, Some(p.name), p.twin);
        }
    }

    /// A whole scenario (a link, a file): it becomes the configuration and the
    /// sleigh resets, with a twin if one is given. Call with a validated scenario.
    pub fn load_scenario(&mut self, scenario: Scenario, preset: Option<String>, twin: Option<Change>) {
        self.scenario = scenario;
        self.preset = preset;
        self.twin = None;
        self.reset();
        if let Some(c) = twin {
            let _ = self.start_twin(c);
        }
    }

    /// Where the mass is held still, if it is: grabbed, or on a target it has
    /// reached (not while click-to-go moves it).
    /// Why the held-mass circle does not apply to this sleigh, if it does not:
    /// it is MODEL.md's closed form for the ideal fluid with no rotor.
    pub fn held_mass_hidden(&self) -> Option<&'static str> {
        let p = self.sim().model().params;
        if !p.drag.is_zero() {
            Some("with drag a held mass lets the sleigh slow to rest, on no circle")
        } else if p.rotor.J > 0.0 {
            Some("a rotor's spin turns the body, so where the mass is held no longer sets the path")
        } else {
            None
        }
    }

    pub fn held_r(&self) -> Option<f64> {
        if self.steering.active() {
            return None;
        }
        let o = self.observe();
        match *self.sim().drive() {
            Drive::Held => Some(o.r),
            Drive::Actuated { r_target, .. } if (o.r - r_target).abs() < HELD_SLACK && o.r_dot.abs() < HELD_SLACK => {
                Some(r_target)
            }
            _ => None,
        }
    }

    pub(super) fn record(&mut self) {
        for run in self.runs_mut() {
            run.record(HISTORY_SPAN);
        }
        let t = self.t();
        // Members in the workers are recorded as their rounds come.
        if let Some(ens) = self.ensemble.as_mut().filter(|e| e.members().is_some()) {
            ens.record(t, HISTORY_SPAN);
            let trail = self.main.trail();
            ens.record_trail(trail.origin, trail.min_distance);
        }
    }
}

#[cfg(test)]
mod tests;
