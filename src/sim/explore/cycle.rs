//! Limit cycles of a periodically driven sleigh (`sleigh cycle`): after a
//! transient, Newton shooting on the reduced state over one gait period, the
//! monodromy matrix from the variational equations, its Floquet multipliers,
//! and the cycle's mean speed and turning rate.
//!
//! The reduced state leaves out what the equations do not depend on (x, y,
//! theta; psi without a rotor spring; the work and dissipation tallies), so the
//! period map is well defined on it and its fixed point is the steady state.

use nalgebra::DMatrix;

use crate::sim::FieldError;
use crate::sim::integrate::dop853::{Dop853, Tolerance};
use crate::sim::math;
use crate::sim::model::additions::{Gait, RotorDrive};
use crate::sim::model::dynamics::{Drive, N, Observables, Vector, slot};
use crate::sim::motion::simulation::{AdvanceError, Direction, Simulation};
use crate::sim::scenario::{Mode, Scenario};

/// The shooting stops when `|P(z) - z| <= RESIDUAL_TOL max(1, |z|)` (max norms).
pub const RESIDUAL_TOL: f64 = 1e-10;
/// The transient, in gait periods, unless told.
pub const DEFAULT_TRANSIENT_PERIODS: f64 = 20.0;
/// The cycle's tolerance unless told: tighter than a run's, so the residual
/// can reach [`RESIDUAL_TOL`] above the integration's own error.
pub const CYCLE_TOL: Tolerance = Tolerance::new(1e-12, 1e-14);
const MAX_NEWTON: usize = 30;
/// Most steps one period's variational flow may take. A periodic orbit takes
/// hundreds; a Newton step that flung the state where the motion is violent
/// (a sleigh that accelerates without bound, with nothing to dissipate) would
/// otherwise grind through the run's whole step budget, for minutes.
pub const FLOW_MAX_STEPS: u64 = 200_000;
/// Points per period at which the averages are taken (the trapezoid rule on a
/// smooth periodic function converges faster than any power).
const SAMPLES: usize = 4096;
/// Two gaits' periods share a multiple `a P1 = b P2` with a, b up to this.
const MAX_MULTIPLE: u64 = 1000;
/// At most this many reduced coordinates (p1, p2, r, r', psi, psi').
const MAX_COORDS: usize = 6;
const AUG: usize = N * (MAX_COORDS + 1);

/// Why no cycle was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CycleError {
    /// Bad input (exit 2): no periodic drive, periods with no common multiple.
    #[error(transparent)]
    Invalid(#[from] FieldError),
    /// Newton did not converge (exit 1).
    #[error("Newton shooting did not converge: relative residual {residual:e} after {iterations} iterations")]
    NotConverged { residual: f64, iterations: usize },
    #[error(transparent)]
    Advance(#[from] AdvanceError),
}

/// One Floquet multiplier the symmetries force to 1, and why.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Trivial {
    pub multiplier: [f64; 2],
    pub why: &'static str,
}

/// The periodic steady state.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Cycle {
    pub period: f64,
    /// Where the cycle was found: the transient's end, a whole number of periods.
    pub t0: f64,
    pub mean_u: f64,
    pub mean_omega: f64,
    /// mean_u / mean_omega; None when the mean turning is negligible (a line).
    pub radius: Option<f64>,
    pub omega_range: [f64; 2],
    pub u_range: [f64; 2],
    /// The reduced state at phase 0, by name.
    pub state: Vec<(&'static str, f64)>,
    /// Largest modulus first.
    pub floquet: Vec<[f64; 2]>,
    pub trivial: Vec<Trivial>,
    pub stable: bool,
    pub residual: f64,
    pub iterations: usize,
    /// Mean of omega^2 over the period (for `<u> = M a <omega^2> / C_u`).
    pub mean_omega_sq: f64,
    #[serde(skip)]
    pub monodromy: Vec<Vec<f64>>,
    /// (u, omega) at the period's sample points: the cycle in the (u, omega) plane.
    #[serde(skip)]
    pub orbit: Vec<[f64; 2]>,
}

/// The scenario's gaits by path: the mass's and the rotor's.
fn gaits(s: &Scenario) -> Vec<(String, Gait)> {
    let mut v = Vec::new();
    if let Mode::Driven(d) = &s.mode
        && let Some(g) = d.gait
    {
        v.push(("mode.driven.gait".to_string(), g));
    }
    if let Some(g) = s.rotor_drive.gait() {
        v.push((format!("rotor_drive.{}", s.rotor_drive.kind()), *g));
    }
    v
}

