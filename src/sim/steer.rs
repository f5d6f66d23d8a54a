//! Steering by the internal mass alone: a receding-horizon controller that moves
//! the actuator's target, within bounds and a rate limit, to bring the contact
//! point to a goal.
//!
//! Why it works (MODEL.md's last section): with the mass held at r every motion
//! tends to a circle of radius `-I13(r) / I23`, or a line when `I23 = 0`; moving
//! the mass changes where that limit lies, and moving it across `I13 = 0`
//! reverses the direction of travel. Which limit a given move leads to depends on
//! the transient, which has no useful closed form once the mass moves, so the
//! controller asks the simulation: every re-plan it predicts, on clones of the
//! running [`Simulation`], what each candidate command sequence does over a
//! horizon, scores the predicted path by how soon it reaches the goal (or how
//! close it gets, and when), and starts the best one. Re-planning every fraction
//! of a second turns this one-step choice into a feedback law: the moment a
//! switch aims the sleigh at the goal is found to within the re-plan interval.

use glam::DVec2;

use crate::sim::clock::stopwatch;

use super::FieldError;
use crate::sim::integrate::dop853::Tolerance;
use crate::sim::model::actuator::TargetPath;
use crate::sim::model::dynamics::Drive;
use crate::sim::motion::simulation::Simulation;

// The search links argmin, and through its clock (web-time) the page's
// JavaScript bindings: the bare wasm32 core, which the Node benchmark loads
// with no JavaScript at hand, plans without it (it has no clock either).
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
mod search;
#[cfg(all(target_arch = "wasm32", not(feature = "app")))]
#[path = "steer/no_search.rs"]
mod search;
use search::PlanSearch;
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
mod strokes;
#[cfg(all(target_arch = "wasm32", not(feature = "app")))]
use search as strokes;
use strokes::{STROKE_WINDOW, STROKE_WINDOW_MIN, StrokeSearch};
mod pump;
mod trials;
mod walk;
use pump::PumpSearch;
pub use trials::{CHECK_DT, Outcome, actuated, median, median_time, random_goals, steer_route, steer_to};
use walk::Circles;

/// Where the controller may put the target, and how fast it may move it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Limits {
    pub r_min: f64,
    pub r_max: f64,
    /// Largest |d r_target / dt|, per second.
    pub rate: f64,
}

/// Bound on |r_min|, |r_max| (the parameters' own bound would allow absurd plans).
pub const R_LIMIT: f64 = 1e3;
/// Allowed rate limits, per second.
pub const RATE_RANGE: (f64, f64) = (1e-3, 1e3);
/// Allowed capture radii.
pub const CAPTURE_RANGE: (f64, f64) = (1e-3, 1e3);

impl Default for Limits {
    fn default() -> Self {
        Self { r_min: -3.0, r_max: 3.0, rate: 1.0 }
    }
}

impl Limits {
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        let field = |name: &str| if prefix.is_empty() { name.to_string() } else { format!("{prefix}.{name}") };
        for (name, v) in [("r_min", self.r_min), ("r_max", self.r_max)] {
            if !(v.is_finite() && v.abs() <= R_LIMIT) {
                return Err(FieldError::new(field(name), format!("must be a number in [-{R_LIMIT}, {R_LIMIT}]")));
            }
        }
        if self.r_min >= self.r_max {
            return Err(FieldError::new(field("r_max"), "must be greater than r_min"));
        }
        let (lo, hi) = RATE_RANGE;
        if !(self.rate.is_finite() && (lo..=hi).contains(&self.rate)) {
            return Err(FieldError::new(field("rate"), format!("must be a number in [{lo}, {hi}] per second")));
        }
        Ok(())
    }

    pub fn clamp(&self, r: f64) -> f64 {
        r.clamp(self.r_min, self.r_max)
    }
}

/// How the controller plans. The defaults are what `sleigh steer` and the app use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    pub limits: Limits,
    /// The goal counts as reached when the contact point is this close.
    pub capture: f64,
    /// Seconds each candidate is predicted ahead.
    pub horizon: f64,
    /// Seconds between re-plans.
    pub replan_every: f64,
    /// Evenly spaced target levels tried in [r_min, r_max] (plus the level where
    /// I13 = 0, if it lies inside, and the current command).
    pub levels: usize,
    /// Tolerance of the predictions: looser than the running sleigh's, since
    /// every re-plan starts again from the true state.
    pub tol: Tolerance,
    /// Whether to pump energy in first, and scale the horizon with the speed.
    pub planner: Planner,
}

