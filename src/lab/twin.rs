//! "What if": a second [`Run`] started from the running sleigh's state with one
//! thing changed (a [`Change`]), advanced in lockstep with it. Edits the user makes
//! afterwards reach both, the difference kept.

use crate::lab::live_run::{Edit, Run};
use crate::sim::scenario::whatif::Change;
use crate::sim::{FieldError, Simulation};

/// Most trail points the twin keeps (older ones drop off the ring).
pub const TWIN_TRAIL: usize = 20_000;

pub struct Twin {
    pub change: Change,
    pub run: Run,
}

impl Twin {
    /// A twin of `main` with `change` applied, refused (with the field's message)
    /// if the change makes the parameters invalid.
    pub fn new(main: &Simulation, change: Change) -> Result<Self, FieldError> {
        let mut sim = main.clone();
        let params = change.params(main.model().params);
        params.validate("params")?;
        sim.set_params(params);
        if let Change::MassMoved(d) = change {
            if !d.is_finite() {
                return Err(FieldError::new("what if: mass moved by", "must be a finite number"));
            }
            let r = main.r_target().unwrap_or(main.observe().r);
            sim.place_mass(r + d, false);
        }
        Ok(Self { change, run: Run::new(sim, TWIN_TRAIL) })
    }
}

/// The main sleigh's edit as the twin takes it: parameters with its change
/// applied (dropped if that makes them invalid), the mass with its offset.
pub fn adapt(change: Change, e: Edit) -> Option<Edit> {
    match e {
        Edit::Params(p) => {
            let q = change.params(p);
            q.validate("params").is_ok().then_some(Edit::Params(q))
        }
        Edit::PlaceMass { r, hold } => Some(Edit::PlaceMass { r: r + change.mass_offset(), hold }),
        other => Some(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Params, Tolerance, scenario::presets};

    fn sim(name: &str) -> Simulation {
        let s = presets::find(name).unwrap().scenario;
        Simulation::new(
            s.params,
            &s.initial,
            &s.mode,
            crate::sim::motion::simulation::Direction::Forward,
            f64::INFINITY,
            Tolerance::default(),
        )
    }

    #[test]
    fn a_twin_starts_from_the_same_state_with_one_change() {
        let main = sim("fig-3.4.15");
        let twin = Twin::new(&main, Change::FluidOff).unwrap();
        // The velocities go through the new momenta: equal up to rounding.
        const SAME_STATE: f64 = 1e-12;
        let (a, b) = (main.observe(), twin.run.observe());
        for (x, y) in [(a.x, b.x), (a.y, b.y), (a.theta, b.theta), (a.r, b.r), (a.omega, b.omega), (a.u, b.u)] {
            assert!((x - y).abs() <= SAME_STATE, "{x} vs {y}");
        }
        assert_eq!(twin.run.sim().model().params.eps, 0.0);
        let moved = Twin::new(&main, Change::MassMoved(0.5)).unwrap();
        assert_eq!(moved.run.observe().r, a.r + 0.5);
        let a_axis = crate::sim::model::params::SEMI_AXIS_A;
        let bad = Twin::new(&main, Change::Nudge(a_axis, -100.0)).err().unwrap();
        assert_eq!(bad.field, "params.A");
    }

    #[test]
    fn the_twin_diverges_and_keeps_its_difference_through_edits() {
        let mut main = sim("fig-3.4.15");
        let change = Change::Nudge(crate::sim::model::params::ALPHA, 0.3);
        let mut twin = Twin::new(&main, change).unwrap();
        for k in 1..=200 {
            let t = 0.1 * k as f64;
            main.advance_to(t).unwrap();
            twin.run.advance_to(t, None).unwrap();
            twin.run.record(60.0);
        }
        let (a, b) = (main.observe(), twin.run.observe());
        assert_eq!(twin.run.sim().t(), main.t());
        assert!(a.position().distance(b.position()) > 0.05, "a different alpha takes it elsewhere");
        assert!(twin.run.trail().len() > 10);
        let p = Params { B: 1.5, ..main.model().params };
        twin.run.edit(adapt(change, Edit::Params(p)).unwrap());
        assert_eq!(twin.run.sim().model().params.B, 1.5);
        assert_eq!(twin.run.sim().model().params.alpha, p.alpha + 0.3);
        let too_far = Params { alpha: 999.9, ..p };
        assert_eq!(adapt(change, Edit::Params(too_far)), None, "invalid for the twin: it keeps its own");
    }
}
