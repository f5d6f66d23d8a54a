//! `sleigh`: run Chaplygin-sleigh scenarios and write their trajectories as CSV.
//!
//! This file holds the parser, the dispatch and what several subcommands share
//! (loading a scenario, the tolerance flags, writing output, the exit status);
//! each subcommand's flags and code live together in its own file.

mod cycle;
mod params;
mod presets;
mod run;
mod section;
mod shape;
mod show;
mod steer;
mod sweep;

use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::process::ExitCode;

use chaplygin_sleigh::sim::{RunError, Scenario, Tolerance, scenario::presets as preset_list};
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

/// The subcommands, in the order `sleigh --help` lists them.
#[derive(Subcommand)]
enum Command {
    /// Integrate a scenario (a file or a preset) and write one CSV row per sample time.
    ///
    /// Columns: t,x,y,theta,r,r_dot,omega,u,p1,p2,energy, plus r_target,F,work in driven mode.
    Run(run::RunArgs),
    /// Steer the sleigh to goals by moving the internal mass only, and report.
    ///
    /// For each goal the sleigh starts again from the scenario's initial state (a
    /// free-mode scenario gets an actuator, wn = 5, holding r). A receding-horizon
    /// controller moves the actuator's target within [--r-min, --r-max] at no more
    /// than --rate per second until the contact point is within --capture of the
    /// goal; for a far goal on a rotated blade it may first swing the mass to pump
    /// energy in (--planner). A swimmer (a mass driven by a gait, or a rotor
    /// driven by a torque or rate gait) is steered by its gait's mean instead,
    /// the swing going on underneath: target= then reports the mean's range.
    /// With --route the goals are waypoints of one run,
    /// visited in order. One line per goal (its time, the actuator's net work
    /// ∫F r' dt and gross work ∫|F r'| dt since the start, and pumped_until=T
    /// strokes=K if it pumped, K the pump's windows played with searched strokes),
    /// then exactly:
    /// `steer: success=K/N median_time=T plan_ms=P`
    /// (T: median time to the goals, a missed goal counted as --t-max; P: median
    /// CPU milliseconds per re-plan).
    Steer(steer::SteerArgs),
    /// Sweep: vary numbers of a scenario over a grid and report each cell at T.
    ///
    /// Each cell is the scenario with the --vary values, run from t = 0 to T
    /// (--t-end, default the scenario's t_end). One CSV row per cell, in row-major
    /// order (the last --vary fastest): the varied values (columns named by path),
    /// the observables, then `error` (empty, or why that cell failed; the sweep goes
    /// on). By default the observables are the columns of `sleigh run`'s row at T,
    /// the same numbers. The output is the same for any --threads; --shard K/N writes
    /// only its part, and the N parts concatenated (one header) are the whole.
    Sweep(sweep::SweepArgs),
    /// Poincaré section: the states where the run crosses a surface NAME = VALUE.
    ///
    /// Forward from t = 0 until --count crossings or --t-end, whichever comes first;
    /// one CSV row per crossing in time order, in `sleigh run`'s columns. Each state
    /// is stepped onto at its crossing time (to the run's tolerance), with
    /// |NAME − VALUE| <= 1e-9.
    Section(section::SectionArgs),
    /// The periodic steady state of a sleigh driven by a gait, as JSON.
    ///
    /// The mass's gait (mode.driven.gait), the rotor's (rotor_drive) or both set the
    /// period (two gaits: their least common multiple within 1e-9). After the
    /// transient (default 20 periods, rounded up to whole periods), Newton shooting
    /// on the reduced state (p1, p2; r, r_dot when integrated; psi with a rotor
    /// spring; psi_dot for a free or torque-driven rotor) until the relative
    /// residual is below 1e-10. Prints the period, mean_u, mean_omega, radius
    /// (null for a line), the omega and u ranges, the state at phase 0, the Floquet
    /// multipliers (from the variational equations, largest first), the trivial
    /// ones and why, whether the cycle is stable, and the residual. Exit 2 without a
    /// periodic drive, 1 if Newton does not converge.
    Cycle(cycle::CycleArgs),
    /// The body's numbers as JSON: area, centroid, M, I_C and F.
    ///
    /// F is the fluid's Kirchhoff tensor (the added masses), 3×3, about the
    /// centroid, ordered (rotation, f1, f2), for the scenario's M and eps — not the
    /// actuator force F of `sleigh run`'s CSV. An ellipse's comes from the closed
    /// form, any other outline's from the panel method, a tensor body's as given.
    /// Also: rho_F = eps M / area, and whether the blade's contact point lies
    /// inside the outline (outside is allowed: a blade on a strut).
    Shape(shape::ShapeArgs),
    /// List the presets: one per figure of the dissertation and six swimmers beyond the ideal fluid, each with its caption.
    Presets(presets::PresetsArgs),
    /// List the scenario's numbers: each parameter and initial condition with its
    /// allowed range, the app's slider range, its unit and what it means (the
    /// table the app's sliders, links and checks are built from), as Markdown.
    Params,
    /// Print a preset's scenario as JSON (a starting point for your own file).
    Show(show::ShowArgs),
}

