//! The actuator's target schedule: piecewise constant, on intervals closed on the
//! left, the first target holding before the first time.

use serde::{Deserialize, Serialize};

/// One point of a target's schedule or path: from time `t`, the level `level`
/// (where the mass is sent). Files and links write it `[t, level]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct Knot {
    pub t: f64,
    pub level: f64,
}

impl Knot {
    pub const fn new(t: f64, level: f64) -> Self {
        Knot { t, level }
    }
}

impl From<[f64; 2]> for Knot {
    fn from([t, level]: [f64; 2]) -> Self {
        Knot { t, level }
    }
}

impl From<Knot> for [f64; 2] {
    fn from(k: Knot) -> Self {
        [k.t, k.level]
    }
}

/// A knot reads as the `[t, level]` pair it is written as (tests compare them).
impl PartialEq<[f64; 2]> for Knot {
    fn eq(&self, other: &[f64; 2]) -> bool {
        [self.t, self.level] == *other
    }
}

/// `[[t0, r0], [t1, r1], ...]` with strictly increasing times (checked by
/// [`crate::sim::Scenario::validate`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Schedule(pub Vec<Knot>);

impl Schedule {
    /// A single target from the start.
    pub fn constant(r: f64) -> Self {
        Self(vec![Knot::new(0.0, r)])
    }

    /// No entries: a mass driven by a gait instead.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// A schedule from `[t, level]` pairs.
    pub fn of(pairs: &[[f64; 2]]) -> Self {
        Self(pairs.iter().map(|&p| Knot::from(p)).collect())
    }

    /// The target in effect at `t`: the last entry with `t_i <= t`, else the first.
    /// An empty schedule (a mass driven by a gait) reads 0.
    pub fn target_at(&self, t: f64) -> f64 {
        let i = self.0.partition_point(|e| e.t <= t);
        self.0.get(i.saturating_sub(1)).map_or(0.0, |e| e.level)
    }

    /// The first switch time strictly after `t` (where the target may change).
    pub fn next_switch_after(&self, t: f64) -> Option<f64> {
        let i = self.0.partition_point(|e| e.t <= t);
        self.0.get(i).map(|e| e.t)
    }

    /// The switch times, for drawing them on plots and trails.
    pub fn switch_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.0.iter().map(|e| e.t)
    }
}

/// A target that may move at a limited rate: knots `[t, r]`, linear between
/// neighbours, constant before the first and after the last. Two knots at one
/// time make a jump, the later one holding from that time on (closed on the
/// left, like [`Schedule`]). The simulation cuts its steps at every knot, where
/// the target's slope changes.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetPath(Vec<Knot>);

/// The piece of a [`TargetPath`] in effect at some time: `r0 + slope (t - t0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub t0: f64,
    pub r0: f64,
    pub slope: f64,
}

impl Segment {
    pub fn at(&self, t: f64) -> f64 {
        if self.slope == 0.0 { self.r0 } else { self.r0 + self.slope * (t - self.t0) }
    }
}

impl TargetPath {
    /// A constant target.
    pub fn constant(r: f64) -> Self {
        Self(vec![Knot::new(0.0, r)])
    }

    /// The scenario's instant switches.
    pub fn from_schedule(s: &Schedule) -> Self {
        let mut knots = Vec::with_capacity(2 * s.0.len());
        for (i, e) in s.0.iter().enumerate() {
            if i > 0 {
                knots.push(Knot::new(e.t, s.0[i - 1].level));
            }
            knots.push(*e);
        }
        Self(knots)
    }

    /// From `r0` at `t0`, following `commands` `[[t_i, r_i]]` (times increasing)
    /// but moving at no more than `rate` per second: each command is chased from
    /// wherever the target is when it arrives. An infinite rate jumps.
    pub fn rate_limited(t0: f64, r0: f64, commands: &[[f64; 2]], rate: f64) -> Self {
        let mut knots = vec![Knot::new(t0, r0)];
        let (mut t, mut r) = (t0, r0);
        for (i, c) in commands.iter().enumerate() {
            let until = commands.get(i + 1).map_or(f64::INFINITY, |n| n[0].max(t));
            let tc = c[0].max(t);
            let gap = c[1] - r;
            if gap == 0.0 {
                continue;
            }
            if tc > t {
                knots.push(Knot::new(tc, r));
            }
            let arrive = tc + gap.abs() / rate;
            if arrive == tc {
                // A gap of rounding size: take the command's value as it is.
                match knots.last_mut() {
                    Some(last) if last.t == tc => last.level = c[1],
                    _ => knots.push(Knot::new(tc, c[1])),
                }
                (t, r) = (tc, c[1]);
            } else if arrive <= until {
                knots.push(Knot::new(arrive, c[1]));
                (t, r) = (arrive, c[1]);
            } else {
                r += gap.signum() * rate * (until - tc);
                knots.push(Knot::new(until, r));
                t = until;
            }
        }
        Self(knots)
    }

