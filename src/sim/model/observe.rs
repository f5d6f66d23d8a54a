//! What a state shows (MODEL.md's energy, the mass's force, the rotor's torque,
//! the constraint's residual): the right-hand side's kinematics and rates read
//! back, on the same compiled path as the run, so a CSV keeps its bytes.

use crate::sim::math;
use crate::sim::model::dynamics::{Drive, Model, Observables, RotorNow, Vector, slot};
use crate::sim::model::kinematics::Kinematics;
use crate::sim::model::paths::on_path;

impl Model {
    /// The force the mass needs to move as it does. On its spring this is 0 (the
    /// spring is part of the model); held, it is the force that keeps r fixed.
    pub fn force(&self, t: f64, y: &Vector, drive: &Drive) -> f64 {
        if matches!(drive, Drive::Spring) {
            return 0.0;
        }
        on_path!(self, force_of(t, y, drive))
    }

    fn force_of<const TRACK: bool, const ROTOR: bool, const LOSS: bool>(
        &self,
        t: f64,
        y: &Vector,
        drive: &Drive,
    ) -> f64 {
        let kin = self.kinematics::<TRACK, ROTOR>(t, y, drive);
        let d = self.rhs_of::<TRACK, ROTOR, LOSS>(t, y, drive);
        self.mass_force::<TRACK>(&kin, y[slot::R], &self.rates::<TRACK, ROTOR>(&kin, &d, drive))
    }

    /// What a sample shows at this state. The ideal fluid's copy keeps its
    /// arithmetic (Cramer's rule by division), so the additions leave its
    /// CSVs' bytes as they were.
    pub fn observe(&self, t: f64, y: &Vector, drive: &Drive) -> Observables {
        on_path!(self, observe_of(t, y, drive))
    }

    fn observe_of<const TRACK: bool, const ROTOR: bool, const LOSS: bool>(
        &self,
        t: f64,
        y: &Vector,
        drive: &Drive,
    ) -> Observables {
        let p = &self.params;
        let kin = self.kinematics::<TRACK, ROTOR>(t, y, drive);
        let Kinematics { i, omega, u, r_dot, psi_dot, rotor, .. } = kin;
        let [g1, g2, g3] = self.g;
        let r = y[slot::R];
        let kinetic = 0.5 * (i.I11 * omega * omega + 2.0 * i.I12 * omega * u + i.I22 * u * u)
            + p.m * r_dot * (g1 * omega + g2 * u)
            + 0.5 * p.m * r_dot * r_dot;
        let mut energy = kinetic + 0.5 * p.k * r * r;
        if self.has_rotor {
            let spin = omega + psi_dot;
            energy += 0.5 * p.rotor.J * spin * spin + 0.5 * p.rotor.k * y[slot::PSI] * y[slot::PSI];
        }
        let d = self.rhs_of::<TRACK, ROTOR, LOSS>(t, y, drive);
        let needs_rates = !matches!(drive, Drive::Spring) || matches!(rotor, RotorNow::Rate { .. });
        let rates = needs_rates.then(|| self.rates::<TRACK, ROTOR>(&kin, &d, drive));
        let force = match (drive, &rates) {
            (Drive::Held | Drive::Actuated { .. }, Some(rates)) => self.mass_force::<TRACK>(&kin, r, rates),
            _ => 0.0,
        };
        let tau = match (rotor, &rates) {
            (RotorNow::Torque(tau), _) => tau,
            (RotorNow::Rate { psi_ddot, .. }, Some(rates)) => self.rate_torque(y, rates, psi_ddot),
            _ => 0.0,
        };
        let (s, c) = math::sin_cos(y[slot::THETA]);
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
            p3: i.I13 * omega + i.I23 * u + p.m * g3 * r_dot,
            p_r: p.m * (g1 * omega + g2 * u + r_dot),
            energy,
            force,
            work: y[slot::WORK],
            dissipated: y[slot::DISSIPATED],
            psi: y[slot::PSI],
            psi_dot,
            tau,
            constraint: -d[slot::X] * s + d[slot::Y] * c,
        }
    }
}
