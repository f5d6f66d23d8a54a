//! Parameter maps: an observable over a grid of two of the scenario's numbers,
//! computed coarse to fine (16×16, then 32×32, then 64×64) a few cells at a time,
//! so a caller with a time budget per frame (the page) always has a whole picture
//! to show and never freezes. Each cell is a sweep cell (`sweep::Sweep`): the base
//! scenario with the two values at the cell's centre, run from 0 to T.

use crate::sim::Tolerance;
use crate::sim::explore::sweep::{Observable, Sweep, Target, Vary};
use crate::sim::model::params::{ALPHA, OFFSET_A};
use crate::sim::scenario::Scenario;

/// Cells per side of the levels, coarse to fine.
pub const LEVELS: [usize; 3] = [16, 32, 64];

/// What a map shows: `observe` over `x` (across) and `y` (up), each a range of
/// one scenario number, for runs to `t_end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapSpec {
    pub x: Axis,
    pub y: Axis,
    pub observe: Observable,
    pub t_end: f64,
}

impl Default for MapSpec {
    /// The map window's defaults: the blade's angle across, the centroid's offset
    /// a up, the limit radius.
    fn default() -> Self {
        MapSpec {
            x: Axis { target: Target::Param(ALPHA), from: -std::f64::consts::PI, to: std::f64::consts::PI },
            y: Axis { target: Target::Param(OFFSET_A), from: -1.0, to: 1.0 },
            observe: Observable::RLimit,
            t_end: 200.0,
        }
    }
}

/// One axis: a scenario number and its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub target: Target,
    pub from: f64,
    pub to: f64,
}

impl MapSpec {
    /// Checks the ranges (distinct, finite ends the numbers allow), T, and that
    /// `wn` is mapped only for a driven scenario; errors name the axis.
    pub fn validate(&self, base: &Scenario) -> Result<(), crate::sim::FieldError> {
        for (name, a) in [("map_x", &self.x), ("map_y", &self.y)] {
            for v in [a.from, a.to] {
                a.target
                    .allowed()
                    .check(v)
                    .map_err(|e| crate::sim::FieldError::new(name, format!("{}: {e}", a.target.path())))?;
            }
            if a.from == a.to {
                return Err(crate::sim::FieldError::new(name, "the range is empty: from must differ from to"));
            }
        }
        if self.x.target == self.y.target {
            return Err(crate::sim::FieldError::new("map_y", "must be another number than map_x"));
        }
        Sweep {
            base: base.clone(),
            vary: vec![self.x.centres(2), self.y.centres(2)],
            observe: vec![self.observe],
            t_end: self.t_end,
            tol: Tolerance::default(),
        }
        .validate()
    }
}

impl MapSpec {
    /// The cells of the `n` × `n` level as a sweep (row-major with the last
    /// fastest: y rows, x across): a map is this sweep, computed a cell at a time;
    /// `sleigh sweep` or a thread pool can compute the same rows at once.
    pub fn level_sweep(&self, base: &Scenario, tol: Tolerance, n: usize) -> Sweep {
        Sweep {
            base: base.clone(),
            vary: vec![self.y.centres(n), self.x.centres(n)],
            observe: vec![self.observe],
            t_end: self.t_end,
            tol,
        }
    }

    /// The box between fractions `fx` and `fy` of the ranges (0 = from, 1 = to,
    /// in either order): a dragged box, recomputed coarse to fine over its own
    /// ranges, so at four times the resolution when it spans a quarter.
    pub fn zoomed(&self, fx: (f64, f64), fy: (f64, f64)) -> MapSpec {
        let sub = |a: &Axis, (f0, f1): (f64, f64)| {
            let (f0, f1) = (f0.min(f1).clamp(0.0, 1.0), f0.max(f1).clamp(0.0, 1.0));
            let at = |f: f64| a.from + f * (a.to - a.from);
            Axis { target: a.target, from: at(f0), to: at(f1) }
        };
        MapSpec { x: sub(&self.x, fx), y: sub(&self.y, fy), ..*self }
    }
}

