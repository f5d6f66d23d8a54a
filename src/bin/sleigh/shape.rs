//! `sleigh shape`: the body's geometry and added masses as JSON, to check an
//! outline before running it.

use std::path::PathBuf;

use chaplygin_sleigh::sim::{model::body_report, scenario::presets};
use clap::Args;

use crate::{Failure, load_scenario, to_stdout};

/// The scenario whose body is reported (a file or a preset).
#[derive(Args)]
pub struct ShapeArgs {
    /// Scenario JSON file (default: the default preset).
    #[arg(conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// A preset instead of a file.
    #[arg(long)]
    preset: Option<String>,
}

pub fn shape(args: ShapeArgs) -> Result<(), Failure> {
    let s = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), presets::DEFAULT_PRESET)?;
    let report = body_report::report(&s.params);
    let text = serde_json::to_string_pretty(&report).map_err(|e| Failure(1, e.to_string()))?;
    to_stdout(|w| writeln!(w, "{text}"))
}
