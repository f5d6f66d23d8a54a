//! A running ensemble: N [`Run`]s from `sim::explore::ensemble`'s member scenarios,
//! advanced in lockstep with the sleigh at its tolerance, reached by live edits
//! (a member keeps its own value of a spread parameter), summarised per sample as
//! percentile bands of E, p1, p2 and r and the spread of their positions.

use crate::sim::model::limits::Range;
use std::collections::VecDeque;

use glam::DVec2;

use crate::lab::live_run::{Edit, Run};
use crate::lab::trail::{SharedTrail, Trail};
use crate::sim::explore::ensemble::{EnsembleSpec, Spread};
use crate::sim::explore::sweep::Target;
use crate::sim::{FieldError, Scenario, Simulation, Tolerance};

/// The 10th, 50th and 90th percentiles of E, p1, p2 and r over the members at t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub t: f64,
    pub energy: [f64; 3],
    pub p1: [f64; 3],
    pub p2: [f64; 3],
    pub r: [f64; 3],
    /// RMS distance of the members' contact points from their centroid.
    pub spread: f64,
}

/// Seconds over which the spread's growth rate is measured.
pub const GROWTH_WINDOW: f64 = 10.0;

pub struct Ensemble {
    pub spec: EnsembleSpec,
    /// The members that could start, and the value each is coloured by.
    pub members: Vec<(Run, f64)>,
    /// Members whose scenario was invalid (a parameter pushed out of range).
    pub skipped: usize,
    pub bands: VecDeque<Band>,
    /// Every member's trail in one ring of tagged points (the tag is the
    /// member's colour value), drawn as fading dots in one instanced draw.
    trail: SharedTrail,
    /// Each member's last kept trail point, for thinning member by member.
    last: Vec<Option<DVec2>>,
    /// The lowest and highest colour value (fixed once the members are made).
    range: Range,
}

/// Points the members' trails keep between them: a few seconds of 10,000
/// members, minutes of a hundred (4 MiB on the GPU).
pub const TRAIL_POINTS: usize = 1 << 18;

/// Up to this many members are also drawn as faint bodies; more are dots.
pub const FAINT_BODIES: usize = 30;

fn percentiles(v: &mut [f64]) -> [f64; 3] {
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v.get(((v.len().max(1) - 1) as f64 * q).round() as usize).copied().unwrap_or(f64::NAN);
    [at(0.1), at(0.5), at(0.9)]
}

impl Ensemble {
    /// The members at t = 0 from `base` (the lab resets to start one).
    pub fn new(base: &Scenario, spec: EnsembleSpec, tol: Tolerance) -> Result<Self, FieldError> {
        spec.validate()?;
        let mut members = Vec::with_capacity(spec.n);
        let mut skipped = 0;
        for k in 0..spec.n {
            let (s, value) = spec.member(base, k);
            if s.validate().is_err() {
                skipped += 1;
                continue;
            }
            let sim = Simulation::forward(&s, tol);
            // No trail ring of their own: members are drawn where they are.
            members.push((Run::new(sim, 0), value));
        }
        if members.is_empty() {
            return Err(FieldError::new("spread", "no member's scenario is valid"));
        }
        let last = vec![None; members.len()];
        let trail = std::sync::Arc::new(std::sync::Mutex::new(Trail::new(TRAIL_POINTS)));
        let range = members
            .iter()
            .fold(Range::new(f64::INFINITY, f64::NEG_INFINITY), |r, (_, v)| Range::new(r.lo.min(*v), r.hi.max(*v)));
        Ok(Self { spec, members, skipped, bands: VecDeque::new(), trail, last, range })
    }

    /// Every member to `t` (a failed member stops where it failed).
    pub fn advance_to(&mut self, t: f64) {
        for (run, _) in &mut self.members {
            let _ = run.advance_to(t, None);
        }
    }

    /// A live edit: parameters with each member's own spread value kept.
    pub fn edit(&mut self, e: Edit) {
        for (run, value) in &mut self.members {
            let e = match (e, self.spec.spread) {
                (Edit::Params(mut p), Spread::Along(Target::Param(f), _)) => {
                    (f.field().set)(&mut p, *value);
                    if p.validate("params").is_err() {
                        continue;
                    }
                    Edit::Params(p)
                }
                (e, _) => e,
            };
            run.edit(e);
        }
    }

    /// One band at time `t`; bands older than `span` are dropped.
    pub fn record(&mut self, t: f64, span: f64) {
        let obs: Vec<_> = self.members.iter().filter(|(r, _)| r.error.is_none()).map(|(r, _)| r.observe()).collect();
        let col = |f: fn(&crate::sim::Observables) -> f64| percentiles(&mut obs.iter().map(f).collect::<Vec<_>>());
        let (energy, p1, p2, r) = (col(|o| o.energy), col(|o| o.p1), col(|o| o.p2), col(|o| o.r));
        let n = obs.len().max(1) as f64;
        let centroid = obs.iter().map(|o| o.position()).sum::<glam::DVec2>() / n;
        let spread = (obs.iter().map(|o| o.position().distance_squared(centroid)).sum::<f64>() / n).sqrt();
        self.bands.push_back(Band { t, energy, p1, p2, r, spread });
        while self.bands.front().is_some_and(|b| b.t < t - span) {
            self.bands.pop_front();
        }
    }

    /// A trail point for every member that moved `min_distance` since its last,
    /// relative to `origin` (the sleigh's trail's, so both draw in one frame).
    pub fn record_trail(&mut self, origin: DVec2, min_distance: f64) {
        let Range { lo, hi } = self.value_range();
        let mut trail = crate::sim::locked(&self.trail);
        if trail.origin != origin {
            trail.clear();
            trail.origin = origin;
            self.last.iter_mut().for_each(|l| *l = None);
        }
        for ((run, v), last) in self.members.iter().zip(&mut self.last) {
            let (at, t) = (run.observe().position(), run.sim().t());
            if last.is_some_and(|l| l.distance(at) < min_distance) {
                continue;
            }
            *last = Some(at);
            trail.push_tagged(at, t, colour_value(*v, lo, hi) as f32);
        }
    }

    pub fn clear_trail(&mut self) {
        crate::sim::locked(&self.trail).clear();
        self.last.iter_mut().for_each(|l| *l = None);
    }

    /// The members' trail ring, for the renderer.
    pub fn trail_handle(&self) -> SharedTrail {
        self.trail.clone()
    }

    /// The spread's exponential growth rate over the last [`GROWTH_WINDOW`]
    /// seconds: d ln(spread) / dt.
    pub fn growth_rate(&self) -> Option<f64> {
        let last = self.bands.back()?;
        let then = self.bands.iter().find(|b| b.t >= last.t - GROWTH_WINDOW)?;
        (last.t > then.t && then.spread > 0.0 && last.spread > 0.0)
            .then(|| (last.spread / then.spread).ln() / (last.t - then.t))
    }

    /// What the colours mean: the spread number, or the angle on the disc.
    pub fn colour_label(&self) -> String {
        match self.spec.spread {
            Spread::Along(t, _) => t.key().to_string(),
            Spread::Disc(_) => "angle on the (p1, p2) disc".to_string(),
        }
    }

    /// The range of the members' colour values.
    pub fn value_range(&self) -> Range {
        self.range
    }
}

/// Where `v` sits in the colour map over [lo, hi] (the middle when they are equal).
pub fn colour_value(v: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 }
}
