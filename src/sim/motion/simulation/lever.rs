//! What a steering plan moves: the actuator's target, or the mean of a gait
//! (the mass's, or the rotor's) whose swing goes on underneath, so a swimmer
//! keeps swimming while it is steered.

use super::{Direction, Simulation};
use crate::sim::model::actuator::TargetPath;
use crate::sim::model::additions::RotorDrive;
use crate::sim::model::dynamics::Drive;

/// The number a plan's levels set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lever {
    /// The actuator's target r (a mass driven by a schedule or a plan).
    Target,
    /// The mean of the mass's gait (`mode.driven.gait.mean`).
    MassMean,
    /// The mean of the rotor's gait (`rotor_drive.torque.mean` or
    /// `rotor_drive.rate.mean`), where the mass is not actuated.
    RotorMean,
}

impl Lever {
    /// The scenario path of the number it moves, for messages and the CLI's help.
    pub fn path(self, sim: &Simulation) -> &'static str {
        match self {
            Lever::Target => "mode.driven.schedule",
            Lever::MassMean => "mode.driven.gait.mean",
            Lever::RotorMean if matches!(sim.model.rotor_drive, RotorDrive::Torque(_)) => "rotor_drive.torque.mean",
            Lever::RotorMean => "rotor_drive.rate.mean",
        }
    }

    /// Whether the sleigh swims under it (a gait goes on while it moves).
    pub fn swims(self) -> bool {
        self != Lever::Target
    }
}

impl Simulation {
    /// What a steering plan would move, if anything: a mass with a gait its
    /// mean, an actuated mass its target, else a rotor driven by a gait its
    /// mean. None for a free mass beside a free rotor, and backward.
    pub fn lever(&self) -> Option<Lever> {
        if self.direction == Direction::Backward {
            return None;
        }
        match (&self.drive, &self.gait) {
            (Drive::Actuated { .. }, Some(_)) => Some(Lever::MassMean),
            (Drive::Actuated { .. }, None) => Some(Lever::Target),
            _ if self.model.rotor_drive.gait_on(&self.model.params.rotor).is_some() => Some(Lever::RotorMean),
            _ => None,
        }
    }

    /// The lever's level now: the target, or the gait's mean as played.
    pub fn command(&self) -> Option<f64> {
        let t = self.t_now;
        let planned = self.path.as_ref().map(|p| p.target_at(t));
        match self.lever()? {
            Lever::Target => self.r_target(),
            Lever::MassMean => planned.or(self.gait.as_ref().map(|g| g.mean)),
            Lever::RotorMean => planned.or(self.model.rotor_drive.gait().map(|g| g.mean)),
        }
    }

    /// Replaces the lever's levels ahead with `path` from now on (the steering
    /// controller's plan): the target, or the gait's mean under its swing.
    /// Ignored where there is no lever.
    pub fn set_command_path(&mut self, path: TargetPath) {
        match self.lever() {
            None => {}
            Some(Lever::Target) => self.set_target_path(path),
            Some(Lever::MassMean) => {
                if let (Drive::Actuated { r_target, .. }, Some(r)) =
                    (&mut self.drive, super::target_at(Some(path.target_at(self.t_now)), &self.gait, self.t_now))
                {
                    *r_target = r;
                }
                self.path = Some(path);
                self.restart_here();
            }
            Some(Lever::RotorMean) => {
                self.path = Some(path);
                self.restart_here();
            }
        }
    }

    /// Hands the rotor its mean's piece of the path, where the rotor's mean
    /// is the lever (the model reads it in the right-hand side).
    pub(super) fn lever_segment(&mut self) {
        self.model.rotor_mean = match self.lever() {
            Some(Lever::RotorMean) => self.segment,
            _ => None,
        };
    }
}
