//! A running ensemble: N [`Member`]s from `sim::explore::ensemble`'s member
//! scenarios, advanced in lockstep with the sleigh at its tolerance, reached by
//! live edits (a member keeps its own value of a spread parameter), summarised
//! per sample as percentile bands of E, p1, p2 and r and the spread of their
//! positions. From [`AWAY_FROM`] members they run in the workers (`away`),
//! shown a round behind the sleigh, and summarised per round.

use crate::sim::model::limits::Range;
use std::collections::VecDeque;

use glam::DVec2;

use crate::lab::trail::{SharedTrail, Trail};
use crate::sim::explore::ensemble::{EnsembleSpec, Spread};
use crate::sim::explore::shard::{Member, Row, member_scenarios, members};
use crate::sim::motion::edit::Edit;
use crate::sim::{FieldError, Scenario, Tolerance};

mod away;
use away::Away;
pub use away::{Post, ROUNDS_AHEAD};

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
    /// Members whose scenario was invalid (a parameter pushed out of range).
    pub skipped: usize,
    pub bands: VecDeque<Band>,
    /// Where the members run: in the frame, or in the workers.
    place: Place,
    /// Each member as shown: the frame's members now, or the workers' last
    /// whole round.
    rows: Vec<Row>,
    /// Each member's colour value, and their numbers in the spec.
    values: Vec<f64>,
    ks: Vec<usize>,
    /// The scenario and tolerance the members start from, and the live edits
    /// since then with their times: what members replay when they move.
    base: Scenario,
    tol: Tolerance,
    log: Vec<(f64, Edit)>,
    /// Every member's trail in one ring of tagged points (the tag is the
    /// member's colour value), drawn as fading dots in one instanced draw.
    trail: SharedTrail,
    /// Each member's last kept trail point, for thinning member by member.
    last: Vec<Option<DVec2>>,
    /// The lowest and highest colour value (fixed once the members are made).
    range: Range,
}

enum Place {
    Here(Vec<Member>),
    Away(Away),
}

/// From this many members an ensemble runs in the workers, where there are
/// any: fewer cost the frame little, and draw as bodies.
pub const AWAY_FROM: usize = 1000;

/// Points the members' trails keep between them: a few seconds of 10,000
/// members, minutes of a hundred (4 MiB on the GPU).
pub const TRAIL_POINTS: usize = 1 << 18;

/// Up to this many members are also drawn as faint bodies; more are dots.
pub const FAINT_BODIES: usize = 30;

fn percentiles(v: &mut [f64]) -> [f64; 3] {
    // A selection, not a sort: 10,000 members a round on the page's main thread.
    let mut at = |q: f64| match v.len() {
        0 => f64::NAN,
        n => *v.select_nth_unstable_by(((n - 1) as f64 * q).round() as usize, f64::total_cmp).1,
    };
    [at(0.1), at(0.5), at(0.9)]
}

impl Ensemble {
    /// The members at t = 0 from `base` (the lab resets to start one), in
    /// the frame, or split over `workers` from [`AWAY_FROM`] members.
    pub fn new(base: &Scenario, spec: EnsembleSpec, tol: Tolerance, workers: usize) -> Result<Self, FieldError> {
        spec.validate()?;
        let scenarios = member_scenarios(base, &spec, 0..spec.n);
        if scenarios.is_empty() {
            return Err(FieldError::new("spread", "no member's scenario is valid"));
        }
        let ks: Vec<usize> = scenarios.iter().map(|(k, _, _)| *k).collect();
        let values: Vec<f64> = scenarios.iter().map(|(_, _, v)| *v).collect();
        let skipped = spec.n - ks.len();
        let place = if workers == 0 || spec.n < AWAY_FROM {
            Place::Here(members(&scenarios, tol))
        } else {
            Place::Away(Away::new(base, &spec, tol, &ks, workers, &[], 0.0))
        };
        let rows = match &place {
            Place::Here(m) => m.iter().map(Member::row).collect(),
            Place::Away(_) => Vec::new(),
        };
        let last = vec![None; ks.len()];
        let trail = std::sync::Arc::new(std::sync::Mutex::new(Trail::new(TRAIL_POINTS)));
        let range = values
            .iter()
            .fold(Range::new(f64::INFINITY, f64::NEG_INFINITY), |r, v| Range::new(r.lo.min(*v), r.hi.max(*v)));
        let (base, log) = (base.clone(), Vec::new());
        Ok(Self { spec, skipped, bands: VecDeque::new(), place, rows, values, ks, base, tol, log, trail, last, range })
    }

    /// How many members there are.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Each member as shown, in order (none yet while the workers make them).
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// Each member's colour value, in order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The members, where the frame runs them.
    pub fn members(&self) -> Option<&[Member]> {
        match &self.place {
            Place::Here(m) => Some(m),
            Place::Away(_) => None,
        }
    }

