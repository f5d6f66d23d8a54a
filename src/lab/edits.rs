//! The live changes the app's action path makes to the lab: parameters, initial
//! conditions, the mode, the mass, the time span, speed and tolerance, the twin,
//! the trail, and click-to-go. Each keeps the sleigh running where it can and
//! refuses a bad value with the field's message, changing nothing.

use glam::DVec2;

use crate::lab::live_run::Edit;
use crate::lab::twin::Twin;
use crate::lab::{HISTORY_SPAN, Lab};
use crate::sim::link::SPEED_RANGE;
use crate::sim::model::additions::Gait;
use crate::sim::scenario::Driven;
use crate::sim::scenario::whatif::Change;
use crate::sim::steer;
use crate::sim::{FieldError, Initial, Mode, Params, Scenario, Schedule, Tolerance, scenario::presets};

impl Lab {
    /// What a frame may spend on steering's re-plans (the rest wait a frame).
    pub fn set_plan_budget(&mut self, budget: web_time::Duration) {
        self.plan_budget = budget;
    }

    pub fn set_speed(&mut self, speed: f64) {
        if speed.is_finite() {
            self.speed = SPEED_RANGE.clamp(speed);
        }
    }

    /// The integrator's relative tolerance (absolute: 1% of it); invalid ones are ignored.
    pub fn set_tolerance(&mut self, rtol: f64) {
        let tol = Tolerance::new(rtol, rtol * 1e-2);
        if tol.validate().is_ok() {
            self.tol = tol;
            self.edit(Edit::Tolerance(tol));
        }
    }

