//! Work as text a worker computes: a batch of a map's cells, or a column of
//! an orbit diagram. The page's Web Workers run the core alone (`worker/`),
//! and the app's native pool the same jobs on threads of its own. The values come
//! back as their bits, so they are the frame's own (`map::cell_value`,
//! `orbit::column_values`) bit for bit, NaN included.

use serde::{Deserialize, Serialize};

use crate::sim::Tolerance;
use crate::sim::explore::map::{Axis, Batch, Map, cell_value};
use crate::sim::explore::observable::{Observable, RunColumn};
use crate::sim::explore::orbit::{Orbit, OrbitSpec, column_values};
use crate::sim::explore::section::Surface;
use crate::sim::explore::shard::{ShardJob, Shards};
use crate::sim::explore::sweep::{Sweep, Vary};
use crate::sim::scenario::Scenario;
use crate::sim::scenario::target::Target;

/// What a worker is asked: a level's sweep and a range of its cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellJob {
    pub base: Scenario,
    /// Each varied number: its path, its first and last cell centre, its cells.
    pub vary: Vec<(String, f64, f64, usize)>,
    pub observe: String,
    pub t_end: f64,
    pub rtol: f64,
    pub atol: f64,
    pub start: usize,
    pub end: usize,
}

/// One column of an orbit diagram: the diagram's scenario and spec, by names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnJob {
    pub base: Scenario,
    /// The number across: its path and range.
    pub x: (String, f64, f64),
    pub phase: Option<f64>,
    /// The section's run column and value (when `phase` is None).
    pub surface: (String, f64),
    pub y: String,
    pub transient: f64,
    pub count: usize,
    pub t_end: f64,
    pub rtol: f64,
    pub atol: f64,
    pub column: usize,
}

/// A job as a worker reads it: `{"map": CellJob}`, `{"orbit": ColumnJob}`,
/// or `{"shard": ShardJob}` for an ensemble's members the worker keeps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Job {
    Map(CellJob),
    Orbit(ColumnJob),
    Shard(ShardJob),
}

/// What a worker keeps between jobs: its shards of ensembles.
#[derive(Default)]
pub struct Worker {
    pub shards: Shards,
}

impl Worker {
    /// Runs one job: a map's or an orbit's answer is its text (see
    /// [`run_text`]), a shard's its rows (`shard::write_rows`); a job the
    /// worker cannot run is the error.
    pub fn run(&mut self, job: &str) -> Result<Vec<u8>, String> {
        match serde_json::from_str::<Job>(job).map_err(|e| format!("the job: {e}"))? {
            Job::Shard(j) => self.shards.run(j),
            job => Ok(text_answer(Ok(job)).into_bytes()),
        }
    }
}

impl ColumnJob {
    /// The job for column `c` of `orbit`.
    pub fn of(orbit: &Orbit, c: usize) -> ColumnJob {
        let (sp, tol) = (&orbit.spec, orbit.tolerance());
        ColumnJob {
            base: orbit.base().clone(),
            x: (sp.x.target.path(), sp.x.from, sp.x.to),
            phase: sp.phase,
            surface: (sp.surface.column.name().to_string(), sp.surface.value),
            y: sp.y.name().to_string(),
            transient: sp.transient,
            count: sp.count,
            t_end: sp.t_end,
            rtol: tol.rtol,
            atol: tol.atol,
            column: c,
        }
    }

    /// Computes its column: the values up, as bits.
    pub fn run(&self) -> Result<Vec<u64>, String> {
        let column = |name: &str| RunColumn::parse(name).ok_or_else(|| format!("no run column {name:?}"));
        let target = Target::parse(&self.x.0).ok_or_else(|| format!("x: no number {:?}", self.x.0))?;
        let spec = OrbitSpec {
            x: Axis { target, from: self.x.1, to: self.x.2 },
            surface: Surface { column: column(&self.surface.0)?, value: self.surface.1 },
            phase: self.phase,
            y: column(&self.y)?,
            transient: self.transient,
            count: self.count,
            t_end: self.t_end,
        };
        let tol = Tolerance { rtol: self.rtol, atol: self.atol };
        Ok(column_values(&self.base, &spec, tol, self.column)?.into_iter().map(f64::to_bits).collect())
    }
}

/// What comes back: each cell's value from `start`, as `f64::to_bits`, and
/// why the failed cells (NaN) failed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CellResults {
    pub bits: Vec<u64>,
    pub errors: Vec<(usize, String)>,
}

impl CellJob {
    /// The job for `batch` of `map`.
    pub fn of(map: &Map, batch: Batch) -> CellJob {
        let sweep = map.sweep(batch.level);
        CellJob {
            base: sweep.base.clone(),
            vary: sweep.vary.iter().map(|v| (v.target.path(), v.from, v.to, v.n)).collect(),
            observe: sweep.observe[0].name().to_string(),
            t_end: sweep.t_end,
            rtol: sweep.tol.rtol,
            atol: sweep.tol.atol,
            start: batch.start,
            end: batch.end,
        }
    }

