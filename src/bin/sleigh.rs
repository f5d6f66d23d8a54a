//! `sleigh`: run Chaplygin-sleigh scenarios and write their trajectories as CSV.

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use chaplygin_sleigh::sim::{Scenario, Tolerance, motion::csv, run, scenario::presets};
use clap::{Args, Parser, Subcommand};
use glam::DVec2;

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
    /// Steer the sleigh to goals by moving the internal mass only, and report.
    ///
    /// For each goal the sleigh starts again from the scenario's initial state (a
    /// free-mode scenario gets an actuator, wn = 5, holding r). A receding-horizon
    /// controller moves the actuator's target within [--r-min, --r-max] at no more
    /// than --rate per second until the contact point is within --capture of the
    /// goal; for a far goal on a rotated blade it may first swing the mass to pump
    /// energy in (--planner). With --route the goals are waypoints of one run,
    /// visited in order. One line per goal (its time, the actuator's net work
    /// ∫F r' dt and gross work ∫|F r'| dt since the start, and pumped_until=T
    /// strokes=K if it pumped, K the pump's windows played with searched strokes),
    /// then exactly:
    /// `steer: success=K/N median_time=T plan_ms=P`
    /// (T: median time to the goals, a missed goal counted as --t-max; P: median
    /// CPU milliseconds per re-plan).
    Steer(SteerArgs),
    /// Sweep: vary numbers of a scenario over a grid and report each cell at T.
    ///
    /// Each cell is the scenario with the --vary values, run from t = 0 to T
    /// (--t-end, default the scenario's t_end). One CSV row per cell, in row-major
    /// order (the last --vary fastest): the varied values (columns named by path),
    /// the observables, then `error` (empty, or why that cell failed; the sweep goes
    /// on). By default the observables are the columns of `sleigh run`'s row at T,
    /// the same numbers. The output is the same for any --threads; --shard K/N writes
    /// only its part, and the N parts concatenated (one header) are the whole.
    Sweep(SweepArgs),
    /// Poincaré section: the states where the run crosses a surface NAME = VALUE.
    ///
    /// Forward from t = 0 until --count crossings or --t-end, whichever comes first;
    /// one CSV row per crossing in time order, in `sleigh run`'s columns. Each state
    /// is stepped onto at its crossing time (to the run's tolerance), with
    /// |NAME − VALUE| <= 1e-9.
    Section(SectionArgs),
    /// The body's numbers as JSON: area, centroid, M, I_C and F.
    ///
    /// F is the fluid's Kirchhoff tensor (the added masses), 3×3, about the
    /// centroid, ordered (rotation, f1, f2), for the scenario's M and eps — not the
    /// actuator force F of `sleigh run`'s CSV. An ellipse's comes from the closed
    /// form, any other outline's from the panel method, a tensor body's as given.
    /// Also: rho_F = eps M / area, and whether the blade's contact point lies
    /// inside the outline (outside is allowed: a blade on a strut).
    Shape {
        /// Scenario JSON file (default: the default preset).
        #[arg(conflicts_with = "preset")]
        scenario: Option<PathBuf>,
        /// A preset instead of a file.
        #[arg(long)]
        preset: Option<String>,
    },
    /// List the presets: one per figure of the dissertation, with its caption.
    Presets {
        /// Also say what each figure shows and what to look for (the app's
        /// "About this figure" text).
        #[arg(long)]
        explain: bool,
    },
    /// List the scenario's numbers: each parameter and initial condition with its
    /// allowed range, the app's slider range, its unit and what it means (the
    /// table the app's sliders, links and checks are built from), as Markdown.
    Params,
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
    #[command(flatten)]
    tol: TolArgs,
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