/// How the controller goes about a goal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Planner {
    /// Pump energy in first where that pays, then steer, with the horizon and
    /// the turn allowance scaled to the speed. A swing of the mass between
    /// r_min and the middle of the bounds puts kinetic energy into the sleigh
    /// (on fig-4.4.1 ten times over in 150 s). At the first update the
    /// controller plays candidate swings ahead with the integrator and, for
    /// each pumping time, estimates the time still to go from where the swing
    /// leaves the sleigh with the held-mass closed form ([`Circles`]; a
    /// straight-line sleigh by distance over speed); it pumps for the best
    /// total, or not at all. The steering's weights were tuned at the
    /// chapter-4 presets' start energy ([`T_REF`]): a faster sleigh runs the
    /// same path in less time, so its horizon and turn allowance shrink by the
    /// ratio of the speeds. On a rotated blade every re-plan also tries the
    /// closed form's walk to the goal as a multi-switch candidate, and a grid
    /// of two-switch plans ([`SWITCH_DELAYS`], scaled like the horizon once
    /// pumped); where the circles turn both ways the walk scores the
    /// predictions ([`Controller::walks`]). Every re-plan ends with a search
    /// over the switch times and levels of a two-switch plan ([`PlanSearch`]),
    /// warm-started from the plan being played.
    #[default]
    Pump,
    /// Steer at once with the fixed weights: the controller of earlier
    /// versions, kept to compare.
    Steer,
}

impl Planner {
    pub const NAMES: [&'static str; 2] = ["pump", "steer"];

    pub fn parse(s: &str) -> Result<Self, FieldError> {
        match s {
            "pump" => Ok(Self::Pump),
            "steer" => Ok(Self::Steer),
            _ => Err(FieldError::new("planner", format!("must be one of {}, got {s:?}", Self::NAMES.join(", ")))),
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Self {
            limits: Limits::default(),
            capture: 0.5,
            horizon: 40.0,
            replan_every: 0.25,
            levels: 9,
            tol: Tolerance::new(1e-7, 1e-9),
            planner: Planner::default(),
        }
    }
}

impl Config {
    pub fn validate(&self) -> Result<(), FieldError> {
        self.limits.validate("")?;
        let (lo, hi) = CAPTURE_RANGE;
        if !(self.capture.is_finite() && (lo..=hi).contains(&self.capture)) {
            return Err(FieldError::new("capture", format!("must be a number in [{lo}, {hi}]")));
        }
        Ok(())
    }
}

/// Seconds between the predicted points kept for drawing and scoring.
const SAMPLE_DT: f64 = 0.25;
/// How much a metre still to go weighs against a second, in units of the time
/// the sleigh needs to cover it: more than 1, since it must still turn.
const DISTANCE_WEIGHT: f64 = 2.0;
/// What a sleigh heading straight away from the goal pays for turning round, in
/// seconds (of the order of a reversal's duration on the chapter-4 presets).
const TURN_TIME: f64 = 30.0;
/// The kinetic energy the weights above were tuned at: the chapter-4 presets'
/// at their start (fig-4.2.1 0.103, fig-4.4.1 0.094).
pub const T_REF: f64 = 0.1;
/// The least [`Controller::pace`]: a sleigh 5 times as fast as at [`T_REF`] or
/// more keeps a horizon of a fifth.
const PACE_MIN: f64 = 0.2;
/// When a two-switch candidate of [`Planner::Pump`] (on a rotated blade)
/// switches to its second level, seconds after the re-plan, times
/// [`Controller::pace`]: a grid over every other of the levels and these
/// delays (60 more candidates at 9 levels, about ten times the re-plan's time;
/// STEERING.md measures it).
const SWITCH_DELAYS: [f64; 3] = [3.0, 8.0, 15.0];
/// Steps one prediction may take (a stiff configuration must not stall a frame).
const PREDICTION_STEPS: u64 = 20_000;

/// One candidate's predicted outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// The command sequence `[[t, r], ...]` (rate-limited when played).
    pub commands: Vec<[f64; 2]>,
    /// Predicted contact points every [`SAMPLE_DT`], from now.
    pub points: Vec<DVec2>,
    /// Estimated seconds to the goal (lower is better).
    pub cost: f64,
    /// Closest predicted approach and when.
    pub closest: f64,
    pub closest_t: f64,
    /// When the prediction enters the capture radius, if it does.
    pub hit: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status {
    Steering,
    /// Reached at time t; the mass then goes where I13 = 0 (clamped to the
    /// bounds): a rotated blade then circles by the goal as tightly as the bounds
    /// allow (radius 0 inside them), a straight one freezes its current circle.
    Reached {
        t: f64,
    },
}

/// What one [`Controller::update`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    Nothing,
    Replanned,
    Reached,
}

#[derive(Clone, Debug)]
pub struct Controller {
    pub goal: DVec2,
    pub config: Config,
    pub status: Status,
    /// The plan being played, as predicted when it was chosen.
    pub prediction: Option<Prediction>,
    next_plan: f64,
    /// CPU milliseconds of every re-plan so far (NaN where there is no clock),
    /// summed over the frames a spread-out plan took.
    pub plan_ms: Vec<f64>,
    /// Calls of [`Controller::update_within`] that predicted candidates, per
    /// re-plan: the frames it was spread over (1 where it ran at once).
    pub plan_frames: Vec<usize>,
    /// The re-plan in progress, when a frame budget spreads it over frames.
    planning: Option<Box<Planning>>,
    /// Whether [`Planner::Pump`] has chosen whether to pump (at the first update).
    pump_chosen: bool,
    /// That choice under way, when a frame budget spreads it over frames.
    pump_search: Option<Box<PumpSearch>>,
    /// Until when the pump plays (the chosen swing, then searched strokes,
    /// which may end it sooner); then steering starts.
    pub pump_until: Option<f64>,
    /// Pump windows played with searched strokes, and the CPU milliseconds
    /// the searches took in all (NaN where there is no clock).
    pub stroke_windows: usize,
    pub stroke_ms: f64,
    /// While it pumps: the search for the strokes of its next window, and
    /// that window's start (the swing plays the first).
    strokes: Option<Box<StrokeSearch>>,
    next_window: f64,
    /// When the choice to pump expected the goal to be reached.
    pump_arrival: f64,
    /// Whether the goal was near when steering began ([`Controller::is_near`]):
    /// decided at the first update.
    near: Option<bool>,
    /// [`Controller::walks`]' circles for the model and limits they were
    /// found for: finding the walking cycle searches pairs of levels, and
    /// every prediction asks.
    walk_cache: std::cell::RefCell<Option<(crate::sim::model::dynamics::Model, Limits, Option<Circles>)>>,
}

/// A re-plan under way: the candidates still to predict from a snapshot of the
/// sleigh taken when it was due, and the best so far.
#[derive(Clone, Debug)]
struct Planning {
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

