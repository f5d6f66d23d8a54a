//! The running laboratory without any UI: the simulation the app owns, advanced by
//! real time and speed within a frame budget, with the trail and plot history it
//! feeds. Kept free of egui so it can be tested and benchmarked on its own.

use web_time::{Duration, Instant};

use super::twin::{Change, Twin};
use crate::render::trail::{SharedTrail, Trail};
use crate::sim::dynamics::Drive;
use crate::sim::held::{Limit, predict_limit};
use crate::sim::scenario::Driven;
use crate::sim::simulation::Direction;
use crate::sim::steer::{self, Controller};
use crate::sim::{Mode, Observables, Params, Scenario, Schedule, Simulation, Tolerance, presets};

/// Speed range: simulated seconds per real second.
pub const SPEED_RANGE: (f64, f64) = (0.1, 1000.0);
/// Simulated time between trail and history samples: fine enough to follow the
/// oscillating mass, whatever the speed.
pub const SAMPLE_DT: f64 = 0.02;
/// Past trail: points per simulated second (at most [`PAST_POINTS`]).
pub const PAST_DENSITY: f64 = 20.0;
pub const PAST_POINTS: usize = 4000;
/// Real time between recomputations of the past trail or the heading while the
/// user keeps changing what they depend on (a slider being dragged).
pub const RECOMPUTE_EVERY: Duration = Duration::from_millis(60);
/// The mass counts as held still (for the heading) within this of its target,
/// moving slower than this.
pub const HELD_SLACK: f64 = 0.02;
/// Default CPU budget per frame for the integrator.
pub const FRAME_BUDGET: Duration = Duration::from_millis(8);

/// One row of the live plots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryPoint {
    pub t: f64,
    pub energy: f64,
    pub p1: f64,
    pub p2: f64,
    pub r: f64,
    pub r_target: Option<f64>,
}

/// The "steer by hand" challenge: a goal ring and a clock that runs until the
/// contact point is inside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Challenge {
    pub goal: [f64; 2],
    /// Simulated time the clock started.
    pub started: f64,
    /// Click-to-go was used: the time is not a best time.
    pub assisted: bool,
    /// Seconds it took, once reached.
    pub done: Option<f64>,
}

/// Challenge goals lie this far from the contact point.
pub const CHALLENGE_DISTANCE: (f64, f64) = (4.0, 8.0);
/// Best challenge times kept.
pub const BEST_TIMES: usize = 5;

/// What a frame did, for the readouts and the benchmark.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameReport {
    /// Simulated time advanced.
    pub advanced: f64,
    /// The frame ran out of budget before reaching the time it aimed for.
    pub lagging: bool,
    pub samples: usize,
}

pub struct Lab {
    /// The configuration a reset returns to (preset or edited).
    pub scenario: Scenario,
    pub preset: Option<String>,
    sim: Simulation,
    pub playing: bool,
    pub speed: f64,
    pub tol: Tolerance,
    trail: SharedTrail,
    pub history: std::collections::VecDeque<HistoryPoint>,
    /// Simulated seconds of history kept for the plots.
    pub history_span: f64,
    /// Times of live parameter changes, marked on the energy plot.
    pub change_marks: Vec<f64>,
    /// Energy right after the last change (for "E drift since the last change").
    pub energy_ref: f64,
    /// Actuator work at the last change: in driven mode E - W is what is conserved.
    pub work_ref: f64,
    pub lagging: bool,
    /// The last error (an integration failure); the lab stays on its last valid state.
    pub error: Option<String>,
    next_sample: f64,
    /// Bounds, rate and capture radius for click-to-go (the user's settings).
    pub steer_config: steer::Config,
    /// The click-to-go controller while it steers (and after, to show the result).
    pub steer: Option<Controller>,
    pub challenge: Option<Challenge>,
    /// Best unassisted challenge times, shortest first.
    pub best_times: Vec<f64>,
    challenges: u64,
    /// Contact point and time at each switch of the scenario's schedule so far.
    pub switch_marks: Vec<[f64; 3]>,
    /// The "what if" sleigh, if one runs.
    pub twin: Option<Twin>,
    /// The contact point's path for t in [t_start, 0] (x, y, t), from 0 down.
    pub past: Vec<[f64; 3]>,
    past_stale: bool,
    past_at: Option<Instant>,
    /// The circle or line the sleigh heads for while its mass is held: for which
    /// parameters and mass position it was predicted, and when.
    heading: Option<(Params, f64, Option<Limit>)>,
    heading_at: Option<Instant>,
    heading_asked: Option<(Params, f64)>,
}

