//! The mass held still: the closed-form motion of MODEL.md's last section and the
//! circle (or line) every such motion tends to. Tests check the integrator against
//! it; where that circle lies in the plane is [`crate::sim::motion::limit`].
#![allow(non_snake_case)]

use glam::{DMat2, DVec2};

use crate::sim::math;
use crate::sim::model::dynamics::Model;

/// Where a motion with the mass held at r ends up as t -> +inf.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heading {
    /// A uniform circle of this signed radius `R = u / omega = -I13 / I23`
    /// (positive: turning left, counter-clockwise, when u > 0).
    Circle { radius: f64 },
    /// A straight line (I23 = 0: no fluid, or a blade along a principal axis).
    Line,
}

/// The limiting heading with the mass held at `r`.
pub fn heading(model: &Model, r: f64) -> Heading {
    let i = model.inertia.locked(r);
    let scale = i.I22.max(i.I11.abs()).max(f64::MIN_POSITIVE);
    if i.I23.abs() <= 1e-14 * scale { Heading::Line } else { Heading::Circle { radius: -i.I13 / i.I23 } }
}

/// `xi(t) = s X_perp sech(kappa (t - t0)) + X_inf tanh(kappa (t - t0))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldMotion {
    pub energy: f64,
    pub kappa: f64,
    pub t0: f64,
    pub s: f64,
    pub x_perp: DVec2,
    pub x_inf: DVec2,
    /// Set when the motion is uniform from the start (c = 0, or already at a
    /// relative equilibrium): then xi(t) = xi(0).
    pub uniform: Option<DVec2>,
}

impl HeldMotion {
    /// The motion from (omega, u) at t = 0 with the mass held at `r`.
    pub fn new(model: &Model, r: f64, omega: f64, u: f64) -> Self {
        let i = model.inertia.locked(r);
        // K: the kinetic energy's matrix on (omega, u); c: p3 = c · xi.
        let k = DMat2::from_cols(DVec2::new(i.I11, i.I12), DVec2::new(i.I12, i.I22));
        let kq = |a: DVec2, b: DVec2| a.dot(k * b);
        let xi0 = DVec2::new(omega, u);
        let two_e = kq(xi0, xi0);
        let det = k.determinant();
        let c = DVec2::new(i.I13, i.I23);
        let kinv_c = k.inverse() * c;
        let q = c.dot(kinv_c);
        let raw_inf = c.perp();
        let n_inf = kq(raw_inf, raw_inf);
        let mut m = Self {
            energy: 0.5 * two_e,
            kappa: 0.0,
            t0: 0.0,
            s: 1.0,
            x_perp: DVec2::ZERO,
            x_inf: DVec2::ZERO,
            uniform: Some(xi0),
        };
        if two_e <= 0.0 || q <= 0.0 || n_inf <= 0.0 {
            return m;
        }
        let sp = (two_e / q).sqrt();
        let si = (two_e / n_inf).sqrt();
        m.x_perp = kinv_c * sp;
        m.x_inf = raw_inf * si;
        m.kappa = (two_e * q / det).sqrt();
        let beta = kq(xi0, m.x_inf) / two_e;
        if beta.abs() >= 1.0 - 1e-15 {
            return m; // at a relative equilibrium (stable or unstable): stays there
        }
        m.t0 = -beta.atanh() / m.kappa;
        let p3 = c.dot(xi0);
        m.s = if p3 < 0.0 { -1.0 } else { 1.0 };
        m.uniform = None;
        m
    }

    /// (omega, u) at time t.
    pub fn at(&self, t: f64) -> DVec2 {
        if let Some(xi) = self.uniform {
            return xi;
        }
        let z = self.kappa * (t - self.t0);
        self.s * self.x_perp / math::cosh(z) + self.x_inf * math::tanh(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Params;

    #[test]
    fn heading_is_a_line_without_fluid_and_a_circle_with_it() {
        let vacuum = Model::new(Params { eps: 0.0, ..Params::default() });
        assert_eq!(heading(&vacuum, 1.0), Heading::Line);
        let p = Params { alpha: 0.3, ..Params::default() };
        let model = Model::new(p);
        let Heading::Circle { radius } = heading(&model, 1.0) else {
            panic!("a rotated blade in a fluid has I23 != 0");
        };
        let i = model.inertia.locked(1.0);
        assert_eq!(radius, -i.I13 / i.I23);
    }

    /// The closed form conserves energy and tends to X_inf, where p3 = 0.
    #[test]
    fn closed_form_conserves_energy_and_settles() {
        let model = Model::new(Params { alpha: 0.4, b: 0.1, ..Params::default() });
        let h = HeldMotion::new(&model, 0.5, 0.3, -0.7);
        let i = model.inertia.locked(0.5);
        for t in [-30.0, -1.0, 0.0, 2.5, 40.0] {
            let DVec2 { x: w, y: u } = h.at(t);
            let e = 0.5 * (i.I11 * w * w + 2.0 * i.I12 * w * u + i.I22 * u * u);
            assert!((e / h.energy - 1.0).abs() < 1e-13, "t = {t}");
        }
        let DVec2 { x: w, y: u } = h.at(1e3);
        assert!((i.I13 * w + i.I23 * u).abs() < 1e-12);
        assert_eq!((h.at(0.0) * 1e12).round(), DVec2::new(0.3e12, -0.7e12));
    }
}