impl Axis {
    /// The centres of `n` equal cells over the range, as a sweep's values.
    fn centres(&self, n: usize) -> Vary {
        let w = (self.to - self.from) / n as f64;
        Vary { target: self.target, from: self.from + 0.5 * w, to: self.to - 0.5 * w, n }
    }

    /// Which of `n` cells holds `v`, if it is in range.
    pub fn cell_of(&self, v: f64, n: usize) -> Option<usize> {
        let f = (v - self.from) / (self.to - self.from);
        (0.0..1.0).contains(&f).then(|| ((f * n as f64) as usize).min(n - 1))
    }
}

/// Cell `k` of a level's sweep: its observable, or why the run failed. The
/// frame's loop and the page's workers compute cells by this one function.
pub fn cell_value(sweep: &Sweep, k: usize) -> Result<f64, String> {
    sweep.observe_cell(&sweep.scenario(&sweep.values(k))).map(|v| v[0])
}

/// A grid of values, row `j` (from y's `from` up) after row, `i` across.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub n: usize,
    /// n × n values, NaN where a cell failed.
    pub values: Vec<f64>,
    /// Why cells failed: the first failure's reason and how many.
    pub failed: Option<(String, usize)>,
}

impl Grid {
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.n + i]
    }
}

pub struct Map {
    pub spec: MapSpec,
    base: Scenario,
    /// Every level's grid, NaN where a cell is not in yet, and which cells are.
    grids: Vec<Grid>,
    have: Vec<Vec<bool>>,
    filled: Vec<usize>,
    /// Each level's digest, once it is done (what the view caches its picture by).
    digests: Vec<Option<u64>>,
    /// The next cell to hand out: its level and index (cells go out in order,
    /// level after level, to the frame's own loop or to a pool's batches).
    next: Vec<usize>,
    /// Each level's sweep: what its cells are cells of.
    sweeps: Vec<Sweep>,
    /// Cancelled: nothing more is handed out.
    stopped: bool,
}

/// A range of one level's cells, handed to a worker (or the frame's loop).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Batch {
    pub level: usize,
    pub start: usize,
    pub end: usize,
}

impl Map {
    pub fn new(base: Scenario, spec: MapSpec, tol: Tolerance) -> Self {
        let sweeps = LEVELS.iter().map(|&n| spec.level_sweep(&base, tol, n)).collect();
        let grids = LEVELS.iter().map(|&n| Grid { n, values: vec![f64::NAN; n * n], failed: None }).collect();
        let have = LEVELS.iter().map(|&n| vec![false; n * n]).collect();
        let (filled, digests) = (vec![0; LEVELS.len()], vec![None; LEVELS.len()]);
        let next = vec![0; LEVELS.len()];
        Self { spec, base, grids, have, filled, digests, next, sweeps, stopped: false }
    }

    /// The picture to show: the finest level done (None before the first is).
    pub fn shown(&self) -> Option<&Grid> {
        self.shown_level().map(|l| &self.grids[l])
    }

    /// The finest level done, by index.
    fn shown_level(&self) -> Option<usize> {
        (0..LEVELS.len()).rev().find(|&l| self.filled[l] == LEVELS[l] * LEVELS[l])
    }

    /// Whether every level is done.
    pub fn complete(&self) -> bool {
        self.filled.iter().zip(LEVELS).all(|(&f, n)| f == n * n)
    }

    /// Whether cells are still to come: not complete, not cancelled.
    pub fn busy(&self) -> bool {
        !self.complete() && !self.stopped
    }

    /// Cancels the rest: nothing more is handed out (answers still in flight
    /// are placed; the finest level done stays shown).
    pub fn stop(&mut self) {
        self.stopped = true;
    }

    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// Cells done, and all the levels' cells.
    pub fn cells(&self) -> (usize, usize) {
        (self.filled.iter().sum(), LEVELS.iter().map(|n| n * n).sum())
    }

