//! "What if": a second sleigh started from the running one's state with one thing
//! changed, advanced in lockstep with it, with a trail and plot history of its own.
//! Edits the user makes afterwards reach both, the difference kept.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::sim::{Params, Simulation};

/// The one thing the twin does differently.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Change {
    /// No fluid: eps = 0.
    FluidOff,
    /// The mass (or its target) moved by this much along the blade.
    MassMoved(f64),
    /// One parameter changed by this much (added).
    Nudge(Nudged, f64),
}

/// The parameters a nudge can change (MODEL.md's names).
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Nudged {
    A,
    B,
    a,
    b,
    alpha,
    M,
    m,
    k,
    eps,
}

impl Nudged {
    pub const ALL: [Nudged; 9] =
        [Nudged::A, Nudged::B, Nudged::a, Nudged::b, Nudged::alpha, Nudged::M, Nudged::m, Nudged::k, Nudged::eps];

    pub fn name(self) -> &'static str {
        match self {
            Nudged::A => "A",
            Nudged::B => "B",
            Nudged::a => "a",
            Nudged::b => "b",
            Nudged::alpha => "alpha",
            Nudged::M => "M",
            Nudged::m => "m",
            Nudged::k => "k",
            Nudged::eps => "eps",
        }
    }

    fn slot(self, p: &mut Params) -> &mut f64 {
        match self {
            Nudged::A => &mut p.A,
            Nudged::B => &mut p.B,
            Nudged::a => &mut p.a,
            Nudged::b => &mut p.b,
            Nudged::alpha => &mut p.alpha,
            Nudged::M => &mut p.M,
            Nudged::m => &mut p.m,
            Nudged::k => &mut p.k,
            Nudged::eps => &mut p.eps,
        }
    }
}

impl Change {
    /// The twin's parameters for the main sleigh's `p`.
    pub fn params(self, p: Params) -> Params {
        match self {
            Change::FluidOff => Params { eps: 0.0, ..p },
            Change::MassMoved(_) => p,
            Change::Nudge(which, by) => {
                let mut q = p;
                *which.slot(&mut q) += by;
                q
            }
        }
    }

    /// How far the twin's mass sits from the main one's.
    pub fn mass_offset(self) -> f64 {
        match self {
            Change::MassMoved(d) => d,
            _ => 0.0,
        }
    }

    /// In words, for the legend and the panel.
    pub fn describe(self) -> String {
        match self {
            Change::FluidOff => "fluid off".to_string(),
            Change::MassMoved(d) => format!("mass moved by {d:+}"),
            Change::Nudge(which, by) => format!("{} {by:+}", which.name()),
        }
    }
}

/// One row of the twin's plots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwinPoint {
    pub t: f64,
    pub energy: f64,
    pub p1: f64,
    pub p2: f64,
    pub r: f64,
}

/// Most trail points kept: when full, every other one is dropped (the trail
/// keeps its whole length at half the resolution).
pub const TWIN_TRAIL: usize = 20_000;

pub struct Twin {
    pub change: Change,
    pub sim: Simulation,
    /// Contact-point positions, thinned.
    pub trail: Vec<[f64; 2]>,
    pub history: VecDeque<TwinPoint>,
    /// Why it stopped (an integration failure); the main sleigh runs on.
    pub error: Option<String>,
    min_distance: f64,
}

impl Twin {
    /// A twin of `main` with `change` applied, refused (with the field's message)
    /// if the change makes the parameters invalid.
    pub fn new(main: &Simulation, change: Change) -> Result<Self, crate::sim::FieldError> {
        let mut sim = main.clone();
        let params = change.params(main.model().params);
        params.validate("params")?;
        sim.set_params(params);
        if let Change::MassMoved(d) = change {
            if !d.is_finite() {
                return Err(crate::sim::FieldError::new("what if: mass moved by", "must be a finite number"));
            }
            let r = main.r_target().unwrap_or(main.observe().r);
            sim.place_mass(r + d, false);
        }
        let mut twin =
            Self { change, sim, trail: Vec::new(), history: VecDeque::new(), error: None, min_distance: 0.01 };
        twin.record(f64::INFINITY);
        Ok(twin)
    }

    /// Advances to `t` (the main sleigh's time); a failure stops only the twin.
    pub fn advance_to(&mut self, t: f64) {
        if self.error.is_some() {
            return;
        }
        if let Err(e) = self.sim.advance_to(t) {
            self.error = Some(format!("the twin stopped: {e}"));
        }
    }

    /// A trail point (if it moved far enough) and a plot row; history older
    /// than `span` before now is dropped.
    pub fn record(&mut self, span: f64) {
        let o = self.sim.observe();
        let t = self.sim.t();
        if self.trail.last().is_none_or(|l| (l[0] - o.x).hypot(l[1] - o.y) >= self.min_distance) {
            self.trail.push([o.x, o.y]);
            if self.trail.len() > TWIN_TRAIL {
                self.trail = self.trail.iter().step_by(2).copied().collect();
                self.min_distance *= 2.0;
            }
        }
        self.history.push_back(TwinPoint { t, energy: o.energy, p1: o.p1, p2: o.p2, r: o.r });
        while self.history.front().is_some_and(|h| h.t < t - span) {
            self.history.pop_front();
        }
    }

    /// The main sleigh's parameters changed: the twin takes them, its change kept.
    pub fn follow_params(&mut self, p: Params) {
        let q = self.change.params(p);
        if q.validate("params").is_ok() {
            self.sim.set_params(q);
        }
    }

    /// The main sleigh's mass was moved: the twin's goes along, offset kept.
    pub fn follow_mass(&mut self, r: f64, holding: bool) {
        self.sim.place_mass(r + self.change.mass_offset(), holding);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Tolerance, presets};

    fn sim(name: &str) -> Simulation {
        let s = presets::find(name).unwrap().scenario;
        Simulation::new(
            s.params,
            &s.initial,
            &s.mode,
            crate::sim::simulation::Direction::Forward,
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
        let (a, b) = (main.observe(), twin.sim.observe());
        for (x, y) in [(a.x, b.x), (a.y, b.y), (a.theta, b.theta), (a.r, b.r), (a.omega, b.omega), (a.u, b.u)] {
            assert!((x - y).abs() <= SAME_STATE, "{x} vs {y}");
        }
        assert_eq!(twin.sim.model().params.eps, 0.0);
        let moved = Twin::new(&main, Change::MassMoved(0.5)).unwrap();
        assert_eq!(moved.sim.observe().r, a.r + 0.5);
        let bad = Twin::new(&main, Change::Nudge(Nudged::A, -100.0)).err().unwrap();
        assert_eq!(bad.field, "params.A");
    }

    #[test]
    fn the_twin_diverges_and_keeps_its_difference_through_edits() {
        let mut main = sim("fig-3.4.15");
        let mut twin = Twin::new(&main, Change::Nudge(Nudged::alpha, 0.3)).unwrap();
        for k in 1..=200 {
            let t = 0.1 * k as f64;
            main.advance_to(t).unwrap();
            twin.advance_to(t);
            twin.record(60.0);
        }
        let (a, b) = (main.observe(), twin.sim.observe());
        assert_eq!(twin.sim.t(), main.t());
        assert!((a.x - b.x).hypot(a.y - b.y) > 0.05, "a different alpha takes it elsewhere");
        assert!(twin.trail.len() > 10);
        let p = Params { B: 1.5, ..main.model().params };
        twin.follow_params(p);
        assert_eq!(twin.sim.model().params.B, 1.5);
        assert_eq!(twin.sim.model().params.alpha, p.alpha + 0.3);
    }
}
