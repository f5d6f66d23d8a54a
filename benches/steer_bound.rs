//! How fast the straight blades can reach issue 14's seeded goals at all: the
//! best open-loop plans a multistart derivative-free search finds, offline,
//! with far more computing than a controller has. Prints figures, asserts
//! nothing.
//!
//! For each of `--random 8 --seed 1`'s goals (distances 5 to 30, capture 0.5,
//! bounds [-3, 3], rate 1/s) a plan of `SEGMENTS` levels held in turn, with
//! free durations, is played from the start with the actuator's limits, and
//! argmin's Nelder-Mead minimises the time it first enters the capture radius
//! (one that misses within `T` scores `T` plus 5 times its closest distance),
//! from `STARTS` seeded random starts of `ITERS` iterations each. A local
//! search does not prove an optimum; it shows what plans of this kind reach.
//! Then plans that can pump as well: the best level plan with the target moved
//! every second (dozens of switches), searched by CMA-ES from it.
//!
//! On the rotated blade, where issue 14's 32-goal median is missed: the
//! controller's own runs to the two goals that make that median, and the best
//! plans CMA-ES finds near the target it played.
//!
//! Then how much kinetic energy moving the mass can pump in from the start, at
//! 40, 80 and 200 s (the mass then held 6 s, so the energy is the sleigh's own):
//! the controller's swings, a feedback law, and the best stroke times the same
//! multistart search finds. The controller's pumping and its limits are in
//! docs/STEERING.md.
//!
//! Run: `cargo bench --bench steer_bound` (or `make bench`), about twelve
//! minutes on two cores.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use chaplygin_sleigh::sim::model::actuator::TargetPath;
use chaplygin_sleigh::sim::motion::simulation::{Direction, Simulation};
use chaplygin_sleigh::sim::steer::{self, Limits};
use chaplygin_sleigh::sim::{Scenario, Tolerance, scenario::presets};
use glam::DVec2;
use rayon::prelude::*;

/// Levels held in turn (so `SEGMENTS - 1` switches at free times).
const SEGMENTS: usize = 6;
const STARTS: usize = 60;
const ITERS: u64 = 400;
/// Seconds a plan is played for.
const T: f64 = 120.0;
const CAPTURE: f64 = 0.5;
/// The prediction's tolerance, as the controller's.
const TOL: Tolerance = Tolerance::new(1e-7, 1e-9);

struct OpenLoop {
    sim: Simulation,
    goal: DVec2,
}

impl OpenLoop {
    fn commands(&self, x: &[f64]) -> Vec<[f64; 2]> {
        let lim = Limits::default();
        let mut t = 0.0;
        x.chunks(2)
            .map(|pair| {
                let c = [t, lim.clamp(pair[0])];
                t += pair.get(1).map_or(0.0, |d| d.abs().min(T));
                c
            })
            .collect()
    }
}

impl CostFunction for OpenLoop {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        Ok(first_entry(&self.sim, self.goal, &self.commands(x), T))
    }
}

/// The time `commands` (played from the start under the rate limit) first bring
/// the contact point within [`CAPTURE`] of `goal`, interpolated between 0.25-s
/// samples so that a search sees a plan a little sooner as better; one that
/// misses within `t_max` scores `t_max` plus 5 times its closest distance.
fn first_entry(sim: &Simulation, goal: DVec2, commands: &[[f64; 2]], t_max: f64) -> f64 {
    let mut s = sim.clone();
    s.set_tolerance(TOL);
    let now = s.r_target().unwrap_or(0.0);
    s.set_target_path(TargetPath::rate_limited(0.0, now, commands, Limits::default().rate));
    let mut last = s.observe().position().distance(goal);
    let mut closest = last;
    for i in 1..=(t_max / 0.25) as usize {
        let t = i as f64 * 0.25;
        if s.advance_to(t).is_err() {
            return 1e9;
        }
        let d = s.observe().position().distance(goal);
        closest = closest.min(d);
        if d <= CAPTURE {
            return t - 0.25 * (CAPTURE - d) / (last - d).max(1e-12);
        }
        last = d;
    }
    t_max + 5.0 * closest
}