    pub fn knots(&self) -> &[Knot] {
        &self.0
    }

    /// The piece in effect at `t`.
    pub fn segment_at(&self, t: f64) -> Segment {
        let i = self.0.partition_point(|k| k.t <= t);
        if i == 0 {
            return Segment { t0: t, r0: self.0.first().map_or(0.0, |k| k.level), slope: 0.0 };
        }
        let a = self.0[i - 1];
        match self.0.get(i) {
            Some(b) if b.t > a.t => Segment { t0: a.t, r0: a.level, slope: (b.level - a.level) / (b.t - a.t) },
            _ => Segment { t0: a.t, r0: a.level, slope: 0.0 },
        }
    }

    pub fn target_at(&self, t: f64) -> f64 {
        self.segment_at(t).at(t)
    }

    /// The first knot strictly after `t` (where the slope or the value may change).
    pub fn next_knot_after(&self, t: f64) -> Option<f64> {
        let i = self.0.partition_point(|k| k.t <= t);
        self.0.get(i).map(|k| k.t)
    }

    /// The greatest rate of change between knots (infinite at a jump).
    pub fn max_rate(&self) -> f64 {
        self.0
            .windows(2)
            .map(|w| (w[1].level - w[0].level).abs() / (w[1].t - w[0].t))
            .filter(|x| !x.is_nan())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_on_the_left_first_holds_before() {
        let s = Schedule::of(&[[0.0, 1.0], [10.0, 0.4], [30.0, 2.0]]);
        assert_eq!(s.target_at(-5.0), 1.0);
        assert_eq!(s.target_at(0.0), 1.0);
        assert_eq!(s.target_at(9.999), 1.0);
        assert_eq!(s.target_at(10.0), 0.4);
        assert_eq!(s.target_at(29.0), 0.4);
        assert_eq!(s.target_at(30.0), 2.0);
        assert_eq!(s.target_at(1e9), 2.0);
        assert_eq!(s.next_switch_after(0.0), Some(10.0));
        assert_eq!(s.next_switch_after(10.0), Some(30.0));
        assert_eq!(s.next_switch_after(30.0), None);
        assert_eq!(Schedule::of(&[[5.0, 3.0]]).target_at(0.0), 3.0);
    }

    #[test]
    fn a_path_from_a_schedule_switches_like_it() {
        let s = Schedule::of(&[[0.0, 1.0], [10.0, 0.4], [30.0, 2.0]]);
        let p = TargetPath::from_schedule(&s);
        for t in [-5.0, 0.0, 5.0, 9.999, 10.0, 20.0, 29.999, 30.0, 1e9] {
            assert_eq!(p.target_at(t), s.target_at(t), "t = {t}");
        }
        assert_eq!(p.next_knot_after(0.0), Some(10.0));
        assert_eq!(p.next_knot_after(10.0), Some(30.0));
        assert_eq!(p.next_knot_after(30.0), None);
        assert_eq!(p.max_rate(), f64::INFINITY);
    }

    #[test]
    fn rate_limited_commands_ramp_and_are_overtaken() {
        // From 0 at t = 1: to 2 at rate 0.5 (arrives at t = 5), but at t = 3
        // (value 1) a new command -1 turns it back (arrives at t = 7).
        let p = TargetPath::rate_limited(1.0, 0.0, &[[1.0, 2.0], [3.0, -1.0]], 0.5);
        assert_eq!(p.knots(), &[[1.0, 0.0], [3.0, 1.0], [7.0, -1.0]]);
        assert_eq!(p.target_at(2.0), 0.5);
        assert_eq!(p.target_at(5.0), 0.0);
        assert_eq!(p.target_at(100.0), -1.0);
        assert!((p.max_rate() - 0.5).abs() < 1e-15);
        // A command equal to the value adds no knot; a later one waits for its time.
        let q = TargetPath::rate_limited(0.0, 1.0, &[[0.0, 1.0], [4.0, 2.0]], 1.0);
        assert_eq!(q.knots(), &[[0.0, 1.0], [4.0, 1.0], [5.0, 2.0]]);
    }
}
