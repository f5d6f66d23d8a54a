//! The integrator: Dormand–Prince 8(5,3) with dense output, and its tableau.

pub mod dop853;
mod tableau;
#[cfg(test)]
mod tests;
