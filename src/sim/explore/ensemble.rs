//! Ensembles: N sleighs started from a cloud around the scenario, a spread in one
//! of its numbers (evenly spaced over ±width) or a disc in (p1, p2) (a Fibonacci
//! lattice), deterministic so the same link gives the same ensemble. Each member
//! is a scenario of its own, so a member equals `sleigh run` of its scenario.

use crate::sim::FieldError;
use crate::sim::explore::sweep::Target;
use crate::sim::math;
use crate::sim::model::params::{ALPHA, EPS, MASS, OFFSET_A, OFFSET_B};
use crate::sim::scenario::{P1, P2, R_DOT0, R0, Scenario, THETA0};

/// The numbers an ensemble's panel offers to spread along: the state at t = 0,
/// then the blade's place and angle, the internal mass and the fluid.
pub const SPREADS: [Target; 10] = [
    Target::Initial(P1),
    Target::Initial(P2),
    Target::Initial(R0),
    Target::Initial(R_DOT0),
    Target::Initial(THETA0),
    Target::Param(ALPHA),
    Target::Param(OFFSET_A),
    Target::Param(OFFSET_B),
    Target::Param(MASS),
    Target::Param(EPS),
];

/// Most members an ensemble may have.
pub const MAX_MEMBERS: usize = 10_000;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spread {
    /// One number, evenly spaced over [v − width, v + width].
    Along(Target, f64),
    /// (p1, p2) on a disc of this radius around the scenario's.
    Disc(f64),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnsembleSpec {
    pub n: usize,
    pub spread: Spread,
}

impl Default for EnsembleSpec {
    fn default() -> Self {
        let p1 = Spread::Along(Target::Initial(P1), 0.1);
        Self { n: 100, spread: p1 }
    }
}

impl EnsembleSpec {
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(1..=MAX_MEMBERS).contains(&self.n) {
            return Err(FieldError::new("ensemble", format!("must be in [1, {MAX_MEMBERS}], got {}", self.n)));
        }
        let w = match self.spread {
            Spread::Along(_, w) | Spread::Disc(w) => w,
        };
        if !(w.is_finite() && (0.0..=1e3).contains(&w)) {
            return Err(FieldError::new("spread", format!("the width must be in [0, 1e3], got {w}")));
        }
        Ok(())
    }

    /// As a link's `spread=` value: `p1:0.1`, `disc:0.1`.
    pub fn spread_to_link(&self, num: impl Fn(f64) -> String) -> String {
        match self.spread {
            Spread::Along(t, w) => format!("{}:{}", t.key(), num(w)),
            Spread::Disc(r) => format!("disc:{}", num(r)),
        }
    }

    /// A link's `spread=` value; errors name the key `spread`.
    pub fn spread_from_link(v: &str) -> Result<Spread, FieldError> {
        let bad = || FieldError::new("spread", format!("must be NAME:WIDTH (e.g. p1:0.1) or disc:RADIUS, got {v:?}"));
        let (name, w) = v.split_once(':').ok_or_else(bad)?;
        let w: f64 = w.parse().map_err(|_| bad())?;
        match name {
            "disc" => Ok(Spread::Disc(w)),
            _ => Target::parse(name).map(|t| Spread::Along(t, w)).ok_or_else(bad),
        }
    }

    /// Member `k`'s scenario and the value it is coloured by (the spread number,
    /// or the angle on the disc).
    pub fn member(&self, base: &Scenario, k: usize) -> (Scenario, f64) {
        let mut s = base.clone();
        let n = self.n.max(1);
        match self.spread {
            Spread::Along(t, w) => {
                let f = if n == 1 { 0.0 } else { 2.0 * k as f64 / (n - 1) as f64 - 1.0 };
                let v = t.get(base) + w * f;
                t.set(&mut s, v);
                (s, v)
            }
            Spread::Disc(radius) => {
                // The Fibonacci lattice: even area per point, no randomness.
                let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
                let rho = radius * ((k as f64 + 0.5) / n as f64).sqrt();
                let a = golden * k as f64;
                s.initial.p1 += rho * math::cos(a);
                s.initial.p2 += rho * math::sin(a);
                (s, a.rem_euclid(std::f64::consts::TAU))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    #[test]
    fn members_are_deterministic_and_spread_as_asked() {
        let base = presets::find("fig-3.4.15").unwrap().scenario;
        let spec = EnsembleSpec { n: 5, spread: EnsembleSpec::spread_from_link("p1:0.2").unwrap() };
        let p1: Vec<f64> = (0..5).map(|k| spec.member(&base, k).0.initial.p1).collect();
        assert!((p1[0] - 0.8).abs() < 1e-15 && (p1[4] - 1.2).abs() < 1e-15 && (p1[2] - 1.0).abs() < 1e-15);
        let disc = EnsembleSpec { n: 200, spread: Spread::Disc(0.1) };
        for k in 0..200 {
            let (s, _) = disc.member(&base, k);
            let d = (s.initial.p1 - base.initial.p1).hypot(s.initial.p2 - base.initial.p2);
            assert!(d <= 0.1, "{d}");
        }
        assert_eq!(disc.member(&base, 7), disc.member(&base, 7));
        assert_eq!(EnsembleSpec::spread_from_link("bogus:1").unwrap_err().field, "spread");
        assert_eq!(EnsembleSpec { n: 0, ..spec }.validate().unwrap_err().field, "ensemble");
    }
}
