//! An ensemble's members, wherever they run: in the frame (the lab's own) or
//! as a shard of them in a worker, which keeps its members between jobs,
//! advances them to the lab's time, applies the sleigh's live edits to them at
//! that time, and answers with one [`Row`] per member. Both run the same
//! [`Member`]s, so an ensemble away from the frame is the frame's bit for bit.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::sim::explore::ensemble::{EnsembleSpec, Spread};
use crate::sim::explore::sweep::Target;
use crate::sim::motion::edit::Edit;
use crate::sim::{Scenario, Simulation, Tolerance};

/// One member: its sleigh, the value it is coloured by, and why it stopped
/// (an integration failure: it stays on its last valid state).
pub struct Member {
    pub sim: Simulation,
    pub value: f64,
    pub error: Option<String>,
}

/// The members of `spec` on `base` numbered in `range` whose scenarios are
/// valid (a spread can push one out of range), each with its number and its
/// colour value. The frame, the lab and a worker's shard count them the same way.
pub fn member_scenarios(base: &Scenario, spec: &EnsembleSpec, range: Range<usize>) -> Vec<(usize, Scenario, f64)> {
    range
        .map(|k| {
            let (s, value) = spec.member(base, k);
            (k, s, value)
        })
        .filter(|(_, s, _)| s.validate().is_ok())
        .collect()
}

/// Those members at t = 0.
pub fn members(scenarios: &[(usize, Scenario, f64)], tol: Tolerance) -> Vec<Member> {
    scenarios.iter().map(|(_, s, v)| Member::new(s, *v, tol)).collect()
}

impl Member {
    pub fn new(scenario: &Scenario, value: f64, tol: Tolerance) -> Self {
        Self { sim: Simulation::forward(scenario, tol), value, error: None }
    }

    /// To `t`; a failure stops the member where it failed.
    pub fn advance_to(&mut self, t: f64) {
        if self.error.is_none()
            && let Err(e) = self.sim.advance_to(t)
        {
            self.error = Some(e.to_string());
        }
    }

    /// A live edit, the member keeping its own value of a spread parameter
    /// (an edit that would push it out of range passes it by).
    pub fn edit(&mut self, spread: Spread, e: Edit) {
        let e = match (e, spread) {
            (Edit::Params(mut p), Spread::Along(Target::Param(f), _)) => {
                (f.field().set)(&mut p, self.value);
                if p.validate("params").is_err() {
                    return;
                }
                Edit::Params(p)
            }
            (e, _) => e,
        };
        self.sim.edit(e);
    }

    pub fn row(&self) -> Row {
        let o = self.sim.observe();
        let (t, failed) = (self.sim.t(), self.error.is_some());
        Row { t, x: o.x, y: o.y, theta: o.theta, energy: o.energy, p1: o.p1, p2: o.p2, r: o.r, failed }
    }
}

/// What the lab draws and summarises of a member at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub energy: f64,
    pub p1: f64,
    pub p2: f64,
    pub r: f64,
    pub failed: bool,
}

/// Numbers a row takes on the wire.
const ROW_WORDS: usize = 9;

impl Row {
    pub fn position(&self) -> glam::DVec2 {
        glam::DVec2::new(self.x, self.y)
    }
}