/// The best level plan found for `goal`: its time and its commands.
fn best_plan(sim: &Simulation, goal: DVec2) -> (f64, Vec<[f64; 2]>) {
    let mut rng = fastrand::Rng::with_seed(7);
    let dim = 2 * SEGMENTS - 1;
    let mut best = (f64::INFINITY, Vec::new());
    for _ in 0..STARTS {
        let x0: Vec<f64> = (0..dim)
            .map(|j| if j % 2 == 0 { -3.0 + 6.0 * rng.f64() } else { 2.0 + T / SEGMENTS as f64 * rng.f64() })
            .collect();
        let mut simplex = vec![x0.clone()];
        for j in 0..dim {
            let mut v = x0.clone();
            v[j] += if j % 2 == 0 { 1.5 } else { 5.0 };
            simplex.push(v);
        }
        let problem = OpenLoop { sim: sim.clone(), goal };
        let res = Executor::new(problem, NelderMead::new(simplex)).configure(|st| st.max_iters(ITERS)).run();
        if let Ok(r) = res
            && r.state().get_best_cost() < best.0
            && let Some(x) = r.state().get_best_param()
        {
            let plan = OpenLoop { sim: sim.clone(), goal };
            best = (r.state().get_best_cost(), plan.commands(x));
        }
    }
    best
}

/// Plans that can pump as well as steer: the level plan with the target moved
/// by a free amount every `KNOT` seconds (each a command chased under the rate
/// limit, so between the plan's own switches the target can do anything the
/// limits allow, at this resolution), up to a little past the level plan's
/// time, searched by CMA-ES from the level plan itself (every amount zero).
/// That is dozens of switches, which the level plans cannot express and which
/// pumping needs; Nelder-Mead stalls in so many dimensions.
const KNOT: f64 = 1.0;
/// Seconds of knots past the level plan's time (the last level is then held).
const KNOT_SLACK: f64 = 10.0;
/// CMA-ES runs per goal (seeds), each of at most `KNOT_EVALS` plans.
const KNOT_RUNS: u64 = 2;
const KNOT_EVALS: usize = 20_000;
/// The first step size, in units of the target (the bounds are 6 wide). Tried
/// on one goal (6.6 away, fig-4.2.1) from its level plan (57.5 s) rounded to
/// the knots (123.6 s, a miss): 30 000 plans found 56.6 s with 0.3, 57.0 s
/// with 1.0.
const KNOT_SIGMA: f64 = 0.3;

/// The target level `commands` ask for at `t`.
fn level_at(commands: &[[f64; 2]], t: f64) -> f64 {
    commands.iter().rev().find(|c| c[0] <= t).map_or(commands[0][1], |c| c[1])
}

/// The best time found for plans that move the plan `warm` (its time `t_warm`)
/// every `knot` seconds, played for at most `t_max`; never worse than `warm`'s.
fn best_knotted(sim: &Simulation, goal: DVec2, warm: &[[f64; 2]], t_warm: f64, knot: f64, t_max: f64) -> f64 {
    let lim = Limits::default();
    let n = ((t_warm.min(t_max) + KNOT_SLACK) / knot).ceil() as usize;
    // Each knot's time and the level `warm` asks for there, which its move is added to.
    let knots: Vec<[f64; 2]> = (1..=n)
        .map(|k| {
            let t = k as f64 * knot;
            [t, level_at(warm, t)]
        })
        .collect();
    let commands = |x: &cmaes::DVector<f64>| {
        let mut c: Vec<[f64; 2]> = warm.to_vec();
        c.extend(knots.iter().zip(x.iter()).map(|(k, dr)| [k[0], lim.clamp(k[1] + dr)]));
        c.sort_by(|a, b| a[0].total_cmp(&b[0]));
        c
    };
    let mut best = first_entry(sim, goal, warm, t_max);
    for seed in 0..KNOT_RUNS {
        let f = |x: &cmaes::DVector<f64>| first_entry(sim, goal, &commands(x), t_max);
        let Ok(mut es) =
            cmaes::CMAESOptions::new(vec![0.0; n], KNOT_SIGMA).seed(seed).max_function_evals(KNOT_EVALS).build(f)
        else {
            continue;
        };
        if let Some(b) = es.run().overall_best {
            best = best.min(b.value);
        }
    }
    best
}

