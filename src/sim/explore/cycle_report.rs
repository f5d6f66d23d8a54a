//! `sleigh cycle`'s JSON: one [`Cycle`] as the CLI prints it and the Python
//! package returns it, in one place.

use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::sim::explore::cycle::{Cycle, Trivial};

/// The reduced state as a JSON object, in the cycle's order.
struct State<'a>(&'a [(&'static str, f64)]);

impl Serialize for State<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// What `sleigh cycle` prints, in its order.
#[derive(serde::Serialize)]
struct Output<'a> {
    period: f64,
    transient: f64,
    mean_u: f64,
    mean_omega: f64,
    radius: Option<f64>,
    omega_range: [f64; 2],
    u_range: [f64; 2],
    state: State<'a>,
    floquet: &'a [[f64; 2]],
    trivial: &'a [Trivial],
    stable: bool,
    residual: f64,
    iterations: usize,
}

impl Cycle {
    /// The cycle as `sleigh cycle` prints it (and `sleigh.cycle` returns it).
    pub fn to_json_pretty(&self) -> String {
        let out = Output {
            period: self.period,
            transient: self.t0,
            mean_u: self.mean_u,
            mean_omega: self.mean_omega,
            radius: self.radius,
            omega_range: self.omega_range,
            u_range: self.u_range,
            state: State(&self.state),
            floquet: &self.floquet,
            trivial: &self.trivial,
            stable: self.stable,
            residual: self.residual,
            iterations: self.iterations,
        };
        // Numbers, strings and booleans: serializing cannot fail.
        serde_json::to_string_pretty(&out).unwrap_or_default()
    }
}
