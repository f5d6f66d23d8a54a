//! The constrained equations of motion in momentum form (MODEL.md), for the three
//! ways the internal mass can move (on its spring, held still, or actuated), with
//! what lies beyond the ideal fluid: the mass on any straight track, a rotor
//! (free, torque- or rate-driven) and drag.
//!
//! The state is one fixed-size vector for every case so the stepper never
//! allocates. Its slot [`slot::Z`] means `p_r` on the spring and `r'` otherwise
//! (where `r` is prescribed the momentum `p_r` is not a free variable), and
//! [`slot::P_PSI`] holds the rotor's momentum unless its rate is prescribed. The
//! work and the dissipated energy are integrated alongside, so the energy balance
//! `E - E0 = work - dissipated` can be checked at every sample.

use glam::DVec2;

use crate::sim::model::actuator::Segment;
use crate::sim::model::additions::RotorDrive;
use crate::sim::model::params::{Inertia, Locked, Params, solve2};
pub use crate::sim::model::state::{Motion, Observables};

/// Length of the state vector.
pub const N: usize = 11;
/// The slots the ideal-fluid sleigh uses (pose, r, p1, p2, z, work). When nothing
/// beyond it is switched on, the stepper's error norm counts only these, so every
/// earlier run takes the same steps, to the bit.
pub const N_IDEAL: usize = 8;
pub type Vector = [f64; N];

/// Slots of the state vector.
pub mod slot {
    pub const X: usize = 0;
    pub const Y: usize = 1;
    pub const THETA: usize = 2;
    pub const R: usize = 3;
    /// MODEL.md's p1, the rotor's `J_r (omega + psi')` included.
    pub const P1: usize = 4;
    pub const P2: usize = 5;
    /// `p_r` in [`crate::sim::Drive::Spring`], `r'` in the other drives.
    pub const Z: usize = 6;
    /// Work done by the actuator and the rotor's motor, `∫ (F r' + tau psi') dt`.
    pub const WORK: usize = 7;
    /// The rotor's angle to the body, unwrapped.
    pub const PSI: usize = 8;
    /// The rotor's momentum `p_psi = J_r (omega + psi')` (0 when its rate is driven).
    pub const P_PSI: usize = 9;
    /// Energy taken by drag and the dampers, `∫ (-w . f + c r'^2 + c_psi psi'^2) dt`.
    pub const DISSIPATED: usize = 10;
}

/// How the internal mass moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// Free on its spring (the oscillator): `p_r' = dT/dr - k r - c r'`.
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

/// What the rotor's motor does at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum RotorNow {
    /// No rotor, or a free one.
    Free,
    Torque(f64),
    Rate {
        psi_dot: f64,
        psi_ddot: f64,
    },
}

/// Parameters with their precomputed inertia: what the right-hand side needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub params: Params,
    pub inertia: Inertia,
    /// How the rotor turns (free unless the scenario drives it).
    pub rotor_drive: RotorDrive,
    /// MODEL.md's g for the track.
    pub(super) g: [f64; 3],
    /// sin and cos of alpha, for the drag's twist at the centroid.
    blade: (f64, f64),
    pub(super) has_rotor: bool,
    has_drag: bool,
    /// 1 / m and 1 / J_r (0 where they are 0), so the general path multiplies.
    inv_m: f64,
    inv_jr: f64,
    /// The rotor's gait's angular frequency `2 pi / period` (0 for a free rotor).
    rotor_w: f64,
    /// The rotor gait's mean as a steering plan moves it (`None`: the gait's
    /// own): its value and slope now, the slope adding to a rate drive's psi''.
    pub rotor_mean: Option<Segment>,
    /// The ideal fluid on the blade line: the right-hand side is compiled for
    /// it apart ([`Model::rhs`]), its added terms known to be zero.
    pub(super) plain: bool,
}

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

/// The reduced matrix `[[a11, a12], [a12, a22]]` and `1 / det` (general path only).
#[derive(Clone, Copy, Debug)]
struct Reduced {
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
    pub fn new(params: Params) -> Self {
        Self::with_rotor(params, RotorDrive::Free)
    }