    /// How far the map is: cells done of all the levels' cells.
    pub fn progress(&self) -> f64 {
        let (done, total) = self.cells();
        done as f64 / total as f64
    }

    /// The level the next batch comes from.
    pub fn handing_level(&self) -> usize {
        (0..LEVELS.len()).find(|&l| self.next[l] < LEVELS[l] * LEVELS[l]).unwrap_or(LEVELS.len())
    }

    /// The next `max` cells (at most; within one level) in the coarse-to-fine
    /// order, or None once every cell is handed out.
    pub fn next_batch(&mut self, max: usize) -> Option<Batch> {
        self.next_batch_from(0, max)
    }

    /// The same from level `lowest` up: the pool's, while the frame computes
    /// the coarse level.
    pub fn next_batch_from(&mut self, lowest: usize, max: usize) -> Option<Batch> {
        if self.stopped {
            return None;
        }
        let level = (lowest..LEVELS.len()).find(|&l| self.next[l] < LEVELS[l] * LEVELS[l])?;
        let (k, cells) = (self.next[level], LEVELS[level] * LEVELS[level]);
        let end = (k + max.max(1)).min(cells);
        self.next[level] = end;
        Some(Batch { level, start: k, end })
    }

    /// The sweep of a batch's level: what its cells are cells of.
    pub fn sweep(&self, level: usize) -> &Sweep {
        &self.sweeps[level]
    }

    /// A batch's results, cell by cell from its start (an error is the
    /// cell's reason): placed where they belong, in whatever order batches
    /// come back; a cell already in is left as it is.
    pub fn accept(&mut self, batch: Batch, results: Vec<Result<f64, String>>) {
        let Some(grid) = self.grids.get_mut(batch.level) else { return };
        for (k, r) in (batch.start..batch.end).zip(results) {
            if std::mem::replace(&mut self.have[batch.level][k], true) {
                continue;
            }
            self.filled[batch.level] += 1;
            grid.values[k] = match r {
                Ok(v) => v,
                Err(e) => {
                    grid.failed.get_or_insert((e, 0)).1 += 1;
                    f64::NAN
                }
            };
        }
        if self.filled[batch.level] == grid.n * grid.n {
            self.digests[batch.level] = Some(super::digest(grid.values.iter().copied()));
        }
    }

    /// Hands out again, from the first cell not in, what was handed out but
    /// never came back (a worker that failed).
    pub fn rewind(&mut self) {
        for (next, have) in self.next.iter_mut().zip(&self.have) {
            *next = have.iter().position(|h| !h).unwrap_or(have.len());
        }
    }

    /// Computes cells in the frame until `out_of_time()` says stop (it is
    /// asked after each cell, so at least one is done per call); returns how
    /// many were done.
    pub fn step(&mut self, out_of_time: &mut dyn FnMut() -> bool) -> usize {
        self.step_up_to(LEVELS.len(), out_of_time)
    }

    /// [`Map::step`] on the levels below `end` only: the frame takes the
    /// coarse level while a pool takes the finer ones, so it shows as soon as
    /// the frame alone would show it (a worker just loaded runs slower at
    /// first, and waits for the frames that hand it work).
    pub fn step_up_to(&mut self, end: usize, out_of_time: &mut dyn FnMut() -> bool) -> usize {
        let mut done = 0;
        while self.handing_level() < end
            && let Some(batch) = self.next_batch(1)
        {
            let v = cell_value(&self.sweeps[batch.level], batch.start);
            self.accept(batch, vec![v]);
            done += 1;
            if out_of_time() {
                break;
            }
        }
        done
    }

    /// A digest of the finest level shown: FNV-1a over its values' bits, so
    /// the page's test compares maps computed by workers and in the frame.
    pub fn digest(&self) -> Option<u64> {
        self.digests[self.shown_level()?]
    }

