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

use crate::sim::math;
use crate::sim::model::actuator::Segment;
use crate::sim::model::additions::{BladeDrag, RotorDrive};
use crate::sim::model::kinematics::Kinematics;
use crate::sim::model::params::{Inertia, Params};
use crate::sim::model::paths::{Path, on_path};
pub use crate::sim::model::state::{Motion, Observables};

/// Length of the state vector.
pub const N: usize = 11;
/// The slots the ideal-fluid sleigh uses (pose, r, p1, p2, z, work). When nothing
/// beyond it is switched on, the stepper's error norm counts only these, so the
/// additions leave every ideal-fluid run's steps as they were, to the bit.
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
    /// The drag in the velocities' terms.
    drag: BladeDrag,
    pub(super) has_rotor: bool,
    has_drag: bool,
    /// 1 / m and 1 / J_r (0 where they are 0), so the solve with a rotor or a
    /// track multiplies.
    pub(super) inv_m: f64,
    pub(super) inv_jr: f64,
    /// The rotor's gait's angular frequency `2 pi / period` (0 for a free rotor).
    pub(super) rotor_w: f64,
    /// The rotor gait's mean as a steering plan moves it (`None`: the gait's
    /// own): its value and slope now, the slope adding to a rate drive's psi''.
    pub rotor_mean: Option<Segment>,
    /// Which compiled copy of the right-hand side runs ([`Model::rhs`]).
    pub(super) path: Path,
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
            drag: BladeDrag::new(&params.drag, params.a, params.b, math::sin_cos(params.alpha)),
            has_rotor: params.rotor.J > 0.0,
            has_drag: !params.drag.is_zero(),
            inv_m: if params.m > 0.0 { 1.0 / params.m } else { 0.0 },
            rotor_w: match rotor_drive {
                RotorDrive::Free => 0.0,
                RotorDrive::Torque(g) | RotorDrive::Rate(g) => std::f64::consts::TAU / g.period,
            },
            inv_jr: if params.rotor.J > 0.0 { 1.0 / params.rotor.J } else { 0.0 },
            rotor_mean: None,
            path: Path::of(&params),
        }
    }

    /// Whether this is the ideal-fluid sleigh of the dissertation: no rotor, no
    /// drag, no damper (a track is only geometry).
    pub fn ideal(&self) -> bool {
        !self.has_rotor && !self.has_drag && self.params.c == 0.0
    }

    /// The right-hand side `y' = f(t, y)`; t enters only through the rotor's gait
    /// (the mass's target is in `drive`). It runs the copy of its `Path`: the
    /// ideal-fluid sleigh on the blade line keeps its arithmetic to the bit.
    #[inline]
    pub fn rhs(&self, t: f64, y: &Vector, drive: &Drive) -> Vector {
        on_path!(self, rhs_of(t, y, drive))
    }

    /// `TRACK`: any track (else the blade line); `ROTOR`: a rotor; `LOSS`: drag
    /// and the mass's damper. What is false is compiled out.
    #[inline(always)]
    pub(super) fn rhs_of<const TRACK: bool, const ROTOR: bool, const LOSS: bool>(
        &self,
        t: f64,
        y: &Vector,
        drive: &Drive,
    ) -> Vector {
        let p = &self.params;
        let kin = self.kinematics::<TRACK, ROTOR>(t, y, drive);
        let Kinematics { i, omega, u, r_dot, psi_dot, rotor, .. } = kin;
        let (m, r) = (p.m, y[slot::R]);
        let mut p3 = i.I13 * omega + i.I23 * u;
        if TRACK && self.g[2] != 0.0 {
            p3 += m * self.g[2] * r_dot;
        }
        let (s, c) = math::sin_cos(y[slot::THETA]);
        let mut d = [0.0; N];
        d[slot::X] = u * c;
        d[slot::Y] = u * s;
        d[slot::THETA] = omega;
        d[slot::R] = r_dot;
        d[slot::P1] = -p3 * u;
        d[slot::P2] = p3 * omega;
        let mut dissipated = 0.0;
        if LOSS && self.has_drag {
            let (f1, f2) = self.drag.rates(omega, u);
            d[slot::P1] += f1;
            d[slot::P2] += f2;
            dissipated -= omega * f1 + u * f2;
        }
        let sb = self.sin_beta::<TRACK>();
        match *drive {
            Drive::Spring if m > 0.0 => {
                let mut dz = m * self.reach::<TRACK>(&i) * omega * omega - p.k * r;
                if TRACK && sb != 0.0 {
                    dz -= m * omega * u * sb;
                }
                if LOSS && p.c > 0.0 {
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
        if ROTOR && self.has_rotor {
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
            let rates = self.rates::<TRACK, ROTOR>(&kin, &d, drive);
            if actuated {
                power += self.mass_force::<TRACK>(&kin, r, &rates) * r_dot;
            }
            if let RotorNow::Rate { psi_ddot, .. } = rotor {
                power += self.rate_torque(y, &rates, psi_ddot) * psi_dot;
            }
        }
        d[slot::WORK] = power;
        d[slot::DISSIPATED] = dissipated;
        d
    }
}
