//! `sleigh sweep`: a grid of scenarios run in parallel, one CSV row per cell,
//! the same bytes for any number of threads or shards.

use std::io::{self, Write};
use std::path::PathBuf;

use chaplygin_sleigh::sim::explore::sweep::{self, Observable, Sweep, Vary};
use chaplygin_sleigh::sim::scenario::presets;
use clap::Args;
use rayon::prelude::*;

use crate::{Failure, TolArgs, bad, load_scenario, write_output};

/// The base scenario, the grid and the observables, and how the work is split.
#[derive(Args)]
pub struct SweepArgs {
    /// Scenario JSON file to vary.
    #[arg(conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Vary a preset instead of a file [default: fig-3.4.15].
    #[arg(long)]
    preset: Option<String>,
    /// NAME=FROM:TO:N: N evenly spaced values from FROM to TO inclusive (N = 1:
    /// FROM). NAME is a path (params.alpha, initial.r, mode.driven.wn) or its bare
    /// key (alpha, eps, p1, r, r_dot, wn). Repeat for a grid.
    #[arg(long, value_name = "NAME=FROM:TO:N", required = true, allow_hyphen_values = true)]
    vary: Vec<String>,
    /// Comma-separated observables: x, y, theta, r, r_dot, omega, u, p1, p2, energy
    /// (at T, as `sleigh run`), R_limit (−I13/I23 at initial.r; ±inf: a line),
    /// distance (∫|u| dt), net (|P(T) − P(0)|), turning (θ(T) − θ(0)), mean_speed
    /// (distance / T), ftle (largest finite-time Lyapunov exponent of p1, p2, r and
    /// p_r or r', by renormalised neighbours, 1e-8 apart, every 1 s).
    #[arg(long, value_name = "LIST", default_value = sweep::DEFAULT_OBSERVE)]
    observe: String,
    /// End time T of every cell [default: the scenario's t_end].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    t_end: Option<f64>,
    #[command(flatten)]
    tol: TolArgs,
    /// Worker threads [default: every core].
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// K/N (1-based): write only the K-th of N equal parts of the rows, for a
    /// cluster's job array; the parts concatenated (one header) are the whole.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Write the CSV here instead of standard output.
    #[arg(short, long, value_name = "OUT.csv")]
    output: Option<PathBuf>,
}

pub fn sweep(args: SweepArgs) -> Result<(), Failure> {
    let base = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), presets::DEFAULT_PRESET)?;
    let vary = args
        .vary
        .iter()
        .map(|v| Vary::parse(v).map_err(|e| bad(format!("--vary {v}: {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let observe = Observable::parse_list(&args.observe).map_err(|e| bad(format!("--observe: {e}")))?;
    let tol = args.tol.tolerance()?;
    let sweep = Sweep { t_end: args.t_end.unwrap_or(base.t_end), base, vary, observe, tol };
    sweep.validate().map_err(|e| bad(format!("--{e}")))?;
    let n = sweep.len();
    if n > 1 << 32 {
        return Err(bad(format!("--vary: {n} cells is more than a sweep can hold (2^32)")));
    }
    let rows = match &args.shard {
        None => 0..n,
        Some(s) => {
            let (k, of) = sweep::parse_shard(s).map_err(|e| bad(format!("--shard: {e}")))?;
            sweep::shard_rows(k, of, n)
        }
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    match args.threads {
        Some(0) => return Err(bad("--threads: must be at least 1")),
        Some(t) => pool = pool.num_threads(t),
        None => {}
    }
    let pool = pool.build().map_err(|e| Failure(1, format!("--threads: {e}")))?;
    write_output(args.output.as_deref(), |w: &mut dyn Write| -> io::Result<()> {
        writeln!(w, "{}", sweep.header())?;
        // A chunk at a time, in order: rows appear as they are done, and each
        // row depends on its cell alone, so the bytes do not depend on the threads.
        let chunk = 64 * pool.current_num_threads();
        let mut start = rows.start;
        while start < rows.end {
            let end = (start + chunk).min(rows.end);
            let done: Vec<String> = pool.install(|| (start..end).into_par_iter().map(|i| sweep.row(i)).collect());
            for row in done {
                writeln!(w, "{row}")?;
            }
            start = end;
        }
        Ok(())
    })
}