impl Lab {
    pub fn new(scenario: Scenario, preset: Option<String>) -> Self {
        let tol = Tolerance::default();
        let sim = Self::simulation(&scenario, tol);
        let energy_ref = sim.observe().energy;
        let mut lab = Self {
            scenario,
            preset,
            sim,
            playing: true,
            speed: 1.0,
            tol,
            trail: std::sync::Arc::new(std::sync::Mutex::new(Trail::new(crate::render::trail::DEFAULT_CAPACITY))),
            history: std::collections::VecDeque::new(),
            history_span: 60.0,
            change_marks: Vec::new(),
            energy_ref,
            work_ref: 0.0,
            lagging: false,
            error: None,
            next_sample: 0.0,
            steer_config: steer::Config::default(),
            steer: None,
            challenge: None,
            best_times: Vec::new(),
            challenges: 0,
            switch_marks: Vec::new(),
            twin: None,
            past: Vec::new(),
            past_stale: true,
            past_at: None,
            heading: None,
            heading_at: None,
            heading_asked: None,
        };
        lab.refresh_past(true);
        lab.record();
        lab
    }

    /// The lab on a preset (by name), or on the default preset if there is none.
    pub fn from_preset(name: &str) -> Self {
        let p = presets::find(name).or_else(|| presets::find(presets::DEFAULT_PRESET));
        match p {
            Some(p) => Self::new(p.scenario, Some(p.name)),
            None => Self::new(fallback_scenario(), None),
        }
    }

    fn simulation(s: &Scenario, tol: Tolerance) -> Simulation {
        Simulation::new(s.params, &s.initial, &s.mode, Direction::Forward, f64::INFINITY, tol)
    }

