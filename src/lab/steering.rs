//! Click-to-go and the "steer by hand" challenge, as the lab runs them: the
//! controller's settings and its state, the challenge's ring and clock, and the
//! best times. The controller itself is `sim::steer`.

use crate::sim::model::limits::Range;
use glam::DVec2;
use web_time::{Duration, Instant};

use crate::sim::model::actuator::TargetPath;
use crate::sim::motion::simulation::Lever;
use crate::sim::steer::{self, Controller, Status};
use crate::sim::{FieldError, Simulation};

/// The "steer by hand" challenge: a goal ring and a clock that runs until the
/// contact point is inside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Challenge {
    pub goal: DVec2,
    /// Simulated time the clock started.
    pub started: f64,
    /// Click-to-go was used: the time is not a best time.
    pub assisted: bool,
    /// Seconds it took, once reached.
    pub done: Option<f64>,
}

/// Challenge goals lie this far from the contact point.
pub const CHALLENGE_DISTANCE: Range = Range::new(4.0, 8.0);
/// Best challenge times kept.
pub const BEST_TIMES: usize = 5;

/// Steering's share of one frame: a re-plan's candidates are predicted while the
/// frame has spent less than `limit` on planning (one at least, so a re-plan
/// always moves on); the rest wait for the next frame.
#[derive(Clone, Copy, Debug)]
pub struct PlanBudget {
    limit: Duration,
    spent: Duration,
    candidates: usize,
    /// The longest single step this frame (with what its call did around it):
    /// tells a step that overran the budget from many that filled it.
    longest: Duration,
}

impl PlanBudget {
    pub fn new(limit: Duration) -> Self {
        Self { limit, spent: Duration::ZERO, candidates: 0, longest: Duration::ZERO }
    }

    /// CPU time planning took this frame so far.
    pub fn spent(&self) -> Duration {
        self.spent
    }

    /// Planning steps (predictions, or steps of the pumping choice) this frame.
    pub fn steps(&self) -> usize {
        self.candidates
    }

    /// The longest planning step this frame, with the work its call did
    /// before or after the steps (starting a re-plan, playing its plan).
    pub fn longest_step(&self) -> Duration {
        self.longest
    }
}

/// What a frame may spend planning by default: half the frame budget.
pub const PLAN_BUDGET: Duration = Duration::from_millis(4);
/// How far past its budget a frame's planning counts as overrun: about three
/// of a prediction's steps natively, so a frame that overran by more lost time
/// to something other than the planner's own step (the page test counts them).
pub const PLAN_OVERRUN: Duration = Duration::from_millis(1);

#[derive(Clone, Debug, Default)]
pub struct Steering {
    /// Bounds, rate and capture radius for click-to-go (the user's settings).
    pub config: steer::Config,
    /// The controller while it steers (and after, to show the result).
    pub controller: Option<Controller>,
    pub challenge: Option<Challenge>,
    /// Best unassisted challenge times, shortest first.
    pub best_times: Vec<f64>,
    challenges: u64,
    /// A route's waypoints after the current goal, visited in order (shift-click
    /// or route mode adds them).
    pub route: Vec<DVec2>,
    /// Waypoints of this route reached so far.
    pub waypoints_reached: usize,
    /// Race mode: a course by hand, then by the controller.
    pub race: Option<crate::lab::race::Race>,
    races: u64,
    /// The actuator's work while steering (since the goal was set): net ∫F r' dt
    /// and gross ∫|F r'| dt, summed per sample as `sleigh steer` does.
    pub work: Work,
    /// What one step of planning (a prediction) takes, a running mean: a step
    /// starts only if it should end within the frame's budget.
    step_estimate: Duration,
}

/// Net and gross actuator work since steering began.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Work {
    pub net: f64,
    pub gross: f64,
    last: Option<f64>,
}

impl Work {
    fn add(&mut self, w: f64) {
        if let Some(last) = self.last {
            self.net += w - last;
            self.gross += (w - last).abs();
        }
        self.last = Some(w);
    }
}

/// Most waypoints a route holds (a long route is better drawn again).
pub const MAX_WAYPOINTS: usize = 32;

impl Steering {
    /// Whether click-to-go is steering now (not yet reached).
    pub fn active(&self) -> bool {
        self.controller.as_ref().is_some_and(|c| c.status == Status::Steering)
    }

    /// New bounds, rate or capture radius, also for a controller at work.
    pub fn set_config(&mut self, c: steer::Config) -> Result<(), FieldError> {
        c.validate()?;
        self.config = c;
        if let Some(ctl) = &mut self.controller {
            ctl.config = c;
        }
        Ok(())
    }

    /// What a planning step takes on this machine, as the scheduler's running
    /// mean has it (zero before the first).
    pub fn step_estimate(&self) -> Duration {
        self.step_estimate
    }

    /// Best times from stored settings: finite, non-negative, sorted, at most
    /// [`BEST_TIMES`].
    pub fn set_best_times(&mut self, times: &[f64]) {
        self.best_times = times.iter().copied().filter(|t| t.is_finite() && *t >= 0.0).collect();
        self.best_times.sort_by(f64::total_cmp);
        self.best_times.truncate(BEST_TIMES);
    }

