//! Dormand–Prince 8(5,3): an adaptive, error-controlled explicit Runge–Kutta stepper
//! with 7th-order dense output.
//!
//! Written here rather than taken from a crate because the app needs a *stepper*
//! that is advanced a little every frame, keeps its step size between frames and can
//! be restarted after a parameter change, with fixed-size arrays (no allocation per
//! step) that compile unchanged for wasm32. The step-size control and error norm are
//! Hairer's, as in `dop853.f` and SciPy's `DOP853`, so step counts are comparable.

use crate::sim::integrate::tableau::{A, B, C, D, E3, E5, STAGES, STAGES_EXTENDED};
use crate::sim::math;
use crate::sim::range::Range;

/// Relative and absolute error tolerances, applied per component as
/// `atol + rtol * max(|y_old|, |y_new|)`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
}

impl Tolerance {
    /// Allowed range of `rtol`: below ~100 machine epsilons the error estimate is noise.
    pub const RTOL_RANGE: Range = Range::new(1e-14, 1e-2);
    /// Allowed range of `atol`.
    pub const ATOL_RANGE: Range = Range::new(1e-16, 1e-2);

    pub const fn new(rtol: f64, atol: f64) -> Self {
        Self { rtol, atol }
    }

    /// Checks both against their ranges; the error names the option.
    pub fn validate(&self) -> Result<(), crate::sim::FieldError> {
        let check = |name: &str, v: f64, Range { lo, hi }: Range| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(crate::sim::FieldError::new(name, format!("must be in [{lo:e}, {hi:e}], got {v}")))
            }
        };
        check("rtol", self.rtol, Self::RTOL_RANGE)?;
        check("atol", self.atol, Self::ATOL_RANGE)
    }
}

impl Default for Tolerance {
    fn default() -> Self {
        Self::new(1e-10, 1e-12)
    }
}

/// Why a step could not be taken.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    #[error("integration stopped at t = {t}: the step size fell below {h:e} (the motion is too fast or not finite)")]
    StepTooSmall { t: f64, h: f64 },
    #[error("integration stopped at t = {t}: the state is not finite")]
    NotFinite { t: f64 },
}

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// `err^(-1/8)`, Hairer's step factor before its safety margin (the exponent is
/// `-1 / (order of the error estimator + 1)`), as three square roots: they
/// round exactly alike natively and in wasm, within 2 ulp of `pow`, and take a
/// third of libm's `pow` time (23 against 70-80 ns in a chain here). That call
/// sat between every step and the next: 8% of a drag run.
#[inline]
fn step_factor(err: f64) -> f64 {
    1.0 / err.sqrt().sqrt().sqrt()
}

/// Counters that benchmarks and tests read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub evaluations: u64,
    pub accepted: u64,
    pub rejected: u64,
}

/// The last accepted step, kept so that any time inside it can be interpolated
/// (its stages are [`Dop853::k`]).
#[derive(Clone, Debug)]
struct LastStep<const N: usize> {
    t_old: f64,
    y_old: [f64; N],
    h: f64,
    /// Interpolant coefficients, computed on the first dense request only
    /// (three extra evaluations), since whole steps often contain no sample.
    dense: Option<[[f64; N]; 7]>,
}

/// The stepper's state: time, solution, next step size and the last step.
#[derive(Clone, Debug)]
pub struct Dop853<const N: usize> {
    t: f64,
    y: [f64; N],
    /// Derivative at `(t, y)` (first-same-as-last), if known.
    f: Option<[f64; N]>,
    /// Magnitude of the next step to try; 0 until the first step chooses one.
    h_abs: f64,
    tol: Tolerance,
    /// The stages of the step being tried, then of the last accepted one:
    /// held here, not copied into [`LastStep`] at every step.
    k: [[f64; N]; STAGES_EXTENDED],
    last: Option<LastStep<N>>,
    stats: Stats,
}

