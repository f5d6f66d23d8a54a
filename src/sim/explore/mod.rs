//! Exploring the space of sleighs: sweeps over scenario numbers, parameter maps,
//! orbit diagrams, Poincaré sections, ensembles and a driven sleigh's limit cycles.

pub mod cells;
pub mod cycle;
pub mod cycle_report;
pub mod ensemble;
pub mod map;
pub mod observable;
pub mod orbit;
pub mod section;
pub mod shard;
pub mod sweep;
