//! What several test files share: strategies for a sleigh's parameters (so each
//! test file says only the ranges it needs), the world-frame check's pieces
//! (`world`) and running the command line (`cli`). Each file uses some of it.
#![allow(dead_code)]

pub mod cli;
pub mod world;

use chaplygin_sleigh::sim::Params;
use proptest::prelude::*;

/// A small deterministic generator for random states (xorshift64*).
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * x
    }

    /// An ellipse in the fluid: (M, A, B), (a, b, alpha), (m, k, eps), in that order.
    pub fn params(&mut self) -> Params {
        Params {
            M: self.uniform(0.5, 4.0),
            A: self.uniform(0.4, 2.5),
            B: self.uniform(0.4, 2.5),
            a: self.uniform(-1.0, 1.0),
            b: self.uniform(-1.0, 1.0),
            alpha: self.uniform(-3.0, 3.0),
            m: self.uniform(0.1, 2.0),
            k: self.uniform(0.0, 3.0),
            eps: self.uniform(0.0, 2.0),
            ..Params::default()
        }
    }
}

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