/// `y + h sum_j a_j k_j`, the sums in the stages' order; the newest stage is
/// read one number at a time ([`settled`]).
#[inline(always)]
fn axpy<const N: usize>(y: &[f64; N], h: f64, k: &[[f64; N]], a: &[f64]) -> [f64; N] {
    let mut out = *y;
    for (j, (kj, &aj)) in k.iter().zip(a).enumerate() {
        if aj != 0.0 {
            let kj = if j + 1 == k.len() { settled(kj) } else { *kj };
            for i in 0..N {
                out[i] += h * aj * kj[i];
            }
        }
    }
    out
}

/// `v`, read one number at a time. A right-hand side's result is stored one
/// number at a time, and a load of two of them at once (what the vectorised
/// loops here would issue) cannot be forwarded from those stores: the
/// processor then waits until they retire, which exposes every stage's whole
/// latency (the heading's sine and cosine among it). Volatile reads keep these
/// loads single. They read a valid reference, so this is sound, and the
/// arithmetic is the same to the bit. It took a seventh off a drag run's
/// process (docs/BENCHMARKS.md). `M` may be below `N`: the first `M` numbers
/// (a stepper on some of a state's slots).
#[inline(always)]
pub(crate) fn settled<const N: usize, const M: usize>(v: &[f64; N]) -> [f64; M] {
    // SAFETY: `&v[i]` is a valid, aligned reference to an initialised f64.
    std::array::from_fn(|i| unsafe { std::ptr::read_volatile(&v[i]) })
}

/// Stage `S` of a step of size `h` from `(t, y)`: `k[S]` from the stages
/// before it (the caller counts the evaluation).
#[inline(always)]
fn stage<const S: usize, const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    k: &mut [[f64; N]; STAGES_EXTENDED],
    h: f64,
) {
    let ys = axpy(y, h, &k[..S], &A[S][..S]);
    k[S] = settled(&f(t + C[S] * h, &ys));
}

fn rms_norm<const N: usize>(v: &[f64; N], scale: &[f64; N]) -> f64 {
    let s: f64 = v.iter().zip(scale).map(|(x, s)| (x / s).powi(2)).sum();
    (s / N as f64).sqrt()
}

impl<const N: usize> Dop853<N> {
    pub fn new(t: f64, y: [f64; N], tol: Tolerance) -> Self {
        Self { t, y, f: None, h_abs: 0.0, tol, k: [[0.0; N]; STAGES_EXTENDED], last: None, stats: Stats::default() }
    }

    pub fn t(&self) -> f64 {
        self.t
    }

    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    pub fn stats(&self) -> Stats {
        self.stats
    }

    pub fn tolerance(&self) -> Tolerance {
        self.tol
    }

    /// Time interval `(t_old, t)` of the last accepted step, in integration order.
    pub fn last_step(&self) -> Option<(f64, f64)> {
        self.last.as_ref().map(|l| (l.t_old, l.t_old + l.h))
    }

    pub fn set_tolerance(&mut self, tol: Tolerance) {
        self.tol = tol;
    }

    /// Restarts from a new state (after a parameter change or a switch of the
    /// actuator target). The step size is kept: the next step starts from it and
    /// the error control shrinks it if the new right-hand side needs that.
    pub fn reset(&mut self, t: f64, y: [f64; N]) {
        self.t = t;
        self.y = y;
        self.f = None;
        self.last = None;
    }

    fn eval<F: FnMut(f64, &[f64; N]) -> [f64; N]>(&mut self, f: &mut F, t: f64, y: &[f64; N]) -> [f64; N] {
        self.stats.evaluations += 1;
        f(t, y)
    }

    /// Hairer's starting step: an explicit Euler step sized by the derivative,
    /// corrected by an estimate of the second derivative.
    fn initial_step<F: FnMut(f64, &[f64; N]) -> [f64; N]>(
        &mut self,
        f: &mut F,
        f0: &[f64; N],
        dir: f64,
        span: f64,
    ) -> f64 {
        let scale = self.y.map(|y| self.tol.atol + y.abs() * self.tol.rtol);
        let d0 = rms_norm(&self.y, &scale);
        let d1 = rms_norm(f0, &scale);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(span);
        let mut y1 = self.y;
        for i in 0..N {
            y1[i] += dir * h0 * f0[i];
        }
        let f1 = self.eval(f, self.t + dir * h0, &y1);
        let mut diff = [0.0; N];
        for i in 0..N {
            diff[i] = f1[i] - f0[i];
        }
        let d2 = rms_norm(&diff, &scale) / h0;
        let h1 =
            if d1 <= 1e-15 && d2 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { math::pow(0.01 / d1.max(d2), 1.0 / 8.0) };
        (100.0 * h0).min(h1).min(span)
    }

