//! The scenario's checks that need more than a field's range: the actuator's
//! schedule or gait, and the sample times.

use super::{DEFAULT_SAMPLE_EVERY, Driven, MAX_SAMPLES, Samples, Scenario, ScenarioError, grid_len};
use crate::sim::FieldError;
use crate::sim::model::actuator::Knot;
use crate::sim::model::params::PARAM_LIMIT;
use crate::sim::scenario::WN;

impl Scenario {
    pub(super) fn validate_driven(&self, d: &Driven) -> Result<(), ScenarioError> {
        WN.validate(d, "mode.driven")?;
        let s = &d.schedule.0;
        if let Some(g) = &d.gait {
            if !s.is_empty() {
                return Err(FieldError::new(
                    "mode.driven.gait",
                    "give a gait or a schedule, not both (mode.driven.schedule is given too)",
                ));
            }
            g.validate("mode.driven.gait")?;
            if self.t_start < 0.0 {
                return Err(FieldError::new(
                    "mode.driven.gait",
                    format!("a gait drives the mass forward in time only: t_start must be 0, got {}", self.t_start),
                ));
            }
            return Ok(());
        }
        if s.is_empty() {
            return Err(FieldError::new(
                "mode.driven.schedule",
                "must hold at least one [t, r] entry (or give mode.driven.gait instead)",
            ));
        }
        let backward = self.t_start < 0.0;
        for (k, &Knot { t, level: r }) in s.iter().enumerate() {
            if !t.is_finite() {
                return Err(FieldError::new(
                    format!("mode.driven.schedule[{k}][0]"),
                    format!("must be a finite time, got {t}"),
                ));
            }
            if k > 0 && t <= s[k - 1].t {
                return Err(FieldError::new(
                    format!("mode.driven.schedule[{k}][0]"),
                    format!("times must increase strictly: {t} follows {}", s[k - 1].t),
                ));
            }
            if !(r.is_finite() && r.abs() <= PARAM_LIMIT) {
                return Err(FieldError::new(
                    format!("mode.driven.schedule[{k}][1]"),
                    format!("must be in [-{PARAM_LIMIT:e}, {PARAM_LIMIT:e}], got {r}"),
                ));
            }
            if backward && t < 0.0 && r != self.initial.r {
                return Err(FieldError::new(
                    format!("mode.driven.schedule[{k}][1]"),
                    format!(
                        "the actuator cannot run backward in time, so for t < 0 the mass is held at initial.r = {}; \
                         a target at t = {t} < 0 must equal it, got {r}",
                        self.initial.r
                    ),
                ));
            }
        }
        if backward && self.initial.r_dot != 0.0 {
            return Err(FieldError::new(
                "initial.r_dot",
                format!(
                    "must be 0 in driven mode when t_start < 0 (the mass is held at r(0) for t < 0), got {}",
                    self.initial.r_dot
                ),
            ));
        }
        Ok(())
    }

    pub(super) fn validate_samples(&self) -> Result<(), ScenarioError> {
        let span = format!("[t_start, t_end] = [{}, {}]", self.t_start, self.t_end);
        let within = |t: f64| t.is_finite() && t >= self.t_start && t <= self.t_end;
        match &self.samples {
            None => {
                if grid_len(self.t_start, self.t_end, DEFAULT_SAMPLE_EVERY) > MAX_SAMPLES {
                    return Err(FieldError::new(
                        "samples",
                        format!("the default grid (every 0.5) would exceed {MAX_SAMPLES} samples"),
                    ));
                }
            }
            Some(Samples::Times(v)) => {
                if v.len() > MAX_SAMPLES {
                    return Err(FieldError::new("samples", format!("at most {MAX_SAMPLES} samples, got {}", v.len())));
                }
                if let Some((k, t)) = v.iter().enumerate().find(|(_, t)| !within(**t)) {
                    return Err(FieldError::new(format!("samples[{k}]"), format!("must be within {span}, got {t}")));
                }
            }
            Some(Samples::Grid(g)) => {
                for (name, v) in [("from", g.from), ("to", g.to)] {
                    if !within(v) {
                        return Err(FieldError::new(
                            format!("samples.{name}"),
                            format!("must be within {span}, got {v}"),
                        ));
                    }
                }
                if g.to < g.from {
                    return Err(FieldError::new(
                        "samples.to",
                        format!("must be >= samples.from = {}, got {}", g.from, g.to),
                    ));
                }
                if !(g.every.is_finite() && g.every > 0.0) {
                    return Err(FieldError::new("samples.every", format!("must be > 0, got {}", g.every)));
                }
                let n = grid_len(g.from, g.to, g.every);
                if n > MAX_SAMPLES {
                    return Err(FieldError::new(
                        "samples.every",
                        format!("gives {n} samples, at most {MAX_SAMPLES} are allowed"),
                    ));
                }
            }
        }
        Ok(())
    }
}