    /// How many workers run the members (0: the frame does), and how many
    /// rounds of theirs have been shown.
    pub fn away(&self) -> Option<(usize, u64)> {
        match &self.place {
            Place::Here(_) => None,
            Place::Away(a) => Some((a.workers(), a.shown)),
        }
    }

    /// The rows shown, hashed by their bits (the page test's check that the
    /// workers' members are the frame's).
    pub fn digest(&self) -> u64 {
        let numbers = |r: &Row| [r.t, r.x, r.y, r.theta, r.energy, r.p1, r.p2, r.r];
        crate::sim::explore::digest(self.rows.iter().flat_map(numbers))
    }

    /// Whether the workers owe a round.
    pub fn waiting(&self) -> bool {
        matches!(&self.place, Place::Away(a) if a.pending())
    }

    /// The time the members are shown at.
    pub fn t(&self) -> f64 {
        self.rows.iter().find(|r| !r.failed).or(self.rows.first()).map_or(0.0, |r| r.t)
    }

    /// Every member in the frame to `t` (a failed member stops where it
    /// failed); members in the workers are asked at the frame's end.
    pub fn advance_to(&mut self, t: f64) {
        if let Place::Here(members) = &mut self.place {
            members.iter_mut().for_each(|m| m.advance_to(t));
            self.rows.clear();
            self.rows.extend(members.iter().map(Member::row));
        }
    }

    /// A live edit at the sleigh's time `t`: parameters with each member's
    /// own spread value kept.
    pub fn edit(&mut self, e: Edit, t: f64) {
        self.log.push((t, e));
        match &mut self.place {
            Place::Here(members) => members.iter_mut().for_each(|m| m.edit(self.spec.spread, e)),
            Place::Away(away) => away.edit(e, t),
        }
    }

    /// Members in the frame from [`AWAY_FROM`] go to `workers` (just
    /// loaded), each shard replaying the live edits, asked for `t`.
    pub fn go_away(&mut self, workers: usize, t: f64) {
        if workers > 0 && self.spec.n >= AWAY_FROM && matches!(self.place, Place::Here(_)) {
            self.place = Place::Away(Away::new(&self.base, &self.spec, self.tol, &self.ks, workers, &self.log, t));
        }
    }

    /// The workers failed: the members are made again in the frame and
    /// brought to the sleigh's time `t` with the live edits replayed, so
    /// they are where the workers' would be.
    pub fn come_back(&mut self, t: f64) {
        if matches!(self.place, Place::Here(_)) {
            return;
        }
        let mut members = members(&member_scenarios(&self.base, &self.spec, 0..self.spec.n), self.tol);
        for &(te, e) in &self.log {
            members.iter_mut().for_each(|m| m.advance_to(te));
            members.iter_mut().for_each(|m| m.edit(self.spec.spread, e));
        }
        members.iter_mut().for_each(|m| m.advance_to(t));
        self.rows = members.iter().map(Member::row).collect();
        self.place = Place::Here(members);
    }

    /// The workers' jobs to post now (none for members in the frame).
    pub fn take_posts(&mut self) -> Vec<Post> {
        match &mut self.place {
            Place::Away(a) => a.take_posts(),
            Place::Here(_) => Vec::new(),
        }
    }

    /// A round for the sleigh's time `t`, when the workers have room.
    pub fn ask(&mut self, t: f64) {
        if let Place::Away(a) = &mut self.place {
            a.ask(t);
        }
    }

    /// The drops the workers need when this ensemble goes.
    pub fn retire(self) -> Vec<Post> {
        match self.place {
            Place::Away(a) => a.retire(),
            Place::Here(_) => Vec::new(),
        }
    }

    /// Whether shard `id` holds some of these members.
    pub fn holds(&self, id: u64) -> bool {
        matches!(&self.place, Place::Away(a) if a.holds(id))
    }

    /// A shard's answer to a round: each round now whole is shown, with its
    /// band and trail points (`origin` and `min_distance` as for
    /// [`Ensemble::record_trail`]).
    pub fn accept(
        &mut self,
        shard: u64,
        round: u64,
        bytes: &[u8],
        origin: DVec2,
        min_distance: f64,
    ) -> Result<(), String> {
        let Place::Away(a) = &mut self.place else { return Ok(()) };
        for (t, rows) in a.accept(shard, round, bytes)? {
            self.rows = rows;
            self.record(t, super::HISTORY_SPAN);
            self.record_trail(origin, min_distance);
        }
        Ok(())
    }

    /// One band at time `t`; bands older than `span` are dropped.
    pub fn record(&mut self, t: f64, span: f64) {
        let obs: Vec<&Row> = self.rows.iter().filter(|r| !r.failed).collect();
        let col = |f: fn(&Row) -> f64| percentiles(&mut obs.iter().map(|r| f(r)).collect::<Vec<_>>());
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
        for ((row, v), last) in self.rows.iter().zip(&self.values).zip(&mut self.last) {
            let (at, t) = (row.position(), row.t);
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
