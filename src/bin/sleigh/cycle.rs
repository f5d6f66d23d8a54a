//! `sleigh cycle`: the periodic steady state of a periodically driven sleigh
//! (a mass gait, a rotor gait or both), as JSON.

use std::path::PathBuf;

use chaplygin_sleigh::sim::Tolerance;
use chaplygin_sleigh::sim::explore::cycle::{self, Cycle, CycleError};
use chaplygin_sleigh::sim::scenario::presets;
use clap::Args;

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

pub fn cycle(args: CycleArgs) -> Result<(), Failure> {
    let scenario = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), presets::ROTOR_PRESET)?;
    let tol = Tolerance::new(args.rtol, args.atol);
    tol.validate().map_err(|e| bad(format!("--{e}")))?;
    let c: Cycle = cycle::find(&scenario, args.transient, tol).map_err(|e| match e {
        CycleError::Invalid(e) if e.field == "transient" => bad(format!("--{e}")),
        CycleError::Invalid(e) => bad(e.to_string()),
        e => Failure(1, e.to_string()),
    })?;
    let text = c.to_json_pretty();
    write_output(args.output.as_deref(), |w| writeln!(w, "{text}"))
}