#[derive(Args)]
struct SteerArgs {
    /// Scenario JSON file (its params and initial state; its schedule is replaced).
    #[arg(conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Start from a preset instead of a file [default: fig-4.4.1].
    #[arg(long)]
    preset: Option<String>,
    /// Goals as a JSON file: [[x, y], ...].
    #[arg(long, value_name = "FILE", conflicts_with_all = ["random", "route"])]
    goals: Option<PathBuf>,
    /// A route as a JSON file: [[x, y], ...], waypoints visited in order in one
    /// run (--t-max for the whole route; each waypoint reached counts).
    #[arg(long, value_name = "FILE", conflicts_with = "random")]
    route: Option<PathBuf>,
    /// A budget on the actuator's gross work ∫|F r'| dt: once it is spent the
    /// mass is held where it is and the sleigh coasts.
    #[arg(long, value_name = "W", allow_hyphen_values = true)]
    max_work: Option<f64>,
    /// Instead, N random goals at distances 5 to 30 from the start [default: 8].
    #[arg(long, value_name = "N")]
    random: Option<usize>,
    /// Seed of the random goals.
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Capture radius: a goal is reached when the contact point is this close.
    #[arg(long, default_value_t = 0.5)]
    capture: f64,
    /// Give up on a goal after this many seconds of simulated time.
    #[arg(long, default_value_t = 600.0)]
    t_max: f64,
    /// Lowest target the controller may set for the mass position r.
    #[arg(long, default_value_t = -3.0, allow_hyphen_values = true)]
    r_min: f64,
    /// Highest target.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    r_max: f64,
    /// Fastest change of the target, per second.
    #[arg(long, default_value_t = 1.0)]
    rate: f64,
    /// Override the fluid density ratio (0: the sleigh in vacuum).
    #[arg(long)]
    eps: Option<f64>,
    /// `pump` (the default): first swing the mass to pump energy in, for as long
    /// as the held-mass closed form says it pays (perhaps not at all, and never
    /// for a goal its walk puts under 280 s away; after the first 20 s each
    /// next 20 s is searched for the strokes that pump most, and the pump ends
    /// once stopping is estimated to arrive as soon), then steer with a horizon
    /// 1.5 times as long, scaled to the speed (the same longer horizon, unscaled,
    /// for a goal within the widest held circle's diameter), on a rotated blade also trying
    /// the closed form's walk (tight and wide circles in turn) and two-switch
    /// plans (one level, then another; sooner once pumped); every re-plan
    /// ends with a Nelder-Mead search over the switch times and levels of a
    /// two-switch plan, started from the plan being played;
    /// `steer`: steer at once with fixed weights over held levels (the
    /// controller of earlier versions).
    #[arg(long, default_value = "pump", value_parser = ["pump", "steer"])]
    planner: String,
}

#[derive(Args)]
struct SweepArgs {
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
    #[arg(long, value_name = "LIST", default_value = chaplygin_sleigh::sim::explore::sweep::DEFAULT_OBSERVE)]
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

#[derive(Args)]
struct SectionArgs {
    /// Scenario JSON file.
    #[arg(conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Use a preset instead of a file [default: fig-3.4.15].
    #[arg(long)]
    preset: Option<String>,
    /// The surface NAME=VALUE: any run column but t (x, y, theta as it is, not mod
    /// 2π, r, r_dot, omega, u, p1, p2, energy).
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
        Command::Presets { explain } => to_stdout(|w| {
            for p in presets::all() {
                writeln!(w, "{}\n    {}", p.name, p.description)?;
                if explain && let Some(text) = chaplygin_sleigh::sim::scenario::explanations::for_preset(&p.name) {
                    writeln!(w, "    About: {text}")?;
                }
            }
            Ok(())
        }),
        Command::Params => to_stdout(|w| write!(w, "{}", chaplygin_sleigh::sim::scenario::fields_markdown())),
        Command::Show { preset } => {
            let p = presets::find(&preset).ok_or_else(|| unknown_preset(&preset))?;
            to_stdout(|w| writeln!(w, "{}", p.scenario.to_json_pretty()))
        }
        Command::Shape { scenario, preset } => {
            let s = load_scenario(&scenario, &preset, presets::DEFAULT_PRESET)?;
            let report = chaplygin_sleigh::sim::model::body_report::report(&s.params);
            let text = serde_json::to_string_pretty(&report).map_err(|e| Failure(1, e.to_string()))?;
            to_stdout(|w| writeln!(w, "{text}"))
        }
        Command::Run(args) => run_command(args),
        Command::Steer(args) => steer_command(args),
        Command::Sweep(args) => sweep_command(args),
        Command::Section(args) => section_command(args),
    }
}

fn load_scenario(file: &Option<PathBuf>, preset: &Option<String>, default_preset: &str) -> Result<Scenario, Failure> {
    match (file, preset) {
        (_, Some(name)) => Ok(presets::find(name).ok_or_else(|| unknown_preset(name))?.scenario),
        (Some(path), None) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
            Scenario::from_json(&text).map_err(|e| bad(format!("{}: {e}", path.display())))
        }
        (None, None) => Ok(presets::find(default_preset).ok_or_else(|| unknown_preset(default_preset))?.scenario),
    }
}

