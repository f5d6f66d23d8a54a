//! `sleigh run`: one scenario's trajectory as CSV, the numbers every other
//! subcommand's output is checked against.

use std::path::PathBuf;

use chaplygin_sleigh::sim::{self, motion::csv, scenario::presets};
use clap::Args;

use crate::{Failure, TolArgs, bad, load_scenario, run_failure, write_output};

/// A file or a preset (one of them is required: no default scenario here),
/// where to write, and the tolerance.
#[derive(Args)]
pub struct RunArgs {
    /// Scenario JSON file.
    #[arg(required_unless_present = "preset", conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Run a preset instead of a file, e.g. fig-3.4.14.
    #[arg(long)]
    preset: Option<String>,
    /// Write the CSV here instead of standard output.
    #[arg(short, long, value_name = "OUT.csv")]
    output: Option<PathBuf>,
    #[command(flatten)]
    tol: TolArgs,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let tol = args.tol.tolerance()?;
    // clap already requires one; this keeps the message if that ever changes.
    if args.scenario.is_none() && args.preset.is_none() {
        return Err(bad("give a SCENARIO.json file or --preset NAME"));
    }
    let scenario = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), presets::DEFAULT_PRESET)?;
    let traj = sim::run(&scenario, tol).map_err(run_failure)?;
    write_output(args.output.as_deref(), |w| csv::write(w, &traj))
}