    fn distance(&self, sim: &Simulation) -> f64 {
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
        if self.status != Status::Steering || !matches!(sim.drive(), Drive::Actuated { .. }) {
            return Event::Nothing;
        }
        let t = sim.t();
        if self.distance(sim) <= self.config.capture {
            self.status = Status::Reached { t };
            let stop = self.config.limits.clamp(zero_i13(sim));
            let now = sim.r_target().unwrap_or(stop);
            sim.set_target_path(TargetPath::rate_limited(t, now, &[[t, stop]], self.config.limits.rate));
            self.prediction = None;
            self.planning = None;
            return Event::Reached;
        }
        if self.near.is_none() {
            self.near = Some(self.is_near(sim));
        }
        if !self.pump_chosen && self.config.planner == Planner::Pump {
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
        let now = sim.r_target().unwrap_or(0.0);
        sim.set_target_path(TargetPath::rate_limited(t, now, &best.commands, self.config.limits.rate));
        self.prediction = Some(best);
        self.next_plan = p.from.t() + self.config.replan_every;
        Event::Replanned
    }

    /// While pumping until `end`: searches the next window's strokes (a
    /// score at a time while `more()` allows) and, when found in time and
    /// better than the plan being played, plays them from the window's start.
    /// A window the sleigh has already reached (the app at high speed) is
    /// skipped: the plan being played goes on there.
    fn pump_strokes(&mut self, sim: &mut Simulation, end: f64, more: &mut dyn FnMut() -> bool) -> Event {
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
    fn start_planning(&self, sim: &Simulation) -> Box<Planning> {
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
    fn advance_planning(&self, p: &mut Planning, late: bool, more: &mut dyn FnMut() -> bool) -> (bool, bool) {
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
    fn keeps(&self, sim: &Simulation) -> bool {
        self.prediction.as_ref().is_some_and(|p| p.commands.iter().any(|c| c[0] <= sim.t()))
    }

    /// The command sequences a re-plan tries: the rest of the plan being played,
    /// then each level held from now on.
    fn candidates(&self, sim: &Simulation) -> Vec<Vec<[f64; 2]>> {
        let t = sim.t();
        let lim = self.config.limits;
        let mut levels: Vec<f64> = (0..self.config.levels.max(2))
            .map(|i| lim.r_min + (lim.r_max - lim.r_min) * i as f64 / (self.config.levels.max(2) - 1) as f64)
            .collect();
        let flip = zero_i13(sim);
        if flip > lim.r_min && flip < lim.r_max {
            levels.push(flip);
        }
        // Keep the plan being played (its remaining commands) in the running.
        let mut candidates: Vec<Vec<[f64; 2]>> = Vec::with_capacity(levels.len() + 1);
        if let Some(p) = &self.prediction {
            let rest: Vec<[f64; 2]> = p.commands.iter().copied().filter(|c| c[0] > t).collect();
            let current = p.commands.iter().rev().find(|c| c[0] <= t).map(|c| c[1]);
            if let Some(r) = current {
                let mut keep = vec![[t, r]];
                keep.extend(rest);
                candidates.push(keep);
            }
        }
        candidates.extend(levels.iter().map(|&r| vec![[t, r]]));
        let walks = self.walks(sim);
        // Two-switch candidates: one level for a while, then another, on a
        // rotated blade; a pumped sleigh, faster, switches sooner, as its
        // horizon shrinks (STEERING.md: every pumped goal of fig-4.4.1's 32
        // sooner with them; on straight blades they gained less and lost one).
        if walks.is_some() {
            let pace = self.pace(sim);
            let some: Vec<f64> = levels.iter().copied().take(self.config.levels.max(2)).step_by(2).collect();
            for &a in &some {
                for &b in some.iter().filter(|&&b| b != a) {
                    candidates.extend(SWITCH_DELAYS.iter().map(|&delay| vec![[t, a], [t + pace * delay, b]]));
                }
            }
        }
        // A multi-switch candidate: the closed form's walk over the horizon.
        if let Some(c) = walks {
            let horizon = self.horizon() * self.pace(sim);
            let plan: Vec<[f64; 2]> =
                c.walk_plan(sim, self.goal, horizon).into_iter().map(|[t, r]| [t, lim.clamp(r)]).collect();
            if !plan.is_empty() {
                candidates.push(plan);
            }
        }
        candidates
    }

    /// Plays `commands` on a clone of `sim` over the horizon and scores the path.
    pub fn predict(&self, sim: &Simulation, commands: Vec<[f64; 2]>) -> Prediction {
        let cfg = &self.config;
        let t0 = sim.t();
        let mut s = self.ahead(sim, PREDICTION_STEPS);
        let now = s.r_target().unwrap_or(0.0);
        s.set_target_path(TargetPath::rate_limited(t0, now, &commands, cfg.limits.rate));
        let speed = speed_scale(&s);
        let pace = self.pace(&s);
        let walk_score = self.walks(&s).filter(Circles::both_senses);
        let mut points = vec![position(&s)];
        let d0 = self.distance(&s);
        let (mut closest, mut closest_t, mut hit) = (d0, t0, None);
        let n = (self.horizon() * pace / SAMPLE_DT).ceil() as usize;
        for i in 1..=n {
            let t = t0 + i as f64 * SAMPLE_DT;
            if s.advance_to(t).is_err() {
                break;
            }
            points.push(position(&s));
            let d = self.distance(&s);
            if d < closest {
                (closest, closest_t) = (d, t);
            }
            if d <= cfg.capture {
                hit = Some(t);
                break;
            }
        }
        let cost = match hit {
            Some(th) => th - t0,
            None => {
                s.t() - t0
                    + match &walk_score {
                        Some(c) => self.walk_to_go(c, &s),
                        None => self.cost_to_go(&s, speed, pace),
                    }
            }
        };
        Prediction { commands, points, cost, closest, closest_t, hit }
    }

    /// A clone of `sim` to predict on: at the controller's tolerance, and
    /// allowed `steps` more integrator steps (a prediction that stalls fails
    /// instead of hanging the frame).
    fn ahead(&self, sim: &Simulation, steps: u64) -> Simulation {
        let mut s = sim.clone();
        s.set_tolerance(self.config.tol);
        let st = s.stats();
        s.set_max_steps(st.accepted + st.rejected + steps);
        s
    }

    /// Estimated seconds to come back to the goal after passing it at distance `d`.
    fn miss(&self, d: f64, speed: f64, pace: f64) -> f64 {
        TURN_TIME * pace + DISTANCE_WEIGHT * (d - self.config.capture).max(0.0) / speed
    }

    /// The horizon before [`Controller::pace`] scales it: the configured one,
    /// [`LONG_HORIZON`] times that once the controller has pumped or for a
    /// near goal.
    fn horizon(&self) -> f64 {
        if self.pump_until.is_some() || self.near == Some(true) {
            self.config.horizon * LONG_HORIZON
        } else {
            self.config.horizon
        }
    }

    /// Whether the goal is near for [`Planner::Pump`] on a rotated blade:
    /// closer than [`NEAR_GOAL`] times the widest held circle's radius, so
    /// one loop of the circles reaches it.
    fn is_near(&self, s: &Simulation) -> bool {
        self.walks(s).is_some_and(|c| self.distance(s) < NEAR_GOAL * c.ra.abs().max(c.rb.abs()))
    }

    /// The factor on the horizon and the turn allowance: 1 for [`Planner::Steer`]
    /// and for a sleigh no faster than at [`T_REF`], else the ratio of the
    /// speeds, sqrt(T_REF / T), down to [`PACE_MIN`].
    fn pace(&self, s: &Simulation) -> f64 {
        if self.pump_until.is_none() {
            return 1.0;
        }
        // All the kinetic energy, the mass's motion on the blade too: the
        // locked part alone swings while the mass moves.
        let o = s.observe();
        let kinetic = o.energy - 0.5 * s.model().params.k * o.r * o.r;
        (T_REF / kinetic.max(1e-12)).sqrt().clamp(PACE_MIN, 1.0)
    }

    /// Estimated seconds from the end of a prediction to the goal. The motion
    /// there is continued along its osculating circle (or line) to the point
    /// nearest the goal: if that point is within the capture radius, the time to
    /// it is the cost; else the sleigh will have to come back, which costs
    /// [`TURN_TIME`] plus the distance left at [`DISTANCE_WEIGHT`] times the
    /// straight-line speed. A sleigh heading away pays up to a second turn.
    fn cost_to_go(&self, s: &Simulation, speed: f64, pace: f64) -> f64 {
        let cfg = &self.config;
        let o = s.observe();
        let miss = |d: f64| self.miss(d, speed, pace);
        let g = self.goal - o.position();
        let d = g.length();
        if o.u.abs() <= 1e-9 || o.u.is_nan() {
            return miss(d) + TURN_TIME * pace;
        }
        let e1 = o.heading();
        let dir = e1 * o.u.signum();
        let curvature = o.omega / o.u;
        let (near, time) = if curvature.abs() * d < 1e-3 {
            let along = g.dot(dir);
            let across = g.perp_dot(dir).abs();
            if along < 0.0 {
                // Heading away: a second turn, in proportion to the angle beyond 90 degrees.
                let beyond = across.atan2(along) / std::f64::consts::FRAC_PI_2 - 1.0;
                return miss(d) + TURN_TIME * pace * beyond;
            }
            (across, along / o.u.abs())
        } else {
            // The centre of curvature is P + (u / omega) e2; P turns about it at omega.
            let radius = o.u / o.omega;
            let centre = o.position() + radius * e1.perp();
            let dc = self.goal.distance(centre);
            let a_now = (o.position() - centre).to_angle();
            let a_goal = (self.goal - centre).to_angle();
            let swept = ((a_goal - a_now) * o.omega.signum()).rem_euclid(std::f64::consts::TAU);
            ((dc - radius.abs()).abs(), swept / o.omega.abs())
        };
        if near <= cfg.capture { time } else { time + miss(near) }
    }
}

/// The kinetic energy of the sleigh moving with its mass locked where it is,
/// 1/2 xi^T I(r) xi on the blade's constraint: kept while the mass is held.
pub fn locked_kinetic_energy(s: &Simulation) -> f64 {
    let o = s.observe();
    let i = s.model().inertia.locked(o.r);
    0.5 * (i.I11 * o.omega * o.omega + 2.0 * i.I12 * o.omega * o.u + i.I22 * o.u * o.u)
}

/// The factor on the horizon once pumped, and for a near goal ([`NEAR_GOAL`]):
/// a sleigh pumped up to speed, or one that may have to loop round to a goal
/// close by, looks further ahead (60 s at the default 40, before the pace's
/// scaling). On fig-4.4.1's 32 goals its 11 pumped goals arrived 12.3 s sooner
/// on average, and its 9 near goals 24.3 s sooner in all; for every goal it
/// lost the mid-range ones (STEERING.md).
const LONG_HORIZON: f64 = 1.5;
/// A goal nearer than this many times the widest held circle's radius (the
/// circle's diameter: 9.7 on fig-4.4.1, 6.4 at alpha = 0.5 in the fluid) is
/// near, and planned for with [`LONG_HORIZON`].
const NEAR_GOAL: f64 = 2.0;
/// The straight-line estimate's allowance for turning: the distance over the
/// speed times this (about what fig-4.2.1's goals took).
const LINE_DETOUR: f64 = 1.5;

impl Controller {
    /// The estimated seconds from `s` to the goal if the mass were held now and
    /// the sleigh then steered: the closed form's walk ([`Circles::walk_time`])
    /// on a rotated blade, the distance over the straight-line speed (with
    /// [`LINE_DETOUR`]) on a straight one.
    fn estimate_to_go(&self, s: &Simulation) -> f64 {
        // Only [`Planner::Pump`] estimates, so its cached circles serve.
        match self.walks(s) {
            Some(c) => self.walk_to_go(&c, s),
            None => {
                let t_kin = locked_kinetic_energy(s).max(1e-12);
                let o = s.observe();
                let i22 = s.model().inertia.locked(o.r).I22;
                LINE_DETOUR * self.distance(s) / (2.0 * t_kin / i22).sqrt()
            }
        }
    }

    /// The closed form's walk from `s` to the goal ([`Circles::walk_time`]).
    fn walk_to_go(&self, c: &Circles, s: &Simulation) -> f64 {
        let t_kin = locked_kinetic_energy(s).max(1e-12);
        let o = s.observe();
        c.walk_time(o.position(), o.heading().to_angle(), o.u.signum(), t_kin, self.goal)
    }

    /// The held-mass circles [`Planner::Pump`] plans walks on (a rotated
    /// blade's): their closed-form walk is one more candidate of each re-plan
    /// (several switches over the horizon, [`Circles::walk_plan`]), and where
    /// they turn both ways ([`Circles::both_senses`]) it also scores the
    /// predictions' ends instead of the osculating circle
    /// ([`Controller::cost_to_go`]). `None` for a straight blade and for
    /// [`Planner::Steer`].
    fn walks(&self, s: &Simulation) -> Option<Circles> {
        if self.config.planner != Planner::Pump {
            return None;
        }
        let (model, lim) = (*s.model(), self.config.limits);
        let mut cache = self.walk_cache.borrow_mut();
        match &*cache {
            Some((m, l, c)) if *m == model && *l == lim => *c,
            _ => {
                let c = Circles::new(&model, &lim);
                *cache = Some((model, lim, c));
                c
            }
        }
    }
}

/// Times a re-plan in milliseconds: natively and in the app (whose wasm-bindgen
/// gives the browser's clock); the bare wasm32 core (the benchmark under Node)
/// imports nothing from JavaScript, so it has no clock and reports NaN.
/// Steering needs an internal mass: it is the only control.
pub fn check_steerable(params: &super::Params) -> Result<(), FieldError> {
    if params.m > 0.0 {
        Ok(())
    } else {
        Err(FieldError::new("params.m", "must be > 0 to steer: moving the internal mass is the only control"))
    }
}

/// The mass position where I13 = 0: there the sleigh's direction of travel flips.
pub fn zero_i13(sim: &Simulation) -> f64 {
    let model = sim.model();
    let m = model.params.m;
    if m <= 0.0 {
        return 0.0;
    }
    -model.inertia.locked(0.0).I13 / m
}

/// The speed the sleigh has at its energy on a straight line: the scale that
/// turns distances into times in the score.
fn speed_scale(s: &Simulation) -> f64 {
    let o = s.observe();
    let i22 = s.model().inertia.locked(o.r).I22;
    (2.0 * o.energy.max(0.0) / i22).sqrt().max(1e-3)
}

/// The contact point P of a simulation's state.
fn position(sim: &Simulation) -> DVec2 {
    let y = sim.state();
    DVec2::new(y[0], y[1])
}

/// A preset's sleigh, actuated and then changed by `edit`, from its initial
/// state at the default tolerance: where the controller's tests start.
#[cfg(test)]
fn test_start(name: &str, edit: impl FnOnce(&mut super::Scenario)) -> Simulation {
    let mut s = actuated(&crate::sim::scenario::presets::find(name).unwrap().scenario);
    edit(&mut s);
    let dir = crate::sim::motion::simulation::Direction::Forward;
    Simulation::new(s.params, &s.initial, &s.mode, dir, f64::INFINITY, Tolerance::default())
}

#[cfg(test)]
mod tests {
    use super::search::SEARCH_SEGMENTS;
    use super::*;

    /// A preset's sleigh, actuated, from its initial state at the default tolerance.
    fn start(name: &str) -> Simulation {
        test_start(name, |_| {})
    }

    /// A goal within the widest held circle's diameter on a rotated blade
    /// (9.7 on fig-4.4.1) is planned for with the long horizon from the first
    /// update on; a farther goal, a straight blade and `--planner steer` keep
    /// the configured one.
    #[test]
    fn a_near_goal_on_a_rotated_blade_is_planned_with_the_long_horizon() {
        let horizon = |name: &str, goal: DVec2, planner: Planner| {
            let mut s = start(name);
            let mut ctl = Controller::new(goal, Config { planner, ..Config::default() }).unwrap();
            ctl.update(&mut s);
            assert!(ctl.pump_until.is_none());
            ctl.horizon()
        };
        let h = Config::default().horizon;
        let (near, mid) = (DVec2::new(5.039, 5.3), DVec2::new(-0.211, 11.536));
        assert_eq!(horizon("fig-4.4.1", near, Planner::Pump), h * LONG_HORIZON);
        assert_eq!(horizon("fig-4.4.1", mid, Planner::Pump), h);
        assert_eq!(horizon("fig-4.2.1", near, Planner::Pump), h);
        assert_eq!(horizon("fig-4.4.1", near, Planner::Steer), h);
    }

    /// The candidates of a re-plan: on a rotated blade, the held levels, 60
    /// two-switch plans (every other level, then another, after each of
    /// [`SWITCH_DELAYS`]; once pumped, after those times the pace, here a
    /// sleigh three times as fast) and the walk; on a straight blade, and for
    /// [`Planner::Steer`], the held levels only.
    #[test]
    fn two_switch_plans_are_tried_on_a_rotated_blade_sooner_once_pumped() {
        let two = |c: &Vec<Vec<[f64; 2]>>, t: f64, k: f64| {
            c.iter()
                .filter(|p| {
                    p.len() == 2 && p[0][0] == t && SWITCH_DELAYS.iter().any(|d| (k * d - (p[1][0] - t)).abs() < 1e-12)
                })
                .count()
        };
        let goal = DVec2::new(3.0, -4.0);
        let rotated = start("fig-4.4.1");
        let mut ctl = Controller::new(goal, Config::default()).unwrap();
        let c = ctl.candidates(&rotated);
        assert_eq!(two(&c, rotated.t(), 1.0), 60);
        let lim = Limits::default();
        assert!(c.iter().flatten().all(|&[_, r]| (lim.r_min..=lim.r_max).contains(&r)), "within the bounds");
        ctl.pump_until = Some(10.0);
        assert_eq!(two(&ctl.candidates(&rotated), rotated.t(), 1.0), 60, "at the tuned speed, as before pumping");
        let fast = test_start("fig-4.4.1", |s| (s.initial.p1, s.initial.p2) = (3.0 * s.initial.p1, 3.0 * s.initial.p2));
        let pace = ctl.pace(&fast);
        assert!(pace > 0.3 && pace < 0.4, "three times as fast: pace {pace}");
        assert_eq!(two(&ctl.candidates(&fast), fast.t(), pace), 60, "sooner once pumped");
        let steer_only = Controller::new(goal, Config { planner: Planner::Steer, ..Config::default() }).unwrap();
        assert_eq!(two(&steer_only.candidates(&rotated), rotated.t(), 1.0), 0);
        let straight = start("fig-4.2.1");
        assert_eq!(two(&Controller::new(goal, Config::default()).unwrap().candidates(&straight), straight.t(), 1.0), 0);
    }

    /// The search starts from the re-plan's best candidate and finds a better
    /// plan on a straight blade's near goal: its levels within the bounds at
    /// times that do not go back, and no more predictions than its budget (a
    /// last shrink may score a whole simplex more). `--planner steer` has none.
    #[test]
    fn the_search_refines_the_best_candidate_within_its_budget() {
        let sim = start("fig-4.2.1");
        let ctl = Controller::new(DVec2::new(3.375, -3.866), Config::default()).unwrap();
        let start = ctl
            .candidates(&sim)
            .into_iter()
            .map(|c| ctl.predict(&sim, c))
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .unwrap();
        let mut search = ctl.plan_search(&sim, &start).unwrap();
        let mut best = Some(start.clone());
        assert!(search.run(&ctl, &sim, &mut best, &mut || true), "it finishes when always allowed to go on");
        let n = search.predictions();
        assert!(n <= search.cap(), "{n} predictions");
        let best = best.unwrap();
        assert!(best.cost < start.cost, "searched {} against the best candidate's {}", best.cost, start.cost);
        assert_eq!(best.commands.len(), SEARCH_SEGMENTS);
        let lim = Limits::default();
        assert!(best.commands.iter().all(|&[_, r]| (lim.r_min..=lim.r_max).contains(&r)), "{:?}", best.commands);
        assert!(best.commands.windows(2).all(|w| w[1][0] >= w[0][0]), "{:?}", best.commands);
        assert_eq!(best.commands[0][0], sim.t());
        let old = Controller::new(ctl.goal, Config { planner: Planner::Steer, ..Config::default() }).unwrap();
        assert!(old.plan_search(&sim, &start).is_none());
    }

    /// Spread over frames, one step of planning per call, a re-plan picks the
    /// plan it picks at once: the search keeps its simplex between calls.
    #[test]
    fn a_re_plan_spread_over_calls_picks_the_same_plan() {
        let goal = DVec2::new(3.375, -3.866);
        let (mut at_once, mut spread) = (start("fig-4.4.1"), start("fig-4.4.1"));
        let mut a = Controller::new(goal, Config::default()).unwrap();
        let mut b = a.clone();
        assert_eq!(a.update(&mut at_once), Event::Replanned);
        let mut calls = 0;
        loop {
            calls += 1;
            let mut once = true;
            if b.update_within(&mut spread, &mut || std::mem::take(&mut once)) == Event::Replanned {
                break;
            }
            assert!(calls < 1000);
        }
        assert!(b.plan_frames.len() == 1 && b.plan_frames[0] > 10, "{calls} calls, {:?} frames", b.plan_frames);
        assert_eq!(a.prediction.unwrap().commands, b.prediction.unwrap().commands);
    }

    /// A re-plan spread over so many calls that the sleigh has run on past the
    /// next re-plan's time (the app at high speed) plays its best candidate
    /// without the search, in fewer calls than one on time.
    #[test]
    fn a_late_re_plan_skips_the_search() {
        let frames = |advance: f64| {
            let mut sim = start("fig-4.2.1");
            let mut c = Controller::new(DVec2::new(3.375, -3.866), Config::default()).unwrap();
            for _ in 0..1000 {
                let mut once = true;
                if c.update_within(&mut sim, &mut || std::mem::take(&mut once)) == Event::Replanned {
                    break;
                }
                sim.advance_to(sim.t() + advance).unwrap();
            }
            c.plan_frames.clone()
        };
        let (on_time, late) = (frames(0.0), frames(0.3));
        assert!(on_time.len() == 1 && late.len() == 1, "{on_time:?} {late:?}");
        let levels = Config::default().levels;
        assert!(late[0] <= levels + 2 && on_time[0] > levels + 10, "late {late:?}, on time {on_time:?}");
    }

    /// Walks are planned on a rotated blade's circles, only for
    /// [`Planner::Pump`]; they score predictions where the circles turn both ways.
    #[test]
    fn the_walk_scores_where_circles_turn_both_ways() {
        let sim = |name: &str, alpha: Option<f64>| {
            test_start(name, |s| {
                if let Some(a) = alpha {
                    s.params.alpha = a;
                }
            })
        };
        let ctl = |planner| Controller::new(DVec2::new(20.0, 0.0), Config { planner, ..Config::default() }).unwrap();
        let both = sim("fig-4.2.1", Some(0.5));
        let c = ctl(Planner::Pump).walks(&both).expect("alpha = 0.5 in the fluid has circles");
        assert!(c.both_senses() && c.rb.max(-c.ra) < 3.5, "radii {} .. {}", c.ra, c.rb);
        assert!(ctl(Planner::Steer).walks(&both).is_none());
        let one = ctl(Planner::Pump).walks(&sim("fig-4.4.1", None)).expect("a rotated blade has circles");
        assert!(!one.both_senses(), "fig-4.4.1 turns one way: radii {} .. {}", one.ra, one.rb);
        assert!(ctl(Planner::Pump).walks(&sim("fig-4.2.1", None)).is_none(), "lines");
    }
}
