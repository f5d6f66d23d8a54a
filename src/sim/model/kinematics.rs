//! From momenta to velocities, and from the momenta's rates to the velocities'
//! rates: MODEL.md's linear system, solved once per right-hand side on the
//! copy of its `Path` (`sim::model::paths`; what a path lacks is
//! compiled out, by the const flags `TRACK` and `ROTOR`).

use glam::DVec2;

use crate::sim::math;
use crate::sim::model::additions::RotorDrive;
use crate::sim::model::dynamics::{Drive, Model, RotorNow, Vector, slot};
use crate::sim::model::params::{Locked, solve2};

/// Velocities (omega, u, r', psi') and the locked inertia at one state.
#[derive(Clone, Copy, Debug)]
pub(super) struct Kinematics {
    pub(super) i: Locked,
    k: Reduced,
    pub(super) omega: f64,
    pub(super) u: f64,
    pub(super) r_dot: f64,
    pub(super) psi_dot: f64,
    pub(super) rotor: RotorNow,
}

/// The reduced matrix `[[a11, a12], [a12, a22]]` and `1 / det` (all but the
/// ideal fluid's and the lossy copies, which solve by division as always).
#[derive(Clone, Copy, Debug)]
pub(super) struct Reduced {
    a11: f64,
    a12: f64,
    a22: f64,
    inv_det: f64,
}

/// The rates of (omega, u, r').
#[derive(Clone, Copy, Debug)]
pub(super) struct Rates {
    omega: f64,
    u: f64,
    r: f64,
}

impl Model {
    /// MODEL.md's g, the blade line's `(0, 1, 0)` where `TRACK` is false.
    #[inline(always)]
    pub(super) fn g_of<const TRACK: bool>(&self) -> [f64; 3] {
        if TRACK { self.g } else { [0.0, 1.0, 0.0] }
    }

    #[inline(always)]
    pub(super) fn sin_beta<const TRACK: bool>(&self) -> f64 {
        if TRACK { self.inertia.track_dir.y } else { 0.0 }
    }

    /// What the rotor's motor does at `t`: its gait's torque or rate now.
    #[inline(always)]
    pub(super) fn rotor_now(&self, t: f64) -> RotorNow {
        match self.rotor_drive {
            _ if !self.has_rotor => RotorNow::Free,
            RotorDrive::Free => RotorNow::Free,
            // 2 pi / period is precomputed: one multiplication, not a division,
            // and the rate's sine and cosine come from one sin_cos.
            RotorDrive::Torque(g) => {
                let mean = self.rotor_mean.map_or(g.mean, |m| m.at(t));
                RotorNow::Torque(mean + g.amplitude * math::sin(self.rotor_w * t + g.phase))
            }
            RotorDrive::Rate(g) => {
                let (s, c) = math::sin_cos(self.rotor_w * t + g.phase);
                let psi_ddot = g.amplitude * self.rotor_w * c;
                match self.rotor_mean {
                    None => RotorNow::Rate { psi_dot: g.mean + g.amplitude * s, psi_ddot },
                    Some(m) => RotorNow::Rate { psi_dot: m.at(t) + g.amplitude * s, psi_ddot: psi_ddot + m.slope },
                }
            }
        }
    }

    /// The velocities (omega, u, r', psi') at `y` from its momenta, with the
    /// locked inertia and the solve's matrix, which the rates reuse.
    #[inline(always)]
    pub(super) fn kinematics<const TRACK: bool, const ROTOR: bool>(
        &self,
        t: f64,
        y: &Vector,
        drive: &Drive,
    ) -> Kinematics {
        let i = self.inertia.locked_on::<TRACK>(y[slot::R]);
        let has_rotor = ROTOR && self.has_rotor;
        let rotor = if has_rotor { self.rotor_now(t) } else { RotorNow::Free };
        let psi = match rotor {
            RotorNow::Rate { psi_dot, .. } => psi_dot,
            RotorNow::Free | RotorNow::Torque(_) => y[slot::P_PSI],
        };
        let z = if self.moves_mass(drive) { y[slot::Z] } else { 0.0 };
        let k = self.reduced::<TRACK, ROTOR>(&i, &rotor, drive);
        let (omega, u, r_dot) =
            self.solve_rows::<TRACK, ROTOR>(&i, &k, &rotor, drive, y[slot::P1], y[slot::P2], z, psi);
        let psi_dot = match rotor {
            _ if !has_rotor => 0.0,
            RotorNow::Rate { psi_dot, .. } => psi_dot,
            RotorNow::Free | RotorNow::Torque(_) => y[slot::P_PSI] * self.inv_jr - omega,
        };
        Kinematics { i, k, omega, u, r_dot, psi_dot, rotor }
    }

