//! A steering run as a user asks for it, by the command line's flags or the
//! Python package's keywords alike: checked here, once, each field against its
//! range. The callers name the fields their own way (`--t-max`, `t_max`).

use glam::DVec2;

#[cfg(doc)]
use crate::sim::steer::check_steerable;
use crate::sim::steer::{Config, Limits, Planner, default_limits, random_goals};
use crate::sim::{FieldError, Scenario};

/// The longest run a user may ask for, in simulated seconds.
pub const T_MAX_LIMIT: f64 = 1e6;
/// How far a goal may lie from the origin, in each coordinate.
pub const GOAL_LIMIT: f64 = 1e6;

/// What a user gives beside the scenario. `None`: the lever's own limits
/// ([`default_limits`]), or no work budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Request<'a> {
    pub t_max: f64,
    pub max_work: Option<f64>,
    pub r_min: Option<f64>,
    pub r_max: Option<f64>,
    pub rate: Option<f64>,
    pub capture: f64,
    pub planner: &'a str,
}

impl Request<'_> {
    /// The controller's configuration for `scenario`, or the first field of
    /// the request out of its range. The scenario's own fields are checked
    /// apart, by [`check_steerable`], so the errors here name only these.
    pub fn config(&self, scenario: &Scenario) -> Result<Config, FieldError> {
        let t = self.t_max;
        if !(t.is_finite() && t > 0.0 && t <= T_MAX_LIMIT) {
            return Err(FieldError::new("t_max", format!("must be a number in (0, {T_MAX_LIMIT:e}], got {t}")));
        }
        if let Some(w) = self.max_work
            && !(w.is_finite() && w >= 0.0)
        {
            return Err(FieldError::new("max_work", format!("must be a number >= 0, got {w}")));
        }
        let lever = default_limits(scenario);
        let config = Config {
            limits: Limits {
                r_min: self.r_min.unwrap_or(lever.r_min),
                r_max: self.r_max.unwrap_or(lever.r_max),
                rate: self.rate.unwrap_or(lever.rate),
            },
            capture: self.capture,
            planner: Planner::parse(self.planner)?,
            ..Config::default()
        };
        config.validate()?;
        Ok(config)
    }
}

/// The goals (or a route's waypoints) a user gave, under `name`: at least
/// one, each two numbers within [`GOAL_LIMIT`].
pub fn given_goals(name: &str, given: &[[f64; 2]]) -> Result<Vec<DVec2>, FieldError> {
    if given.is_empty() {
        return Err(FieldError::new(name, "give at least one [x, y]"));
    }
    for (i, g) in given.iter().enumerate() {
        if !g.iter().all(|v| v.is_finite() && v.abs() <= GOAL_LIMIT) {
            return Err(FieldError::new(
                format!("{name}[{i}]"),
                format!("must be two numbers in [-{GOAL_LIMIT:e}, {GOAL_LIMIT:e}], got {g:?}"),
            ));
        }
    }
    Ok(given.iter().map(|&g| DVec2::from(g)).collect())
}

/// `n` seeded goals about `start` ([`random_goals`]): at least one.
pub fn seeded_goals(n: usize, seed: u64, start: DVec2) -> Result<Vec<DVec2>, FieldError> {
    if n == 0 {
        return Err(FieldError::new("random", "must be at least 1"));
    }
    Ok(random_goals(n, seed, start))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    fn asked() -> Request<'static> {
        Request { t_max: 600.0, max_work: None, r_min: None, r_max: None, rate: None, capture: 0.5, planner: "pump" }
    }

    /// Each field out of its range is named; a good request gives the
    /// lever's limits unless told others.
    #[test]
    fn a_request_names_the_field_out_of_range() {
        let s = presets::find("fig-4.2.1").unwrap().scenario;
        let field = |r: Request| r.config(&s).unwrap_err().field;
        assert_eq!(field(Request { t_max: 0.0, ..asked() }), "t_max");
        assert_eq!(field(Request { t_max: f64::NAN, ..asked() }), "t_max");
        assert_eq!(field(Request { max_work: Some(-1.0), ..asked() }), "max_work");
        assert_eq!(field(Request { planner: "fly", ..asked() }), "planner");
        assert_eq!(field(Request { capture: 0.0, ..asked() }), "capture");
        let c = asked().config(&s).unwrap();
        assert_eq!(c.limits, default_limits(&s));
        assert_eq!(Request { r_max: Some(1.5), ..asked() }.config(&s).unwrap().limits.r_max, 1.5);
        assert_eq!(given_goals("goals", &[]).unwrap_err().field, "goals");
        assert_eq!(given_goals("route", &[[1.0, 2.0], [f64::INFINITY, 0.0]]).unwrap_err().field, "route[1]");
        assert_eq!(given_goals("goals", &[[1.0, 2.0]]).unwrap(), [DVec2::new(1.0, 2.0)]);
        assert_eq!(seeded_goals(0, 1, DVec2::ZERO).unwrap_err().field, "random");
        assert_eq!(seeded_goals(3, 1, DVec2::ZERO).unwrap(), random_goals(3, 1, DVec2::ZERO));
    }
}
