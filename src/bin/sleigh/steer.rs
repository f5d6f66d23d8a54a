//! `sleigh steer`: the receding-horizon controller on goals or a route, one line
//! per goal and a summary line that scripts (and `make bench`) read.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use chaplygin_sleigh::sim::steer::{self, request};
use chaplygin_sleigh::sim::{FieldError, Tolerance};
use clap::Args;
use glam::DVec2;

use crate::{Failure, bad, load_scenario, to_stdout};

/// The start, the goals, the actuator's limits and the planner.
#[derive(Args)]
pub struct SteerArgs {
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
    /// Lowest level the controller may set: the mass's target r [default: -3];
    /// for a swimmer, its gait's mean (a mass gait's: -3; a rotor gait's: its
    /// mean less 10 amplitudes, -1000 rad/s on rotor-sleigh).
    #[arg(long, allow_hyphen_values = true)]
    r_min: Option<f64>,
    /// Highest level [default: 3; a rotor gait's mean plus 10 amplitudes].
    #[arg(long, allow_hyphen_values = true)]
    r_max: Option<f64>,
    /// Fastest change of the level, per second [default: 1; for a rotor
    /// gait's mean, 2 amplitudes].
    #[arg(long)]
    rate: Option<f64>,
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

/// Goals or a route's waypoints (`flag` names which in the messages).
fn read_goals(path: &Path, flag: &str) -> Result<Vec<DVec2>, Failure> {
    let text =
        std::fs::read_to_string(path).map_err(|e| bad(format!("{flag} {}: cannot read: {e}", path.display())))?;
    let goals: Vec<[f64; 2]> = serde_json::from_str(&text)
        .map_err(|e| bad(format!("{flag} {}: expected [[x, y], ...]: {e}", path.display())))?;
    let name = if flag == "--route" { "waypoints" } else { "goals" };
    request::given_goals(name, &goals).map_err(|e| bad(format!("{flag} {}: {e}", path.display())))
}

/// One goal's line, flushed at once so a long run shows its progress.
fn report(w: &mut dyn Write, label: &str, i: usize, o: &steer::Outcome, start: DVec2) -> io::Result<()> {
    let d = o.goal.distance(start);
    let verdict = match o.reached {
        Some(t) => format!("reached t={t:.2}"),
        None => format!("missed closest={:.3}", o.closest),
    };
    let budget = o.budget_spent.map(|t| format!(" budget_spent_at={t:.2}")).unwrap_or_default()
        + &o.pumped_until.map(|t| format!(" pumped_until={t:.2} strokes={}", o.stroke_windows)).unwrap_or_default();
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
}

pub fn steer(args: SteerArgs) -> Result<(), Failure> {
    let mut scenario = load_scenario(args.scenario.as_deref(), args.preset.as_deref(), "fig-4.4.1")?;
    if let Some(eps) = args.eps {
        scenario.params.eps = eps;
    }
    scenario.validate().map_err(|e| bad(e.to_string()))?;
    // The core checks what the Python package checks; the messages name flags.
    let flag = |e: FieldError| bad(format!("--{}: {}", e.field.replace('_', "-"), e.message));
    let asked = request::Request {
        t_max: args.t_max,
        max_work: args.max_work,
        r_min: args.r_min,
        r_max: args.r_max,
        rate: args.rate,
        capture: args.capture,
        planner: &args.planner,
    };
    steer::check_steerable(&scenario.params, &scenario.rotor_drive).map_err(|e| bad(e.to_string()))?;
    let config = asked.config(&scenario).map_err(flag)?;
    let start = DVec2::new(scenario.initial.x, scenario.initial.y);
    let goals = match (args.goals.as_deref(), args.route.as_deref()) {
        (Some(path), _) => read_goals(path, "--goals")?,
        (None, Some(path)) => read_goals(path, "--route")?,
        (None, None) => request::seeded_goals(args.random.unwrap_or(8), args.seed, start).map_err(flag)?,
    };
    let tol = Tolerance::default();
    let failed = |e: FieldError| io::Error::other(e.to_string());
    let (mut outcomes, mut plan_ms) = (Vec::new(), Vec::new());
    let label = if args.route.is_some() { "waypoint" } else { "goal" };
    to_stdout(|w| {
        if args.route.is_some() {
            let route =
                steer::steer_route(&scenario, &goals, config, args.t_max, tol, args.max_work).map_err(failed)?;
            for (i, o) in route.into_iter().enumerate() {
                report(w, label, i, &o, start)?;
                outcomes.push(o);
            }
        } else {
            // Each goal from the start again: separate runs of one goal each.
            for (i, &goal) in goals.iter().enumerate() {
                let mut one =
                    steer::steer_route(&scenario, &[goal], config, args.t_max, tol, args.max_work).map_err(failed)?;
                let o = one.remove(0);
                report(w, label, i, &o, start)?;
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