    /// A controller for `goal` (the caller has given the mass an actuator).
    /// A rotor gait's mean is steered within its own limits
    /// ([`steer::Limits::for_lever`]): the user's bounds are the mass's.
    pub fn start(&mut self, goal: DVec2, sim: &Simulation) -> Result<(), FieldError> {
        let mut config = self.config;
        if sim.lever() == Some(Lever::RotorMean) {
            config.limits = steer::Limits::for_lever(sim);
        }
        let controller = Controller::new(goal, config)?;
        // A goal of its own ends any route.
        self.route.clear();
        self.waypoints_reached = 0;
        self.work = Work::default();
        if let Some(c) = &mut self.challenge {
            c.assisted = true;
        }
        self.controller = Some(controller);
        Ok(())
    }

    /// A waypoint after the route's last: steered to at once when nothing is
    /// being steered to (the caller then starts it), else queued. Returns whether
    /// it is to be started now.
    pub fn add_waypoint(&mut self, goal: DVec2) -> Result<bool, FieldError> {
        if !goal.is_finite() {
            return Err(FieldError::new("waypoint", "must be a finite point"));
        }
        if !self.active() {
            self.route.clear();
            self.waypoints_reached = 0;
            return Ok(true);
        }
        if self.route.len() >= MAX_WAYPOINTS {
            return Err(FieldError::new("waypoint", format!("a route holds at most {MAX_WAYPOINTS} waypoints")));
        }
        self.route.push(goal);
        Ok(false)
    }

    /// The controller lets go; the mass stays at its target of the moment.
    pub fn cancel(&mut self, sim: &mut Simulation) {
        self.route.clear();
        if self.controller.take().is_none() {
            return;
        }
        match (sim.lever(), sim.command()) {
            // A swimmer swims on, its gait's mean held where it is.
            (Some(lever), Some(c)) if lever.swims() => sim.set_command_path(TargetPath::constant(c)),
            _ => {
                if let Some(r) = sim.r_target() {
                    sim.set_target(r);
                }
            }
        }
    }

    /// The sleigh started again: no goal, no challenge.
    pub fn restart(&mut self) {
        self.controller = None;
        self.challenge = None;
        self.race = None;
        self.route.clear();
        self.waypoints_reached = 0;
    }

    /// A ring 4 to 8 from `from` in a direction drawn at random (seeded, so
    /// sessions replay).
    pub fn start_challenge(&mut self, from: DVec2, t: f64) {
        self.challenges += 1;
        let mut rng = fastrand::Rng::with_seed(0x5eed ^ self.challenges);
        let Range { lo, hi } = CHALLENGE_DISTANCE;
        let d = lo + (hi - lo) * rng.f64();
        let a = std::f64::consts::TAU * rng.f64();
        self.set_challenge(from + d * DVec2::from_angle(a), t);
    }

    /// A race from the sleigh as it is (the caller has given the mass an actuator).
    pub fn start_race(&mut self, sim: &Simulation) {
        self.races += 1;
        self.controller = None;
        self.route.clear();
        self.race = Some(crate::lab::race::Race::new(sim.clone(), self.races));
    }

    /// A challenge towards a given goal (the tests place it).
    pub fn set_challenge(&mut self, goal: DVec2, t: f64) {
        self.challenge = Some(Challenge { goal, started: t, assisted: self.active(), done: None });
    }

    /// After every sample: the controller plans (a candidate at a time, within
    /// the frame's planning budget) and moves the target; the challenge's clock
    /// stops inside the ring.
    pub fn after_sample(&mut self, sim: &mut Simulation, budget: &mut PlanBudget) {
        if self.active() {
            self.work.add(sim.observe().work);
        }
        if let Some(c) = &mut self.controller {
            let call = Instant::now();
            let spent = budget.spent;
            let (limit, candidates, longest) = (budget.limit, &mut budget.candidates, &mut budget.longest);
            let estimate = &mut self.step_estimate;
            let (mut last, mut stepped) = (call, false);
            let event = c.update_within(sim, &mut || {
                let now = Instant::now();
                if stepped {
                    // The step allowed last time has just ended.
                    *estimate = (*estimate * 7 + (now - last) * 3) / 10;
                }
                // Since the last question: a step, or the call's own work.
                *longest = (*longest).max(now - last);
                let ok = *candidates == 0 || spent + (now - call) + *estimate < limit;
                *candidates += ok as usize;
                (last, stepped) = (now, ok);
                ok
            });
            budget.longest = budget.longest.max(last.elapsed());
            budget.spent += call.elapsed();
            // A leg of a route reached: on to the next waypoint, in the same run.
            if event == steer::Event::Reached {
                self.waypoints_reached += 1;
                if !self.route.is_empty() {
                    let next = self.route.remove(0);
                    if let Ok(ctl) = Controller::new(next, self.config) {
                        *c = ctl;
                    }
                }
            }
        }
        let (at, t) = (sim.observe().position(), sim.t());
        if let Some(c) = &mut self.challenge
            && c.done.is_none()
            && at.distance(c.goal) <= self.config.capture
        {
            let took = t - c.started;
            c.done = Some(took);
            if !c.assisted {
                let mut times = self.best_times.clone();
                times.push(took);
                self.set_best_times(&times);
            }
        }
    }
}