    /// The scenario's time span: `past` seconds before 0 (the past trail, and the
    /// CSV's first rows) and up to `t_end`. Refused with the field's message.
    pub fn set_span(&mut self, past: f64, t_end: f64) -> Result<(), FieldError> {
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
        }
        Ok(())
    }

    /// Changes the running sleigh's parameters at once, keeping its velocities.
    /// Invalid values are refused with the field's message; nothing changes then.
    pub fn set_params(&mut self, params: Params) -> Result<(), FieldError> {
        params.validate("params")?;
        if params == self.sim().model().params {
            return Ok(());
        }
        self.scenario.params = params;
        self.preset = None;
        self.edit(Edit::Params(params));
        self.mark_change();
        Ok(())
    }

    /// Another body for the running sleigh (its numbers computed once, see
    /// `sim::model::shape`); another shape's A, B become its half extents (they size the
    /// drawing). With `keep_place` (an outline edited in the scene) a, b follow the
    /// centroid, so the vertices not moved stay where they are.
    pub fn set_body(&mut self, body: &crate::sim::model::shape::Body, keep_place: bool) -> Result<(), FieldError> {
        use crate::sim::model::shape::{Body, intern};
        let before = self.sim().model().params;
        let r = intern(body)?;
        let mut p = Params { body: r, ..before };
        match (body, r.shaped()) {
            (Body::Ellipse { A, B }, _) => (p.A, p.B) = (*A, *B),
            (_, Some(s)) => {
                (p.A, p.B) = (s.half_extent[0].max(1e-3), s.half_extent[1].max(1e-3));
                let old = before.body.shaped().and_then(|o| o.centroid);
                if let (true, Some(old), Some(new)) = (keep_place, old, s.centroid) {
                    (p.a, p.b) = (p.a + new[0] - old[0], p.b + new[1] - old[1]);
                }
            }
            _ => {}
        }
        self.set_params(p)
    }

    /// New initial conditions (a driven schedule holds the new r); the sleigh resets.
    pub fn set_initial(&mut self, initial: Initial) -> Result<(), FieldError> {
        let mut s = self.scenario.clone();
        s.initial = initial;
        if let Mode::Driven(d) = &mut s.mode {
            d.schedule = Schedule::constant(initial.r);
        }
        s.validate()?;
        self.scenario = s;
        self.preset = None;
        self.reset();
        Ok(())
    }

    /// Free spring or driven actuator; the sleigh resets to apply it.
    pub fn set_mode(&mut self, mode: Mode) -> Result<(), FieldError> {
        let s = Scenario { mode, ..self.scenario.clone() };
        s.validate()?;
        self.scenario = s;
        self.preset = None;
        self.reset();
        Ok(())
    }

    /// The r control: in driven mode a new target; in free mode the mass is grabbed
    /// and held at r while `holding`, then handed back to the spring.
    pub fn move_mass(&mut self, r: f64, holding: bool) {
        if !r.is_finite() {
            return;
        }
        // The user takes over from click-to-go.
        self.steering.cancel(self.main.sim_mut());
        self.edit(Edit::PlaceMass { r, hold: holding });
        if self.driven().is_none() {
            self.mark_change();
        }
    }

    /// The mass's gait, live, in the scenario too (so a link or a reset keeps
    /// it): swimming by hand moves its bias and amplitude.
    pub fn set_gait(&mut self, gait: Option<Gait>) -> Result<(), FieldError> {
        let Some(gait) = gait else {
            if let Mode::Driven(d) = &mut self.scenario.mode {
                d.gait = None;
            }
            let r = self.sim().r_target().unwrap_or(self.observe().r);
            self.move_mass(r, false);
            return Ok(());
        };
        gait.validate("mode.driven.gait")?;
        let Mode::Driven(d) = &mut self.scenario.mode else {
            return Err(FieldError::new("mode.driven.gait", "only in driven mode"));
        };
        if self.scenario.t_start != 0.0 {
            return Err(FieldError::new("mode.driven.gait", "needs t_start = 0 (a gait runs forward from 0)"));
        }
        d.gait = Some(gait);
        d.schedule = Default::default();
        self.steering.cancel(self.main.sim_mut());
        self.edit(Edit::Gait(gait));
        Ok(())
    }

    pub fn release_mass(&mut self) {
        self.edit(Edit::Release);
    }

    /// Starts a "what if" twin from the running state (replacing any other).
    pub fn start_twin(&mut self, change: Change) -> Result<(), FieldError> {
        let mut twin = Twin::new(self.main.sim(), change)?;
        twin.run.trail().min_distance = self.main.trail().min_distance;
        twin.run.record(HISTORY_SPAN);
        self.twin = Some(twin);
        Ok(())
    }

    pub fn stop_twin(&mut self) {
        self.twin = None;
    }

    /// Trail points closer than `d` (world units) are not kept: the scene asks
    /// for about a pixel at its zoom.
    pub fn set_trail_spacing(&mut self, d: f64) {
        for run in self.runs_mut() {
            run.trail().min_distance = d;
        }
    }

    pub fn clear_trail(&mut self) {
        for run in self.runs_mut() {
            run.trail().clear();
        }
        if let Some(ens) = &mut self.ensemble {
            ens.clear_trail();
        }
    }

    /// Click-to-go: a controller moves the mass's target to bring the contact
    /// point to `goal`. A free-mode sleigh gets an actuator holding the mass where
    /// it is (the mode becomes driven); a new goal replaces the old one.
    pub fn steer_to(&mut self, goal: DVec2) -> Result<(), FieldError> {
        steer::check_steerable(&self.sim().model().params, &self.sim().model().rotor_drive)?;
        self.steering.start(goal, self.main.sim())?;
        self.actuate_and_play();
        Ok(())
    }

    /// Steering's start (click-to-go, a race): a free-mode sleigh gets an
    /// actuator holding the mass where it is (the scenario becomes driven,
    /// holding r0), and the sleigh plays unless its run has failed.
    fn actuate_and_play(&mut self) {
        if self.driven().is_none() && !steer::rotor_gait(&self.scenario) {
            let r = self.scenario.initial.r;
            self.scenario.mode = Mode::Driven(Driven::scheduled(presets::PRESET_WN, Schedule::constant(r)));
            self.preset = None;
            self.edit(Edit::Actuate(presets::PRESET_WN));
        }
        if self.main.error.is_none() {
            self.playing = true;
        }
    }

    /// Race mode: a course of gates from here, to pass by hand; then the
    /// controller flies it from the same start (see `Lab::after_race_sample`).
    pub fn start_race(&mut self) -> Result<(), FieldError> {
        steer::check_steerable(&self.sim().model().params, &self.sim().model().rotor_drive)?;
        self.actuate_and_play();
        self.steering.cancel(self.main.sim_mut());
        self.steering.start_race(self.main.sim());
        Ok(())
    }

    /// After a sample in race mode: the last gate by hand hands the course to
    /// the controller, which starts from the race's start with the gates as its
    /// route. Returns whether it did (the frame then stops advancing).
    pub(super) fn after_race_sample(&mut self) -> bool {
        use crate::lab::race::Event;
        let capture = self.steering.config.capture;
        let Some(race) = &mut self.steering.race else { return false };
        if race.after_sample(self.main.sim(), capture) != Event::HandDone {
            return false;
        }
        let (start, gates) = (race.start.clone(), race.gates.clone());
        self.next_sample = start.t();
        self.main.restart(start);
        for g in gates {
            if let Err(e) = self.add_waypoint(g) {
                self.main.error = Some(e.to_string());
            }
        }
        true
    }

    /// Race mode ends; the sleigh goes on where it is.
    pub fn stop_race(&mut self) {
        self.steering.race = None;
    }

    /// A route: the first waypoint is steered to at once, the others are visited
    /// in order after it, in the same run.
    pub fn add_waypoint(&mut self, goal: DVec2) -> Result<(), FieldError> {
        if self.steering.add_waypoint(goal)? {
            self.steer_to(goal)?;
        }
        Ok(())
    }

    /// Escape: the controller lets go; the mass stays at its target of the moment.
    pub fn cancel_steering(&mut self) {
        self.steering.cancel(self.main.sim_mut());
    }

    pub fn set_steer_config(&mut self, c: steer::Config) -> Result<(), FieldError> {
        self.steering.set_config(c)
    }

    /// Starts a parameter map over the current scenario (replacing any other);
    /// refused with the axis's message.
    pub fn open_map(&mut self, spec: crate::sim::explore::map::MapSpec) -> Result<(), FieldError> {
        spec.validate(&self.scenario)?;
        self.map = Some(crate::sim::explore::map::Map::new(self.scenario.clone(), spec, self.tol));
        self.map_clock = Some(web_time::Instant::now());
        if let Some(w) = &mut self.work {
            // A new map (a zoom box too) cancels the old one's jobs.
            w.forget();
        }
        Ok(())
    }

    pub fn close_map(&mut self) {
        self.map = None;
        if let Some(w) = &mut self.work {
            w.forget();
        }
    }

    /// Loads cell (i, j) of the map's shown grid: its two numbers, the rest as the
    /// scenario the map was made from.
    pub fn load_map_cell(&mut self, i: usize, j: usize) -> Result<(), FieldError> {
        let s = self.map.as_ref().and_then(|m| m.cell_scenario(i, j));
        let s = s.ok_or_else(|| FieldError::new("map", "no map cell there"))?;
        s.validate()?;
        self.load_scenario(s, None, None);
        Ok(())
    }

    /// Starts an orbit diagram over the current scenario (replacing any other).
    pub fn open_orbit(&mut self, spec: crate::sim::explore::orbit::OrbitSpec) -> Result<(), FieldError> {
        spec.validate()?;
        self.orbit = Some(crate::sim::explore::orbit::Orbit::new(self.scenario.clone(), spec, self.tol));
        if let Some(w) = &mut self.work {
            w.forget_orbit();
        }
        Ok(())
    }

    pub fn close_orbit(&mut self) {
        self.orbit = None;
        if let Some(w) = &mut self.work {
            w.forget_orbit();
        }
    }

    /// Loads the sleigh of column `c` of the orbit diagram.
    pub fn load_orbit_column(&mut self, c: usize) -> Result<(), FieldError> {
        let s = self.orbit.as_ref().map(|o| o.column_scenario(c));
        let s = s.ok_or_else(|| FieldError::new("orbit", "no orbit diagram"))?;
        s.validate()?;
        self.load_scenario(s, None, None);
        Ok(())
    }

    /// Records the running sleigh's (and twin's) crossings of a section from now on
    /// (a new section starts empty).
    pub fn record_section(&mut self, spec: crate::lab::live_section::SectionSpec) {
        if self.section.as_ref().is_none_or(|s| s.spec != spec) {
            self.section = Some(crate::lab::live_section::LiveSection { spec, ..Default::default() });
        }
    }

    pub fn stop_section(&mut self) {
        self.section = None;
    }

    /// Starts a sleigh on the section at (x, y) of its plane with the running
    /// sleigh's energy (free mode); the section goes on recording, so the new
    /// orbit's points join the old ones. Refused, saying why, where no such
    /// state exists.
    pub fn seed_section(&mut self, x: f64, y: f64) -> Result<(), String> {
        let spec = self.section.as_ref().map(|s| s.spec).ok_or("no section is being recorded")?;
        let energy = self.observe().energy;
        let initial = crate::sim::explore::section::seed(
            &self.scenario,
            spec.surface,
            spec.direction,
            (spec.x, spec.y),
            (x, y),
            energy,
        )?;
        let s = Scenario { initial, ..self.scenario.clone() };
        s.validate().map_err(|e| e.to_string())?;
        let twin = self.twin.as_ref().map(|t| t.change);
        self.load_scenario(s, None, twin);
        self.playing = true;
        Ok(())
    }

    /// Keeps recording, without the points so far.
    pub fn clear_section(&mut self) {
        if let Some(s) = &mut self.section {
            s.main = Default::default();
            s.twin = Default::default();
        }
    }

    /// An ensemble from the scenario: the lab resets so every member starts at
    /// t = 0 with the sleigh (a member is then `sleigh run` of its scenario).
    pub fn start_ensemble(&mut self, spec: crate::sim::explore::ensemble::EnsembleSpec) -> Result<(), FieldError> {
        let ens = crate::lab::ensemble::Ensemble::new(&self.scenario, spec, self.tol, self.ensemble_workers())?;
        self.replace_ensemble(None);
        self.reset();
        self.replace_ensemble(Some(ens));
        self.record();
        Ok(())
    }

    pub fn stop_ensemble(&mut self) {
        self.replace_ensemble(None);
    }

    /// A new goal ring for the "steer by hand" challenge near the sleigh.
    pub fn start_challenge(&mut self) {
        let (at, t) = (self.observe().position(), self.t());
        self.steering.start_challenge(at, t);
    }

    /// A challenge towards a given goal (the tests place it).
    pub fn set_challenge(&mut self, goal: DVec2) {
        let t = self.t();
        self.steering.set_challenge(goal, t);
    }

    pub(super) fn mark_change(&mut self) {
        // A drag changes things every frame: one mark per half second is enough.
        let t = self.t();
        if self.change_marks.last().is_none_or(|&last| t - last > 0.5) {
            self.change_marks.push(t);
        }
        let o = self.observe();
        self.reference = (o.energy, o.work);
        self.record();
    }

    /// The scenario's whole run as the command line's CSV, at the app's tolerance.
    pub fn run_csv(&self) -> Result<Vec<u8>, String> {
        let traj = crate::sim::run(&self.scenario, self.tol).map_err(|e| e.to_string())?;
        let mut out = Vec::new();
        crate::sim::motion::csv::write(&mut out, &traj).map_err(|e| e.to_string())?;
        Ok(out)
    }
}
