//! Exploring the space of sleighs: sweeps over scenario numbers, parameter maps,
//! orbit diagrams, Poincaré sections and ensembles.

pub mod ensemble;
pub mod map;
pub mod observable;
pub mod orbit;
pub mod section;
pub mod sweep;
