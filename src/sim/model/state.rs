//! What a state shows ([`Observables`]) and states built from what a user or a
//! test knows: the velocities (how the app keeps them across a change of
//! parameters), or the momenta a caption gives.

use glam::DVec2;

use crate::sim::model::additions::RotorDrive;
use crate::sim::model::dynamics::{Drive, Model, RotorNow, Vector, slot};
use crate::sim::model::params::solve2;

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
    /// `p3 = I13 omega + I23 u + m g3 r'`, the momentum across the blade.
    pub p3: f64,
    pub p_r: f64,
    /// Total energy `E = T + U`, the rotor and its spring included.
    pub energy: f64,
    /// Actuator force F (0 when the mass is on its spring; held, the force that keeps r).
    pub force: f64,
    pub work: f64,
    pub dissipated: f64,
    /// The rotor's angle, rate and the motor's torque (0 for a free rotor).
    pub psi: f64,
    pub psi_dot: f64,
    pub tau: f64,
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

/// A state by its velocities: how the app keeps them across a change of
/// parameters, and how tests set up states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    pub pose: (f64, f64, f64),
    pub r: f64,
    pub omega: f64,
    pub u: f64,
    pub r_dot: f64,
    pub psi: f64,
    pub psi_dot: f64,
    pub work: f64,
    pub dissipated: f64,
}

impl From<&Observables> for Motion {
    fn from(o: &Observables) -> Self {
        Motion {
            pose: (o.x, o.y, o.theta),
            r: o.r,
            omega: o.omega,
            u: o.u,
            r_dot: o.r_dot,
            psi: o.psi,
            psi_dot: o.psi_dot,
            work: o.work,
            dissipated: o.dissipated,
        }
    }
}

impl Model {
    /// The state at time `t` with the given velocities, its momenta computed for
    /// `drive`; r' becomes 0 where the drive holds the mass, and psi' is the
    /// gait's where the rotor's rate is driven.
    pub fn state_of(&self, t: f64, drive: &Drive, v: &Motion) -> Vector {
        let i = self.inertia.locked(v.r);
        let m = self.params.m;
        let [g1, g2, _] = self.g;
        let held = matches!(drive, Drive::Held) || (matches!(drive, Drive::Spring) && m == 0.0);
        let r_dot = if held { 0.0 } else { v.r_dot };
        let Motion { omega, u, .. } = *v;
        let mut p1 = i.I11 * omega + i.I12 * u + m * g1 * r_dot;
        let p2 = i.I12 * omega + i.I22 * u + m * g2 * r_dot;
        let z = if drive.z_is_momentum() { m * (g1 * omega + g2 * u + r_dot) } else { r_dot };
        let mut p_psi = 0.0;
        if self.has_rotor {
            let psi_dot = match self.rotor_now(t) {
                RotorNow::Rate { psi_dot, .. } => psi_dot,
                _ => v.psi_dot,
            };
            let spin = self.params.rotor.J * (omega + psi_dot);
            p1 += spin;
            if !matches!(self.rotor_drive, RotorDrive::Rate(_)) {
                p_psi = spin;
            }
        }
        let (x, y, theta) = v.pose;
        [x, y, theta, v.r, p1, p2, z, v.work, v.psi, p_psi, v.dissipated]
    }

    /// [`Model::state_of`] at t = 0 with the rotor at rest relative to the body.
    #[allow(clippy::too_many_arguments)]
    pub fn state_from_velocities(
        &self,
        drive: &Drive,
        pose: (f64, f64, f64),
        r: f64,
        omega: f64,
        u: f64,
        r_dot: f64,
        work: f64,
    ) -> Vector {
        self.state_of(0.0, drive, &Motion { pose, r, omega, u, r_dot, work, ..Motion::default() })
    }

    /// The state at time `t` from the momenta the dissertation's captions give
    /// (p1, with the rotor's share, and p2), the mass's place and rate and the
    /// rotor's angle and rate (the gait's rate where it is driven).
    #[allow(clippy::too_many_arguments)]
    pub fn state_from_momenta(
        &self,
        t: f64,
        drive: &Drive,
        (x, y, theta): (f64, f64, f64),
        (r, r_dot): (f64, f64),
        (p1, p2): (f64, f64),
        (psi, psi_dot): (f64, f64),
    ) -> Vector {
        let held = matches!(drive, Drive::Held) || (matches!(drive, Drive::Spring) && self.params.m == 0.0);
        let r_dot = if held { 0.0 } else { r_dot };
        let mut s = [x, y, theta, r, p1, p2, r_dot, 0.0, psi, 0.0, 0.0];
        let psi_dot = match self.rotor_now(t) {
            RotorNow::Rate { psi_dot, .. } => psi_dot,
            _ => psi_dot,
        };
        if drive.z_is_momentum() || self.has_rotor {
            // (omega, u) from rows 1-2 with r' and psi' given.
            let m = self.params.m;
            let [g1, g2, _] = self.g;
            let i = self.inertia.locked(r);
            let (mut a11, mut q1) = (i.I11, p1 - m * g1 * r_dot);
            if self.has_rotor {
                a11 += self.params.rotor.J;
                q1 -= self.params.rotor.J * psi_dot;
            }
            let DVec2 { x: omega, y: u } = solve2(a11, i.I12, i.I22, DVec2::new(q1, p2 - m * g2 * r_dot));
            if drive.z_is_momentum() {
                s[slot::Z] = m * (g1 * omega + g2 * u + r_dot);
            }
            if self.has_rotor && !matches!(self.rotor_drive, RotorDrive::Rate(_)) {
                s[slot::P_PSI] = self.params.rotor.J * (omega + psi_dot);
            }
        }
        s
    }

    /// Re-expresses a state for another drive, keeping the velocities, the pose,
    /// the rotor and the tallies; r' becomes 0 when the new drive holds the mass.
    pub fn convert(&self, t: f64, y: &Vector, from: &Drive, to: &Drive) -> Vector {
        self.state_of(t, to, &Motion::from(&self.observe(t, y, from)))
    }
}
