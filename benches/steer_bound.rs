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
//!
//! Run: `cargo bench --bench steer_bound` (or `make bench`), about a minute.

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use chaplygin_sleigh::sim::actuator::TargetPath;
use chaplygin_sleigh::sim::simulation::{Direction, Simulation};
use chaplygin_sleigh::sim::steer::{self, Limits};
use chaplygin_sleigh::sim::{Scenario, Tolerance, presets};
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
        let mut s = self.sim.clone();
        s.set_tolerance(TOL);
        let now = s.r_target().unwrap_or(0.0);
        s.set_target_path(TargetPath::rate_limited(0.0, now, &self.commands(x), Limits::default().rate));
        let mut closest = f64::INFINITY;
        for i in 1..=(T / 0.25) as usize {
            let t = i as f64 * 0.25;
            if s.advance_to(t).is_err() {
                return Ok(1e9);
            }
            let d = s.observe().position().distance(self.goal);
            closest = closest.min(d);
            if d <= CAPTURE {
                return Ok(t);
            }
        }
        Ok(T + 5.0 * closest)
    }
}

fn best_plan(sim: &Simulation, goal: DVec2) -> f64 {
    let mut rng = fastrand::Rng::with_seed(7);
    let dim = 2 * SEGMENTS - 1;
    let mut best = f64::INFINITY;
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
        if let Ok(r) = res {
            best = best.min(r.state().get_best_cost());
        }
    }
    best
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
        let sim =
            Simulation::new(s.params, &s.initial, &s.mode, Direction::Forward, f64::INFINITY, Tolerance::default());
        let start = sim.observe().position();
        let goals = steer::random_goals(8, 1, start);
        let t0 = std::time::Instant::now();
        let times: Vec<f64> = goals.par_iter().map(|&g| best_plan(&sim, g)).collect();
        let cells: Vec<String> = goals
            .iter()
            .zip(&times)
            .map(|(g, t)| {
                if *t <= T {
                    format!("{:.1}: {t:.1} s", g.distance(start))
                } else {
                    format!("{:.1}: > {T} s", g.distance(start))
                }
            })
            .collect();
        println!("  {name}: distance: best time {}", cells.join(", "));
        println!(
            "  {name}: median {:.1} s (issue 14's target {target} s; a miss counted as {T} s), searched in {:.0} s",
            steer::median(&times.iter().map(|t| t.min(T)).collect::<Vec<_>>()),
            t0.elapsed().as_secs_f64()
        );
    }
}
