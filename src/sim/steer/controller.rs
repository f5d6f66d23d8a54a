//! The controller's state machine: checking the goal, choosing whether to pump,
//! playing the searched strokes, and re-planning (spread over frames when a
//! frame budget asks).

use glam::DVec2;

use super::pump::PumpSearch;
use super::search::PlanSearch;
use super::strokes::{STROKE_WINDOW, STROKE_WINDOW_MIN};
use super::{Config, Controller, Event, FieldError, Planner, Prediction, SAMPLE_DT, Status, position, zero_i13};
use crate::sim::clock::stopwatch;
use crate::sim::model::actuator::TargetPath;
use crate::sim::motion::simulation::Simulation;

/// A re-plan under way: the candidates still to predict from a snapshot of the
/// sleigh taken when it was due, and the best so far.
#[derive(Clone, Debug)]
pub(super) struct Planning {
    from: Simulation,
    /// In the order they are tried (the first of equal costs wins), reversed.
    left: Vec<Vec<[f64; 2]>>,
    best: Option<Prediction>,
    /// Whether the next candidate is the rest of the plan being played, and
    /// its prediction once made: the search starts from it.
    keep_next: bool,
    kept: Option<Prediction>,
    /// The refinement of the best candidate, once the candidates are done.
    search: Option<PlanSearch>,
    ms: f64,
    frames: usize,
}

impl Controller {
    pub fn new(goal: DVec2, config: Config) -> Result<Self, FieldError> {
        config.validate()?;
        if !goal.is_finite() {
            return Err(FieldError::new("goal", "must be a finite point"));
        }
        Ok(Self {
            goal,
            config,
            status: Status::Steering,
            prediction: None,
            next_plan: f64::NEG_INFINITY,
            plan_ms: Vec::new(),
            plan_frames: Vec::new(),
            planning: None,
            pump_chosen: false,
            pump_search: None,
            pump_until: None,
            strokes: None,
            next_window: f64::INFINITY,
            pump_arrival: f64::NEG_INFINITY,
            near: None,
            stroke_windows: 0,
            stroke_ms: 0.0,
            walk_cache: Default::default(),
        })
    }

    pub(super) fn distance(&self, sim: &Simulation) -> f64 {
        position(sim).distance(self.goal)
    }

    /// Call after every advance of `sim` (the command line every few hundredths
    /// of a second): checks the goal, re-plans when due and hands the chosen plan
    /// to the actuator. Does nothing unless the mass is actuated.
    pub fn update(&mut self, sim: &mut Simulation) -> Event {
        self.update_within(sim, &mut || true)
    }