/// The drive's period: the gait's, or the least common multiple of two gaits'
/// (within 1e-9). Errors name what is not periodic.
pub fn period(s: &Scenario) -> Result<f64, FieldError> {
    if let Mode::Driven(d) = &s.mode
        && d.gait.is_none()
        && d.schedule.0.len() > 1
    {
        return Err(FieldError::new(
            "mode.driven.schedule",
            "a schedule that switches is not periodic: give mode.driven.gait for a periodic steady state",
        ));
    }
    let g = gaits(s);
    match g.as_slice() {
        [] => Err(FieldError::new(
            "mode",
            "no periodic drive: give mode.driven.gait or rotor_drive {\"torque\" or \"rate\": GAIT}",
        )),
        [(_, a)] => Ok(a.period),
        [(na, a), (nb, b), ..] => {
            for i in 1..=MAX_MULTIPLE {
                let t = i as f64 * a.period;
                let j = (t / b.period).round();
                if j >= 1.0 && (t - j * b.period).abs() <= 1e-9 * t {
                    return Ok(t);
                }
            }
            Err(FieldError::new(
                format!("{nb}.period"),
                format!(
                    "{na}.period = {} and {nb}.period = {} have no common multiple within 1e-9 \
                     (at most {MAX_MULTIPLE} periods): the drive is not periodic",
                    a.period, b.period
                ),
            ))
        }
    }
}

/// The reduced coordinates: (name, slot), and whether each is trivial.
fn coordinates(s: &Scenario, drive: &Drive) -> Vec<(&'static str, usize, Option<&'static str>)> {
    let mut v = vec![("p1", slot::P1, None), ("p2", slot::P2, None)];
    if matches!(drive, Drive::Actuated { .. }) || (matches!(drive, Drive::Spring) && s.params.m > 0.0) {
        v.push(("r", slot::R, None));
        v.push(("r_dot", slot::Z, None));
    }
    let rotor = s.params.rotor;
    let rate = matches!(s.rotor_drive, RotorDrive::Rate(_));
    if rotor.J > 0.0 && !rate {
        if rotor.k > 0.0 {
            v.push(("psi", slot::PSI, None));
        }
        let trivial = (rotor.k == 0.0 && rotor.c == 0.0).then_some(
            "the rotor's momentum p_psi changes by the motor's torque alone (no rotor spring, no damper): \
             its multiplier is 1",
        );
        v.push(("psi_dot", slot::P_PSI, trivial));
    }
    v
}

