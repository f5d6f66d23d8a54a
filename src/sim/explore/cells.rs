//! A batch of a map's cells as text a worker computes: the page's Web Workers
//! run the core alone (`worker/`), and the app's native pool the same job on
//! rayon's threads. The level's sweep and the cells' range go in; the values
//! come out as their bits, so they are the frame's own (`map::cell_value`)
//! bit for bit, NaN included.

use serde::{Deserialize, Serialize};

use crate::sim::Tolerance;
use crate::sim::explore::map::{Batch, Map, cell_value};
use crate::sim::explore::observable::Observable;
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

/// A worker's whole job, text in and text out: the [`CellResults`] as JSON,
/// or `{"error": "..."}` for a job it cannot read.
pub fn run_text(job: &str) -> String {
    let done = serde_json::from_str::<CellJob>(job).map_err(|e| format!("the job: {e}")).and_then(|j| j.run());
    match done {
        Ok(r) => serde_json::to_string(&r).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}")),
        Err(e) => serde_json::json!({ "error": e }).to_string(),
    }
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
    /// order, equals the frame's own map bit for bit, failures included.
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
            let answer = run_text(&serde_json::to_string(&CellJob::of(&pooled, b)).unwrap());
            pooled.accept(b, read_text(&answer).unwrap().into_results(b.start));
        }
        assert!(pooled.complete());
        assert_eq!(pooled.digest(), frame.digest());
        let (a, b) = (pooled.shown().unwrap(), frame.shown().unwrap());
        assert!(a.values.iter().zip(&b.values).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(read_text(&run_text("{}")).unwrap_err().split(':').next(), Some("the job"));
    }
}