/// Goals or a route's waypoints (`flag` names which in the messages).
fn read_goals(path: &PathBuf, flag: &str) -> Result<Vec<DVec2>, Failure> {
    let text =
        std::fs::read_to_string(path).map_err(|e| bad(format!("{flag} {}: cannot read: {e}", path.display())))?;
    let goals: Vec<[f64; 2]> = serde_json::from_str(&text)
        .map_err(|e| bad(format!("{flag} {}: expected [[x, y], ...]: {e}", path.display())))?;
    if goals.is_empty() {
        return Err(bad(format!("{flag} {}: no goals", path.display())));
    }
    for (i, g) in goals.iter().enumerate() {
        if !g.iter().all(|v| v.is_finite() && v.abs() <= 1e6) {
            return Err(bad(format!("{flag} {}: goal [{i}] must be two numbers in [-1e6, 1e6]", path.display())));
        }
    }
    Ok(goals.into_iter().map(DVec2::from).collect())
}

fn steer_command(args: SteerArgs) -> Result<(), Failure> {
    use chaplygin_sleigh::sim::steer::{self, Config, Limits};
    let mut scenario = load_scenario(&args.scenario, &args.preset, "fig-4.4.1")?;
    if let Some(eps) = args.eps {
        scenario.params.eps = eps;
    }
    scenario.validate().map_err(|e| bad(e.to_string()))?;
    steer::check_steerable(&scenario.params).map_err(|e| bad(e.to_string()))?;
    if args.random == Some(0) {
        return Err(bad("--random: must be at least 1"));
    }
    if !(args.t_max.is_finite() && args.t_max > 0.0 && args.t_max <= 1e6) {
        return Err(bad("--t-max: must be a number in (0, 1e6]"));
    }
    let config = Config {
        limits: Limits { r_min: args.r_min, r_max: args.r_max, rate: args.rate },
        capture: args.capture,
        planner: steer::Planner::parse(&args.planner).map_err(|e| bad(format!("--planner: {}", e.message)))?,
        ..Config::default()
    };
    config.validate().map_err(|e| bad(format!("--{}: {}", e.field.replace('_', "-"), e.message)))?;
    let start = DVec2::new(scenario.initial.x, scenario.initial.y);
    if let Some(w) = args.max_work
        && !(w.is_finite() && w >= 0.0)
    {
        return Err(bad("--max-work: must be a number >= 0"));
    }
    let goals = match (&args.goals, &args.route) {
        (Some(path), _) => read_goals(path, "--goals")?,
        (None, Some(path)) => read_goals(path, "--route")?,
        (None, None) => steer::random_goals(args.random.unwrap_or(8), args.seed, start),
    };
    let tol = Tolerance::default();
    let failed = |e: chaplygin_sleigh::sim::FieldError| io::Error::other(e.to_string());
    let (mut outcomes, mut plan_ms) = (Vec::new(), Vec::new());
    let label = if args.route.is_some() { "waypoint" } else { "goal" };
    to_stdout(|w| {
        let report = |i: usize, o: &steer::Outcome, w: &mut dyn Write| -> io::Result<()> {
            let d = o.goal.distance(start);
            let verdict = match o.reached {
                Some(t) => format!("reached t={t:.2}"),
                None => format!("missed closest={:.3}", o.closest),
            };
            let budget = o.budget_spent.map(|t| format!(" budget_spent_at={t:.2}")).unwrap_or_default()
                + &o.pumped_until
                    .map(|t| format!(" pumped_until={t:.2} strokes={}", o.stroke_windows))
                    .unwrap_or_default();
            writeln!(
                w,
                "{label} {}: ({:.3}, {:.3}) distance={:.2} {verdict} replans={} target=[{:.3}, {:.3}] rate<={:.3} \
                 work_net={:.4} work_gross={:.4}{budget}",
                i + 1,
                o.goal.x,
                o.goal.y,
                d,
                o.plan_ms.len(),
                o.target_range.0,
                o.target_range.1,
                o.target_rate,
                o.work_net,
                o.work_gross,
            )?;
            w.flush()
        };
        if args.route.is_some() {
            let route =
                steer::steer_route(&scenario, &goals, config, args.t_max, tol, args.max_work).map_err(failed)?;
            for (i, o) in route.into_iter().enumerate() {
                report(i, &o, w)?;
                outcomes.push(o);
            }
        } else {
            for (i, &goal) in goals.iter().enumerate() {
                let mut one =
                    steer::steer_route(&scenario, &[goal], config, args.t_max, tol, args.max_work).map_err(failed)?;
                let o = one.remove(0);
                report(i, &o, w)?;
                outcomes.push(o);
            }
        }
        let reached = outcomes.iter().filter(|o| o.reached.is_some()).count();
        plan_ms.extend(outcomes.iter().flat_map(|o| o.plan_ms.iter().copied()));
        writeln!(
            w,
            "steer: success={reached}/{} median_time={:.2} plan_ms={:.3}",
            goals.len(),
            steer::median_time(&outcomes, args.t_max),
            steer::median(&plan_ms)
        )
    })
}

