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

use super::FieldError;
use super::actuator::TargetPath;
use super::dop853::Tolerance;
use super::dynamics::Drive;
use super::held::{self, Heading};
use super::simulation::Simulation;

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
    /// closed form's walk to the goal as a multi-switch candidate, and before
    /// any pumping a grid of two-switch plans ([`SWITCH_DELAYS`]); where the
    /// circles turn both ways the walk scores the predictions
    /// ([`Controller::walks`]). Every re-plan ends with a search over the
    /// switch times and levels of a two-switch plan ([`PlanSearch`]),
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
/// switches to its second level, seconds after the re-plan: a grid over every
/// other of the levels and these delays (60 more candidates at 9 levels, about
/// ten times the re-plan's time; STEERING.md measures it).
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
    walk_cache: std::cell::RefCell<Option<(super::dynamics::Model, Limits, Option<Circles>)>>,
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
        // rotated blade that has not pumped. (STEERING.md: after pumping they
        // lost far goals; on straight blades they gained less and lost one.)
        if self.pump_until.is_none() && walks.is_some() {
            let some: Vec<f64> = levels.iter().copied().take(self.config.levels.max(2)).step_by(2).collect();
            for &a in &some {
                for &b in some.iter().filter(|&&b| b != a) {
                    candidates.extend(SWITCH_DELAYS.iter().map(|&delay| vec![[t, a], [t + delay, b]]));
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

/// The pumping swings tried: from r_min to this fraction of the bounds' span
/// and back, every so many seconds (the best measured on fig-4.4.1; STEERING.md).
const PUMP_SWINGS: [(f64, f64); 2] = [(0.5, 6.0), (0.42, 4.0)];
/// Pumping times tried, seconds (steering at once is always a candidate).
const PUMP_TIMES: [f64; 8] = [25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0, 200.0];
/// The most simulated seconds of a swing one step of the pumping search plays,
/// so a frame's planning budget is overshot by little (a step is about 0.1 ms
/// natively).
const PUMP_STEP: f64 = 5.0;
/// Goals the walk puts nearer than this many seconds are steered to at once,
/// without trying the swings: on fig-4.4.1's 32 goals pumping paid for every
/// goal above it and lost for most below, where the walk's estimate runs 1.1 to
/// 2.4 times long (STEERING.md).
const PUMP_WALK_MIN: f64 = 280.0;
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

/// [`Planner::Pump`]'s search, a step at a time so the app can spread it over
/// frames: for each swing, for each pumping time, the swing played on to that
/// time from a snapshot, then the mass held half a period and the closed form's
/// estimate of the rest. The best total so far is kept, with its plan.
#[derive(Clone, Debug)]
struct PumpSearch {
    t0: f64,
    from: Simulation,
    swings: Vec<(f64, f64)>,
    swing: Option<Swing>,
    best_cost: f64,
    best: Option<Prediction>,
    ms: f64,
    /// Frames (calls) that took a step.
    frames: usize,
}

/// One swing being played ahead: its commands, the path so far, and the next
/// of [`PUMP_TIMES`] to stop at.
#[derive(Clone, Debug)]
struct Swing {
    s: Simulation,
    half: f64,
    commands: Vec<[f64; 2]>,
    points: Vec<DVec2>,
    next: usize,
}

impl PumpSearch {
    fn new(ctl: &Controller, sim: &Simulation) -> Self {
        let best_cost = ctl.estimate_to_go(sim);
        let mut swings = if best_cost < PUMP_WALK_MIN { Vec::new() } else { PUMP_SWINGS.to_vec() };
        swings.reverse();
        Self { t0: sim.t(), from: sim.clone(), swings, swing: None, best_cost, best: None, ms: 0.0, frames: 0 }
    }

    /// One step (a swing set up, or played on for at most [`PUMP_STEP`] and,
    /// at a pumping time, scored); true when the search is done.
    fn step(&mut self, ctl: &Controller) -> bool {
        let lim = ctl.config.limits;
        let t0 = self.t0;
        let Some(w) = &mut self.swing else {
            let Some((level, half)) = self.swings.pop() else { return true };
            let hi = lim.r_min + (lim.r_max - lim.r_min) * level;
            let end = t0 + PUMP_TIMES[PUMP_TIMES.len() - 1];
            let commands: Vec<[f64; 2]> = (0..)
                .map(|k| [t0 + k as f64 * half, if k % 2 == 0 { hi } else { lim.r_min }])
                .take_while(|c| c[0] < end)
                .collect();
            let mut s = ctl.ahead(&self.from, 10 * PREDICTION_STEPS);
            let now = s.r_target().unwrap_or(0.0);
            s.set_target_path(TargetPath::rate_limited(t0, now, &commands, lim.rate));
            let points = vec![position(&s)];
            self.swing = Some(Swing { s, half, commands, points, next: 0 });
            return false;
        };
        let tp = PUMP_TIMES[w.next];
        let stop = (w.s.t() + PUMP_STEP).min(t0 + tp);
        let mut ok = true;
        while w.s.t() < stop - 1e-9 {
            if w.s.advance_to((w.s.t() + SAMPLE_DT).min(stop)).is_err() {
                ok = false;
                break;
            }
            w.points.push(position(&w.s));
            // Reached while pumping: steering at once gets there no later.
            if ctl.distance(&w.s) <= ctl.config.capture {
                ok = false;
                break;
            }
        }
        if ok && w.s.t() < t0 + tp - 1e-9 {
            // More of the swing to play before this pumping time: next step.
            return false;
        }
        w.next += 1;
        if ok {
            // The swing stops here: the mass is held where it is, and the
            // estimate starts once it has settled.
            let r = lim.clamp(w.s.observe().r);
            let mut held = w.s.clone();
            held.set_target(r);
            if held.advance_to(held.t() + w.half).is_ok() {
                let cost = held.t() - t0 + ctl.estimate_to_go(&held);
                if cost < self.best_cost {
                    let mut c: Vec<[f64; 2]> = w.commands.iter().copied().filter(|c| c[0] < t0 + tp).collect();
                    c.push([t0 + tp, r]);
                    let closest = w.points.iter().map(|p| p.distance(ctl.goal)).fold(f64::INFINITY, f64::min);
                    self.best_cost = cost;
                    self.best = Some(Prediction {
                        commands: c,
                        points: w.points.clone(),
                        cost,
                        closest,
                        closest_t: t0,
                        hit: None,
                    });
                }
            }
        }
        let over = !ok || w.next == PUMP_TIMES.len();
        if over {
            self.swing = None;
        }
        false
    }
}

/// Longest a walk of [`Circles::walk_time`] is followed, seconds.
const WALK_LIMIT: f64 = 3000.0;
/// Its time step, seconds.
const WALK_DT: f64 = 0.5;
/// Half-widths phi tried for the walking cycle, in (0, pi/2].
const WALK_PHIS: usize = 45;

/// The circles a held mass runs on, for every level the bounds allow, in
/// closed form (MODEL.md's relative equilibria): the signed radius
/// R(r) = -I13(r) / I23 is linear in r, and at kinetic energy T the speed on
/// the circle of radius R is |u| = sqrt(2T / (I11/R^2 + 2 I12/R + I22)).
#[derive(Clone, Copy, Debug)]
struct Circles {
    model: super::dynamics::Model,
    /// The radii at the bounds, lower first.
    ra: f64,
    rb: f64,
    /// The walking cycle: its tight and wide radius and half-width phi.
    tight: f64,
    wide: f64,
    phi: f64,
}

impl Circles {
    /// `None` for a straight-line sleigh (I23 = 0).
    fn new(model: &super::dynamics::Model, lim: &Limits) -> Option<Self> {
        let (Heading::Circle { radius: r0 }, Heading::Circle { radius: r1 }) =
            (held::heading(model, lim.r_min), held::heading(model, lim.r_max))
        else {
            return None;
        };
        let mut c = Self { model: *model, ra: r0.min(r1), rb: r0.max(r1), tight: r0, wide: r1, phi: 1.0 };
        // The best walking cycle over pairs of levels turning the same way: it
        // gains 2 (R_w - R_t) sin(phi) a cycle, in 2 phi R_w / u_w + (2 pi - 2 phi) R_t / u_t.
        let levels: Vec<f64> = (0..=8).map(|k| lim.r_min + (lim.r_max - lim.r_min) * k as f64 / 8.0).collect();
        let mut best = 0.0;
        for &lt in &levels {
            for &lw in &levels {
                let (rt, rw) = (c.radius(lt), c.radius(lw));
                if rt * rw <= 0.0 || rt.abs() >= rw.abs() {
                    continue;
                }
                let (ht, hw) = (rt.abs() / c.speed(rt, 1.0), rw.abs() / c.speed(rw, 1.0));
                for k in 1..=WALK_PHIS {
                    let phi = std::f64::consts::FRAC_PI_2 * k as f64 / WALK_PHIS as f64;
                    let rate = 2.0 * (rw.abs() - rt.abs()) * phi.sin()
                        / (2.0 * phi * hw + (std::f64::consts::TAU - 2.0 * phi) * ht);
                    if rate > best {
                        best = rate;
                        (c.tight, c.wide, c.phi) = (rt, rw, phi);
                    }
                }
            }
        }
        Some(c)
    }

    /// Whether the bounds hold circles of both senses (I13 = 0 inside them, as
    /// at alpha = 0.5 in the fluid). There every circle is small (|R| <= 3.2
    /// at alpha = 0.5), every held level misses a far goal, and the osculating
    /// score flips between the senses and thrashes the mass (gross work 17
    /// times the net on a missed goal); the walk prices the way round. Where
    /// all circles turn one way (fig-4.4.1) the osculating score did better
    /// (STEERING.md has both).
    fn both_senses(&self) -> bool {
        self.ra < 0.0 && self.rb > 0.0
    }

    /// The signed radius of the circle with the mass held at `r`.
    fn radius(&self, r: f64) -> f64 {
        match held::heading(&self.model, r) {
            Heading::Circle { radius } => radius,
            Heading::Line => f64::INFINITY,
        }
    }

    /// |u| on the circle of signed radius `radius` at kinetic energy `t_kin`.
    fn speed(&self, radius: f64, t_kin: f64) -> f64 {
        let i = self.model.inertia.locked(self.level(radius));
        (2.0 * t_kin / (i.I11 / (radius * radius) + 2.0 * i.I12 / radius + i.I22)).max(0.0).sqrt()
    }

    /// Seconds a sleigh at `p` with body heading angle `theta`, moving forward
    /// (`sense` > 0) or back at kinetic energy `t_kin`, needs to reach `goal`
    /// when it may run any of these circles, switched at once: a rollout of the
    /// walking cycle — the wide circle while the direction of travel is within
    /// phi of the goal's bearing, the tight one otherwise — until the goal lies
    /// on a circle tangent to the path, then round that arc. A unicycle stepped
    /// every [`WALK_DT`], no integration; it ignores the transients after a
    /// switch, and agrees with what the controller takes at the start's energy
    /// (STEERING.md).
    fn walk_time(&self, p: DVec2, theta: f64, sense: f64, t_kin: f64, goal: DVec2) -> f64 {
        self.walk(p, theta, sense, t_kin, goal, WALK_LIMIT, &mut |_, _| {})
    }

    /// The walk of [`Circles::walk_time`] as commands from `t0` for `horizon`
    /// seconds: the level of each circle it runs, from when it starts running
    /// it, and the level of the final arc once the goal is on one.
    fn walk_plan(&self, s: &Simulation, goal: DVec2, horizon: f64) -> Vec<[f64; 2]> {
        let t_kin = locked_kinetic_energy(s).max(1e-12);
        let o = s.observe();
        let t0 = s.t();
        let mut commands: Vec<[f64; 2]> = Vec::new();
        self.walk(o.position(), o.heading().to_angle(), o.u.signum(), t_kin, goal, horizon, &mut |t, radius| {
            let r = self.level(radius);
            if commands.last().is_none_or(|c| c[1] != r) {
                commands.push([t0 + t, r]);
            }
        });
        commands
    }

    /// The mass position whose circle has this signed radius (R is linear in r).
    fn level(&self, radius: f64) -> f64 {
        let (r0, r1) = (self.radius(0.0), self.radius(1.0));
        (radius - r0) / (r1 - r0)
    }

    /// The rollout behind [`Circles::walk_time`], for at most `limit` seconds:
    /// `on(t, radius)` hears the circle run from `t` (every step, and the
    /// final arc's); returns the time to the goal, `limit` if not there by then.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        mut p: DVec2,
        mut theta: f64,
        sense: f64,
        t_kin: f64,
        goal: DVec2,
        limit: f64,
        on: &mut dyn FnMut(f64, f64),
    ) -> f64 {
        let (u_tight, u_wide) = (self.speed(self.tight, t_kin), self.speed(self.wide, t_kin));
        let mut t = 0.0;
        while t < limit {
            let e1 = DVec2::from_angle(theta);
            let g = goal - p;
            let across = g.dot(e1.perp());
            // The tangent circle through the goal: |g - R n| = |R|.
            let through = if across.abs() > 1e-12 { g.length_squared() / (2.0 * across) } else { f64::INFINITY };
            if (self.ra..=self.rb).contains(&through) {
                on(t, through);
                return t + arc_time(p, e1, sense, through, goal, self.speed(through, t_kin).max(1e-9));
            }
            let travel = (e1 * sense).to_angle();
            let off =
                (travel - g.to_angle() + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            let (radius, u) = if off.abs() <= self.phi { (self.wide, u_wide) } else { (self.tight, u_tight) };
            on(t, radius);
            // The unicycle's exact arc over one step.
            let dtheta = sense * u * WALK_DT / radius;
            let centre = p + radius * e1.perp();
            p = centre + DVec2::from_angle(dtheta).rotate(p - centre);
            theta += dtheta;
            t += WALK_DT;
        }
        limit
    }
}

/// Seconds along the circle of signed radius `radius` tangent at `p` (heading
/// `e1`, moving forward when `u > 0`) from `p` to `goal`, at `speed`.
fn arc_time(p: DVec2, e1: DVec2, u: f64, radius: f64, goal: DVec2, speed: f64) -> f64 {
    let centre = p + radius * e1.perp();
    let a_now = (p - centre).to_angle();
    let a_goal = (goal - centre).to_angle();
    // omega = u / R: the sense the contact point runs round the centre.
    let sense = u.signum() * radius.signum();
    let swept = ((a_goal - a_now) * sense).rem_euclid(std::f64::consts::TAU);
    swept * radius.abs() / speed
}

/// Times a re-plan in milliseconds: natively and in the app (whose wasm-bindgen
/// gives the browser's clock); the bare wasm32 core (the benchmark under Node)
/// imports nothing from JavaScript, so it has no clock and reports NaN.
#[cfg(any(not(target_arch = "wasm32"), feature = "app"))]
pub(crate) fn stopwatch() -> impl FnOnce() -> f64 {
    let start = web_time::Instant::now();
    move || start.elapsed().as_secs_f64() * 1e3
}

#[cfg(all(target_arch = "wasm32", not(feature = "app")))]
pub(crate) fn stopwatch() -> impl FnOnce() -> f64 {
    || f64::NAN
}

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

/// One goal's run from a scenario's initial state (or one waypoint of a route).
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub goal: DVec2,
    /// Time the contact point entered the capture radius, if it did by `t_max`.
    pub reached: Option<f64>,
    /// Closest the contact point came (sampled every [`CHECK_DT`]).
    pub closest: f64,
    pub plan_ms: Vec<f64>,
    /// Range and fastest rate of the target actually played, and range of r.
    pub target_range: (f64, f64),
    pub target_rate: f64,
    pub r_range: (f64, f64),
    /// Fastest |r'| seen.
    pub r_dot_max: f64,
    /// The actuator's work on the sleigh from the start of the run to the end of
    /// this goal: net, ∫F r' dt (the state's own integral, exact to the
    /// tolerance), and gross, ∫|F r'| dt, as Σ|ΔW| over the [`CHECK_DT`] samples
    /// (a lower bound, exact wherever F r' keeps its sign within a sample).
    pub work_net: f64,
    pub work_gross: f64,
    /// When the gross work reached the `max_work` budget and the mass was held.
    pub budget_spent: Option<f64>,
    /// Until when the controller pumped energy in before steering, if it did.
    pub pumped_until: Option<f64>,
    /// Windows of that pump played with searched strokes.
    pub stroke_windows: usize,
}

/// How often a steering run checks the goal and the controller.
pub const CHECK_DT: f64 = 0.05;

/// The scenario with its mass actuated: a free-mode scenario gets the presets'
/// actuator (wn = [`super::presets::PRESET_WN`]) holding r at its initial value.
pub fn actuated(scenario: &super::Scenario) -> super::Scenario {
    use super::scenario::{Driven, Mode};
    let mut s = scenario.clone();
    if matches!(s.mode, Mode::Free) {
        s.mode =
            Mode::Driven(Driven { wn: super::presets::PRESET_WN, schedule: super::Schedule::constant(s.initial.r) });
        s.initial.r_dot = 0.0;
    }
    s
}

/// Steers the scenario's sleigh (actuated, from its initial state at t = 0) to
/// `goal`, for at most `t_max` seconds; the running sleigh integrates at `tol`.
pub fn steer_to(
    scenario: &super::Scenario,
    goal: DVec2,
    config: Config,
    t_max: f64,
    tol: Tolerance,
) -> Result<Outcome, FieldError> {
    let mut route = steer_route(scenario, &[goal], config, t_max, tol, None)?;
    Ok(route.remove(0))
}

/// Steers one run through `goals` in order (a route: each reached, the next is
/// steered to from there), for at most `t_max` seconds in all; one outcome per
/// goal (after a miss, the rest are missed too). With a `max_work` budget, once
/// the gross work reaches it the mass is held where it is and the sleigh coasts
/// (a goal it then passes still counts).
pub fn steer_route(
    scenario: &super::Scenario,
    goals: &[DVec2],
    config: Config,
    t_max: f64,
    tol: Tolerance,
    max_work: Option<f64>,
) -> Result<Vec<Outcome>, FieldError> {
    use super::simulation::Direction;
    let s = actuated(scenario);
    s.validate().map_err(|e| FieldError::new("scenario", e.to_string()))?;
    check_steerable(&s.params)?;
    if let Some(w) = max_work
        && !(w.is_finite() && w >= 0.0)
    {
        return Err(FieldError::new("max_work", "must be a number >= 0"));
    }
    let mut sim = Simulation::new(s.params, &s.initial, &s.mode, Direction::Forward, f64::INFINITY, tol);
    sim.set_max_steps(super::run::MAX_STEPS);
    let widen = |range: &mut (f64, f64), v: f64| *range = (range.0.min(v), range.1.max(v));
    let mut step = 0u64;
    let (mut gross, mut last_work) = (0.0, sim.observe().work);
    let mut budget_spent: Option<f64> = None;
    let mut outcomes = Vec::with_capacity(goals.len());
    let mut running = true;
    for &goal in goals {
        let mut ctl = Controller::new(goal, config)?;
        let r0 = sim.r_target().unwrap_or(sim.observe().r);
        let r = sim.observe().r;
        let mut out = Outcome {
            goal,
            reached: None,
            closest: sim.observe().position().distance(goal),
            plan_ms: Vec::new(),
            target_range: (r0, r0),
            target_rate: 0.0,
            r_range: (r, r),
            r_dot_max: 0.0,
            work_net: 0.0,
            work_gross: 0.0,
            budget_spent: None,
            pumped_until: None,
            stroke_windows: 0,
        };
        while running {
            if budget_spent.is_none() {
                if ctl.update(&mut sim) == Event::Reached {
                    out.reached = Some(sim.t());
                    break;
                }
            } else if sim.observe().position().distance(goal) <= config.capture {
                out.reached = Some(sim.t());
                break;
            }
            if let Some(p) = sim.target_path() {
                // The rate over the part of the path just set (or still in play).
                out.target_rate = out.target_rate.max(p.max_rate());
            }
            let t = (step + 1) as f64 * CHECK_DT;
            if t > t_max || sim.advance_to(t).is_err() {
                running = false;
                break;
            }
            step += 1;
            let o = sim.observe();
            gross += (o.work - last_work).abs();
            last_work = o.work;
            if let Some(w) = max_work
                && budget_spent.is_none()
                && gross >= w
            {
                // The budget is spent: the mass is held where it is from now on.
                budget_spent = Some(t);
                sim.set_target(o.r);
            }
            out.closest = out.closest.min(o.position().distance(goal));
            widen(&mut out.r_range, o.r);
            out.r_dot_max = out.r_dot_max.max(o.r_dot.abs());
            if let Some(rt) = sim.r_target() {
                widen(&mut out.target_range, rt);
            }
        }
        out.plan_ms = ctl.plan_ms;
        out.work_net = sim.observe().work;
        out.work_gross = gross;
        out.budget_spent = budget_spent;
        out.pumped_until = ctl.pump_until;
        out.stroke_windows = ctl.stroke_windows;
        outcomes.push(out);
    }
    Ok(outcomes)
}

/// The median time to the goals, a missed one counted as `t_max`, so medians of
/// different controllers on the same goals compare.
pub fn median_time(outcomes: &[Outcome], t_max: f64) -> f64 {
    median(&outcomes.iter().map(|o| o.reached.unwrap_or(t_max)).collect::<Vec<_>>())
}

/// `n` goals at distances 5 to 30 from `start`, in random directions (seeded).
pub fn random_goals(n: usize, seed: u64, start: DVec2) -> Vec<DVec2> {
    let mut rng = fastrand::Rng::with_seed(seed);
    (0..n)
        .map(|_| {
            let d = 5.0 + 25.0 * rng.f64();
            let a = std::f64::consts::TAU * rng.f64();
            start + d * DVec2::from_angle(a)
        })
        .collect()
}

/// The contact point P of a simulation's state.
fn position(sim: &Simulation) -> DVec2 {
    let y = sim.state();
    DVec2::new(y[0], y[1])
}

/// The median of some numbers (NaN if there are none).
pub fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 { s[n / 2] } else { 0.5 * (s[n / 2 - 1] + s[n / 2]) }
}

#[cfg(test)]
mod tests {
    use super::search::SEARCH_SEGMENTS;
    use super::*;
    use crate::sim::presets;

    /// A preset's sleigh, actuated, from its initial state at the default tolerance.
    fn start(name: &str) -> Simulation {
        let s = actuated(&presets::find(name).unwrap().scenario);
        let dir = crate::sim::simulation::Direction::Forward;
        Simulation::new(s.params, &s.initial, &s.mode, dir, f64::INFINITY, Tolerance::default())
    }

    /// The gross work's Σ|ΔW| over the check samples against ∫|F r'| dt from
    /// each step's dense output (Gauss–Legendre between the sign changes), on a
    /// run whose target swings: within 1%, and never above it.
    #[test]
    fn gross_work_sampled_matches_the_dense_integral() {
        use crate::sim::simulation::Direction;
        let mut s = actuated(&presets::find("fig-4.2.1").unwrap().scenario);
        s.mode = crate::sim::Mode::Driven(crate::sim::scenario::Driven {
            wn: presets::PRESET_WN,
            schedule: crate::sim::Schedule(vec![[0.0, 2.0], [3.0, -2.0], [7.0, 1.5], [12.0, -2.5], [18.0, 2.0]]),
        });
        let t_end = 25.0;
        let tol = Tolerance::default();
        let mut dense = Simulation::new(s.params, &s.initial, &s.mode, Direction::Forward, t_end, tol);
        let mut exact = 0.0;
        let mut on_step = |t0: f64, t1: f64, at: &mut dyn FnMut(f64) -> crate::sim::Observables| {
            exact += crate::sim::sweep::integral_of_abs(
                &mut |t| {
                    let o = at(t);
                    o.force * o.r_dot
                },
                t0,
                t1,
            );
        };
        dense.advance_to_observed(t_end, &mut on_step).unwrap();
        let mut sampled_sim = Simulation::new(s.params, &s.initial, &s.mode, Direction::Forward, t_end, tol);
        let (mut sampled, mut last) = (0.0, 0.0);
        for k in 1..=(t_end / CHECK_DT).round() as usize {
            sampled_sim.advance_to(k as f64 * CHECK_DT).unwrap();
            let w = sampled_sim.observe().work;
            sampled += (w - last).abs();
            last = w;
        }
        assert!(exact > 0.1, "the swings do work: {exact}");
        assert!(sampled <= exact * (1.0 + 1e-9), "a lower bound: {sampled} vs {exact}");
        assert!((exact - sampled) / exact < 0.01, "within 1%: {sampled} vs {exact}");
        assert!(sampled >= last.abs(), "gross >= |net|");
    }

    /// Once the gross work reaches the budget the mass is held: the target stops
    /// moving and the gross work stops growing (but for the actuator settling).
    #[test]
    fn a_work_budget_holds_the_mass_once_spent() {
        let s = presets::find("fig-4.2.1").unwrap().scenario;
        let goal = DVec2::new(20.0, 15.0);
        let free = steer_route(&s, &[goal], Config::default(), 200.0, Tolerance::default(), None).unwrap();
        let spent = free[0].work_gross;
        let budget = 0.25 * spent;
        let capped = steer_route(&s, &[goal], Config::default(), 200.0, Tolerance::default(), Some(budget)).unwrap();
        let o = &capped[0];
        let t = o.budget_spent.expect("the budget is spent");
        assert!(
            o.work_gross >= budget && o.work_gross < budget * 1.2 + 0.05,
            "{} for a budget of {budget}",
            o.work_gross
        );
        assert!(t < free[0].reached.unwrap_or(200.0));
        assert!(steer_route(&s, &[goal], Config::default(), 10.0, Tolerance::default(), Some(f64::NAN)).is_err());
    }

    /// A route's outcomes come in order, each reached later than the one before,
    /// and the work only adds up.
    #[test]
    fn a_route_reaches_its_waypoints_in_order() {
        let s = presets::find("fig-4.2.1").unwrap().scenario;
        let route = [DVec2::new(4.0, 2.0), DVec2::new(6.0, -2.0), DVec2::new(2.0, -5.0)];
        let out = steer_route(&s, &route, Config::default(), 900.0, Tolerance::default(), None).unwrap();
        let times: Vec<f64> = out.iter().map(|o| o.reached.expect("reached")).collect();
        assert!(times.windows(2).all(|w| w[0] < w[1]), "{times:?}");
        assert!(out.windows(2).all(|w| w[0].work_gross <= w[1].work_gross));
    }

    /// A swing of the target between `lo` and `hi` every `half` seconds for
    /// `pump` seconds at the default rate, then the mass held `settle` more:
    /// the sleigh's kinetic energy before and after, with the run checked on
    /// the way (the actuator's limits and the work balance E - E0 = W).
    fn pumped(preset: &str, lo: f64, hi: f64, half: f64, pump: f64, settle: f64) -> (f64, f64) {
        use crate::sim::simulation::Direction;
        let sc = actuated(&presets::find(preset).unwrap().scenario);
        let mut sim =
            Simulation::new(sc.params, &sc.initial, &sc.mode, Direction::Forward, f64::INFINITY, Tolerance::default());
        let (t0, e0) = (locked_kinetic_energy(&sim), sim.observe().energy);
        let limits = Limits::default();
        let commands: Vec<[f64; 2]> =
            (0..(pump / half) as usize).map(|k| [k as f64 * half, if k % 2 == 0 { hi } else { lo }]).collect();
        let now = sim.r_target().unwrap();
        sim.set_target_path(TargetPath::rate_limited(0.0, now, &commands, limits.rate));
        assert!(sim.target_path().unwrap().max_rate() <= limits.rate * (1.0 + 1e-12));
        let mut k = 0;
        while sim.t() < pump {
            k += 1;
            sim.advance_to(k as f64 * CHECK_DT).unwrap();
            let o = sim.observe();
            assert!(o.r >= limits.r_min - 1e-9 && o.r <= limits.r_max + 1e-9, "r = {} at {}", o.r, sim.t());
        }
        let r = sim.observe().r;
        sim.set_target(r);
        sim.advance_to(pump + settle).unwrap();
        let o = sim.observe();
        assert!((o.energy - e0 - o.work).abs() <= 1e-6 * o.energy.abs().max(1.0), "E - E0 = W");
        (t0, locked_kinetic_energy(&sim))
    }

    /// Moving the mass does work on the sleigh, and on a rotated blade in the
    /// fluid a swing pumps kinetic energy in many times over: fig-4.4.1's
    /// target swung between -3 and 0 every 6 s for 200 s leaves 47 times the
    /// kinetic energy (6.8 times the speed) once the mass is held, and held it
    /// stays. A straight blade (fig-4.2.1) gains under 3 times from the same.
    /// (docs/STEERING.md: what this means for the steering targets.)
    #[test]
    fn a_swinging_mass_pumps_energy_into_a_rotated_blade() {
        let (before, after) = pumped("fig-4.4.1", -3.0, 0.0, 6.0, 200.0, 30.0);
        assert!(after > 20.0 * before, "fig-4.4.1: {before} -> {after}");
        let (_, later) = pumped("fig-4.4.1", -3.0, 0.0, 6.0, 200.0, 60.0);
        assert!((later - after).abs() <= 1e-3 * after, "held, the energy is kept: {after} then {later}");
        let (before, after) = pumped("fig-4.2.1", -3.0, 0.0, 6.0, 200.0, 30.0);
        assert!(after > before && after < 3.0 * before, "fig-4.2.1: {before} -> {after}");
    }

    /// The closed form the pump planner estimates with: with the mass held at r
    /// the integrated sleigh settles on a circle of radius R(r) and runs it at
    /// sqrt(2T / (I11/R^2 + 2 I12/R + I22)), T its kinetic energy (kept).
    #[test]
    fn held_circles_match_the_closed_form() {
        use crate::sim::simulation::Direction;
        let sc = actuated(&presets::find("fig-4.4.1").unwrap().scenario);
        let sim =
            Simulation::new(sc.params, &sc.initial, &sc.mode, Direction::Forward, f64::INFINITY, Tolerance::default());
        let c = Circles::new(sim.model(), &Limits::default()).expect("a rotated blade has circles");
        assert!(c.ra < c.rb && c.ra * c.rb > 0.0, "all one way round: {} {}", c.ra, c.rb);
        assert!(c.tight.abs() < c.wide.abs() && c.phi > 0.0 && c.phi <= std::f64::consts::FRAC_PI_2);
        // Relative, after 400 s: the tight circle is approached slowly.
        const SETTLED: f64 = 1e-3;
        for r in [-3.0, -1.0, 0.0, 1.5, 3.0] {
            let mut s = sim.clone();
            s.set_target(r);
            s.advance_to(400.0).unwrap();
            let o = s.observe();
            let radius = c.radius(r);
            assert!(
                (o.u / o.omega - radius).abs() < SETTLED * radius.abs(),
                "r = {r}: u/omega {} vs R {radius}",
                o.u / o.omega
            );
            let speed = c.speed(radius, locked_kinetic_energy(&s));
            assert!((o.u.abs() - speed).abs() < SETTLED * speed, "r = {r}: |u| {} vs {speed}", o.u.abs());
        }
        let straight = super::super::dynamics::Model::new(presets::find("fig-4.2.1").unwrap().scenario.params);
        assert!(Circles::new(&straight, &Limits::default()).is_none(), "a straight blade has lines, not circles");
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

    /// The candidates of a re-plan: on a rotated blade that has not pumped,
    /// the held levels, 60 two-switch plans (every other level, then another,
    /// after each of [`SWITCH_DELAYS`]) and the walk; on a straight blade, and
    /// for [`Planner::Steer`], the held levels only.
    #[test]
    fn two_switch_plans_are_tried_on_a_rotated_blade_that_has_not_pumped() {
        let two = |c: &Vec<Vec<[f64; 2]>>, t: f64| {
            c.iter().filter(|p| p.len() == 2 && p[0][0] == t && SWITCH_DELAYS.contains(&(p[1][0] - t))).count()
        };
        let goal = DVec2::new(3.0, -4.0);
        let rotated = start("fig-4.4.1");
        let mut ctl = Controller::new(goal, Config::default()).unwrap();
        let c = ctl.candidates(&rotated);
        assert_eq!(two(&c, rotated.t()), 60);
        let lim = Limits::default();
        assert!(c.iter().flatten().all(|&[_, r]| (lim.r_min..=lim.r_max).contains(&r)), "within the bounds");
        ctl.pump_until = Some(10.0);
        assert_eq!(two(&ctl.candidates(&rotated), rotated.t()), 0, "not after pumping");
        let steer_only = Controller::new(goal, Config { planner: Planner::Steer, ..Config::default() }).unwrap();
        assert_eq!(two(&steer_only.candidates(&rotated), rotated.t()), 0);
        let straight = start("fig-4.2.1");
        assert_eq!(two(&Controller::new(goal, Config::default()).unwrap().candidates(&straight), straight.t()), 0);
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
            let mut s = actuated(&crate::sim::presets::find(name).unwrap().scenario);
            if let Some(a) = alpha {
                s.params.alpha = a;
            }
            let dir = crate::sim::simulation::Direction::Forward;
            Simulation::new(s.params, &s.initial, &s.mode, dir, f64::INFINITY, Tolerance::default())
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

    /// The closed form's walk: a goal on a circle tangent to the path costs the
    /// arc round it; a far one at least the distance over the fastest circle's
    /// speed, and more the farther it is.
    #[test]
    fn the_closed_form_walk_takes_the_arc_or_walks() {
        let sc = actuated(&presets::find("fig-4.4.1").unwrap().scenario);
        let c = Circles::new(&super::super::dynamics::Model::new(sc.params), &Limits::default()).unwrap();
        let (p, theta, t_kin) = (DVec2::ZERO, 0.0, 0.1);
        // A quarter of the way round the circle of radius -3 (clockwise, u > 0).
        let radius = -3.0;
        let centre = DVec2::new(0.0, radius);
        let goal = centre + DVec2::from_angle(std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4) * radius.abs();
        let arc = std::f64::consts::FRAC_PI_4 * radius.abs() / c.speed(radius, t_kin);
        let walk = c.walk_time(p, theta, 1.0, t_kin, goal);
        assert!((walk - arc).abs() < 1e-9 * arc, "{walk} vs {arc}");
        let fastest = (0..=12).map(|k| c.speed(c.radius(-3.0 + 0.5 * k as f64), t_kin)).fold(0.0, f64::max);
        let mut last = 0.0;
        for d in [10.0, 20.0, 40.0] {
            let goal = DVec2::new(-d, 0.0);
            let walk = c.walk_time(p, theta, 1.0, t_kin, goal);
            assert!(walk >= d / fastest && walk < WALK_LIMIT && walk > last, "{d}: {walk}");
            last = walk;
        }
    }

    /// The walk as commands: from now, switching between the cycle's two levels
    /// (each a level whose circle has the cycle's radius), then the final arc's
    /// level, all within the bounds; cut at the horizon.
    #[test]
    fn the_walk_plan_switches_between_the_cycles_levels_then_takes_the_arc() {
        let sc = actuated(&presets::find("fig-4.4.1").unwrap().scenario);
        let dir = crate::sim::simulation::Direction::Forward;
        let sim = Simulation::new(sc.params, &sc.initial, &sc.mode, dir, f64::INFINITY, Tolerance::default());
        let lim = Limits::default();
        let c = Circles::new(sim.model(), &lim).unwrap();
        let goal = DVec2::new(-20.0, 5.0);
        let plan = c.walk_plan(&sim, goal, WALK_LIMIT);
        assert!(plan.len() > 4, "it walks: {plan:?}");
        assert_eq!(plan[0][0], sim.t());
        assert!(plan.windows(2).all(|w| w[1][0] > w[0][0] && w[1][1] != w[0][1]), "one command a switch");
        let (tight, wide) = (c.level(c.tight), c.level(c.wide));
        for &[_, r] in &plan[..plan.len() - 1] {
            assert!(r == tight || r == wide, "{r} is one of the cycle's levels {tight}, {wide}");
        }
        for radius in [c.tight, c.wide] {
            assert!((c.radius(c.level(radius)) - radius).abs() < 1e-9 * radius.abs());
        }
        let last = plan.last().unwrap()[1];
        assert!(
            last >= lim.r_min - 1e-9 && last <= lim.r_max + 1e-9 && last != tight && last != wide,
            "the arc at {last}"
        );
        let short = c.walk_plan(&sim, goal, 10.0);
        assert!(short.last().unwrap()[0] < sim.t() + 10.0 && short.len() < plan.len());
    }
}