/// Rows as bytes: each number's bits, little-endian, so they come back exact
/// and cheap to read (10,000 members are 720 kB, not megabytes of text).
pub fn write_rows(rows: impl Iterator<Item = Row>) -> Vec<u8> {
    let mut out = Vec::new();
    for r in rows {
        let failed = if r.failed { 1.0 } else { 0.0 };
        for v in [r.t, r.x, r.y, r.theta, r.energy, r.p1, r.p2, r.r, failed] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

pub fn read_rows(bytes: &[u8]) -> Result<Vec<Row>, String> {
    const SIZE: usize = ROW_WORDS * 8;
    if !bytes.len().is_multiple_of(SIZE) {
        return Err(format!("a shard's rows: {} bytes is not a whole number of rows", bytes.len()));
    }
    Ok(bytes
        .chunks_exact(SIZE)
        .map(|c| {
            let v = |i: usize| f64::from_le_bytes(c[8 * i..8 * i + 8].try_into().unwrap_or_default());
            Row {
                t: v(0),
                x: v(1),
                y: v(2),
                theta: v(3),
                energy: v(4),
                p1: v(5),
                p2: v(6),
                r: v(7),
                failed: v(8) != 0.0,
            }
        })
        .collect())
}

/// What a worker is asked about a shard, in the order the lab asks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
// A job lives only until it is written as text: its size costs nothing.
#[allow(clippy::large_enum_variant)]
pub enum ShardJob {
    /// Members `from..to` of the ensemble (its spread as a link writes it) at t = 0.
    Make {
        shard: u64,
        base: Scenario,
        n: usize,
        spread: String,
        from: usize,
        to: usize,
        tol: Tolerance,
    },
    /// Every member to `t`; the answer is their rows.
    Advance {
        shard: u64,
        t: f64,
    },
    Edit {
        shard: u64,
        edit: Edit,
    },
    /// The ensemble is gone: the worker frees the shard.
    Drop {
        shard: u64,
    },
}

impl ShardJob {
    /// The job that makes members `range` of `spec` on `base`.
    pub fn make(shard: u64, base: &Scenario, spec: &EnsembleSpec, range: Range<usize>, tol: Tolerance) -> Self {
        let spread = spec.spread_to_link(|w| format!("{w}"));
        ShardJob::Make { shard, base: base.clone(), n: spec.n, spread, from: range.start, to: range.end, tol }
    }
}

/// A worker's shards, by number.
#[derive(Default)]
pub struct Shards(std::collections::HashMap<u64, (Spread, Vec<Member>)>);

impl Shards {
    /// Runs `job`: an advance answers with its rows, the rest with nothing.
    pub fn run(&mut self, job: ShardJob) -> Result<Vec<u8>, String> {
        let missing = |id: u64| format!("no shard {id} in this worker");
        match job {
            ShardJob::Make { shard, base, n, spread, from, to, tol } => {
                let spread = EnsembleSpec::spread_from_link(&spread).map_err(|e| e.to_string())?;
                let spec = EnsembleSpec { n, spread };
                spec.validate().map_err(|e| e.to_string())?;
                let members = members(&member_scenarios(&base, &spec, from..to.min(n)), tol);
                self.0.insert(shard, (spec.spread, members));
                Ok(Vec::new())
            }
            ShardJob::Advance { shard, t } => {
                let (_, members) = self.0.get_mut(&shard).ok_or_else(|| missing(shard))?;
                members.iter_mut().for_each(|m| m.advance_to(t));
                Ok(write_rows(members.iter().map(Member::row)))
            }
            ShardJob::Edit { shard, edit } => {
                let (spread, members) = self.0.get_mut(&shard).ok_or_else(|| missing(shard))?;
                members.iter_mut().for_each(|m| m.edit(*spread, edit));
                Ok(Vec::new())
            }
            ShardJob::Drop { shard } => {
                self.0.remove(&shard);
                Ok(Vec::new())
            }
        }
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    /// A shard, driven as text, gives the rows of the same members run here,
    /// bit for bit, an edit between advances included; a shard's members
    /// split over two shards are the whole's.
    #[test]
    fn a_shard_as_text_runs_the_members_run_here() {
        let base = presets::find("fig-3.4.15").unwrap().scenario;
        let spec = EnsembleSpec { n: 9, spread: EnsembleSpec::spread_from_link("alpha:0.3").unwrap() };
        let tol = Tolerance::default();
        let mut here = members(&member_scenarios(&base, &spec, 0..9), tol);
        let edit = Edit::Params(crate::sim::Params { A: 2.5, ..base.params });
        let mut shards = Shards::default();
        let mut ask = |job: ShardJob| shards.run(serde_json::from_str(&serde_json::to_string(&job).unwrap()).unwrap());
        for (id, range) in [(1, 0..4), (2, 4..9)] {
            assert!(ask(ShardJob::make(id, &base, &spec, range, tol)).unwrap().is_empty());
        }
        let rows = |ask: &mut dyn FnMut(ShardJob) -> Result<Vec<u8>, String>, t| {
            let mut rows = read_rows(&ask(ShardJob::Advance { shard: 1, t }).unwrap()).unwrap();
            rows.extend(read_rows(&ask(ShardJob::Advance { shard: 2, t }).unwrap()).unwrap());
            rows
        };
        assert_eq!(rows(&mut ask, 3.0).len(), 9);
        for id in [1, 2] {
            ask(ShardJob::Edit { shard: id, edit }).unwrap();
        }
        let away = rows(&mut ask, 7.5);
        here.iter_mut().for_each(|m| m.advance_to(3.0));
        here.iter_mut().for_each(|m| m.edit(spec.spread, edit));
        here.iter_mut().for_each(|m| m.advance_to(7.5));
        let want: Vec<Row> = here.iter().map(Member::row).collect();
        assert_eq!(away, want);
        assert!(want.iter().all(|r| r.t == 7.5 && !r.failed));
        assert_eq!(ask(ShardJob::Drop { shard: 1 }).unwrap(), Vec::<u8>::new());
        let gone = ask(ShardJob::Advance { shard: 1, t: 8.0 }).unwrap_err();
        assert_eq!(gone, "no shard 1 in this worker");
        assert!(read_rows(&[0; 13]).unwrap_err().contains("13 bytes"));
    }
}