/// Flows `y` from `t0` over `period` with the variational equations of the
/// `coords` slots: the end state and the monodromy (row i, column k:
/// d y_end[coords[i]] / d y[coords[k]]). Directional derivatives of the
/// right-hand side are central differences.
fn flow(
    sim: &Simulation,
    t0: f64,
    y: &Vector,
    period: f64,
    coords: &[usize],
    tol: Tolerance,
    max_steps: u64,
) -> Result<(Vector, DMatrix<f64>), CycleError> {
    let n = coords.len();
    let mut aug = [0.0; AUG];
    aug[..N].copy_from_slice(y);
    for (k, &c) in coords.iter().enumerate() {
        aug[(k + 1) * N + c] = 1.0;
    }
    let mut f = |t: f64, a: &[f64; AUG]| {
        let mut out = [0.0; AUG];
        let mut base = [0.0; N];
        base.copy_from_slice(&a[..N]);
        out[..N].copy_from_slice(&sim.rhs_at(t, &base));
        let scale = 1.0 + base.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..n {
            let v = &a[(k + 1) * N..(k + 2) * N];
            let norm = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if norm == 0.0 {
                continue;
            }
            let h = 1e-6 * scale / norm;
            let (mut plus, mut minus) = (base, base);
            for i in 0..N {
                plus[i] += h * v[i];
                minus[i] -= h * v[i];
            }
            let (fp, fm) = (sim.rhs_at(t, &plus), sim.rhs_at(t, &minus));
            for i in 0..N {
                out[(k + 1) * N + i] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        out
    };
    let mut stepper = Dop853::new(t0, aug, tol);
    let t1 = t0 + period;
    let mut steps = 0u64;
    while stepper.t() < t1 {
        stepper.step(&mut f, t1).map_err(AdvanceError::from)?;
        steps += 1;
        if steps > max_steps {
            return Err(AdvanceError::TooManySteps { t: stepper.t(), steps }.into());
        }
    }
    let a = stepper.y();
    let mut end = [0.0; N];
    end.copy_from_slice(&a[..N]);
    let m = DMatrix::from_fn(n, n, |i, k| a[(k + 1) * N + coords[i]]);
    Ok((end, m))
}

/// Finds the periodic steady state after `transient` (default
/// [`DEFAULT_TRANSIENT_PERIODS`] periods, rounded up to whole periods).
pub fn find(s: &Scenario, transient: Option<f64>, tol: Tolerance) -> Result<Cycle, CycleError> {
    find_within(s, transient, tol, crate::sim::motion::trajectory::MAX_STEPS, FLOW_MAX_STEPS)
}

/// [`find`] with at most `run_steps` steps for the transient and `flow_steps`
/// for each period's variational flow: the page's swim readout runs in a frame
/// and gives up early where `sleigh cycle` may take seconds.
pub fn find_within(
    s: &Scenario,
    transient: Option<f64>,
    tol: Tolerance,
    run_steps: u64,
    flow_steps: u64,
) -> Result<Cycle, CycleError> {
    s.validate()?;
    tol.validate()?;
    let period = period(s)?;
    let transient = transient.unwrap_or(DEFAULT_TRANSIENT_PERIODS * period);
    if !(0.0..=crate::sim::scenario::TIME_LIMIT).contains(&transient) {
        return Err(FieldError::new("transient", format!("must be in [0, 1e6], got {transient}")).into());
    }
    let t0 = (transient / period).ceil() * period;
    let mut sim = Simulation::of(s, Direction::Forward, f64::INFINITY, tol);
    sim.set_max_steps(run_steps);
    sim.advance_to_exactly(t0)?;
    let coords = coordinates(s, sim.drive());
    let slots: Vec<usize> = coords.iter().map(|c| c.1).collect();
    let free: Vec<usize> = (0..coords.len()).filter(|&i| coords[i].2.is_none()).collect();
    let mut y = *sim.state();
    let mut last = None;
    let mut previous = f64::NAN;
    for iteration in 1..=MAX_NEWTON {
        let (end, m) = match flow(&sim, t0, &y, period, &slots, tol, flow_steps) {
            Ok(v) => v,
            // Newton's last step took the state where a period cannot be integrated.
            Err(CycleError::Advance(AdvanceError::TooManySteps { .. })) if iteration > 1 => {
                return Err(CycleError::NotConverged { residual: previous, iterations: iteration - 1 });
            }
            Err(e) => return Err(e),
        };
        let res: Vec<f64> = slots.iter().map(|&c| end[c] - y[c]).collect();
        let size = slots.iter().fold(1.0f64, |a, &c| a.max(y[c].abs()));
        let residual = res.iter().fold(0.0f64, |a, r| a.max(r.abs())) / size;
        if !residual.is_finite() {
            break;
        }
        if residual <= RESIDUAL_TOL {
            last = Some((m, residual, iteration));
            break;
        }
        previous = residual;
        // Newton on the coordinates that are not trivially neutral.
        let k = free.len();
        let a = DMatrix::from_fn(k, k, |i, j| m[(free[i], free[j])] - if i == j { 1.0 } else { 0.0 });
        let b = nalgebra::DVector::from_fn(k, |i, _| -res[free[i]]);
        let Some(dz) = a.lu().solve(&b) else { break };
        for (i, &fi) in free.iter().enumerate() {
            y[slots[fi]] += dz[i];
        }
        last = None;
        if iteration == MAX_NEWTON {
            return Err(CycleError::NotConverged { residual, iterations: iteration });
        }
    }
    let Some((m, residual, iterations)) = last else {
        return Err(CycleError::NotConverged { residual: f64::NAN, iterations: MAX_NEWTON });
    };
    let mut on = sim.clone();
    on.set_state(y);
    // The velocities at phase 0, before sampling moves the copy on.
    let start = on.observe();
    let means = sample_cycle(&mut on, t0, period)?;
    let mut floquet: Vec<[f64; 2]> = m.complex_eigenvalues().iter().map(|z| [z.re, z.im]).collect();
    floquet.sort_by(|a, b| math::hypot(b[0], b[1]).total_cmp(&math::hypot(a[0], a[1])));
    // Each trivial coordinate takes away the multiplier nearest 1.
    let mut rest = floquet.clone();
    let mut trivial = Vec::new();
    for (_, _, why) in &coords {
        if let Some(why) = why
            && let Some(i) = (0..rest.len()).min_by(|&a, &b| dist1(rest[a]).total_cmp(&dist1(rest[b])))
        {
            trivial.push(Trivial { multiplier: rest.remove(i), why });
        }
    }
    let stable = rest.iter().all(|z| math::hypot(z[0], z[1]) < 1.0);
    let state = coords
        .iter()
        .map(|&(name, slot_k, _)| {
            let v = match slot_k {
                slot::Z => start.r_dot,
                slot::P_PSI => start.psi_dot,
                _ => y[slot_k],
            };
            (name, v)
        })
        .collect();
    let omega_max = means.omega_range[0].abs().max(means.omega_range[1].abs());
    let radius = (means.omega.abs() > 1e-9 * omega_max).then(|| means.u / means.omega);
    Ok(Cycle {
        period,
        t0,
        mean_u: means.u,
        mean_omega: means.omega,
        radius,
        omega_range: means.omega_range,
        u_range: means.u_range,
        state,
        floquet,
        trivial,
        stable,
        residual,
        iterations,
        mean_omega_sq: means.omega_sq,
        monodromy: (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect(),
        orbit: means.orbit,
    })
}

fn dist1(z: [f64; 2]) -> f64 {
    math::hypot(z[0] - 1.0, z[1])
}

struct Means {
    orbit: Vec<[f64; 2]>,
    u: f64,
    omega: f64,
    omega_sq: f64,
    omega_range: [f64; 2],
    u_range: [f64; 2],
}

/// Averages over one period from `t0` (the trapezoid rule on [`SAMPLES`]
/// points) and the extremes (refined by a parabola through the largest sample
/// and its neighbours).
fn sample_cycle(sim: &mut Simulation, t0: f64, period: f64) -> Result<Means, CycleError> {
    let mut u = Vec::with_capacity(SAMPLES);
    let mut w = Vec::with_capacity(SAMPLES);
    for k in 0..SAMPLES {
        sim.advance_to(t0 + period * k as f64 / SAMPLES as f64)?;
        let o = sim.observe();
        u.push(o.u);
        w.push(o.omega);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let sq: Vec<f64> = w.iter().map(|x| x * x).collect();
    Ok(Means {
        orbit: u.iter().zip(&w).map(|(&u, &w)| [u, w]).collect(),
        u: mean(&u),
        omega: mean(&w),
        omega_sq: mean(&sq),
        omega_range: extremes(&w),
        u_range: extremes(&u),
    })
}

/// The least and largest of a periodic sequence, each refined by a parabola.
fn extremes(v: &[f64]) -> [f64; 2] {
    let n = v.len();
    let peak = |sign: f64| {
        let i = (0..n).max_by(|&a, &b| (sign * v[a]).total_cmp(&(sign * v[b]))).unwrap_or(0);
        let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
        let den = a - 2.0 * b + c;
        if den == 0.0 { b } else { b - 0.125 * (c - a) * (c - a) / den }
    };
    [peak(-1.0), peak(1.0)]
}

/// The mean of u and omega over the last whole gait period that ends at or
/// before `t_end` (the sweep's `mean_u`, `mean_omega`): 5-point Gauss–Legendre
/// on each step's dense output.
pub fn last_period_means(s: &Scenario, t_end: f64, tol: Tolerance) -> Result<(f64, f64), String> {
    let period = period(s).map_err(|e| e.to_string())?;
    let whole = (t_end / period).floor();
    if whole < 1.0 {
        return Err(format!("mean_u: T = {t_end} is shorter than one gait period ({period})"));
    }
    let (a, b) = ((whole - 1.0) * period, whole * period);
    let mut sim = Simulation::of(s, Direction::Forward, b, tol);
    sim.set_max_steps(crate::sim::motion::trajectory::MAX_STEPS);
    let (mut su, mut sw) = (0.0, 0.0);
    let mut on_step = |t0: f64, t1: f64, at: &mut dyn FnMut(f64) -> Observables| {
        let (lo, hi) = (t0.max(a), t1.min(b));
        if hi > lo {
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for &(x, wt) in &GAUSS5 {
                let o = at(mid + half * x);
                su += half * wt * o.u;
                sw += half * wt * o.omega;
            }
        }
    };
    sim.advance_to_observed(b, &mut on_step).map_err(|e| e.to_string())?;
    Ok((su / period, sw / period))
}

const GAUSS5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];