/// Seconds the mass is held before the pumped energy is read.
const SETTLE: f64 = 6.0;

/// The kinetic energy after `pump` seconds of `law` (the target it asks for,
/// rate-limited) and [`SETTLE`] held, over the start's.
fn pumped(sim: &Simulation, pump: f64, law: &mut dyn FnMut(&Simulation) -> f64) -> f64 {
    let rate = Limits::default().rate;
    let mut s = sim.clone();
    s.set_max_steps(u64::MAX / 4);
    let mut target = s.r_target().unwrap_or(0.0);
    let mut k = 0;
    while s.t() < pump - 1e-9 {
        let want = Limits::default().clamp(law(&s));
        if want != target {
            let now = s.target_path().map_or(target, |p| p.target_at(s.t()));
            s.set_target_path(TargetPath::rate_limited(s.t(), now, &[[s.t(), want]], rate));
            target = want;
        }
        k += 1;
        if s.advance_to((k as f64 * 0.05).min(pump)).is_err() {
            return 0.0;
        }
    }
    let r = s.observe().r;
    s.set_target(r);
    if s.advance_to(pump + SETTLE).is_err() {
        return 0.0;
    }
    steer::locked_kinetic_energy(&s) / steer::locked_kinetic_energy(sim)
}

/// A swing between `lo` and `hi` every `half` seconds.
fn swing(lo: f64, hi: f64, half: f64) -> impl FnMut(&Simulation) -> f64 {
    move |s| if ((s.t() / half) as i64) % 2 == 0 { hi } else { lo }
}

/// Feedback: the mass towards the middle while omega^2 is above its running
/// mean over `tau` seconds, out to r_min otherwise (a skater pulls in while
/// spinning fast: the actuator's power on the locked energy is about
/// -m r omega^2 r').
fn feedback(tau: f64) -> impl FnMut(&Simulation) -> f64 {
    let mut mean: Option<f64> = None;
    move |s| {
        let w2 = s.observe().omega.powi(2);
        let m = mean.get_or_insert(w2);
        *m += (w2 - *m) * 0.05 / tau;
        if w2 > *m { 0.0 } else { -3.0 }
    }
}

/// Stroke times searched: targets `hi` and `lo` in turn, each for a free time.
struct Strokes {
    sim: Simulation,
    pump: f64,
}

impl Strokes {
    fn commands(&self, x: &[f64]) -> Vec<[f64; 2]> {
        let lim = Limits::default();
        let (lo, hi) = (lim.clamp(x[0]), lim.clamp(x[1]));
        let mut t = 0.0;
        let mut c = Vec::new();
        for (k, d) in x[2..].iter().enumerate() {
            if t >= self.pump {
                break;
            }
            c.push([t, if k % 2 == 0 { hi } else { lo }]);
            t += d.abs().max(0.2);
        }
        c
    }
}

impl CostFunction for Strokes {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        let c = self.commands(x);
        Ok(-pumped(&self.sim, self.pump, &mut |s| level_at(&c, s.t())))
    }
}

/// The most energy stroke times found by Nelder-Mead from seeded starts put in.
fn best_strokes(sim: &Simulation, pump: f64) -> f64 {
    let strokes = (pump / 2.5) as usize;
    let res: Vec<f64> = (0..8u64)
        .into_par_iter()
        .map(|seed| {
            let mut rng = fastrand::Rng::with_seed(seed);
            let mut x0 = vec![-3.0 + rng.f64(), -1.0 + 2.0 * rng.f64()];
            let d = 1.5 + 5.0 * rng.f64();
            x0.extend((0..strokes).map(|_| d * (0.7 + 0.6 * rng.f64())));
            let mut simplex = vec![x0.clone()];
            for j in 0..x0.len() {
                let mut v = x0.clone();
                v[j] += if j < 2 { 0.7 } else { 1.5 };
                simplex.push(v);
            }
            let problem = Strokes { sim: sim.clone(), pump };
            Executor::new(problem, NelderMead::new(simplex))
                .configure(|st| st.max_iters(1500))
                .run()
                .map_or(0.0, |r| -r.state().get_best_cost())
        })
        .collect();
    res.into_iter().fold(0.0, f64::max)
}