fn sweep_command(args: SweepArgs) -> Result<(), Failure> {
    use chaplygin_sleigh::sim::explore::sweep::{self, Observable, Sweep, Vary};
    use rayon::prelude::*;
    let base = load_scenario(&args.scenario, &args.preset, presets::DEFAULT_PRESET)?;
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
    let write = |w: &mut dyn Write| -> io::Result<()> {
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
    };
    match &args.output {
        None => to_stdout(|w| write(w)),
        Some(path) => {
            let file =
                std::fs::File::create(path).map_err(|e| bad(format!("-o {}: cannot create: {e}", path.display())))?;
            let mut w = BufWriter::new(file);
            write(&mut w)
                .and_then(|()| w.flush())
                .map_err(|e| Failure(1, format!("-o {}: cannot write: {e}", path.display())))
        }
    }
}

fn section_command(args: SectionArgs) -> Result<(), Failure> {
    use chaplygin_sleigh::sim::explore::section::{self, Crossing, Surface};
    let scenario = load_scenario(&args.scenario, &args.preset, presets::DEFAULT_PRESET)?;
    let surface = Surface::parse(&args.surface).map_err(|e| bad(format!("--surface: {e}")))?;
    let direction = Crossing::parse(&args.direction)
        .ok_or_else(|| bad(format!("--direction: must be up, down or both, got {:?}", args.direction)))?;
    if args.count == 0 {
        return Err(bad("--count: must be at least 1"));
    }
    let tol = args.tol.tolerance()?;
    let t_end = args.t_end.unwrap_or(scenario.t_end);
    let traj = section::section(&scenario, surface, direction, args.count, t_end, tol).map_err(|e| match e {
        chaplygin_sleigh::sim::RunError::Invalid(e) if e.field == "t-end" => bad(format!("--{e}")),
        chaplygin_sleigh::sim::RunError::Invalid(e) => bad(e.to_string()),
        e => Failure(1, e.to_string()),
    })?;
    write_csv(&args.output, &traj)
}

/// A trajectory's CSV to standard output or a file.
fn write_csv(output: &Option<PathBuf>, traj: &chaplygin_sleigh::sim::Trajectory) -> Result<(), Failure> {
    match output {
        None => to_stdout(|w| csv::write(w, traj)),
        Some(path) => {
            let file =
                std::fs::File::create(path).map_err(|e| bad(format!("-o {}: cannot create: {e}", path.display())))?;
            let mut w = BufWriter::new(file);
            csv::write(&mut w, traj)
                .and_then(|()| w.flush())
                .map_err(|e| Failure(1, format!("-o {}: cannot write: {e}", path.display())))
        }
    }
}

fn run_command(args: RunArgs) -> Result<(), Failure> {
    let tol = args.tol.tolerance()?;
    if args.scenario.is_none() && args.preset.is_none() {
        return Err(bad("give a SCENARIO.json file or --preset NAME"));
    }
    let scenario = load_scenario(&args.scenario, &args.preset, presets::DEFAULT_PRESET)?;
    let traj = run(&scenario, tol).map_err(|e| match e {
        chaplygin_sleigh::sim::RunError::Invalid(e) => bad(e.to_string()),
        e => Failure(1, e.to_string()),
    })?;
    write_csv(&args.output, &traj)
}