    /// The sweep it stands for.
    pub fn sweep(&self) -> Result<Sweep, String> {
        let vary = self
            .vary
            .iter()
            .map(|(path, from, to, n)| {
                let target = Target::parse(path).ok_or_else(|| format!("vary: no number {path:?}"))?;
                Ok(Vary { target, from: *from, to: *to, n: *n })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let observe = Observable::parse_list(&self.observe)?;
        let tol = Tolerance { rtol: self.rtol, atol: self.atol };
        Ok(Sweep { base: self.base.clone(), vary, observe, t_end: self.t_end, tol })
    }

    /// Computes its cells.
    pub fn run(&self) -> Result<CellResults, String> {
        let sweep = self.sweep()?;
        let total: usize = sweep.vary.iter().map(|v| v.n).product();
        if self.start > self.end || self.end > total {
            return Err(format!("cells {}..{} outside the sweep's {total}", self.start, self.end));
        }
        let mut out = CellResults::default();
        for k in self.start..self.end {
            match cell_value(&sweep, k) {
                Ok(v) => out.bits.push(v.to_bits()),
                Err(e) => {
                    out.bits.push(f64::NAN.to_bits());
                    out.errors.push((k, e));
                }
            }
        }
        Ok(out)
    }
}

impl CellResults {
    /// Cell by cell from the batch's start, as [`Map::accept`] takes them.
    pub fn into_results(self, start: usize) -> Vec<Result<f64, String>> {
        let mut errors = self.errors.into_iter().peekable();
        self.bits
            .into_iter()
            .enumerate()
            .map(|(i, b)| match errors.next_if(|(k, _)| *k == start + i) {
                Some((_, e)) => Err(e),
                None => Ok(f64::from_bits(b)),
            })
            .collect()
    }
}

/// A worker's whole job, text in and text out: a map's [`CellResults`] as
/// JSON, an orbit column's `{"bits": [...]}` (or its `{"failed": why}`), or
/// `{"error": "..."}` for a job it cannot read.
pub fn run_text(job: &str) -> String {
    text_answer(serde_json::from_str::<Job>(job).map_err(|e| format!("the job: {e}")))
}

fn text_answer(job: Result<Job, String>) -> String {
    let answer = match job {
        Ok(Job::Map(j)) => j.run().map(|r| serde_json::to_value(r).unwrap_or_default()),
        Ok(Job::Orbit(j)) => Ok(match j.run() {
            Ok(bits) => serde_json::json!({ "bits": bits }),
            Err(why) => serde_json::json!({ "failed": why }),
        }),
        Ok(Job::Shard(_)) => Err("a shard's job needs a worker that keeps it (cells::Worker)".to_string()),
        Err(e) => Err(e),
    };
    match answer {
        Ok(v) => v.to_string(),
        Err(e) => serde_json::json!({ "error": e }).to_string(),
    }
}

/// Reads an orbit column's answer back: its values, or why the column failed
/// (the outer error: the worker could not run the job).
pub fn read_column(answer: &str) -> Result<Result<Vec<f64>, String>, String> {
    let v: serde_json::Value = serde_json::from_str(answer).map_err(|e| format!("a worker's answer: {e}"))?;
    if let Some(e) = v.get("error").and_then(|e| e.as_str()) {
        return Err(e.to_string());
    }
    if let Some(why) = v.get("failed").and_then(|e| e.as_str()) {
        return Ok(Err(why.to_string()));
    }
    let bits: Vec<u64> = serde_json::from_value(v.get("bits").cloned().unwrap_or_default())
        .map_err(|e| format!("a worker's answer: {e}"))?;
    Ok(Ok(bits.into_iter().map(f64::from_bits).collect()))
}

/// Reads a worker's answer back: the results, or its error.
pub fn read_text(answer: &str) -> Result<CellResults, String> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Answer {
        Done(CellResults),
        Failed { error: String },
    }
    match serde_json::from_str::<Answer>(answer).map_err(|e| format!("a worker's answer: {e}"))? {
        Answer::Done(r) => Ok(r),
        Answer::Failed { error } => Err(error),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::explore::map::{LEVELS, MapSpec};
    use crate::sim::scenario::presets;

    /// A map computed from jobs run as text, batches coming back in reverse
    /// order, equals the frame's own map bit for bit; a failed cell comes back as its reason.
    #[test]
    fn jobs_as_text_give_the_frames_map_bit_for_bit() {
        let base = presets::find("fig-3.4.15").unwrap().scenario;
        let spec = MapSpec { observe: Observable::parse_list("net").unwrap()[0], t_end: 3.0, ..MapSpec::default() };
        let tol = Tolerance::default();
        let mut frame = Map::new(base.clone(), spec, tol);
        while !frame.complete() {
            frame.step(&mut || false);
        }
        let mut pooled = Map::new(base, spec, tol);
        let mut batches = Vec::new();
        while let Some(b) = pooled.next_batch(100) {
            batches.push(b);
        }
        assert_eq!(batches.len(), LEVELS.iter().map(|n| (n * n).div_ceil(100)).sum::<usize>());
        for b in batches.into_iter().rev() {
            let answer = run_text(&serde_json::to_string(&Job::Map(CellJob::of(&pooled, b))).unwrap());
            pooled.accept(b, read_text(&answer).unwrap().into_results(b.start));
        }
        assert!(pooled.complete());
        assert_eq!(pooled.digest(), frame.digest());
        let (a, b) = (pooled.shown().unwrap(), frame.shown().unwrap());
        assert!(a.values.iter().zip(&b.values).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(read_text(&run_text("{}")).unwrap_err().split(':').next(), Some("the job"));
        // A failed cell comes back as its reason, in its place.
        let r = CellResults { bits: vec![1.5f64.to_bits(), f64::NAN.to_bits()], errors: vec![(11, "why".into())] };
        assert_eq!(r.into_results(10), vec![Ok(1.5), Err("why".to_string())]);
    }
}
