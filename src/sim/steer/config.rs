//! What the controller is told: where it may put the target and how fast
//! ([`Limits`]), and how it plans ([`Config`], [`Planner`]), with their checks.

use super::FieldError;
use crate::sim::integrate::dop853::Tolerance;
use crate::sim::model::limits::Range;
use crate::sim::motion::simulation::{Lever, Simulation};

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
pub const RATE_RANGE: Range = Range::new(1e-3, 1e3);
/// Allowed capture radii.
pub const CAPTURE_RANGE: Range = Range::new(1e-3, 1e3);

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
        let Range { lo, hi } = RATE_RANGE;
        if !(self.rate.is_finite() && (lo..=hi).contains(&self.rate)) {
            return Err(FieldError::new(field("rate"), format!("must be a number in [{lo}, {hi}] per second")));
        }
        Ok(())
    }

    pub fn clamp(&self, r: f64) -> f64 {
        r.clamp(self.r_min, self.r_max)
    }

    /// The default limits for what `sim`'s plans move ([`Lever`]): the
    /// mass's ([`Limits::default`]) for its target or its gait's mean; for a
    /// rotor gait's mean, `ROTOR_SPAN` amplitudes either side of the
    /// scenario's mean, moved at `ROTOR_RATE` amplitudes per second (on
    /// rotor-sleigh +-1000 rad/s at 200 rad/s^2: each change of the mean
    /// turns the body, about 0.2 degrees per rad/s, while its drag takes the
    /// angular momentum the rotor gives up).
    pub fn for_lever(sim: &Simulation) -> Limits {
        match (sim.lever(), sim.model().rotor_drive.gait()) {
            (Some(Lever::RotorMean), Some(g)) if g.amplitude != 0.0 => {
                let a = g.amplitude.abs();
                let span = ROTOR_SPAN * a;
                Limits {
                    r_min: (g.mean - span).max(-R_LIMIT),
                    r_max: (g.mean + span).min(R_LIMIT),
                    rate: (ROTOR_RATE * a).clamp(RATE_RANGE.lo, RATE_RANGE.hi),
                }
            }
            _ => Limits::default(),
        }
    }
}

/// A rotor gait's mean is steered within this many amplitudes of its own.
pub const ROTOR_SPAN: f64 = 10.0;
/// And moved at most this many amplitudes per second.
pub const ROTOR_RATE: f64 = 2.0;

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
    /// leaves the sleigh with the held-mass closed form (`walk::Circles`; a
    /// straight-line sleigh by distance over speed); it pumps for the best
    /// total, or not at all. The steering's weights were tuned at the
    /// chapter-4 presets' start energy ([`T_REF`]): a faster sleigh runs the
    /// same path in less time, so its horizon and turn allowance shrink by the
    /// ratio of the speeds. On a rotated blade every re-plan also tries the
    /// closed form's walk to the goal as a multi-switch candidate, and a grid
    /// of two-switch plans (`candidates::SWITCH_DELAYS`, scaled like the horizon once
    /// pumped); where the circles turn both ways the walk scores the
    /// predictions (`Controller::walks`). Every re-plan ends with a search
    /// over the switch times and levels of a two-switch plan (`search::PlanSearch`),
    /// warm-started from the plan being played.
    ///
    /// [`T_REF`]: super::T_REF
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
        let Range { lo, hi } = CAPTURE_RANGE;
        if !(self.capture.is_finite() && (lo..=hi).contains(&self.capture)) {
            return Err(FieldError::new("capture", format!("must be a number in [{lo}, {hi}]")));
        }
        Ok(())
    }
}
