//! `sleigh show`: a preset's scenario as JSON, a file to edit and run.

use clap::Args;

use crate::{Failure, find_preset, to_stdout};

/// The preset to print (required: there is no default to show).
#[derive(Args)]
pub struct ShowArgs {
    /// The preset's name, e.g. fig-3.4.7 (see `sleigh presets`).
    #[arg(long)]
    preset: String,
}

pub fn show(args: ShowArgs) -> Result<(), Failure> {
    let scenario = find_preset(&args.preset)?;
    to_stdout(|w| writeln!(w, "{}", scenario.to_json_pretty()))
}
