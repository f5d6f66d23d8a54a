//! The constrained equations of motion in momentum form (MODEL.md), for the three
//! ways the internal mass can move: on its spring, held still, or actuated.
//!
//! The state is one fixed-size vector for all three so the stepper never allocates;
//! its last-but-one slot means `p_r` on the spring and `r'` otherwise (where `r` is
//! prescribed the momentum `p_r` is not a free variable), and its last slot
//! accumulates the actuator's work.

use glam::DVec2;

use crate::sim::model::params::{Inertia, Locked, Params};

/// Length of the state vector.
pub const N: usize = 8;
pub type Vector = [f64; N];

/// Slots of the state vector.
pub mod slot {
    pub const X: usize = 0;
    pub const Y: usize = 1;
    pub const THETA: usize = 2;
    pub const R: usize = 3;
    pub const P1: usize = 4;
    pub const P2: usize = 5;
    /// `p_r` in [`crate::sim::Drive::Spring`], `r'` in the other drives.
    pub const Z: usize = 6;
    /// Work done by the actuator, `W = ∫ F r' dt`.
    pub const WORK: usize = 7;
}

/// How the internal mass moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// Free on its spring (the oscillator): `p_r' = m r omega^2 - k r`.
    Spring,
    /// Held at its current r with r' = 0: m = 0, or the driven mode for t < 0.
    Held,
    /// Critically damped actuator: `r'' = wn^2 (r_target - r) - 2 wn r'`.
    Actuated { wn: f64, r_target: f64 },
}

impl Drive {
    /// Whether the slot [`slot::Z`] holds `p_r` (else it holds `r'`).
    pub fn z_is_momentum(&self) -> bool {
        matches!(self, Drive::Spring)
    }
}

/// Parameters with their precomputed inertia: what the right-hand side needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub params: Params,
    pub inertia: Inertia,
}

/// Everything a user may want to see at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observables {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub r: f64,
    pub r_dot: f64,
    pub omega: f64,
    pub u: f64,
    pub p1: f64,
    pub p2: f64,
    /// `p3 = I13 omega + I23 u`, the momentum across the blade.
    pub p3: f64,
    pub p_r: f64,
    /// Total energy `E = T + U`.
    pub energy: f64,
    /// Actuator force F (0 when the mass is on its spring or held... see [`Model::force`]).
    pub force: f64,
    pub work: f64,
    /// Blade constraint `-x' sin(theta) + y' cos(theta)`; zero up to rounding.
    pub constraint: f64,
}

impl Observables {
    /// The contact point P.
    pub fn position(&self) -> DVec2 {
        DVec2::new(self.x, self.y)
    }

    /// The blade's direction e1 (the heading).
    pub fn heading(&self) -> DVec2 {
        DVec2::from_angle(self.theta)
    }
}

/// Velocities (omega, u, r') and the locked inertia at one state.
#[derive(Clone, Copy, Debug)]
struct Kinematics {
    i: Locked,
    omega: f64,
    u: f64,
    r_dot: f64,
}

impl Model {
    pub fn new(params: Params) -> Self {
        Self { params, inertia: Inertia::new(&params) }
    }

    #[inline]
    fn kinematics(&self, y: &Vector, drive: &Drive) -> Kinematics {
        let r = y[slot::R];
        let i = self.inertia.locked(r);
        let m = self.params.m;
        match drive {
            Drive::Spring if m > 0.0 => {
                // Rows 1-2 of the 3x3 system with r' eliminated by p_r = m (u + r').
                let p_r = y[slot::Z];
                let DVec2 { x: omega, y: u } = i.solve(i.I22 - m, DVec2::new(y[slot::P1], y[slot::P2] - p_r));
                Kinematics { i, omega, u, r_dot: p_r / m - u }
            }
            _ => {
                let r_dot = if matches!(drive, Drive::Actuated { .. }) { y[slot::Z] } else { 0.0 };
                let DVec2 { x: omega, y: u } = i.solve(i.I22, DVec2::new(y[slot::P1], y[slot::P2] - m * r_dot));
                Kinematics { i, omega, u, r_dot }
            }
        }
    }

    /// The right-hand side `y' = f(y)`; the equations do not depend on t explicitly.
    #[inline]
    pub fn rhs(&self, y: &Vector, drive: &Drive) -> Vector {
        let p = &self.params;
        let kin = self.kinematics(y, drive);
        let Kinematics { i, omega, u, r_dot } = kin;
        let r = y[slot::R];
        let p3 = i.I13 * omega + i.I23 * u;
        let (s, c) = y[slot::THETA].sin_cos();
        let mut d = [0.0; N];
        d[slot::X] = u * c;
        d[slot::Y] = u * s;
        d[slot::THETA] = omega;
        d[slot::R] = r_dot;
        d[slot::P1] = -p3 * u;
        d[slot::P2] = p3 * omega;
        match *drive {
            Drive::Spring if p.m > 0.0 => {
                d[slot::Z] = p.m * r * omega * omega - p.k * r;
            }
            Drive::Spring | Drive::Held => {}
            Drive::Actuated { wn, r_target } => {
                let r_ddot = wn * wn * (r_target - r) - 2.0 * wn * r_dot;
                d[slot::Z] = r_ddot;
                d[slot::WORK] = self.force_with(&kin, r, d[slot::P1], d[slot::P2], r_ddot) * r_dot;
            }
        }
        d
    }