    /// Takes one accepted step towards `t_bound`, never past it; returns the new time.
    /// Stepping in either direction of time is allowed (`t_bound < t` runs backward).
    pub fn step<F: FnMut(f64, &[f64; N]) -> [f64; N]>(&mut self, f: &mut F, t_bound: f64) -> Result<f64, StepError> {
        let span = (t_bound - self.t).abs();
        if span == 0.0 {
            return Ok(self.t);
        }
        let dir = (t_bound - self.t).signum();
        let f0 = match self.f {
            Some(f0) => f0,
            None => {
                let f0 = self.eval(f, self.t, &self.y.clone());
                if f0.iter().any(|v| !v.is_finite()) {
                    return Err(StepError::NotFinite { t: self.t });
                }
                self.f = Some(f0);
                f0
            }
        };
        if self.h_abs == 0.0 {
            self.h_abs = self.initial_step(f, &f0, dir, span);
        }
        // Below ~1e-15 time units (or of |t|) a step no longer advances t reliably;
        // the model's time scales are far above that for any valid parameters.
        let min_step = 10.0 * f64::EPSILON * self.t.abs().max(1.0);
        let mut h_abs = self.h_abs;
        let mut rejected = false;
        // The stages tried below overwrite the last step's (so a step that
        // fails leaves none to interpolate).
        self.last = None;
        loop {
            if h_abs < min_step {
                return Err(StepError::StepTooSmall { t: self.t, h: min_step });
            }
            let (h, t_new) =
                if h_abs >= span { (t_bound - self.t, t_bound) } else { (dir * h_abs, self.t + dir * h_abs) };
            let h_used = (t_new - self.t).abs();

            let k = &mut self.k;
            k[0] = f0;
            // Written out stage by stage: each one's weights are then constants,
            // so its zero weights and the loop over the stages compile away.
            stage::<1, N, F>(f, self.t, &self.y, k, h);
            stage::<2, N, F>(f, self.t, &self.y, k, h);
            stage::<3, N, F>(f, self.t, &self.y, k, h);
            stage::<4, N, F>(f, self.t, &self.y, k, h);
            stage::<5, N, F>(f, self.t, &self.y, k, h);
            stage::<6, N, F>(f, self.t, &self.y, k, h);
            stage::<7, N, F>(f, self.t, &self.y, k, h);
            stage::<8, N, F>(f, self.t, &self.y, k, h);
            stage::<9, N, F>(f, self.t, &self.y, k, h);
            stage::<10, N, F>(f, self.t, &self.y, k, h);
            stage::<11, N, F>(f, self.t, &self.y, k, h);
            const _: () = assert!(STAGES == 12, "one line above for each stage after the first");
            self.stats.evaluations += STAGES as u64 - 1;
            let y_new = axpy(&self.y, h, &self.k[..STAGES], &B);
            let f_new =
                if y_new.iter().all(|v| v.is_finite()) { settled(&self.eval(f, t_new, &y_new)) } else { [f64::NAN; N] };
            self.k[STAGES] = f_new;

            let err = if f_new.iter().all(|v| v.is_finite()) { self.error_norm(&y_new, h_used) } else { f64::INFINITY };
            if err <= 1.0 {
                let mut factor = if err == 0.0 { MAX_FACTOR } else { MAX_FACTOR.min(SAFETY * step_factor(err)) };
                if rejected {
                    factor = factor.min(1.0);
                }
                self.stats.accepted += 1;
                // A step cut short by t_bound says nothing against the longer step
                // that was planned: keep that one if the error allows no more.
                let truncated = h_used < h_abs;
                self.h_abs = if truncated { (h_used * factor).max(h_abs) } else { h_used * factor };
                self.last = Some(LastStep { t_old: self.t, y_old: self.y, h, dense: None });
                self.t = t_new;
                self.y = y_new;
                self.f = Some(f_new);
                return Ok(t_new);
            }
            self.stats.rejected += 1;
            let factor = if err.is_finite() { MIN_FACTOR.max(SAFETY * step_factor(err)) } else { MIN_FACTOR };
            h_abs = h_used * factor;
            rejected = true;
        }
    }