fn pumping() {
    println!("Kinetic energy pumped in from the start (over the start's; the mass then held {SETTLE} s):");
    for preset in ["fig-4.2.1", "fig-4.4.1"] {
        let s = steer::actuated(&presets::find(preset).expect("preset").scenario);
        let sim = Simulation::of(&s, Direction::Forward, f64::INFINITY, Tolerance::default());
        let t0 = std::time::Instant::now();
        let cells: Vec<String> = [40.0, 80.0, 200.0]
            .iter()
            .map(|&pump| {
                // The stroke search is left to the shorter times (its cost grows with them).
                let best = if pump <= 80.0 { format!("{:.2}", best_strokes(&sim, pump)) } else { "not searched".into() };
                format!(
                    "{pump} s: swings -3 <-> 0 every 6 s {:.2}, -3 <-> -0.48 every 4 s {:.2}; feedback (tau 4 s) {:.2}; best stroke times {best}",
                    pumped(&sim, pump, &mut swing(-3.0, 0.0, 6.0)),
                    pumped(&sim, pump, &mut swing(-3.0, -0.48, 4.0)),
                    pumped(&sim, pump, &mut feedback(4.0)),
                )
            })
            .collect();
        for c in cells {
            println!("  {preset}, {c}");
        }
        println!("  ({preset} searched in {:.0} s)", t0.elapsed().as_secs_f64());
    }
}

/// "distance: time" per goal.
fn cells(goals: &[DVec2], start: DVec2, times: &[f64]) -> String {
    let cells: Vec<String> = goals
        .iter()
        .zip(times)
        .map(|(g, t)| {
            if *t <= T {
                format!("{:.1}: {t:.1} s", g.distance(start))
            } else {
                format!("{:.1}: > {T} s", g.distance(start))
            }
        })
        .collect();
    cells.join(", ")
}

/// The median with a miss counted as [`T`].
fn median_of(times: &[f64]) -> f64 {
    steer::median(&times.iter().map(|t| t.min(T)).collect::<Vec<_>>())
}

fn main() {
    let cases: [(&str, f64, f64); 2] = [("fig-4.2.1", 1.0, 38.0), ("fig-4.2.1 --eps 0", 0.0, 27.0)];
    println!(
        "Best open-loop plans ({SEGMENTS} levels, {STARTS} starts x {ITERS} Nelder-Mead iterations) on --random 8 --seed 1:"
    );
    for (name, eps, target) in cases {
        let mut s: Scenario = presets::find("fig-4.2.1").expect("preset").scenario;
        s.params.eps = eps;
        let s = steer::actuated(&s);
        let sim = Simulation::of(&s, Direction::Forward, f64::INFINITY, Tolerance::default());
        let start = sim.observe().position();
        let goals = steer::random_goals(8, 1, start);
        let t0 = std::time::Instant::now();
        let plans: Vec<(f64, Vec<[f64; 2]>)> = goals.par_iter().map(|&g| best_plan(&sim, g)).collect();
        let times: Vec<f64> = plans.iter().map(|p| p.0).collect();
        println!("  {name}: distance: best time {}", cells(&goals, start, &times));
        println!(
            "  {name}: median {:.1} s (issue 14's target {target} s; a miss counted as {T} s), searched in {:.0} s",
            median_of(&times),
            t0.elapsed().as_secs_f64()
        );
        let t0 = std::time::Instant::now();
        let knotted: Vec<f64> =
            goals.par_iter().zip(&plans).map(|(&g, (t, warm))| best_knotted(&sim, g, warm, *t, KNOT, T)).collect();
        println!(
            "  {name}, plans that can pump (the level plan moved every {KNOT} s, CMA-ES, {KNOT_RUNS} x {KNOT_EVALS} plans): {}",
            cells(&goals, start, &knotted)
        );
        println!(
            "  {name}, plans that can pump: median {:.1} s, searched in {:.0} s",
            median_of(&knotted),
            t0.elapsed().as_secs_f64()
        );
    }
    near_the_controller();
    pumping();
}