    /// [`Controller::update`] with a say in how much planning it does now: before
    /// each candidate it asks `more()`, and when told no it keeps the re-plan for
    /// the next call (the app's frame scheduler spreads a re-plan over frames this
    /// way). The candidates are predicted from the state when the re-plan fell
    /// due, and the plan starts when the last is done; with `more` always true
    /// this is one whole re-plan in one call.
    pub fn update_within(&mut self, sim: &mut Simulation, more: &mut dyn FnMut() -> bool) -> Event {
        let Some(lever) = sim.lever() else { return Event::Nothing };
        if self.status != Status::Steering {
            return Event::Nothing;
        }
        let t = sim.t();
        if self.distance(sim) <= self.config.capture {
            self.status = Status::Reached { t };
            // A swimmer holds its gait's mean where it is and swims on.
            let now = sim.command().unwrap_or(0.0);
            let stop = if lever.swims() { now } else { self.config.limits.clamp(zero_i13(sim)) };
            sim.set_command_path(TargetPath::rate_limited(t, now, &[[t, stop]], self.config.limits.rate));
            self.prediction = None;
            self.planning = None;
            return Event::Reached;
        }
        if self.near.is_none() {
            self.near = Some(self.is_near(sim));
        }
        if !self.pump_chosen && self.config.planner == Planner::Pump && !lever.swims() {
            // The choice plays swings ahead (about 2 ms natively in all), a
            // step at a time while the frame has planning time left.
            let elapsed_ms = stopwatch();
            let mut search = self.pump_search.take().unwrap_or_else(|| Box::new(PumpSearch::new(self, sim)));
            let mut done = false;
            let mut stepped = false;
            while !done && more() {
                done = search.step(self);
                stepped = true;
            }
            search.ms += elapsed_ms();
            search.frames += stepped as usize;
            if !done {
                self.pump_search = Some(search);
                return Event::Nothing;
            }
            self.pump_chosen = true;
            if let Some(pump) = search.best {
                let end = pump.commands.last().map_or(t, |c| c[0]);
                let now = sim.r_target().unwrap_or(0.0);
                sim.set_target_path(TargetPath::rate_limited(t, now, &pump.commands, self.config.limits.rate));
                self.next_window = pump.commands.first().map_or(t, |c| c[0]) + STROKE_WINDOW;
                self.pump_arrival = search.t0 + pump.cost;
                self.prediction = Some(pump);
                self.next_plan = end;
                self.pump_until = Some(end);
                self.plan_ms.push(search.ms);
                self.plan_frames.push(search.frames);
                return Event::Replanned;
            }
        }
        if let Some(end) = self.pump_until
            && t < end
            && self.planning.is_none()
        {
            return self.pump_strokes(sim, end, more);
        }
        let mut p = match self.planning.take() {
            Some(p) => p,
            None if t < self.next_plan => return Event::Nothing,
            None => self.start_planning(sim),
        };
        let elapsed_ms = stopwatch();
        // A re-plan spread over so many frames that the sleigh has run on past
        // the next re-plan's time (the app at high speed) is already late: it
        // plays its best candidate rather than refine a plan that grows staler.
        let late = sim.t() - p.from.t() > self.config.replan_every;
        let (done, worked) = self.advance_planning(&mut p, late, more);
        p.ms += elapsed_ms();
        p.frames += worked as usize;
        if !done {
            self.planning = Some(p);
            return Event::Nothing;
        }
        let Some(best) = p.best.take() else { return Event::Nothing };
        self.plan_ms.push(p.ms);
        self.plan_frames.push(p.frames);
        let now = sim.command().unwrap_or(0.0);
        sim.set_command_path(TargetPath::rate_limited(t, now, &best.commands, self.config.limits.rate));
        self.prediction = Some(best);
        self.next_plan = p.from.t() + self.config.replan_every;
        Event::Replanned
    }