    /// Whether the mass moves under `drive` (slot Z holds p_r or r'), not held.
    #[inline(always)]
    pub(super) fn moves_mass(&self, drive: &Drive) -> bool {
        match drive {
            Drive::Spring => self.params.m > 0.0,
            Drive::Held => false,
            Drive::Actuated { .. } => true,
        }
    }

    /// MODEL.md's 4x4 system `K (omega, u, r', psi') = (b1, b2, b_r, b_psi)` for
    /// (omega, u, r'), with the rotor's row taken out (a free rotor's `b_psi`
    /// moves to the right of row 1; a driven rate `psi` adds J_r to I11 and
    /// J_r psi to the right) and, for a free mass, the mass's row (`z` is then
    /// `b_r`; otherwise it is r' itself). The velocities solve it with the
    /// momenta, their rates with the momenta's rates (K's own rate moved right):
    /// both with the same [`Reduced`] matrix.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn solve_rows<const TRACK: bool, const ROTOR: bool>(
        &self,
        i: &Locked,
        k: &Reduced,
        rotor: &RotorNow,
        drive: &Drive,
        b1: f64,
        b2: f64,
        z: f64,
        psi: f64,
    ) -> (f64, f64, f64) {
        let m = self.params.m;
        if !TRACK && !ROTOR {
            // The ideal fluid on the blade line, g = (0, 1, 0): Cramer's rule as
            // it always was, so the additions change no ideal-fluid run's bits.
            return match drive {
                Drive::Spring if m > 0.0 => {
                    let DVec2 { x: omega, y: u } = solve2(i.I11, i.I12, i.I22 - m, DVec2::new(b1, b2 - z));
                    (omega, u, z / m - u)
                }
                _ => {
                    let DVec2 { x: omega, y: u } = solve2(i.I11, i.I12, i.I22, DVec2::new(b1, b2 - m * z));
                    (omega, u, z)
                }
            };
        }
        let [g1, g2, _] = self.g_of::<TRACK>();
        let jr = self.params.rotor.J;
        let b1 = match rotor {
            _ if !(ROTOR && self.has_rotor) => b1,
            RotorNow::Rate { .. } => b1 - jr * psi,
            RotorNow::Free | RotorNow::Torque(_) => b1 - psi,
        };
        let free_mass = matches!(drive, Drive::Spring) && m > 0.0;
        // A free mass: rows 1-2 with r' eliminated by b_r = m (g . xi + r'). On
        // the blade line g is written out: x * 0.0 is not 0 to the compiler.
        let (q1, q2) = match (free_mass, TRACK) {
            (true, true) => (b1 - g1 * z, b2 - g2 * z),
            (true, false) => (b1, b2 - z),
            (false, true) => (b1 - m * g1 * z, b2 - m * g2 * z),
            (false, false) => (b1, b2 - m * z),
        };
        let omega = (k.a22 * q1 - k.a12 * q2) * k.inv_det;
        let u = (k.a11 * q2 - k.a12 * q1) * k.inv_det;
        let r = match (free_mass, TRACK) {
            (true, true) => z * self.inv_m - g1 * omega - g2 * u,
            (true, false) => z * self.inv_m - u,
            (false, _) => z,
        };
        (omega, u, r)
    }

    /// The reduced 2x2 matrix of [`Model::solve_rows`] with a track or a rotor, with
    /// its determinant's reciprocal: formed once per evaluation and used for the
    /// velocities and their rates.
    #[inline(always)]
    pub(super) fn reduced<const TRACK: bool, const ROTOR: bool>(
        &self,
        i: &Locked,
        rotor: &RotorNow,
        drive: &Drive,
    ) -> Reduced {
        if !TRACK && !ROTOR {
            return Reduced { a11: 0.0, a12: 0.0, a22: 0.0, inv_det: 0.0 };
        }
        let m = self.params.m;
        let [g1, g2, _] = self.g_of::<TRACK>();
        let a11 = match rotor {
            RotorNow::Rate { .. } if ROTOR && self.has_rotor => i.I11 + self.params.rotor.J,
            _ => i.I11,
        };
        let (a11, a12, a22) = match (matches!(drive, Drive::Spring) && m > 0.0, TRACK) {
            (true, true) => (a11 - m * g1 * g1, i.I12 - m * g1 * g2, i.I22 - m * g2 * g2),
            (true, false) => (a11, i.I12, i.I22 - m),
            (false, _) => (a11, i.I12, i.I22),
        };
        Reduced { a11, a12, a22, inv_det: 1.0 / (a11 * a22 - a12 * a12) }
    }

    /// `q . (cos beta, sin beta)`: with `-u sin beta`, what dT/dr is made of.
    #[inline(always)]
    pub(super) fn reach<const TRACK: bool>(&self, i: &Locked) -> f64 {
        let d = self.inertia.track_dir;
        if TRACK { i.q.x * d.x + i.q.y * d.y } else { i.q.x }
    }

    /// The rates of (omega, u, r') from the momenta's rates `d`: differentiating
    /// the momenta, K (omega, u, r', psi')' = p' - K' (omega, u, r', psi'), where
    /// only I11 (by 2 m q.dir r') and I12 (by -m sin beta r') change.
    #[inline(always)]
    pub(super) fn rates<const TRACK: bool, const ROTOR: bool>(
        &self,
        kin: &Kinematics,
        d: &Vector,
        drive: &Drive,
    ) -> Rates {
        let Kinematics { i, k, omega, u, r_dot, rotor, .. } = *kin;
        let m = self.params.m;
        let sb = self.sin_beta::<TRACK>();
        let mut q1 = d[slot::P1] - 2.0 * m * self.reach::<TRACK>(&i) * r_dot * omega;
        let mut q2 = d[slot::P2];
        if TRACK && sb != 0.0 {
            q1 += m * sb * r_dot * u;
            q2 += m * sb * r_dot * omega;
        }
        let psi = match rotor {
            RotorNow::Rate { psi_ddot, .. } => psi_ddot,
            RotorNow::Free | RotorNow::Torque(_) => d[slot::P_PSI],
        };
        let z = if self.moves_mass(drive) { d[slot::Z] } else { 0.0 };
        let (omega, u, r) = self.solve_rows::<TRACK, ROTOR>(&i, &k, &rotor, drive, q1, q2, z, psi);
        Rates { omega, u, r }
    }

    /// The actuator's force `F = p_r' - dT/dr + dU/dr` (MODEL.md).
    #[inline(always)]
    pub(super) fn mass_force<const TRACK: bool>(&self, kin: &Kinematics, r: f64, rates: &Rates) -> f64 {
        let m = self.params.m;
        let [g1, g2, _] = self.g_of::<TRACK>();
        let Kinematics { i, omega, u, .. } = *kin;
        let sb = self.sin_beta::<TRACK>();
        let mut dt_dr = m * self.reach::<TRACK>(&i) * omega * omega;
        if TRACK && sb != 0.0 {
            dt_dr -= m * omega * u * sb;
        }
        let along = if TRACK { g1 * rates.omega + g2 * rates.u } else { rates.u };
        m * (along + rates.r) - dt_dr + self.params.k * r
    }

    /// The motor's torque when it drives the rate: `tau = p_psi' + k_psi psi`.
    #[inline(always)]
    pub(super) fn rate_torque(&self, y: &Vector, rates: &Rates, psi_ddot: f64) -> f64 {
        let rc = self.params.rotor;
        rc.J * (rates.omega + psi_ddot) + rc.k * y[slot::PSI]
    }
}