/// Knots of the search near the controller's plans on the rotated blade (its
/// plans run three minutes: 1-s knots would be twice as many numbers).
const NEAR_KNOT: f64 = 2.0;
/// Seconds those plans are played for at most.
const NEAR_T: f64 = 300.0;

/// The controller's run to `goal` (as `sleigh steer` steers it): its time and
/// the target it played, as commands that replay it under the rate limit (a
/// command at each change of the target's slope, asking for where the next
/// one finds it; the target moves at the full rate or holds, so that replays
/// it to the 0.05-s samples it is read at).
fn controlled(sim0: &Simulation, goal: DVec2) -> Option<(f64, Vec<[f64; 2]>)> {
    let mut sim = sim0.clone();
    let mut ctl = steer::Controller::new(goal, steer::Config::default()).ok()?;
    let mut samples = vec![[0.0, sim.r_target()?]];
    for k in 1.. {
        if ctl.update(&mut sim) == steer::Event::Reached {
            break;
        }
        let t = k as f64 * steer::CHECK_DT;
        if t > 600.0 || sim.advance_to(t).is_err() {
            return None;
        }
        samples.push([t, sim.r_target()?]);
    }
    let slope = |a: [f64; 2], b: [f64; 2]| (b[1] - a[1]) / (b[0] - a[0]);
    let mut knots = vec![samples[0]];
    for w in samples.windows(3) {
        if (slope(w[0], w[1]) - slope(w[1], w[2])).abs() > 1e-6 {
            knots.push(w[1]);
        }
    }
    knots.push(*samples.last()?);
    let commands = knots.windows(2).map(|w| [w[0][0], w[1][1]]).collect();
    Some((sim.t(), commands))
}

/// How far from the best plans near its own the controller is, on the rotated
/// blade's 32 seeded goals where issue 14's 32-goal median is missed: the two
/// goals whose times make the median, each searched by CMA-ES from the target
/// the controller played (moved every [`NEAR_KNOT`] s, as above), with
/// pumping, walking and all.
fn near_the_controller() {
    let s = steer::actuated(&presets::find("fig-4.4.1").expect("preset").scenario);
    let sim = Simulation::of(&s, Direction::Forward, f64::INFINITY, Tolerance::default());
    let start = sim.observe().position();
    let goals = steer::random_goals(32, 1, start);
    let t0 = std::time::Instant::now();
    let runs: Vec<Option<(f64, Vec<[f64; 2]>)>> = goals.par_iter().map(|&g| controlled(&sim, g)).collect();
    let times: Vec<f64> = runs.iter().map(|r| r.as_ref().map_or(600.0, |r| r.0)).collect();
    let mut order: Vec<usize> = (0..goals.len()).filter(|&k| runs[k].is_some()).collect();
    order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
    println!(
        "fig-4.4.1, --random 32 --seed 1: the controller reaches {} of 32, median {:.1} s (issue 14's target 163 s), in {:.0} s",
        order.len(),
        steer::median(&times),
        t0.elapsed().as_secs_f64()
    );
    if order.len() < 32 {
        return;
    }
    let t0 = std::time::Instant::now();
    let found: Vec<String> = order[15..17]
        .par_iter()
        .map(|&k| {
            let (t, warm) = runs[k].as_ref().expect("reached");
            let replayed = first_entry(&sim, goals[k], warm, NEAR_T);
            let best = best_knotted(&sim, goals[k], warm, *t, NEAR_KNOT, NEAR_T);
            format!(
                "goal {} ({:.1} away): the controller {t:.1} s, its target replayed {replayed:.1} s, the best found near it {best:.1} s",
                k + 1,
                goals[k].distance(start)
            )
        })
        .collect();
    for f in found {
        println!("  {f}");
    }
    println!(
        "  (CMA-ES, the played target moved every {NEAR_KNOT} s, {KNOT_RUNS} x {KNOT_EVALS} plans; searched in {:.0} s)",
        t0.elapsed().as_secs_f64()
    );
}