    /// Hairer's combined 5th/3rd-order error norm of the stages tried (below 1
    /// means accept).
    /// Each component's sums run over the stages in order, as in dop853.f;
    /// the stages are the outer loop so the components' loop vectorises, and
    /// zero weights are skipped (adding `0 k`, k finite, leaves a sum as it
    /// was up to the sign of a zero, which the squares drop). This was a
    /// sixth of a drag run's time with the components outside.
    fn error_norm(&self, y_new: &[f64; N], h: f64) -> f64 {
        let k = &self.k;
        let mut s5 = [0.0; N];
        let mut s3 = [0.0; N];
        for j in 0..=STAGES {
            if E5[j] != 0.0 {
                for i in 0..N {
                    s5[i] += E5[j] * k[j][i];
                }
            }
            if E3[j] != 0.0 {
                for i in 0..N {
                    s3[i] += E3[j] * k[j][i];
                }
            }
        }
        let mut e5 = 0.0;
        let mut e3 = 0.0;
        for i in 0..N {
            let scale = self.tol.atol + self.y[i].abs().max(y_new[i].abs()) * self.tol.rtol;
            e5 += (s5[i] / scale).powi(2);
            e3 += (s3[i] / scale).powi(2);
        }
        if e5 == 0.0 && e3 == 0.0 {
            return 0.0;
        }
        h * e5 / ((e5 + 0.01 * e3) * N as f64).sqrt()
    }

    /// The solution at any `t` inside the last accepted step, from the 7th-order
    /// interpolant (its error is of the order of the step's own error).
    /// Returns `None` when `t` lies outside the last step (or there is none).
    pub fn dense<F: FnMut(f64, &[f64; N]) -> [f64; N]>(&mut self, f: &mut F, t: f64) -> Option<[f64; N]> {
        let last = self.last.as_ref()?;
        let x = (t - last.t_old) / last.h;
        if !(0.0..=1.0).contains(&x) {
            return None;
        }
        if x == 1.0 {
            return Some(self.y);
        }
        if last.dense.is_none() {
            let coeffs = self.dense_coefficients(f);
            if let Some(l) = self.last.as_mut() {
                l.dense = Some(coeffs);
            }
        }
        let last = self.last.as_ref()?;
        let coeffs = last.dense.as_ref()?;
        // Horner-like evaluation in x and (1 - x), alternating, as in dop853.f.
        let mut y = [0.0; N];
        for (i, c) in coeffs.iter().rev().enumerate() {
            for j in 0..N {
                y[j] += c[j];
                y[j] *= if i % 2 == 0 { x } else { 1.0 - x };
            }
        }
        for j in 0..N {
            y[j] += last.y_old[j];
        }
        Some(y)
    }

    fn dense_coefficients<F: FnMut(f64, &[f64; N]) -> [f64; N]>(&mut self, f: &mut F) -> [[f64; N]; 7] {
        let Some(last) = self.last.as_ref() else {
            return [[0.0; N]; 7];
        };
        let (t_old, y_old, h) = (last.t_old, last.y_old, last.h);
        for s in STAGES + 1..STAGES_EXTENDED {
            let ys = axpy(&y_old, h, &self.k[..s], &A[s][..s]);
            self.k[s] = settled(&self.eval(f, t_old + C[s] * h, &ys));
        }
        let k = &self.k;
        let y_new = self.y;
        let mut coeffs = [[0.0; N]; 7];
        for i in 0..N {
            let dy = y_new[i] - y_old[i];
            coeffs[0][i] = dy;
            coeffs[1][i] = h * k[0][i] - dy;
            coeffs[2][i] = 2.0 * dy - h * (k[STAGES][i] + k[0][i]);
            for (row, d) in D.iter().enumerate() {
                coeffs[3 + row][i] = h * (0..STAGES_EXTENDED).map(|s| d[s] * k[s][i]).sum::<f64>();
            }
        }
        coeffs
    }
}
