//! `sleigh`: run Chaplygin-sleigh scenarios and write their trajectories as CSV.

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use chaplygin_sleigh::sim::{Scenario, Tolerance, csv, presets, run};
use clap::{Args, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "sleigh",
    version,
    about = "Run the Chaplygin sleigh (internal mass, ideal fluid) and write its trajectory",
    long_about = "Run the Chaplygin sleigh with an internal mass in an ideal fluid, as in MODEL.md, and \
                  write its trajectory as CSV. A scenario is a JSON file with params, initial, mode, \
                  t_start, t_end and optional samples; presets reproduce the dissertation's figures.\n\n\
                  Exit status: 0 on success, 2 on bad input (the message names the field), 1 if the \
                  integration itself fails."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Integrate a scenario (a file or a preset) and write one CSV row per sample time.
    ///
    /// Columns: t,x,y,theta,r,r_dot,omega,u,p1,p2,energy, plus r_target,F,work in driven mode.
    Run(RunArgs),
    /// List the presets: one per figure of the dissertation, with its caption.
    Presets,
    /// Print a preset's scenario as JSON (a starting point for your own file).
    Show {
        /// The preset's name, e.g. fig-3.4.7 (see `sleigh presets`).
        #[arg(long)]
        preset: String,
    },
}

#[derive(Args)]
struct RunArgs {
    /// Scenario JSON file.
    #[arg(required_unless_present = "preset", conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Run a preset instead of a file, e.g. fig-3.4.14.
    #[arg(long)]
    preset: Option<String>,
    /// Write the CSV here instead of standard output.
    #[arg(short, long, value_name = "OUT.csv")]
    output: Option<PathBuf>,
    /// Relative error tolerance of the integrator (1e-14 to 1e-2).
    #[arg(long, default_value = "1e-10")]
    rtol: f64,
    /// Absolute error tolerance of the integrator (1e-16 to 1e-2).
    #[arg(long, default_value = "1e-12")]
    atol: f64,
}

/// A failure with its exit status: 2 for bad input, 1 otherwise.
struct Failure(u8, String);

fn bad(message: impl Into<String>) -> Failure {
    Failure(2, message.into())
}

fn unknown_preset(name: &str) -> Failure {
    bad(format!("--preset: no preset named {name:?}; `sleigh presets` lists them"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(code, message)) => {
            eprintln!("sleigh: {message}");
            ExitCode::from(code)
        }
    }
}

/// Writes to standard output; a closed pipe (`sleigh ... | head`) ends quietly.
fn to_stdout(f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), Failure> {
    let stdout = io::stdout();
    let mut w = BufWriter::new(stdout.lock());
    match f(&mut w).and_then(|()| w.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure(1, format!("cannot write to standard output: {e}"))),
    }
}

fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Presets => to_stdout(|w| {
            for p in presets::all() {
                writeln!(w, "{}\n    {}", p.name, p.description)?;
            }
            Ok(())
        }),
        Command::Show { preset } => {
            let p = presets::find(&preset).ok_or_else(|| unknown_preset(&preset))?;
            to_stdout(|w| writeln!(w, "{}", p.scenario.to_json_pretty()))
        }
        Command::Run(args) => run_command(args),
    }
}

fn run_command(args: RunArgs) -> Result<(), Failure> {
    let tol = Tolerance::new(args.rtol, args.atol);
    tol.validate().map_err(|e| bad(format!("--{e}")))?;
    let scenario = match (&args.scenario, &args.preset) {
        (_, Some(name)) => presets::find(name).ok_or_else(|| unknown_preset(name))?.scenario,
        (Some(path), None) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
            Scenario::from_json(&text).map_err(|e| bad(format!("{}: {e}", path.display())))?
        }
        (None, None) => return Err(bad("give a SCENARIO.json file or --preset NAME")),
    };
    let traj = run(&scenario, tol).map_err(|e| match e {
        chaplygin_sleigh::sim::RunError::Invalid(e) => bad(e.to_string()),
        e => Failure(1, e.to_string()),
    })?;
    match &args.output {
        None => to_stdout(|w| csv::write(w, &traj)),
        Some(path) => {
            let file =
                std::fs::File::create(path).map_err(|e| bad(format!("-o {}: cannot create: {e}", path.display())))?;
            let mut w = BufWriter::new(file);
            csv::write(&mut w, &traj)
                .and_then(|()| w.flush())
                .map_err(|e| Failure(1, format!("-o {}: cannot write: {e}", path.display())))
        }
    }
}
