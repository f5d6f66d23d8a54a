//! The Poincaré section of the running sleigh (and its twin): where the run
//! crosses a surface in the chosen direction, found on every step's dense output
//! as `sleigh section` finds them (`sim::section::crossings_in_step`), shown in a
//! plane of two run columns and accumulated until cleared.

use crate::sim::Observables;
use crate::sim::explore::section::crossings_in_step;

pub use crate::sim::explore::section::SectionSpec;

/// The crossings of one run, in the section's plane.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SectionPoints {
    /// (x, y) in the plane, and when.
    pub xy: Vec<[f64; 2]>,
    pub t: Vec<f64>,
}

/// Most points kept per run (the oldest go first).
pub const MAX_POINTS: usize = 100_000;

impl SectionPoints {
    /// A step of the run: its crossings, if any, are added.
    pub fn observe(&mut self, spec: &SectionSpec, t0: f64, t1: f64, at: &mut dyn FnMut(f64) -> Observables) {
        for t in crossings_in_step(spec.surface, spec.direction, t0, t1, at) {
            let o = at(t);
            self.xy.push([spec.x.of(&o), spec.y.of(&o)]);
            self.t.push(t);
        }
        if self.xy.len() > MAX_POINTS {
            let extra = self.xy.len() - MAX_POINTS;
            self.xy.drain(..extra);
            self.t.drain(..extra);
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct LiveSection {
    pub spec: SectionSpec,
    pub main: SectionPoints,
    pub twin: SectionPoints,
}
