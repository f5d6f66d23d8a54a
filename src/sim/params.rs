//! Physical parameters of the sleigh (MODEL.md "Geometry") and the inertia they imply
//! (MODEL.md "Energy" and "Equations in momentum form").
#![allow(non_snake_case)] // M, A, B, mA, mB, J_F, I_C are MODEL.md's names.

use serde::{Deserialize, Serialize};

/// The body, the internal mass and the fluid. Names and meanings are MODEL.md's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Mass of the elliptic plate.
    pub M: f64,
    /// Semi-axis along the body axis f1.
    pub A: f64,
    /// Semi-axis along f2.
    pub B: f64,
    /// Offset of the ellipse centre from the contact point along f1.
    #[serde(default)]
    pub a: f64,
    /// Offset along f2.
    #[serde(default)]
    pub b: f64,
    /// Angle of the blade from the body axis f1.
    #[serde(default)]
    pub alpha: f64,
    /// The internal point mass on the blade line.
    #[serde(default)]
    pub m: f64,
    /// Spring constant, U(r) = k r^2 / 2.
    #[serde(default = "default_k")]
    pub k: f64,
    /// Fluid density as a multiple of the plate's (0: vacuum, 1: the dissertation).
    #[serde(default = "default_eps")]
    pub eps: f64,
}

fn default_k() -> f64 {
    1.0
}

fn default_eps() -> f64 {
    1.0
}

impl Default for Params {
    /// The scenario-file example of the CLI: an elliptic sleigh with a blade offset.
    fn default() -> Self {
        Self { M: 2.0, A: 2.0, B: 1.0, a: 0.2, b: 0.0, alpha: 0.0, m: 1.0, k: 1.0, eps: 1.0 }
    }
}

/// Bound on every length, mass and stiffness: far beyond any physical use, it keeps
/// squares and products of parameters finite.
pub const PARAM_LIMIT: f64 = 1e6;
/// Smallest M, A, B: they must be positive, and this keeps ratios such as B / A
/// (in the added mass) finite.
pub const POSITIVE_MIN: f64 = 1e-6;

impl Params {
    /// Checks every field; errors name the field by its path under `prefix`
    /// (e.g. `params.A`) and give the allowed range.
    pub fn validate(&self, prefix: &str) -> Result<(), crate::sim::FieldError> {
        use crate::sim::FieldError;
        let lim = PARAM_LIMIT;
        let fields = [
            ("M", self.M, false),
            ("A", self.A, false),
            ("B", self.B, false),
            ("m", self.m, true),
            ("k", self.k, true),
            ("eps", self.eps, true),
        ];
        // A lighter internal mass than this makes the spring's frequency sqrt(k / m)
        // needlessly extreme; m = 0 (no mass) stays allowed.
        if self.m > 0.0 && self.m < POSITIVE_MIN {
            return Err(FieldError::new(
                format!("{prefix}.m"),
                format!("must be 0 or in [{POSITIVE_MIN:e}, {lim:e}], got {}", self.m),
            ));
        }
        for (name, v, zero_ok) in fields {
            let lo = if zero_ok { 0.0 } else { POSITIVE_MIN };
            if !(v.is_finite() && v >= lo && v <= lim) {
                let range = if zero_ok { format!("[0, {lim:e}]") } else { format!("[{lo:e}, {lim:e}]") };
                return Err(FieldError::new(format!("{prefix}.{name}"), format!("must be in {range}, got {v}")));
            }
        }
        for (name, v) in [("a", self.a), ("b", self.b)] {
            if !(v.is_finite() && v.abs() <= lim) {
                return Err(FieldError::new(
                    format!("{prefix}.{name}"),
                    format!("must be in [-{lim:e}, {lim:e}], got {v}"),
                ));
            }
        }
        if !(self.alpha.is_finite() && self.alpha.abs() <= 1e3) {
            return Err(FieldError::new(
                format!("{prefix}.alpha"),
                format!("must be a finite angle in radians in [-1e3, 1e3], got {}", self.alpha),
            ));
        }
        Ok(())
    }
}

/// The inertia that does not depend on the mass position r, computed once per
/// parameter set so the right-hand side only adds the r-dependent terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Plate moment of inertia about its centre, M (A^2 + B^2) / 4.
    pub I_C: f64,
    /// Kirchhoff added masses and added moment of inertia.
    pub mA: f64,
    pub mB: f64,
    pub J_F: f64,
    /// Entries of J^T D J (the body with its fluid, without the internal mass).
    pub body: [[f64; 3]; 3],
    /// The internal mass m (repeated for the r-dependent terms).
    pub m: f64,
}