    /// The model with its rotor driven as `rotor_drive` says.
    pub fn with_rotor(params: Params, rotor_drive: RotorDrive) -> Self {
        let inertia = Inertia::new(&params);
        Self {
            params,
            inertia,
            rotor_drive,
            g: inertia.track_g(),
            blade: params.alpha.sin_cos(),
            has_rotor: params.rotor.J > 0.0,
            has_drag: !params.drag.is_zero(),
            inv_m: if params.m > 0.0 { 1.0 / params.m } else { 0.0 },
            rotor_w: match rotor_drive {
                RotorDrive::Free => 0.0,
                RotorDrive::Torque(g) | RotorDrive::Rate(g) => std::f64::consts::TAU / g.period,
            },
            inv_jr: if params.rotor.J > 0.0 { 1.0 / params.rotor.J } else { 0.0 },
            rotor_mean: None,
            plain: params.rotor.J == 0.0 && params.drag.is_zero() && params.c == 0.0 && params.track.is_zero(),
        }
    }

    /// MODEL.md's g, the blade line's `(0, 1, 0)` where `FULL` is false.
    #[inline(always)]
    fn g_of<const FULL: bool>(&self) -> [f64; 3] {
        if FULL { self.g } else { [0.0, 1.0, 0.0] }
    }

    #[inline(always)]
    fn sin_beta<const FULL: bool>(&self) -> f64 {
        if FULL { self.inertia.track_dir.y } else { 0.0 }
    }

    /// Whether this is the ideal-fluid sleigh of the dissertation: no rotor, no
    /// drag, no damper (a track is only geometry).
    pub fn ideal(&self) -> bool {
        !self.has_rotor && !self.has_drag && self.params.c == 0.0
    }

    #[inline(always)]
    pub(super) fn rotor_now(&self, t: f64) -> RotorNow {
        match self.rotor_drive {
            _ if !self.has_rotor => RotorNow::Free,
            RotorDrive::Free => RotorNow::Free,
            // 2 pi / period is precomputed: one multiplication, not a division,
            // and the rate's sine and cosine come from one sin_cos.
            RotorDrive::Torque(g) => {
                let mean = self.rotor_mean.map_or(g.mean, |m| m.at(t));
                RotorNow::Torque(mean + g.amplitude * (self.rotor_w * t + g.phase).sin())
            }
            RotorDrive::Rate(g) => {
                let (s, c) = (self.rotor_w * t + g.phase).sin_cos();
                let psi_ddot = g.amplitude * self.rotor_w * c;
                match self.rotor_mean {
                    None => RotorNow::Rate { psi_dot: g.mean + g.amplitude * s, psi_ddot },
                    Some(m) => RotorNow::Rate { psi_dot: m.at(t) + g.amplitude * s, psi_ddot: psi_ddot + m.slope },
                }
            }
        }
    }

    #[inline(always)]
    pub(super) fn kinematics<const FULL: bool>(&self, t: f64, y: &Vector, drive: &Drive) -> Kinematics {
        let i = self.inertia.locked_on::<FULL>(y[slot::R]);
        let has_rotor = FULL && self.has_rotor;
        let rotor = if has_rotor { self.rotor_now(t) } else { RotorNow::Free };
        let psi = match rotor {
            RotorNow::Rate { psi_dot, .. } => psi_dot,
            RotorNow::Free | RotorNow::Torque(_) => y[slot::P_PSI],
        };
        let z = if self.moves_mass(drive) { y[slot::Z] } else { 0.0 };
        let k = self.reduced::<FULL>(&i, &rotor, drive);
        let (omega, u, r_dot) = self.solve_rows::<FULL>(&i, &k, &rotor, drive, y[slot::P1], y[slot::P2], z, psi);
        let psi_dot = match rotor {
            _ if !has_rotor => 0.0,
            RotorNow::Rate { psi_dot, .. } => psi_dot,
            RotorNow::Free | RotorNow::Torque(_) => y[slot::P_PSI] * self.inv_jr - omega,
        };
        Kinematics { i, k, omega, u, r_dot, psi_dot, rotor }
    }