    /// While pumping until `end`: searches the next window's strokes (a
    /// score at a time while `more()` allows) and, when found in time and
    /// better than the plan being played, plays them from the window's start.
    /// A window the sleigh has already reached (the app at high speed) is
    /// skipped: the plan being played goes on there.
    pub(super) fn pump_strokes(&mut self, sim: &mut Simulation, end: f64, more: &mut dyn FnMut() -> bool) -> Event {
        let t = sim.t();
        let elapsed_ms = stopwatch();
        let mut search = match self.strokes.take() {
            Some(s) => s,
            None => {
                while self.next_window <= t {
                    self.next_window += STROKE_WINDOW;
                }
                let w0 = self.next_window;
                if end - w0 < STROKE_WINDOW_MIN || !more() {
                    return Event::Nothing;
                }
                match self.stroke_search(sim, w0, (w0 + STROKE_WINDOW).min(end)) {
                    Some(s) => Box::new(s),
                    None => {
                        self.next_window = f64::INFINITY;
                        return Event::Nothing;
                    }
                }
            }
        };
        // Playing what it found ahead (two predictions) is a step of its own.
        if !(search.run(self, more) && more()) {
            self.stroke_ms += elapsed_ms();
            self.strokes = Some(search);
            return Event::Nothing;
        }
        let (w0, w1) = search.span();
        self.next_window = w1;
        let found = if t < w0 { search.better(self) } else { None };
        self.stroke_ms += elapsed_ms();
        let (Some(found), Some(pred)) = (found, self.prediction.as_mut()) else { return Event::Nothing };
        let before = pred.commands.iter().copied().filter(|c| c[0] < w0);
        let after = pred.commands.iter().copied().filter(|c| c[0] >= w1);
        let mut commands: Vec<[f64; 2]> = before.chain(found.commands).collect();
        if w1 >= end - 1e-9 || found.arrival <= self.pump_arrival {
            // The pump's end: the mass held where the strokes leave it. The
            // strokes pump faster than the swing the choice was made with, so
            // the pump ends sooner once stopping is estimated to arrive no
            // later than the choice expected: pumping on would leave the
            // sleigh faster than steering handles (three of fig-4.4.1's 16
            // seeded goals were missed so).
            commands.push([w1, found.r_end]);
            self.pump_until = Some(w1);
            self.next_plan = w1;
            // The plan's estimate (seconds from its start), which the app shows.
            pred.cost = found.arrival - pred.commands.first().map_or(t, |c| c[0]);
        } else {
            commands.extend(after);
        }
        // The path drawn: as predicted up to the window, then the strokes'.
        let t_start = pred.commands.first().map_or(w0, |c| c[0]);
        pred.points.truncate(((w0 - t_start) / SAMPLE_DT).round() as usize + 1);
        pred.points.extend(found.points);
        let now = sim.r_target().unwrap_or(0.0);
        sim.set_target_path(TargetPath::rate_limited(t, now, &commands, self.config.limits.rate));
        pred.commands = commands;
        self.stroke_windows += 1;
        Event::Replanned
    }

    /// Whether a re-plan is under way (spread over frames).
    pub fn planning(&self) -> bool {
        self.planning.is_some()
    }

    /// The best candidate from the simulation's current state (it is not changed).
    pub fn plan(&self, sim: &Simulation) -> Prediction {
        let mut p = self.start_planning(sim);
        self.advance_planning(&mut p, false, &mut || true);
        p.best.expect("at least two levels are always tried")
    }

    /// A re-plan from `sim`'s state: its candidates, none predicted yet.
    pub(super) fn start_planning(&self, sim: &Simulation) -> Box<Planning> {
        let mut left = self.candidates(sim);
        left.reverse();
        Box::new(Planning {
            from: sim.clone(),
            left,
            best: None,
            keep_next: self.keeps(sim),
            kept: None,
            search: None,
            ms: 0.0,
            frames: 0,
        })
    }

    /// Predicts the re-plan's candidates, then (unless `late`) steps the
    /// search, while `more()` allows; whether the re-plan is done, and whether
    /// this call predicted anything.
    pub(super) fn advance_planning(
        &self,
        p: &mut Planning,
        late: bool,
        more: &mut dyn FnMut() -> bool,
    ) -> (bool, bool) {
        let mut worked = false;
        while !p.left.is_empty() && more() {
            let commands = p.left.pop().unwrap_or_default();
            let pred = self.predict(&p.from, commands);
            if std::mem::take(&mut p.keep_next) {
                p.kept = Some(pred.clone());
            }
            if p.best.as_ref().is_none_or(|b| pred.cost < b.cost) {
                p.best = Some(pred);
            }
            worked = true;
        }
        if !p.left.is_empty() {
            return (false, worked);
        }
        let mut searched = true;
        if !late {
            let Planning { from, best, kept, search, .. } = p;
            if search.is_none() {
                *search = kept.as_ref().or(best.as_ref()).and_then(|b| self.plan_search(from, b));
            }
            if let Some(search) = search {
                let before = search.predictions();
                searched = search.run(self, from, best, more);
                worked |= search.predictions() > before;
            }
        }
        (searched, worked)
    }

    /// Whether [`Controller::candidates`] starts with the rest of the plan
    /// being played.
    pub(super) fn keeps(&self, sim: &Simulation) -> bool {
        self.prediction.as_ref().is_some_and(|p| p.commands.iter().any(|c| c[0] <= sim.t()))
    }
}
