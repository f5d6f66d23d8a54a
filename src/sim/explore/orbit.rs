//! Orbit diagrams: one scenario number along x, and for each of its values the
//! values of a chosen variable at the run's Poincaré crossings after a transient
//! (the bifurcation picture). Computed a column at a time, in bit-reversed order
//! over [`COLUMNS`] columns, so the diagram covers the whole range early and fills
//! in evenly for a caller with a time budget per frame.

use crate::sim::explore::map::Axis;
use crate::sim::explore::section::{Crossing, Surface, section, stroboscopic};
use crate::sim::explore::sweep::RunColumn;
use crate::sim::model::params::SPRING_K;
use crate::sim::scenario::Scenario;
use crate::sim::scenario::target::Target;
use crate::sim::{FieldError, Tolerance};

/// Columns across the range (a power of two, for the bit-reversed order).
pub const COLUMNS: usize = 128;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitSpec {
    pub x: Axis,
    /// The section the crossings are taken on (e.g. r = 0 going up).
    pub surface: Surface,
    /// Instead, the stroboscopic section of a sleigh driven by a gait: its
    /// state once a gait period, at this phase in radians (a swimmer's
    /// orbit diagram: one point a column on a limit cycle, more once it
    /// doubles or wanders).
    pub phase: Option<f64>,
    /// What is plotted at each crossing.
    pub y: RunColumn,
    /// Crossings before this time are the transient, not shown.
    pub transient: f64,
    /// Crossings kept per column, and the latest time looked at.
    pub count: usize,
    pub t_end: f64,
}

impl Default for OrbitSpec {
    /// The spring's stiffness k from 0.2 to 3 across, p1 at r = 0 going up, after
    /// 100 s, 30 crossings a column, to t = 400.
    fn default() -> Self {
        OrbitSpec {
            x: Axis { target: Target::Param(SPRING_K), from: 0.2, to: 3.0 },
            surface: Surface { column: RunColumn::R, value: 0.0 },
            phase: None,
            y: RunColumn::P1,
            transient: 100.0,
            count: 30,
            t_end: 400.0,
        }
    }
}

impl OrbitSpec {
    pub fn validate(&self) -> Result<(), FieldError> {
        for v in [self.x.from, self.x.to] {
            self.x
                .target
                .allowed()
                .check(v)
                .map_err(|e| FieldError::new("orbit_x", format!("{}: {e}", self.x.target.path())))?;
        }
        if self.x.from == self.x.to {
            return Err(FieldError::new("orbit_x", "the range is empty: from must differ from to"));
        }
        if !(self.transient >= 0.0 && self.t_end > self.transient && self.t_end <= 1e5) {
            return Err(FieldError::new(
                "orbit_t",
                format!("need 0 <= transient < t_end <= 1e5, got {} and {}", self.transient, self.t_end),
            ));
        }
        if self.phase.is_some_and(|p| !p.is_finite()) {
            return Err(FieldError::new("orbit_surface", "the phase must be a finite number of radians"));
        }
        if !(1..=10_000).contains(&self.count) {
            return Err(FieldError::new("orbit_count", format!("must be in [1, 10000], got {}", self.count)));
        }
        Ok(())
    }

    /// The x value of column `c`.
    pub fn x_of(&self, c: usize) -> f64 {
        self.x.from + (self.x.to - self.x.from) * (c as f64 + 0.5) / COLUMNS as f64
    }
}

pub struct Orbit {
    pub spec: OrbitSpec,
    base: Scenario,
    tol: Tolerance,
    /// Columns handed out so far (in the bit-reversed order), and in.
    handed: usize,
    done: usize,
    have: Vec<bool>,
    /// (x, y) points of the columns done.
    pub points: Vec<[f64; 2]>,
    /// How many columns failed, and the first reason.
    pub failed: Option<(String, usize)>,
}

/// `k` with its `bits` lowest bits reversed: 0, 64, 32, 96, … for 7 bits.
fn bit_reversed(k: usize, bits: u32) -> usize {
    k.reverse_bits() >> (usize::BITS - bits)
}

/// Column `c`'s values up: the crossings after the transient. The frame's
/// loop and the page's workers compute columns by this one function.
pub fn column_values(base: &Scenario, spec: &OrbitSpec, tol: Tolerance, c: usize) -> Result<Vec<f64>, String> {
    let mut s = base.clone();
    spec.x.target.set(&mut s, spec.x_of(c));
    // Enough crossings to get past the transient: count them all, keep the late ones.
    let crossings = match spec.phase {
        Some(phi) => stroboscopic(&s, phi, usize::MAX, spec.t_end, tol),
        None => section(&s, spec.surface, Crossing::Up, usize::MAX, spec.t_end, tol),
    };
    let traj = crossings.map_err(|e| e.to_string())?;
    Ok(traj.samples.iter().filter(|x| x.t >= spec.transient).take(spec.count).map(|x| spec.y.of(&x.obs)).collect())
}

impl Orbit {
    pub fn new(base: Scenario, spec: OrbitSpec, tol: Tolerance) -> Self {
        Self { spec, base, tol, handed: 0, done: 0, have: vec![false; COLUMNS], points: Vec::new(), failed: None }
    }

    pub fn complete(&self) -> bool {
        self.done >= COLUMNS
    }

    pub fn progress(&self) -> f64 {
        self.done as f64 / COLUMNS as f64
    }

    /// What its columns are computed from.
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    pub fn tolerance(&self) -> Tolerance {
        self.tol
    }

    /// The scenario of column `c` (what a click loads).
    pub fn column_scenario(&self, c: usize) -> Scenario {
        let mut s = self.base.clone();
        self.spec.x.target.set(&mut s, self.spec.x_of(c));
        s
    }

