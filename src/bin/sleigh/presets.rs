//! `sleigh presets`: the names `--preset` takes, each with its figure's caption.

use chaplygin_sleigh::sim::scenario::{explanations, presets};
use clap::Args;

use crate::{Failure, to_stdout};

/// Whether to add the app's longer text to each caption.
#[derive(Args)]
pub struct PresetsArgs {
    /// Also say what each figure shows and what to look for (the app's
    /// "About this figure" text).
    #[arg(long)]
    explain: bool,
}

pub fn presets(args: PresetsArgs) -> Result<(), Failure> {
    to_stdout(|w| {
        for p in presets::all() {
            writeln!(w, "{}\n    {}", p.name, p.description)?;
            if args.explain
                && let Some(text) = explanations::for_preset(&p.name)
            {
                writeln!(w, "    About: {text}")?;
            }
        }
        Ok(())
    })
}