/// The integrator's tolerances, as `run`, `sweep` and `section` take them.
#[derive(Args)]
struct TolArgs {
    /// Relative error tolerance of the integrator (1e-14 to 1e-2).
    #[arg(long, default_value = "1e-10")]
    rtol: f64,
    /// Absolute error tolerance of the integrator (1e-16 to 1e-2).
    #[arg(long, default_value = "1e-12")]
    atol: f64,
}

impl TolArgs {
    /// The tolerance, or exit 2 naming the flag.
    fn tolerance(&self) -> Result<Tolerance, Failure> {
        let tol = Tolerance::new(self.rtol, self.atol);
        tol.validate().map_err(|e| bad(format!("--{e}")))?;
        Ok(tol)
    }
}

/// A failure with its exit status: 2 for bad input, 1 otherwise.
struct Failure(u8, String);

fn bad(message: impl Into<String>) -> Failure {
    Failure(2, message.into())
}

fn unknown_preset(name: &str) -> Failure {
    bad(format!("--preset: no preset named {name:?}; `sleigh presets` lists them"))
}

/// A run that failed: exit 2 if the scenario was invalid, 1 if the integration failed.
fn run_failure(e: RunError) -> Failure {
    match e {
        RunError::Invalid(e) => bad(e.to_string()),
        e => Failure(1, e.to_string()),
    }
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

fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Presets(args) => presets::presets(args),
        Command::Params => params::params(),
        Command::Show(args) => show::show(args),
        Command::Shape(args) => shape::shape(args),
        Command::Run(args) => run::run(args),
        Command::Steer(args) => steer::steer(args),
        Command::Sweep(args) => sweep::sweep(args),
        Command::Section(args) => section::section(args),
        Command::Cycle(args) => cycle::cycle(args),
    }
}

/// The scenario of `--preset`, else of the file, else of `default_preset`
/// (clap rejects a file and a preset together).
fn load_scenario(file: Option<&Path>, preset: Option<&str>, default_preset: &str) -> Result<Scenario, Failure> {
    match (file, preset) {
        (_, Some(name)) => find_preset(name),
        (Some(path), None) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
            Scenario::from_json(&text).map_err(|e| bad(format!("{}: {e}", path.display())))
        }
        (None, None) => find_preset(default_preset),
    }
}

/// A preset's scenario, or exit 2 pointing at `sleigh presets`.
fn find_preset(name: &str) -> Result<Scenario, Failure> {
    Ok(preset_list::find(name).ok_or_else(|| unknown_preset(name))?.scenario)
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

/// Writes to `-o FILE`, or standard output without one: a file that cannot be
/// created is bad input (exit 2), one that cannot be written is not (exit 1).
fn write_output(output: Option<&Path>, f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), Failure> {
    let Some(path) = output else { return to_stdout(f) };
    let file = std::fs::File::create(path).map_err(|e| bad(format!("-o {}: cannot create: {e}", path.display())))?;
    let mut w = BufWriter::new(file);
    f(&mut w).and_then(|()| w.flush()).map_err(|e| Failure(1, format!("-o {}: cannot write: {e}", path.display())))
}