    /// The next column to compute, in the bit-reversed order (the whole range
    /// early), or None once every column is handed out.
    pub fn next_column(&mut self) -> Option<usize> {
        (self.handed < COLUMNS).then(|| {
            self.handed += 1;
            bit_reversed(self.handed - 1, COLUMNS.trailing_zeros())
        })
    }

    /// Column `c`'s values (or why it failed), in whatever order they come;
    /// a column already in is left as it is.
    pub fn accept_column(&mut self, c: usize, values: Result<Vec<f64>, String>) {
        if c >= COLUMNS || std::mem::replace(&mut self.have[c], true) {
            return;
        }
        self.done += 1;
        match values {
            Ok(v) => {
                let x = self.spec.x_of(c);
                self.points.extend(v.into_iter().map(|y| [x, y]));
            }
            Err(e) => self.failed.get_or_insert((e, 0)).1 += 1,
        }
    }

    /// Hands out again the columns handed out but never in (a failed worker).
    pub fn rewind(&mut self) {
        let bits = COLUMNS.trailing_zeros();
        self.handed = (0..COLUMNS).find(|&k| !self.have[bit_reversed(k, bits)]).unwrap_or(COLUMNS);
    }

    /// Computes columns until `out_of_time()` says stop (at least one per call).
    pub fn step(&mut self, out_of_time: &mut dyn FnMut() -> bool) -> usize {
        let mut n = 0;
        while let Some(c) = self.next_column() {
            let v = column_values(&self.base, &self.spec, self.tol, c);
            self.accept_column(c, v);
            n += 1;
            if out_of_time() {
                break;
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::explore::sweep::Target;
    use crate::sim::scenario::presets;

    #[test]
    fn columns_fill_in_evenly_and_hold_the_late_crossings() {
        assert_eq!((0..4).map(|k| bit_reversed(k, 7)).collect::<Vec<_>>(), vec![0, 64, 32, 96]);
        let base = presets::find("fig-3.4.7").unwrap().scenario;
        let spec = OrbitSpec {
            x: Axis { target: Target::parse("k").unwrap(), from: 0.5, to: 2.0 },
            surface: Surface::parse("r=0").unwrap(),
            phase: None,
            y: RunColumn::parse("p1").unwrap(),
            transient: 20.0,
            count: 5,
            t_end: 60.0,
        };
        spec.validate().unwrap();
        let mut orbit = Orbit::new(base, spec, Tolerance::new(1e-8, 1e-10));
        orbit.step(&mut || true);
        orbit.step(&mut || true);
        let xs: Vec<f64> = orbit.points.iter().map(|p| p[0]).collect();
        assert!(xs.contains(&spec.x_of(0)) && xs.contains(&spec.x_of(64)), "the first columns span the range");
        while !orbit.complete() {
            orbit.step(&mut || false);
        }
        assert!(orbit.points.len() >= COLUMNS * 2, "{}", orbit.points.len());
        // A column's points are its own section after the transient.
        let col = orbit.column_scenario(10);
        let traj = section(&col, spec.surface, Crossing::Up, usize::MAX, 60.0, Tolerance::new(1e-8, 1e-10)).unwrap();
        let want: Vec<f64> = traj.samples.iter().filter(|c| c.t >= 20.0).take(5).map(|c| c.obs.p1).collect();
        let got: Vec<f64> = orbit.points.iter().filter(|p| p[0] == spec.x_of(10)).map(|p| p[1]).collect();
        assert_eq!(got, want);
        let bad = OrbitSpec { transient: 70.0, ..spec };
        assert_eq!(bad.validate().unwrap_err().field, "orbit_t");
    }

    /// On the stroboscopic section a swimmer's column holds its state once a
    /// gait period after the transient, as `sleigh section --surface phase=0`
    /// gives it; on ellipse-swimmer's limit cycle the late points of a
    /// column agree (one point), over the gait's amplitude across.
    #[test]
    fn a_swimmers_column_on_the_stroboscopic_section_is_its_cycle() {
        let base = presets::find("ellipse-swimmer").unwrap().scenario;
        let spec = OrbitSpec {
            x: Axis { target: Target::parse("mode.driven.gait.amplitude").unwrap(), from: 0.4, to: 1.2 },
            phase: Some(0.0),
            y: RunColumn::parse("u").unwrap(),
            transient: 250.0,
            count: 5,
            t_end: 280.0,
            ..OrbitSpec::default()
        };
        spec.validate().unwrap();
        let tol = Tolerance::new(1e-8, 1e-10);
        let mut orbit = Orbit::new(base, spec, tol);
        orbit.step(&mut || true);
        let col = orbit.column_scenario(0);
        let strobe = stroboscopic(&col, 0.0, usize::MAX, 280.0, tol).unwrap();
        let want: Vec<f64> = strobe.samples.iter().filter(|c| c.t >= 250.0).take(5).map(|c| c.obs.u).collect();
        let got: Vec<f64> = orbit.points.iter().map(|p| p[1]).collect();
        assert_eq!(got, want);
        assert_eq!(got.len(), 5);
        let spread = got.iter().fold(0.0f64, |m, u| m.max((u - got[0]).abs()));
        // The weakest gait's column (amplitude 0.40) still creeps onto its
        // cycle at t = 250.
        assert!(spread < 1e-4 && got[0] > 0.1, "one point on the cycle: {got:?}");
        let bad = OrbitSpec { phase: Some(f64::NAN), ..spec };
        assert_eq!(bad.validate().unwrap_err().field, "orbit_surface");
    }
}
