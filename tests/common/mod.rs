//! What several test files share: strategies for a sleigh's parameters (so each
//! test file says only the ranges it needs), the world-frame check's pieces
//! (`world`) and running the command line (`cli`). Each file uses some of it.
#![allow(dead_code)]

pub mod cli;
pub mod world;

use chaplygin_sleigh::sim::Params;
use proptest::prelude::*;

/// Parameters from (M, A, B), (a, b, alpha) and (m, k, eps); the ellipse body.
pub fn params(
    plate: impl Strategy<Value = (f64, f64, f64)>,
    blade: impl Strategy<Value = (f64, f64, f64)>,
    mass_and_fluid: impl Strategy<Value = (f64, f64, f64)>,
) -> impl Strategy<Value = Params> {
    (plate, blade, mass_and_fluid).prop_map(|((big_m, a_axis, b_axis), (a, b, alpha), (m, k, eps))| Params {
        M: big_m,
        A: a_axis,
        B: b_axis,
        a,
        b,
        alpha,
        m,
        k,
        eps,
        ..Params::default()
    })
}
