//! `sleigh cycle`: the periodic steady state of a periodically driven sleigh
//! (a mass gait, a rotor gait or both), as JSON.

use std::path::PathBuf;

use chaplygin_sleigh::sim::Tolerance;
use chaplygin_sleigh::sim::explore::cycle::{self, Cycle, CycleError};
use chaplygin_sleigh::sim::scenario::presets;
use clap::Args;
use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::{Failure, bad, load_scenario, write_output};

/// The scenario, the transient and the tolerance.
#[derive(Args)]
pub struct CycleArgs {
    /// Scenario JSON file (its mass or rotor driven by a gait).
    #[arg(conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Use a preset instead of a file [default: rotor-sleigh].
    #[arg(long)]
    preset: Option<String>,
    /// Time to let the transient die out before shooting [default: 20 gait periods];
    /// rounded up to whole periods, so the cycle's state is given at phase 0.
    #[arg(long, value_name = "T")]
    transient: Option<f64>,
    /// The integrator's relative tolerance: tighter than a run's, so the
    /// residual can reach 1e-10 above the integration's own error (CYCLE_TOL).
    #[arg(long, default_value = "1e-12")]
    rtol: f64,
    /// The integrator's absolute tolerance.
    #[arg(long, default_value = "1e-14")]
    atol: f64,
    /// Write the JSON here instead of standard output.
    #[arg(short, long, value_name = "OUT.json")]
    output: Option<PathBuf>,
}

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
    trivial: &'a [cycle::Trivial],
    stable: bool,
    residual: f64,
    iterations: usize,
}

pub fn cycle(args: CycleArgs) -> Result<(), Failure> {
    let scenario = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), presets::ROTOR_PRESET)?;
    let tol = Tolerance::new(args.rtol, args.atol);
    tol.validate().map_err(|e| bad(format!("--{e}")))?;
    let c: Cycle = cycle::find(&scenario, args.transient, tol).map_err(|e| match e {
        CycleError::Invalid(e) if e.field == "transient" => bad(format!("--{e}")),
        CycleError::Invalid(e) => bad(e.to_string()),
        e => Failure(1, e.to_string()),
    })?;
    let out = Output {
        period: c.period,
        transient: c.t0,
        mean_u: c.mean_u,
        mean_omega: c.mean_omega,
        radius: c.radius,
        omega_range: c.omega_range,
        u_range: c.u_range,
        state: State(&c.state),
        floquet: &c.floquet,
        trivial: &c.trivial,
        stable: c.stable,
        residual: c.residual,
        iterations: c.iterations,
    };
    let text = serde_json::to_string_pretty(&out).map_err(|e| Failure(1, e.to_string()))?;
    write_output(args.output.as_deref(), |w| writeln!(w, "{text}"))
}
