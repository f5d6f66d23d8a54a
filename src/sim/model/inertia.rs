//! The inertia the parameters imply (MODEL.md "Energy", "Equations in momentum
//! form" and "Bodies of any shape"): the body with its fluid, computed once per
//! parameter set, and the locked inertia I(r) the right-hand side needs.
#![allow(non_snake_case)] // I11 … I23, I_C, mA, mB, J_F are MODEL.md's names.

use glam::{DMat3, DVec2, DVec3};

use crate::sim::math;
use crate::sim::model::params::Params;
use crate::sim::model::shape::Shape;

/// The inertia that does not depend on the mass position r, computed once per
/// parameter set so the right-hand side only adds the r-dependent terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Plate moment of inertia about its centroid (the ellipse's M (A^2 + B^2) / 4).
    pub I_C: f64,
    /// Kirchhoff added masses and added moment of inertia (the diagonal of F).
    pub mA: f64,
    pub mB: f64,
    pub J_F: f64,
    /// `Jᵀ D J`: the body with its fluid, without the internal mass, ordered
    /// (rotation, along the blade, across it).
    pub body: DMat3,
    /// The internal mass m (repeated for the r-dependent terms).
    pub m: f64,
    /// D itself: plate and fluid about the centroid, ordered (rotation, f1, f2).
    pub body_d: [[f64; 3]; 3],
    /// The track's origin (d1, d2) and direction (cos beta, sin beta) in the
    /// blade frame: the mass sits at `q = (d1, d2) + r (cos beta, sin beta)`.
    pub track_origin: DVec2,
    pub track_dir: DVec2,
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
    /// Where the mass sits in the blade frame (MODEL.md's q; (r, 0) on the blade line).
    pub q: DVec2,
}

impl Inertia {
    pub fn new(p: &Params) -> Self {
        // MODEL.md: D about the centroid in (rotation, f1, f2): the plate's M and
        // I_C and the fluid's Kirchhoff tensor F.
        let (I_C, f) = match p.body.shape {
            Shape::Ellipse => {
                let mA = p.eps * p.M * p.B / p.A;
                let mB = p.eps * p.M * p.A / p.B;
                let J_F = p.eps * p.M * (p.A * p.A - p.B * p.B).powi(2) / (8.0 * p.A * p.B);
                (p.M * (p.A * p.A + p.B * p.B) / 4.0, [[J_F, 0.0, 0.0], [0.0, mA, 0.0], [0.0, 0.0, mB]])
            }
            Shape::Outline { area, i_c, f } => {
                let rho_f = p.eps * p.M / area;
                (p.M * i_c, f.map(|row| row.map(|v| rho_f * v)))
            }
            Shape::Tensor { i_c, f } => (i_c, f),
        };
        let (mA, mB, J_F) = (f[1][1], f[2][2], f[0][0]);
        let plate = DMat3::from_diagonal(DVec3::new(I_C, p.M, p.M));
        // J takes (omega, u, v) at P along the blade to the centroid's twist.
        let d = plate + DMat3::from_cols_array_2d(&f);
        let (s, c) = math::sin_cos(p.alpha);
        let j = DMat3::from_cols_array_2d(&[[1.0, 0.0, 0.0], [-p.b, c, -s], [p.a, s, c]]).transpose();
        let (sb, cb) = math::sin_cos(p.track.angle);
        Self {
            I_C,
            mA,
            mB,
            J_F,
            body: j.transpose() * d * j,
            m: p.m,
            body_d: d.transpose().to_cols_array_2d(),
            track_origin: DVec2::new(p.track.along, p.track.across),
            track_dir: DVec2::new(cb, sb),
        }
    }

    /// Where the mass at `r` sits in the blade frame.
    #[inline]
    pub fn place(&self, r: f64) -> DVec2 {
        DVec2::new(self.track_origin.x + r * self.track_dir.x, self.track_origin.y + r * self.track_dir.y)
    }

    /// I(r) on the constraint v = 0: the internal mass at q adds m |q|^2, -m q2,
    /// m q1 and m (on the blade line m r^2, 0, m r and m).
    #[inline]
    pub fn locked(&self, r: f64) -> Locked {
        self.locked_on::<true>(r)
    }

    /// [`Inertia::locked`], or with `TRACK` false for the blade line itself
    /// (q = (r, 0)): the same numbers without the track's zero terms, for the
    /// right-hand side of the ideal fluid.
    #[inline(always)]
    pub fn locked_on<const TRACK: bool>(&self, r: f64) -> Locked {
        let (c0, c1, c2) = (self.body.x_axis, self.body.y_axis, self.body.z_axis);
        let m = self.m;
        if !TRACK {
            let q = DVec2::new(r, 0.0);
            return Locked { I11: c0.x + m * r * r, I12: c1.x, I13: c2.x + m * r, I22: c1.y + m, I23: c2.y, q };
        }
        let q = self.place(r);
        Locked {
            I11: c0.x + (m * q.x * q.x + m * q.y * q.y),
            I12: c1.x - m * q.y,
            I13: c2.x + m * q.x,
            I22: c1.y + m,
            I23: c2.y,
            q,
        }
    }

    /// The full 3x3 I(r), for tests and for anyone who needs p3 off the constraint.
    pub fn full(&self, r: f64) -> DMat3 {
        let (m, q) = (self.m, self.place(r));
        let mass = [[m * q.length_squared(), -m * q.y, m * q.x], [-m * q.y, m, 0.0], [m * q.x, 0.0, m]];
        self.body + DMat3::from_cols_array_2d(&mass)
    }
}

impl Locked {
    /// Solves [[I11, I12], [I12, i22]] (omega, u) = q. The matrix is a principal
    /// block of a positive definite inertia, so its determinant is positive.
    /// Cramer's rule written out: this runs in every right-hand side, and
    /// `DMat2::inverse() * q` measured 20% slower per evaluation there.
    #[inline]
    pub fn solve(&self, i22: f64, q: DVec2) -> DVec2 {
        solve2(self.I11, self.I12, i22, q)
    }
}

/// Solves the symmetric [[a11, a12], [a12, a22]] x = q by Cramer's rule.
#[inline]
pub fn solve2(a11: f64, a12: f64, a22: f64, q: DVec2) -> DVec2 {
    let det = a11 * a22 - a12 * a12;
    DVec2::new((a22 * q.x - a12 * q.y) / det, (a11 * q.y - a12 * q.x) / det)
}

impl Inertia {
    /// `g = (d1 sin beta - d2 cos beta, cos beta, sin beta)` of MODEL.md: how the
    /// mass's rate along its track enters the momenta ((0, 1, 0) on the blade line).
    pub fn track_g(&self) -> [f64; 3] {
        let (o, d) = (self.track_origin, self.track_dir);
        [o.x * d.y - o.y * d.x, d.x, d.y]
    }
}