    /// Whether the mass moves under `drive` (slot Z holds p_r or r'), not held.
    #[inline(always)]
    fn moves_mass(&self, drive: &Drive) -> bool {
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
    fn solve_rows<const FULL: bool>(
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
        if !FULL {
            // The ideal fluid on the blade line, g = (0, 1, 0): Cramer's rule as
            // it always was, so every earlier run keeps its bits.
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
        let [g1, g2, _] = self.g;
        let jr = self.params.rotor.J;
        let b1 = match rotor {
            _ if !self.has_rotor => b1,
            RotorNow::Rate { .. } => b1 - jr * psi,
            RotorNow::Free | RotorNow::Torque(_) => b1 - psi,
        };
        let free_mass = matches!(drive, Drive::Spring) && m > 0.0;
        // A free mass: rows 1-2 with r' eliminated by b_r = m (g . xi + r').
        let (q1, q2) = if free_mass { (b1 - g1 * z, b2 - g2 * z) } else { (b1 - m * g1 * z, b2 - m * g2 * z) };
        let omega = (k.a22 * q1 - k.a12 * q2) * k.inv_det;
        let u = (k.a11 * q2 - k.a12 * q1) * k.inv_det;
        let r = if free_mass { z * self.inv_m - g1 * omega - g2 * u } else { z };
        (omega, u, r)
    }

    /// The reduced 2x2 matrix of [`Model::solve_rows`] on the general path, with
    /// its determinant's reciprocal: formed once per evaluation and used for the
    /// velocities and their rates.
    #[inline(always)]
    fn reduced<const FULL: bool>(&self, i: &Locked, rotor: &RotorNow, drive: &Drive) -> Reduced {
        if !FULL {
            return Reduced { a11: 0.0, a12: 0.0, a22: 0.0, inv_det: 0.0 };
        }
        let m = self.params.m;
        let [g1, g2, _] = self.g;
        let a11 = match rotor {
            RotorNow::Rate { .. } if self.has_rotor => i.I11 + self.params.rotor.J,
            _ => i.I11,
        };
        let (a11, a12, a22) = if matches!(drive, Drive::Spring) && m > 0.0 {
            (a11 - m * g1 * g1, i.I12 - m * g1 * g2, i.I22 - m * g2 * g2)
        } else {
            (a11, i.I12, i.I22)
        };
        Reduced { a11, a12, a22, inv_det: 1.0 / (a11 * a22 - a12 * a12) }
    }

    /// `q . (cos beta, sin beta)`: with `-u sin beta`, what dT/dr is made of.
    #[inline(always)]
    fn reach<const FULL: bool>(&self, i: &Locked) -> f64 {
        let d = self.inertia.track_dir;
        if FULL { i.q.x * d.x + i.q.y * d.y } else { i.q.x }
    }

    /// The right-hand side `y' = f(t, y)`; t enters only through the rotor's gait
    /// (the mass's target is in `drive`). The ideal-fluid sleigh on the blade
    /// line runs a copy compiled with the additions known to be zero: the same
    /// arithmetic, to the bit, without their branches (which cost the steering
    /// planner two thirds more time per plan when they were taken at run time).
    #[inline]
    pub fn rhs(&self, t: f64, y: &Vector, drive: &Drive) -> Vector {
        if self.plain { self.rhs_of::<false>(t, y, drive) } else { self.rhs_of::<true>(t, y, drive) }
    }

    #[inline(always)]
    pub(super) fn rhs_of<const FULL: bool>(&self, t: f64, y: &Vector, drive: &Drive) -> Vector {
        let p = &self.params;
        let kin = self.kinematics::<FULL>(t, y, drive);
        let Kinematics { i, omega, u, r_dot, psi_dot, rotor, .. } = kin;
        let (m, r) = (p.m, y[slot::R]);
        let mut p3 = i.I13 * omega + i.I23 * u;
        if FULL && self.g[2] != 0.0 {
            p3 += m * self.g[2] * r_dot;
        }
        let (s, c) = y[slot::THETA].sin_cos();
        let mut d = [0.0; N];
        d[slot::X] = u * c;
        d[slot::Y] = u * s;
        d[slot::THETA] = omega;
        d[slot::R] = r_dot;
        d[slot::P1] = -p3 * u;
        d[slot::P2] = p3 * omega;
        let mut dissipated = 0.0;
        if FULL && self.has_drag {
            // The twist at the centroid w = J xi and its generalized force J^T f.
            let (sa, ca) = self.blade;
            let w = [omega, -p.b * omega + ca * u, p.a * omega + sa * u];
            let f = p.drag.force(w);
            d[slot::P1] += f[0] - p.b * f[1] + p.a * f[2];
            d[slot::P2] += ca * f[1] + sa * f[2];
            dissipated -= w[0] * f[0] + w[1] * f[1] + w[2] * f[2];
        }
        let sb = self.sin_beta::<FULL>();
        match *drive {
            Drive::Spring if m > 0.0 => {
                let mut dz = m * self.reach::<FULL>(&i) * omega * omega - p.k * r;
                if FULL && sb != 0.0 {
                    dz -= m * omega * u * sb;
                }
                if FULL && p.c > 0.0 {
                    dz -= p.c * r_dot;
                    dissipated += p.c * r_dot * r_dot;
                }
                d[slot::Z] = dz;
            }
            Drive::Spring | Drive::Held => {}
            Drive::Actuated { wn, r_target } => {
                d[slot::Z] = wn * wn * (r_target - r) - 2.0 * wn * r_dot;
            }
        }
        let mut power = 0.0;
        if FULL && self.has_rotor {
            d[slot::PSI] = psi_dot;
            let rc = p.rotor;
            if let RotorNow::Free | RotorNow::Torque(_) = rotor {
                let tau = if let RotorNow::Torque(tau) = rotor { tau } else { 0.0 };
                d[slot::P_PSI] = tau - rc.k * y[slot::PSI] - rc.c * psi_dot;
                dissipated += rc.c * psi_dot * psi_dot;
                power += tau * psi_dot;
            }
        }
        let actuated = matches!(drive, Drive::Actuated { .. });
        if actuated || matches!(rotor, RotorNow::Rate { .. }) {
            let rates = self.rates::<FULL>(&kin, &d, drive);
            if actuated {
                power += self.mass_force::<FULL>(&kin, r, &rates) * r_dot;
            }
            if let RotorNow::Rate { psi_ddot, .. } = rotor {
                power += self.rate_torque(y, &rates, psi_ddot) * psi_dot;
            }
        }
        d[slot::WORK] = power;
        d[slot::DISSIPATED] = dissipated;
        d
    }

    /// The rates of (omega, u, r') from the momenta's rates `d`: differentiating
    /// the momenta, K (omega, u, r', psi')' = p' - K' (omega, u, r', psi'), where
    /// only I11 (by 2 m q.dir r') and I12 (by -m sin beta r') change.
    #[inline(always)]
    pub(super) fn rates<const FULL: bool>(&self, kin: &Kinematics, d: &Vector, drive: &Drive) -> Rates {
        let Kinematics { i, k, omega, u, r_dot, rotor, .. } = *kin;
        let m = self.params.m;
        let sb = self.sin_beta::<FULL>();
        let mut q1 = d[slot::P1] - 2.0 * m * self.reach::<FULL>(&i) * r_dot * omega;
        let mut q2 = d[slot::P2];
        if FULL && sb != 0.0 {
            q1 += m * sb * r_dot * u;
            q2 += m * sb * r_dot * omega;
        }
        let psi = match rotor {
            RotorNow::Rate { psi_ddot, .. } => psi_ddot,
            RotorNow::Free | RotorNow::Torque(_) => d[slot::P_PSI],
        };
        let z = if self.moves_mass(drive) { d[slot::Z] } else { 0.0 };
        let (omega, u, r) = self.solve_rows::<FULL>(&i, &k, &rotor, drive, q1, q2, z, psi);
        Rates { omega, u, r }
    }

    /// The actuator's force `F = p_r' - dT/dr + dU/dr` (MODEL.md).
    #[inline(always)]
    pub(super) fn mass_force<const FULL: bool>(&self, kin: &Kinematics, r: f64, rates: &Rates) -> f64 {
        let m = self.params.m;
        let [g1, g2, _] = self.g_of::<FULL>();
        let Kinematics { i, omega, u, .. } = *kin;
        let sb = self.sin_beta::<FULL>();
        let mut dt_dr = m * self.reach::<FULL>(&i) * omega * omega;
        if FULL && sb != 0.0 {
            dt_dr -= m * omega * u * sb;
        }
        let along = if FULL { g1 * rates.omega + g2 * rates.u } else { rates.u };
        m * (along + rates.r) - dt_dr + self.params.k * r
    }

    /// The motor's torque when it drives the rate: `tau = p_psi' + k_psi psi`.
    #[inline(always)]
    pub(super) fn rate_torque(&self, y: &Vector, rates: &Rates, psi_ddot: f64) -> f64 {
        let rc = self.params.rotor;
        rc.J * (rates.omega + psi_ddot) + rc.k * y[slot::PSI]
    }
}
