//! A live change the user makes to a running sleigh. The lab applies it to the
//! sleigh, its twin and an ensemble's members; a worker that holds members away
//! from the frame gets it as text (`sim::explore::shard`), so it is data.

use serde::{Deserialize, Serialize};

use crate::sim::model::additions::Gait;
use crate::sim::{Params, Simulation, Tolerance};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
// One edit per user action: the parameters' size (the additions beyond the
// ideal fluid) costs nothing worth a box.
#[allow(clippy::large_enum_variant)]
pub enum Edit {
    /// New parameters, velocities kept.
    Params(Params),
    /// The mass to r: held there while `hold` (free mode), else its target.
    PlaceMass {
        r: f64,
        hold: bool,
    },
    /// A held mass goes back to its spring.
    Release,
    Tolerance(Tolerance),
    /// The mass gets an actuator of this rate (free mode becomes driven).
    Actuate(f64),
    /// The mass's gait from now on (swimming by hand).
    Gait(Gait),
}

impl Simulation {
    /// Applies `e` now.
    pub fn edit(&mut self, e: Edit) {
        match e {
            Edit::Params(p) => self.set_params(p),
            Edit::PlaceMass { r, hold } => self.place_mass(r, hold),
            Edit::Release => self.release_mass(),
            Edit::Tolerance(t) => self.set_tolerance(t),
            Edit::Actuate(wn) => self.actuate(wn),
            Edit::Gait(g) => self.set_gait(g),
        }
    }
}
