//! One running sleigh as the app shows it: its simulation, its trail and plot
//! history, and why it stopped if it did. The main sleigh and the "what if" twin
//! are both a [`Run`] (and so will be the members of an ensemble), so the lab
//! advances, records and edits them the same way.

use std::collections::VecDeque;

use crate::lab::live_section::{SectionPoints, SectionSpec};
use crate::lab::trail::{SharedTrail, Trail};
use crate::sim::{Observables, Simulation};

/// One row of the live plots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryPoint {
    pub t: f64,
    pub energy: f64,
    pub p1: f64,
    pub p2: f64,
    pub r: f64,
    pub r_target: Option<f64>,
    /// The work done on the sleigh and the energy drag and dampers took, since t = 0.
    pub work: f64,
    pub dissipated: f64,
    /// The body's speeds, for the swim readout's mean over a gait period.
    pub u: f64,
    pub omega: f64,
}

pub use crate::sim::motion::edit::Edit;

pub struct Run {
    sim: Simulation,
    trail: SharedTrail,
    pub history: VecDeque<HistoryPoint>,
    /// Why it stopped (an integration failure); it stays on its last valid state.
    pub error: Option<String>,
}

impl Run {
    pub fn new(sim: Simulation, trail_capacity: usize) -> Self {
        let trail = std::sync::Arc::new(std::sync::Mutex::new(Trail::new(trail_capacity)));
        Self { sim, trail, history: VecDeque::new(), error: None }
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// For the steering controller, which moves the actuator's target.
    pub(super) fn sim_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    pub fn observe(&self) -> Observables {
        self.sim.observe()
    }

    /// The trail, locked (a poisoned lock is taken over: the data stays usable).
    pub fn trail(&self) -> std::sync::MutexGuard<'_, Trail> {
        crate::sim::locked(&self.trail)
    }

    /// A handle the renderer's prepare step reads new points from.
    pub fn trail_handle(&self) -> SharedTrail {
        self.trail.clone()
    }

    /// Starts again from `sim`: trail, history and error cleared.
    pub fn restart(&mut self, sim: Simulation) {
        self.sim = sim;
        self.trail().clear();
        self.history.clear();
        self.error = None;
    }

    /// Advances to `t`, recording its section crossings when `section` is given;
    /// a failure is kept in [`Run::error`] and the run stops there.
    pub fn advance_to(&mut self, t: f64, section: Option<(&SectionSpec, &mut SectionPoints)>) -> Result<(), String> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        let advanced = match section {
            None => self.sim.advance_to(t),
            Some((spec, points)) => self.sim.advance_to_observed(t, &mut |t0, t1, at| points.observe(spec, t0, t1, at)),
        };
        advanced.map(|_| ()).map_err(|e| {
            let e = e.to_string();
            self.error = Some(e.clone());
            e
        })
    }

    /// A trail point (if it moved far enough) and a plot row; history older than
    /// `span` before now is dropped.
    pub fn record(&mut self, span: f64) {
        let o = self.sim.observe();
        let t = self.sim.t();
        self.trail().push(o.position(), t);
        self.history.push_back(HistoryPoint {
            t,
            energy: o.energy,
            p1: o.p1,
            p2: o.p2,
            r: o.r,
            r_target: self.sim.r_target(),
            work: o.work,
            dissipated: o.dissipated,
            u: o.u,
            omega: o.omega,
        });
        // A ring: dropping the oldest sample costs nothing (a Vec would shift the
        // whole window for every sample at high speed).
        while self.history.front().is_some_and(|h| h.t < t - span) {
            self.history.pop_front();
        }
    }

    pub fn edit(&mut self, e: Edit) {
        self.sim.edit(e);
    }
}
