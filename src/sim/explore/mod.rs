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

/// A hash of numbers by their bits (FNV-1a over their little-endian bytes):
/// how the page's tests tell the workers' results from the frame's, bit for bit.
pub fn digest(values: impl Iterator<Item = f64>) -> u64 {
    values.fold(0xcbf2_9ce4_8422_2325u64, |h, v| {
        v.to_bits().to_le_bytes().iter().fold(h, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
    })
}
