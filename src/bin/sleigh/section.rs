//! `sleigh section`: a Poincaré section, the crossings of one surface as CSV
//! rows in `sleigh run`'s columns.

use std::path::PathBuf;

use chaplygin_sleigh::sim::explore::section::SectionOn;
use chaplygin_sleigh::sim::{RunError, motion::csv, scenario::presets};
use clap::Args;

use crate::{Failure, TolArgs, bad, load_scenario, run_failure, write_output};

/// The scenario, the surface and which crossings of it, when to stop, and
/// where to write.
#[derive(Args)]
pub struct SectionArgs {
    /// Scenario JSON file.
    #[arg(conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Use a preset instead of a file [default: fig-3.4.15].
    #[arg(long)]
    preset: Option<String>,
    /// The surface NAME=VALUE: any run column but t (x, y, theta as it is, not mod
    /// 2π, r, r_dot, omega, u, p1, p2, energy); or phase=PHI for a periodically
    /// driven sleigh, the stroboscopic section once a gait period at t = (k + PHI/2π) P.
    #[arg(long, value_name = "NAME=VALUE", default_value = "r=0", allow_hyphen_values = true)]
    surface: String,
    /// Which crossings: up (from below VALUE), down, or both.
    #[arg(long, value_name = "up|down|both", default_value = "up")]
    direction: String,
    /// Stop after this many crossings.
    #[arg(long, value_name = "N", default_value_t = 100)]
    count: usize,
    /// Stop at this time at the latest [default: the scenario's t_end].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    t_end: Option<f64>,
    #[command(flatten)]
    tol: TolArgs,
    /// Write the CSV here instead of standard output.
    #[arg(short, long, value_name = "OUT.csv")]
    output: Option<PathBuf>,
}

pub fn section(args: SectionArgs) -> Result<(), Failure> {
    let scenario = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), presets::DEFAULT_PRESET)?;
    let on = SectionOn::parse(&args.surface, &args.direction).map_err(|e| bad(format!("--{e}")))?;
    if args.count == 0 {
        return Err(bad("--count: must be at least 1"));
    }
    let tol = args.tol.tolerance()?;
    let t_end = args.t_end.unwrap_or(scenario.t_end);
    let traj = on.run(&scenario, args.count, t_end, tol).map_err(|e| match e {
        // The end time is this subcommand's flag, not a field of the file.
        RunError::Invalid(e) if e.field == "t-end" => bad(format!("--{e}")),
        e => run_failure(e),
    })?;
    write_output(args.output.as_deref(), |w| csv::write(w, &traj))
}