    /// The trail, locked (a poisoned lock is taken over: the data stays usable).
    pub fn trail(&self) -> std::sync::MutexGuard<'_, Trail> {
        self.trail.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// A handle the renderer's prepare step reads new points from.
    pub fn trail_handle(&self) -> SharedTrail {
        self.trail.clone()
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    pub fn observe(&self) -> Observables {
        self.sim.observe()
    }

    pub fn t(&self) -> f64 {
        self.sim.t()
    }

    /// Relative change of the conserved quantity (E, or E - W when driven) since
    /// the last reset or live change: the integrator's drift.
    pub fn energy_drift(&self) -> f64 {
        let o = self.sim.observe();
        let now = o.energy - o.work;
        let then = self.energy_ref - self.work_ref;
        (now - then) / then.abs().max(f64::MIN_POSITIVE)
    }

    /// Back to the configured initial conditions; trail and plots start anew.
    pub fn reset(&mut self) {
        self.sim = Self::simulation(&self.scenario, self.tol);
        self.trail().clear();
        self.history.clear();
        self.change_marks.clear();
        self.energy_ref = self.sim.observe().energy;
        self.work_ref = 0.0;
        self.error = None;
        self.next_sample = 0.0;
        self.steer = None;
        self.challenge = None;
        self.switch_marks.clear();
        self.heading = None;
        self.past_stale = true;
        self.refresh_past(true);
        if let Some(change) = self.twin.as_ref().map(|t| t.change) {
            // The twin starts again with the sleigh, from the same state.
            self.twin = Twin::new(&self.sim, change).ok();
        }
        self.record();
    }

    /// Picks a preset: the configuration becomes it and the sleigh resets.
    pub fn load_preset(&mut self, name: &str) {
        if let Some(p) = presets::find(name) {
            self.scenario = p.scenario;
            self.preset = Some(p.name);
            self.reset();
        }
    }

    /// A whole scenario (a link, a file): it becomes the configuration and the
    /// sleigh resets. Call with a validated scenario.
    pub fn load_scenario(&mut self, scenario: Scenario, preset: Option<String>) {
        self.scenario = scenario;
        self.preset = preset;
        self.reset();
    }

    /// The scenario's time span: `past` seconds before 0 (the past trail, and the
    /// CSV's first rows) and up to `t_end`. Refused with the field's message.
    pub fn set_span(&mut self, past: f64, t_end: f64) -> Result<(), crate::sim::FieldError> {
        let mut s = self.scenario.clone();
        s.t_start = -past;
        s.t_end = t_end;
        // Sample times given for the old span may not fit the new one.
        if s.validate().is_err() {
            s.samples = None;
        }
        s.validate()?;
        if s != self.scenario {
            self.scenario = s;
            self.preset = None;
            self.past_stale = true;
        }
        Ok(())
    }

    /// The scenario's whole run as the command line's CSV, at the app's tolerance.
    pub fn run_csv(&self) -> Result<Vec<u8>, String> {
        let traj = crate::sim::run(&self.scenario, self.tol).map_err(|e| e.to_string())?;
        let mut out = Vec::new();
        crate::sim::csv::write(&mut out, &traj).map_err(|e| e.to_string())?;
        Ok(out)
    }

    /// Changes the running sleigh's parameters at once, keeping its velocities.
    /// Invalid values are refused with the field's message; nothing changes then.
    pub fn set_params(&mut self, params: Params) -> Result<(), crate::sim::FieldError> {
        params.validate("params")?;
        if params == self.sim.model().params {
            return Ok(());
        }
        self.scenario.params = params;
        self.preset = None;
        self.sim.set_params(params);
        if let Some(t) = &mut self.twin {
            t.follow_params(params);
        }
        self.past_stale = true;
        self.mark_change();
        Ok(())
    }

    /// Free spring or driven actuator; the sleigh resets to apply it.
    pub fn set_mode(&mut self, mode: Mode) {
        self.scenario.mode = mode;
        self.preset = None;
        self.reset();
    }

    pub fn driven(&self) -> Option<&Driven> {
        match &self.scenario.mode {
            Mode::Driven(d) => Some(d),
            Mode::Free => None,
        }
    }

    /// The r control: in driven mode a new target; in free mode the mass is grabbed
    /// and held at r while `holding`, then handed back to the spring.
    pub fn move_mass(&mut self, r: f64, holding: bool) {
        if !r.is_finite() {
            return;
        }
        // The user takes over from click-to-go.
        self.cancel_steering();
        self.sim.place_mass(r, holding);
        if let Some(t) = &mut self.twin {
            t.follow_mass(r, holding);
        }
        if self.driven().is_none() {
            self.mark_change();
        }
    }

    pub fn release_mass(&mut self) {
        self.sim.release_mass();
        if let Some(t) = &mut self.twin {
            t.sim.release_mass();
        }
    }

    /// Starts a "what if" twin from the running state (replacing any other).
    pub fn start_twin(&mut self, change: Change) -> Result<(), crate::sim::FieldError> {
        let mut twin = Twin::new(&self.sim, change)?;
        twin.history.clear();
        twin.record(self.history_span);
        self.twin = Some(twin);
        Ok(())
    }

    pub fn stop_twin(&mut self) {
        self.twin = None;
    }

    /// Recomputes the past trail if what it depends on changed, at most every
    /// [`RECOMPUTE_EVERY`] unless `now`.
    pub fn refresh_past(&mut self, now: bool) {
        if !self.past_stale || (!now && self.past_at.is_some_and(|at| at.elapsed() < RECOMPUTE_EVERY)) {
            return;
        }
        let span = -self.scenario.t_start;
        let points = ((span * PAST_DENSITY) as usize).clamp(2, PAST_POINTS);
        // The picture only: a looser tolerance than the run's keeps edits fluid.
        let tol = Tolerance::new(1e-9, 1e-11);
        self.past = crate::sim::run::past_path(&self.scenario, tol, points).unwrap_or_default();
        self.past_stale = false;
        self.past_at = Some(Instant::now());
    }

    /// Where the mass is held still, if it is: grabbed, or on a target it has
    /// reached (not while click-to-go moves it).
    pub fn held_r(&self) -> Option<f64> {
        if self.steering() {
            return None;
        }
        let o = self.sim.observe();
        match *self.sim.drive() {
            Drive::Held => Some(o.r),
            Drive::Actuated { r_target, .. } if (o.r - r_target).abs() < HELD_SLACK && o.r_dot.abs() < HELD_SLACK => {
                Some(r_target)
            }
            _ => None,
        }
    }

    /// The circle or line the sleigh heads for while the mass is held (predicted
    /// ahead, cached until the mass or the parameters change).
    pub fn heading(&mut self) -> Option<Limit> {
        let r = self.held_r()?;
        let p = self.sim.model().params;
        let fresh = self.heading.as_ref().is_some_and(|(hp, hr, _)| *hp == p && *hr == r);
        // While the mass keeps moving, recompute at most every RECOMPUTE_EVERY;
        // once it stops (asked twice for the same), at once.
        let recent = self.heading.is_some() && self.heading_at.is_some_and(|at| at.elapsed() < RECOMPUTE_EVERY);
        let settled = self.heading_asked == Some((p, r));
        self.heading_asked = Some((p, r));
        if !fresh && (!recent || settled) {
            self.heading = Some((p, r, predict_limit(&self.sim, r)));
            self.heading_at = Some(Instant::now());
        }
        self.heading.as_ref().and_then(|h| h.2)
    }

    pub fn set_tolerance(&mut self, tol: Tolerance) {
        if tol.validate().is_ok() {
            self.tol = tol;
            self.sim.set_tolerance(tol);
            if let Some(t) = &mut self.twin {
                t.sim.set_tolerance(tol);
            }
        }
    }

    /// Click-to-go: a controller moves the mass's target to bring the contact
    /// point to `goal`. A free-mode sleigh gets an actuator holding the mass where
    /// it is (the mode becomes driven); a new goal replaces the old one.
    pub fn steer_to(&mut self, goal: [f64; 2]) -> Result<(), crate::sim::FieldError> {
        steer::check_steerable(&self.sim.model().params)?;
        let controller = Controller::new(goal, self.steer_config)?;
        if self.driven().is_none() {
            let r = self.scenario.initial.r;
            self.scenario.mode = Mode::Driven(Driven { wn: presets::PRESET_WN, schedule: Schedule::constant(r) });
            self.preset = None;
            self.sim.actuate(presets::PRESET_WN);
            if let Some(t) = &mut self.twin {
                t.sim.actuate(presets::PRESET_WN);
            }
        }
        if let Some(c) = &mut self.challenge {
            c.assisted = true;
        }
        self.steer = Some(controller);
        if !self.playing && self.error.is_none() {
            self.playing = true;
        }
        Ok(())
    }

    /// Escape: the controller lets go; the mass stays at its target of the moment.
    pub fn cancel_steering(&mut self) {
        if self.steer.take().is_some()
            && let Some(r) = self.sim.r_target()
        {
            self.sim.set_target(r);
        }
    }

    /// Whether click-to-go is steering now (not yet reached).
    pub fn steering(&self) -> bool {
        self.steer.as_ref().is_some_and(|c| c.status == steer::Status::Steering)
    }

    /// A new goal ring for the "steer by hand" challenge, 4 to 8 from the contact
    /// point in a direction drawn at random (seeded, so sessions replay).
    pub fn start_challenge(&mut self) {
        self.challenges += 1;
        let mut rng = fastrand::Rng::with_seed(0x5eed ^ self.challenges);
        let (lo, hi) = CHALLENGE_DISTANCE;
        let d = lo + (hi - lo) * rng.f64();
        let a = std::f64::consts::TAU * rng.f64();
        let o = self.sim.observe();
        self.set_challenge([o.x + d * a.cos(), o.y + d * a.sin()]);
    }

    /// A challenge towards a given goal (the tests place it).
    pub fn set_challenge(&mut self, goal: [f64; 2]) {
        self.challenge = Some(Challenge { goal, started: self.sim.t(), assisted: self.steering(), done: None });
    }

    /// Per sample: the controller, the challenge's clock, the schedule's switches.
    fn after_advance(&mut self) {
        if let Some(c) = &mut self.steer {
            c.update(&mut self.sim);
        }
        let o = self.sim.observe();
        let t = self.sim.t();
        let capture = self.steer_config.capture;
        if let Some(c) = &mut self.challenge
            && c.done.is_none()
            && (o.x - c.goal[0]).hypot(o.y - c.goal[1]) <= capture
        {
            let took = t - c.started;
            c.done = Some(took);
            if !c.assisted {
                self.best_times.push(took);
                self.best_times.sort_by(f64::total_cmp);
                self.best_times.truncate(BEST_TIMES);
            }
        }
        if let Mode::Driven(d) = &self.scenario.mode
            && self.steer.is_none()
        {
            let passed = d.schedule.switch_times().filter(|&s| s > 0.0 && s <= t).count();
            let marked = self.switch_marks.len();
            if passed > marked && self.sim.target_path().is_some() {
                self.switch_marks.push([o.x, o.y, t]);
            }
        }
    }

    fn mark_change(&mut self) {
        // A drag changes things every frame: one mark per half second is enough.
        let t = self.sim.t();
        if self.change_marks.last().is_none_or(|&last| t - last > 0.5) {
            self.change_marks.push(t);
        }
        let o = self.sim.observe();
        self.energy_ref = o.energy;
        self.work_ref = o.work;
        self.record();
    }

    fn record(&mut self) {
        let o = self.sim.observe();
        let t = self.sim.t();
        self.trail().push(o.x, o.y, t);
        self.history.push_back(HistoryPoint {
            t,
            energy: o.energy,
            p1: o.p1,
            p2: o.p2,
            r: o.r,
            r_target: self.sim.r_target(),
        });
        if let Some(twin) = &mut self.twin {
            twin.record(self.history_span);
        }
        let keep_from = t - self.history_span;
        // A ring: dropping the oldest sample costs nothing (a Vec would shift
        // the whole window for every sample at high speed).
        while self.history.front().is_some_and(|h| h.t < keep_from) {
            self.history.pop_front();
        }
    }

    /// One single step of [`SAMPLE_DT`] (the "step" button, also while paused).
    pub fn single_step(&mut self) {
        self.advance_by(SAMPLE_DT, FRAME_BUDGET);
    }

    /// Advances by `real_dt * speed` of simulated time, sampling every
    /// [`SAMPLE_DT`], stopping early if the frame's CPU budget runs out.
    pub fn frame(&mut self, real_dt: f64, budget: Duration) -> FrameReport {
        self.refresh_past(false);
        if !self.playing || self.error.is_some() {
            return FrameReport::default();
        }
        // A long pause (hidden tab) must not turn into a burst of work.
        let real_dt = real_dt.clamp(0.0, 0.1);
        self.advance_by(real_dt * self.speed, budget)
    }

    fn advance_by(&mut self, dt: f64, budget: Duration) -> FrameReport {
        let start = Instant::now();
        let t0 = self.sim.t();
        let goal = t0 + dt;
        let mut report = FrameReport::default();
        while self.sim.t() < goal {
            let t = self.next_sample.max(self.sim.t()).min(goal);
            if let Err(e) = self.sim.advance_to(t) {
                self.error = Some(format!("{e}; the sleigh stays at its last valid state (reset to go on)"));
                self.playing = false;
                break;
            }
            if let Some(twin) = &mut self.twin {
                twin.advance_to(self.sim.t());
            }
            self.after_advance();
            if t >= self.next_sample {
                self.record();
                report.samples += 1;
                self.next_sample = t + SAMPLE_DT;
            }
            if start.elapsed() > budget {
                report.lagging = self.sim.t() < goal;
                break;
            }
        }
        report.advanced = self.sim.t() - t0;
        self.lagging = report.lagging;
        report
    }
}

/// Used only if the preset table were empty: the scenario file's example.
fn fallback_scenario() -> Scenario {
    Scenario {
        params: Params::default(),
        initial: crate::sim::Initial { p1: 1.0, p2: 1.0, r: 1.0, r_dot: 0.0, x: 0.0, y: 0.0, theta: 0.0 },
        mode: Mode::Free,
        t_start: 0.0,
        t_end: 200.0,
        samples: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_advance_by_speed_and_sample_the_trail() {
        let mut lab = Lab::from_preset(presets::DEFAULT_PRESET);
        lab.speed = 10.0;
        let r = lab.frame(1.0 / 60.0, Duration::from_secs(1));
        assert!((r.advanced - 10.0 / 60.0).abs() < 1e-12);
        assert!(r.samples >= 8);
        assert!(lab.trail().len() > 1);
        lab.playing = false;
        assert_eq!(lab.frame(1.0 / 60.0, Duration::from_secs(1)).advanced, 0.0);
    }

    #[test]
    fn a_live_change_keeps_velocities_and_marks_the_energy() {
        let mut lab = Lab::from_preset(presets::DEFAULT_PRESET);
        lab.frame(0.05, Duration::from_secs(1));
        let before = lab.observe();
        let p = Params { A: 3.0, ..lab.scenario.params };
        lab.set_params(p).unwrap();
        let after = lab.observe();
        assert!((before.omega - after.omega).abs() < 1e-12 && (before.u - after.u).abs() < 1e-12);
        assert_eq!(lab.change_marks.len(), 1);
        assert_eq!(lab.energy_ref, after.energy);
        let bad = Params { A: -1.0, ..p };
        assert_eq!(lab.set_params(bad).unwrap_err().field, "params.A");
        assert_eq!(lab.sim().model().params.A, 3.0, "the last valid state stays");
    }

    #[test]
    fn a_schedule_marks_its_switches_on_the_trail() {
        let mut lab = Lab::from_preset("fig-4.2.6");
        for _ in 0..400 {
            lab.frame(0.1, Duration::from_secs(1));
        }
        // 40 s: the switches at 10 and 30 have passed, the one at 100 has not.
        let times: Vec<f64> = lab.switch_marks.iter().map(|m| m[2]).collect();
        assert_eq!(times.len(), 2, "{times:?}");
        assert!((times[0] - 10.0).abs() <= SAMPLE_DT && (times[1] - 30.0).abs() <= SAMPLE_DT, "{times:?}");
        lab.reset();
        assert!(lab.switch_marks.is_empty());
    }

    #[test]
    fn steering_needs_the_mass_and_moving_it_by_hand_takes_over() {
        let mut lab = Lab::from_preset("fig-4.2.1");
        lab.steer_to([5.0, 5.0]).unwrap();
        lab.frame(0.1, Duration::from_secs(1));
        assert!(lab.steering());
        lab.move_mass(0.5, false);
        assert!(lab.steer.is_none(), "the user took over");
        let p = Params { m: 0.0, ..lab.scenario.params };
        lab.set_params(p).unwrap();
        assert_eq!(lab.steer_to([5.0, 5.0]).unwrap_err().field, "params.m");
    }

    #[test]
    fn grabbing_the_mass_holds_it_until_release() {
        let mut lab = Lab::from_preset("fig-3.4.7");
        lab.move_mass(0.5, true);
        lab.frame(0.1, Duration::from_secs(1));
        assert_eq!(lab.observe().r, 0.5);
        lab.release_mass();
        lab.speed = 10.0;
        lab.frame(0.1, Duration::from_secs(1));
        assert_ne!(lab.observe().r, 0.5, "the spring moves it again");
    }
}
