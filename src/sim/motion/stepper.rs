//! The stepper on the slots a model moves: the ideal fluid's eight (the rest
//! of the state, a constant psi and zero tallies, held beside it) or all of
//! them. The ideal fluid is what every figure and the steering planner run, and
//! stepping three idle numbers through twelve stages cost it time for nothing.

use crate::sim::integrate::dop853::{Dop853, Stats, StepError, Tolerance, settled};
use crate::sim::model::dynamics::{N, N_IDEAL, Vector};

type Ideal = [f64; N_IDEAL];
type Rest = [f64; N - N_IDEAL];

// Both variants step every frame; a box would put an indirection in the hot
// loop to save the ideal fluid's stepper 600 bytes.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(super) enum Stepper {
    /// The ideal fluid: the first [`N_IDEAL`] slots, the others as they are.
    Ideal(Dop853<N_IDEAL>, Rest),
    Full(Dop853<N>),
}

fn split(y: &Vector) -> (Ideal, Rest) {
    let (mut a, mut b) = ([0.0; N_IDEAL], [0.0; N - N_IDEAL]);
    a.copy_from_slice(&y[..N_IDEAL]);
    b.copy_from_slice(&y[N_IDEAL..]);
    (a, b)
}

fn join(a: &Ideal, b: &Rest) -> Vector {
    let mut y = [0.0; N];
    y[..N_IDEAL].copy_from_slice(a);
    y[N_IDEAL..].copy_from_slice(b);
    y
}

/// The ideal fluid's slots of a right-hand side's result, read as the stepper
/// reads its own ([`settled`]).
fn head(d: &Vector) -> Ideal {
    settled(d)
}

impl Stepper {
    /// `ideal`: the model leaves the slots past [`N_IDEAL`] alone.
    pub fn new(ideal: bool, t: f64, y: Vector, tol: Tolerance) -> Self {
        if ideal {
            let (a, b) = split(&y);
            Stepper::Ideal(Dop853::new(t, a, tol), b)
        } else {
            Stepper::Full(Dop853::new(t, y, tol))
        }
    }

    pub fn is_ideal(&self) -> bool {
        matches!(self, Stepper::Ideal(..))
    }

    pub fn t(&self) -> f64 {
        match self {
            Stepper::Ideal(s, _) => s.t(),
            Stepper::Full(s) => s.t(),
        }
    }

    pub fn y(&self) -> Vector {
        match self {
            Stepper::Ideal(s, rest) => join(s.y(), rest),
            Stepper::Full(s) => *s.y(),
        }
    }

    pub fn stats(&self) -> Stats {
        match self {
            Stepper::Ideal(s, _) => s.stats(),
            Stepper::Full(s) => s.stats(),
        }
    }

    pub fn tolerance(&self) -> Tolerance {
        match self {
            Stepper::Ideal(s, _) => s.tolerance(),
            Stepper::Full(s) => s.tolerance(),
        }
    }

    pub fn last_step(&self) -> Option<(f64, f64)> {
        match self {
            Stepper::Ideal(s, _) => s.last_step(),
            Stepper::Full(s) => s.last_step(),
        }
    }

    pub fn set_tolerance(&mut self, tol: Tolerance) {
        match self {
            Stepper::Ideal(s, _) => s.set_tolerance(tol),
            Stepper::Full(s) => s.set_tolerance(tol),
        }
    }

    pub fn reset(&mut self, t: f64, y: Vector) {
        match self {
            Stepper::Ideal(s, rest) => {
                let (a, b) = split(&y);
                *rest = b;
                s.reset(t, a);
            }
            Stepper::Full(s) => s.reset(t, y),
        }
    }

    pub fn step<F: FnMut(f64, &Vector) -> Vector>(&mut self, f: &mut F, t_bound: f64) -> Result<f64, StepError> {
        match self {
            Stepper::Ideal(s, rest) => {
                let rest = *rest;
                s.step(&mut |t, a: &Ideal| head(&f(t, &join(a, &rest))), t_bound)
            }
            Stepper::Full(s) => s.step(f, t_bound),
        }
    }

    pub fn dense<F: FnMut(f64, &Vector) -> Vector>(&mut self, f: &mut F, t: f64) -> Option<Vector> {
        match self {
            Stepper::Ideal(s, rest) => {
                let rest = *rest;
                s.dense(&mut |t, a: &Ideal| head(&f(t, &join(a, &rest))), t).map(|a| join(&a, &rest))
            }
            Stepper::Full(s) => s.dense(f, t),
        }
    }
}