/// The locked inertia I(r) restricted to what the constrained equations use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Locked {
    pub I11: f64,
    pub I12: f64,
    pub I13: f64,
    /// I22 including the internal mass m.
    pub I22: f64,
    pub I23: f64,
}

impl Inertia {
    pub fn new(p: &Params) -> Self {
        let I_C = p.M * (p.A * p.A + p.B * p.B) / 4.0;
        let mA = p.eps * p.M * p.B / p.A;
        let mB = p.eps * p.M * p.A / p.B;
        let J_F = p.eps * p.M * (p.A * p.A - p.B * p.B).powi(2) / (8.0 * p.A * p.B);
        let d = [I_C + J_F, p.M + mA, p.M + mB];
        let (s, c) = p.alpha.sin_cos();
        let j = [[1.0, 0.0, 0.0], [-p.b, c, -s], [p.a, s, c]];
        let mut body = [[0.0; 3]; 3];
        for (r, row) in body.iter_mut().enumerate() {
            for (col, e) in row.iter_mut().enumerate() {
                *e = (0..3).map(|k| j[k][r] * d[k] * j[k][col]).sum();
            }
        }
        Self { I_C, mA, mB, J_F, body, m: p.m }
    }

    /// I(r) on the constraint v = 0: the internal mass adds m r^2, m r and m.
    #[inline]
    pub fn locked(&self, r: f64) -> Locked {
        let b = &self.body;
        Locked {
            I11: b[0][0] + self.m * r * r,
            I12: b[0][1],
            I13: b[0][2] + self.m * r,
            I22: b[1][1] + self.m,
            I23: b[1][2],
        }
    }

    /// The full 3x3 I(r), for tests and for anyone who needs p3 off the constraint.
    pub fn full(&self, r: f64) -> [[f64; 3]; 3] {
        let mut i = self.body;
        let m = self.m;
        i[0][0] += m * r * r;
        i[0][2] += m * r;
        i[2][0] += m * r;
        i[1][1] += m;
        i[2][2] += m;
        i
    }
}

impl Locked {
    /// Solves [[I11, I12], [I12, i22]] (omega, u) = (q1, q2). The matrix is a principal
    /// block of a positive definite inertia, so its determinant is positive.
    #[inline]
    pub fn solve(&self, i22: f64, q1: f64, q2: f64) -> (f64, f64) {
        let det = self.I11 * i22 - self.I12 * self.I12;
        ((i22 * q1 - self.I12 * q2) / det, (self.I11 * q2 - self.I12 * q1) / det)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With no fluid, alpha = 0 and no offsets, I(r) is the dissertation's (2.2.2).
    #[test]
    fn vacuum_inertia_is_the_plate_plus_mass() {
        let p = Params { a: 0.0, b: 0.0, eps: 0.0, ..Params::default() };
        let i = Inertia::new(&p).locked(0.7);
        let ic = p.M * (p.A * p.A + p.B * p.B) / 4.0;
        assert!((i.I11 - (ic + p.m * 0.49)).abs() < 1e-14);
        assert_eq!(i.I12, 0.0);
        assert_eq!(i.I13, p.m * 0.7);
        assert_eq!(i.I22, p.M + p.m);
        assert_eq!(i.I23, 0.0);
    }

    /// MODEL.md difference 2: for alpha != 0 the couplings are
    /// M (a sin(alpha) - b cos(alpha)) and M (a cos(alpha) + b sin(alpha)).
    #[test]
    fn rotated_blade_couplings() {
        let p = Params { a: 0.3, b: -0.2, alpha: 0.7, eps: 0.0, m: 0.0, ..Params::default() };
        let i = Inertia::new(&p).locked(0.0);
        let (s, c) = p.alpha.sin_cos();
        assert!((i.I12 - p.M * (p.a * s - p.b * c)).abs() < 1e-15);
        assert!((i.I13 - p.M * (p.a * c + p.b * s)).abs() < 1e-15);
        assert!((i.I11 - (p.M * (p.A * p.A + p.B * p.B) / 4.0 + p.M * (p.a * p.a + p.b * p.b))).abs() < 1e-14);
    }

    /// The added-mass coefficients of an elliptic cylinder (Lamb; MODEL.md difference 1).
    #[test]
    fn fluid_added_mass() {
        let p = Params::default();
        let i = Inertia::new(&p);
        let rho_f = p.eps * p.M / (std::f64::consts::PI * p.A * p.B);
        let pi = std::f64::consts::PI;
        assert!((i.mA - pi * rho_f * p.B * p.B).abs() < 1e-14);
        assert!((i.mB - pi * rho_f * p.A * p.A).abs() < 1e-14);
        assert!((i.J_F - pi * rho_f * (p.A * p.A - p.B * p.B).powi(2) / 8.0).abs() < 1e-14);
    }
}
