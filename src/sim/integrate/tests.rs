//! The stepper against closed forms: its tableau, exp both ways with the
//! interpolant, the interpolant's own error, and a blow-up.

use super::dop853::{Dop853, Tolerance};
use super::tableau::{A, B, C, STAGES_EXTENDED};

/// Each row of `a` sums to its node: the stages are consistent.
#[test]
fn tableau_rows_sum_to_nodes() {
    for s in 0..STAGES_EXTENDED {
        let sum: f64 = A[s].iter().sum();
        assert!((sum - C[s]).abs() < 1e-13, "stage {s}: {sum} vs {}", C[s]);
    }
    assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
}

/// y' = y on [0, 1] and back: the stepper and its interpolant match exp.
#[test]
fn exponential_forward_backward_and_dense() {
    let mut f = |_t: f64, y: &[f64; 1]| [y[0]];
    let tol = Tolerance::new(1e-12, 1e-14);
    let mut s = Dop853::new(0.0, [1.0], tol);
    let mut worst: f64 = 0.0;
    while s.t() < 1.0 {
        s.step(&mut f, 1.0).unwrap();
        let (a, b) = s.last_step().unwrap();
        let mid = 0.5 * (a + b);
        let y = s.dense(&mut f, mid).unwrap()[0];
        worst = worst.max((y / mid.exp() - 1.0).abs());
    }
    assert_eq!(s.t(), 1.0);
    assert!((s.y()[0] - 1f64.exp()).abs() < 1e-11);
    assert!(worst < 1e-11, "dense error {worst}");
    let mut b = Dop853::new(0.0, [1.0], tol);
    while b.t() > -1.0 {
        b.step(&mut f, -1.0).unwrap();
    }
    assert!((b.y()[0] - (-1f64).exp()).abs() < 1e-12);
}

/// The interpolant's own error, against the exact solution from each step's
/// start, in units of the step's error scale: measured 1.81 here, the same as
/// SciPy's DOP853 on this problem, so it is *not* below the tolerance.
#[test]
fn dense_output_error_is_near_the_tolerance() {
    let mut f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let tol = Tolerance::new(1e-8, 1e-10);
    let mut s = Dop853::new(0.0, [1.0, 0.0], tol);
    let mut worst: f64 = 0.0;
    while s.t() < 50.0 {
        let y_old = *s.y();
        s.step(&mut f, 50.0).unwrap();
        let (a, b) = s.last_step().unwrap();
        for k in 1..10 {
            let t = a + (b - a) * k as f64 / 10.0;
            let (sn, cs) = (t - a).sin_cos();
            let exact = [cs * y_old[0] + sn * y_old[1], -sn * y_old[0] + cs * y_old[1]];
            let y = s.dense(&mut f, t).unwrap();
            for i in 0..2 {
                // The stepper's own error scale for this step.
                let scale = tol.atol + tol.rtol * y_old[i].abs().max(s.y()[i].abs());
                worst = worst.max((y[i] - exact[i]).abs() / scale);
            }
        }
    }
    println!("dense output error: {worst:.3} of the tolerance");
    assert!(worst < 2.0, "interpolation error {worst} tolerances");
}

/// A right-hand side that blows up in finite time ends in an error, not a hang.
#[test]
fn blow_up_is_an_error() {
    let mut f = |_t: f64, y: &[f64; 1]| [y[0] * y[0]];
    let mut s = Dop853::new(0.0, [1.0], Tolerance::default());
    let mut result = Ok(0.0);
    for _ in 0..100_000 {
        result = s.step(&mut f, 2.0);
        if result.is_err() {
            break;
        }
    }
    assert!(result.is_err(), "y' = y^2 from 1 blows up at t = 1");
}