    /// The scenario of cell (i, j) of the shown grid: what a click loads.
    pub fn cell_scenario(&self, i: usize, j: usize) -> Option<Scenario> {
        let g = self.shown()?;
        let (x, y) = (self.spec.x.centres(g.n).value(i), self.spec.y.centres(g.n).value(j));
        // The base's own time span and samples: only the two numbers change.
        let mut s = self.base.clone();
        self.spec.x.target.set(&mut s, x);
        self.spec.y.target.set(&mut s, y);
        Some(s)
    }

    /// The shown grid as CSV, as `sleigh sweep` would write it for the cell centres.
    pub fn csv(&self) -> Option<String> {
        let level = self.shown_level()?;
        let (g, sweep) = (&self.grids[level], &self.sweeps[level]);
        let mut out = sweep.header();
        out.push('\n');
        for (k, v) in g.values.iter().enumerate() {
            let vals = sweep.values(k);
            let err = if v.is_nan() { "failed" } else { "" };
            out.push_str(&format!("{},{},{v},{err}\n", vals[0], vals[1]));
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    fn spec(observe: &str) -> MapSpec {
        MapSpec {
            x: Axis { target: Target::parse("alpha").unwrap(), from: -1.0, to: 1.0 },
            y: Axis { target: Target::parse("a").unwrap(), from: -0.5, to: 0.5 },
            observe: Observable::parse_list(observe).unwrap()[0],
            t_end: 5.0,
        }
    }

    #[test]
    fn a_dragged_box_is_the_sub_range_in_either_drag_direction() {
        let s = spec("R_limit");
        let z = s.zoomed((0.75, 0.25), (0.0, 0.5));
        assert_eq!((z.x.from, z.x.to), (-0.5, 0.5));
        assert_eq!((z.y.from, z.y.to), (-0.5, 0.0));
        assert_eq!((z.observe, z.t_end, z.x.target, z.y.target), (s.observe, s.t_end, s.x.target, s.y.target));
        let out = s.zoomed((-1.0, 2.0), (0.5, 0.5));
        assert_eq!((out.x.from, out.x.to), (-1.0, 1.0), "clamped to the map");
        assert!(out.validate(&presets::find("fig-3.4.15").unwrap().scenario).is_err(), "an empty box is refused");
    }

    /// Coarse to fine, a whole level shown at a time; each cell is its sweep cell.
    #[test]
    fn levels_complete_coarse_to_fine_and_cells_are_sweep_cells() {
        let base = presets::find("fig-3.4.15").unwrap().scenario;
        let mut map = Map::new(base.clone(), spec("R_limit"), Tolerance::default());
        assert!(map.shown().is_none());
        let mut calls = 0;
        while !map.complete() {
            let mut budget = 100;
            map.step(&mut || {
                budget -= 1;
                budget == 0
            });
            calls += 1;
            if let Some(g) = map.shown() {
                assert!(LEVELS.contains(&g.n));
            }
        }
        assert!(calls > 10, "a little at a time");
        let g = map.shown().unwrap();
        assert_eq!(g.n, 64);
        assert_eq!(map.progress(), 1.0);
        // Cell (10, 40): alpha and a at its centre, the closed-form radius.
        let s = map.cell_scenario(10, 40).unwrap();
        let w = 2.0 / 64.0;
        assert!((s.params.alpha - (-1.0 + 10.5 * w)).abs() < 1e-12);
        assert!((s.params.a - (-0.5 + 40.5 / 64.0)).abs() < 1e-12);
        let m = crate::sim::Model::new(s.params);
        let i = m.inertia.locked(s.initial.r);
        assert_eq!(g.at(10, 40), -i.I13 / i.I23);
        assert_eq!(s.t_start, base.t_start, "the loaded scenario keeps its span");
        assert_eq!(map.csv().unwrap().lines().count(), 1 + 64 * 64);
    }

    #[test]
    fn an_axis_finds_the_cell_of_a_value() {
        let a = Axis { target: Target::parse("eps").unwrap(), from: 0.0, to: 2.0 };
        assert_eq!(a.cell_of(0.0, 16), Some(0));
        assert_eq!(a.cell_of(1.99, 16), Some(15));
        assert_eq!(a.cell_of(2.5, 16), None);
    }
}