    /// F = d/dt(m (u + r')) - m r omega^2 + dU/dr, from the time derivatives of
    /// (omega, u): K (omega, u)' = (p1', p2' - m r'') - K' (omega, u).
    fn force_with(&self, kin: &Kinematics, r: f64, dp1: f64, dp2: f64, r_ddot: f64) -> f64 {
        let m = self.params.m;
        let Kinematics { i, omega, r_dot, .. } = *kin;
        let du = i.solve(i.I22, DVec2::new(dp1 - 2.0 * m * r * r_dot * omega, dp2 - m * r_ddot)).y;
        m * (du + r_ddot) - m * r * omega * omega + self.params.k * r
    }

    /// The force the mass needs to move as it does. On its spring this is 0 (the
    /// spring is part of the model); held, it is the force that keeps r fixed.
    pub fn force(&self, y: &Vector, drive: &Drive) -> f64 {
        if matches!(drive, Drive::Spring) {
            return 0.0;
        }
        self.force_from(&self.kinematics(y, drive), y, &self.rhs(y, drive), drive)
    }

    /// [`Model::force`] from kinematics and a right-hand side already computed.
    fn force_from(&self, kin: &Kinematics, y: &Vector, d: &Vector, drive: &Drive) -> f64 {
        match drive {
            Drive::Spring => 0.0,
            Drive::Held => self.force_with(kin, y[slot::R], d[slot::P1], d[slot::P2], 0.0),
            Drive::Actuated { .. } => self.force_with(kin, y[slot::R], d[slot::P1], d[slot::P2], d[slot::Z]),
        }
    }

    pub fn observe(&self, y: &Vector, drive: &Drive) -> Observables {
        let p = &self.params;
        let kin = self.kinematics(y, drive);
        let Kinematics { i, omega, u, r_dot } = kin;
        let r = y[slot::R];
        let kinetic = 0.5 * (i.I11 * omega * omega + 2.0 * i.I12 * omega * u + i.I22 * u * u)
            + p.m * r_dot * u
            + 0.5 * p.m * r_dot * r_dot;
        let d = self.rhs(y, drive);
        let (s, c) = y[slot::THETA].sin_cos();
        Observables {
            x: y[slot::X],
            y: y[slot::Y],
            theta: y[slot::THETA],
            r,
            r_dot,
            omega,
            u,
            p1: y[slot::P1],
            p2: y[slot::P2],
            p3: i.I13 * omega + i.I23 * u,
            p_r: p.m * (u + r_dot),
            energy: kinetic + 0.5 * p.k * r * r,
            force: self.force_from(&kin, y, &d, drive),
            work: y[slot::WORK],
            constraint: -d[slot::X] * s + d[slot::Y] * c,
        }
    }

    /// The state with the given pose, mass position and velocities (omega, u, r'),
    /// its momenta computed for `drive`: how the app keeps velocities across a
    /// change of parameters, and how tests set up states.
    #[allow(clippy::too_many_arguments)]
    pub fn state_from_velocities(
        &self,
        drive: &Drive,
        (x, y, theta): (f64, f64, f64),
        r: f64,
        omega: f64,
        u: f64,
        r_dot: f64,
        work: f64,
    ) -> Vector {
        let i = self.inertia.locked(r);
        let m = self.params.m;
        let held = matches!(drive, Drive::Held) || (matches!(drive, Drive::Spring) && m == 0.0);
        let r_dot = if held { 0.0 } else { r_dot };
        let p1 = i.I11 * omega + i.I12 * u;
        let p2 = i.I12 * omega + i.I22 * u + m * r_dot;
        let z = if drive.z_is_momentum() { m * (u + r_dot) } else { r_dot };
        [x, y, theta, r, p1, p2, z, work]
    }

    /// The state from the momenta the dissertation's captions give (p1, p2) and the
    /// mass position and rate.
    pub fn state_from_momenta(
        &self,
        drive: &Drive,
        (x, y, theta): (f64, f64, f64),
        r: f64,
        r_dot: f64,
        p1: f64,
        p2: f64,
    ) -> Vector {
        let held = matches!(drive, Drive::Held) || (matches!(drive, Drive::Spring) && self.params.m == 0.0);
        let r_dot = if held { 0.0 } else { r_dot };
        let mut s = [x, y, theta, r, p1, p2, r_dot, 0.0];
        if drive.z_is_momentum() {
            // p_r = m (u + r'), with u from the 3x3 system's first two rows.
            let m = self.params.m;
            let i = self.inertia.locked(r);
            let u = i.solve(i.I22, DVec2::new(p1, p2 - m * r_dot)).y;
            s[slot::Z] = m * (u + r_dot);
        }
        s
    }

    /// Re-expresses a state for another drive, keeping (omega, u, r') and the pose;
    /// r' becomes 0 when the new drive holds the mass.
    pub fn convert(&self, y: &Vector, from: &Drive, to: &Drive) -> Vector {
        let o = self.observe(y, from);
        self.state_from_velocities(to, (o.x, o.y, o.theta), o.r, o.omega, o.u, o.r_dot, o.work)
    }
}
