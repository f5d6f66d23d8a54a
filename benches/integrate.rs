//! Integration benchmark: prints figures, asserts nothing about time.
//!
//! 1. Right-hand-side evaluations per second (native).
//! 2. fig-3.4.14's parameters over t in [0, 2000] at rtol 1e-10: time and evaluations.
//! 3. The same run under SciPy's DOP853, when python3 with scipy is at hand.
//! 4. The same core compiled to wasm32 and run under Node, when the target and node
//!    are at hand.
//!
//! Run: `cargo bench --bench integrate` (or `make bench`); `-- beyond map` runs
//! the native lines and only the sections named (scipy, beyond, sweep, map,
//! shapes, wasm, steer, aids).

use std::hint::black_box;
use std::io::Write;
use std::process::{Command, Stdio};
use std::time::Instant;

use chaplygin_sleigh::sim::model::dynamics::slot;
use chaplygin_sleigh::sim::motion::trajectory::integrate_forward;
use chaplygin_sleigh::sim::{Drive, Model, Simulation, Tolerance, motion::simulation::Direction, scenario::presets};

const T_END: f64 = 2000.0;
const TOL: Tolerance = Tolerance::new(1e-10, 1e-12);

fn best_of<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..reps {
        let t0 = Instant::now();
        let v = f();
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(v);
    }
    (best, out.expect("reps > 0"))
}

fn main() {
    let preset = presets::find("fig-3.4.14").expect("preset exists");
    let s = &preset.scenario;
    let model = Model::new(s.params);

    let native_rhs = rhs_rate(&model, 0.0, [0.1, 0.2, 0.3, 1.0, 0.5, 0.5, 0.1, 0.0, 0.0, 0.0, 0.0]);
    println!("native: {:.1} M right-hand-side evaluations/s ({:.1} ns each)", native_rhs / 1e6, 1e9 / native_rhs);

    let (native_secs, (y_end, stats)) = best_of(20, || integrate_forward(s, T_END, TOL).expect("integrates"));
    println!(
        "native: fig-3.4.14 over [0, {T_END}] at rtol {:e}: {:.3} ms, {} evaluations ({} steps, {} rejected)",
        TOL.rtol,
        native_secs * 1e3,
        stats.evaluations,
        stats.accepted,
        stats.rejected
    );

    // `cargo bench --bench integrate -- beyond map`: the native lines, then
    // only the sections named (all of them when none is).
    let named: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let wanted = |section: &str| named.is_empty() || named.iter().any(|n| n == section);
    let scipy_secs = if wanted("scipy") || wanted("sweep") {
        scipy(s, &y_end, native_secs, stats.evaluations, 3, true).map(|(best, _)| best)
    } else {
        None
    };
    if wanted("beyond") {
        beyond(s, native_rhs);
    }
    if wanted("sweep") {
        sweep(s, scipy_secs);
    }
    if wanted("map") {
        map();
    }
    if wanted("shapes") {
        shapes();
    }
    if wanted("wasm") {
        wasm(native_secs, native_rhs);
    }
    if wanted("steer") {
        steer_plans();
    }
    if wanted("aids") {
        teaching_aids();
    }
}

/// Right-hand-side evaluations per second of `model` (the mass on its spring)
/// from `y` at `t`, its heading and time nudged each time so nothing is hoisted.
/// The whole vector is observed: summing one slot let the compiler drop the
/// rest (the heading's sine and cosine among it), which made the ideal fluid's
/// right-hand side read 3.6 ns, four times too fast.
fn rhs_rate(model: &Model, t: f64, y: chaplygin_sleigh::sim::model::dynamics::Vector) -> f64 {
    let n = 10_000_000;
    let (secs, _) = best_of(5, || rhs_secs(model, t, y, n));
    n as f64 / secs
}

/// The seconds `n` right-hand sides take, as [`rhs_rate`] runs them.
fn rhs_secs(model: &Model, t: f64, y: chaplygin_sleigh::sim::model::dynamics::Vector, n: u32) -> f64 {
    let started = Instant::now();
    let (mut y, mut t) = (y, t);
    for _ in 0..n {
        black_box(&model.rhs(t, black_box(&y), &Drive::Spring));
        y[slot::THETA] += 1e-9;
        t += 1e-9;
    }
    started.elapsed().as_secs_f64()
}

/// What the app computes beside the running sleigh: the held-mass heading
/// (predicted ahead until it settles) and the past trail (a backward run).
fn teaching_aids() {
    use chaplygin_sleigh::sim::motion::limit::predict_limit;
    for name in ["fig-4.4.1", "fig-4.2.1", "fig-3.4.15"] {
        let sc = &presets::find(name).expect("preset").scenario;
        let mut sim = Simulation::forward(sc, TOL);
        sim.advance_to(5.0).expect("runs");
        let r = sim.observe().r;
        let (secs, limit) = best_of(20, || black_box(predict_limit(&sim, r)));
        let kind = match limit {
            Some(chaplygin_sleigh::sim::motion::limit::Limit::Circle { .. }) => "circle",
            Some(chaplygin_sleigh::sim::motion::limit::Limit::Line { .. }) => "line",
            None => "none",
        };
        let past_tol = chaplygin_sleigh::sim::Tolerance::new(1e-9, 1e-11);
        let (past, _) =
            best_of(5, || black_box(chaplygin_sleigh::sim::motion::trajectory::past_path(sc, past_tol, 4000)));
        println!(
            "{name}: held-mass heading ({kind}) {:.2} ms; past trail over [{}, 0] {:.2} ms (best of 20 / 5)",
            secs * 1e3,
            sc.t_start,
            past * 1e3
        );
    }
}

/// One re-plan of the steering controller (every candidate predicted over its
/// horizon from the preset's start), and whole `sleigh steer` runs.
fn steer_plans() {
    use chaplygin_sleigh::sim::steer::{self, Config, Controller};
    for (name, eps) in [("fig-4.2.1", None), ("fig-4.2.1", Some(0.0)), ("fig-4.4.1", None)] {
        let mut sc = steer::actuated(&presets::find(name).expect("preset").scenario);
        if let Some(e) = eps {
            sc.params.eps = e;
        }
        let sim = Simulation::forward(&sc, TOL);
        let ctl = Controller::new(glam::DVec2::new(10.0, 10.0), Config::default()).expect("valid");
        let (secs, _) = best_of(20, || black_box(ctl.plan(&sim)));
        let goals = steer::random_goals(8, 1, glam::DVec2::ZERO);
        let t = std::time::Instant::now();
        let outcomes: Vec<_> =
            goals.iter().map(|&g| steer::steer_to(&sc, g, Config::default(), 600.0, TOL).expect("runs")).collect();
        let reached = outcomes.iter().filter(|o| o.reached.is_some()).count();
        let ms: Vec<f64> = outcomes.iter().flat_map(|o| o.plan_ms.iter().copied()).collect();
        let fluid = if eps == Some(0.0) { ", fluid off" } else { "" };
        println!(
            "steer {name}{fluid}: one plan {:.3} ms (best of 20), 8 seeded goals {reached}/8 reached, median plan {:.3} ms, {:.1} s in all",
            secs * 1e3,
            steer::median(&ms),
            t.elapsed().as_secs_f64()
        );
    }
}

/// Beyond the ideal fluid: one right-hand side with drag and a rotor against
/// one without (target <= 1.3x), and a drag case against the SciPy peer, for the
/// integration alone and for the whole process (interpreter and SciPy's import
/// against `sleigh run`'s process; target >= 300x).
fn beyond(s: &chaplygin_sleigh::sim::Scenario, plain_rhs: f64) {
    use chaplygin_sleigh::sim::model::additions::{Drag, Gait, Rotor, RotorDrive};
    let mut p = s.params;
    p.drag = Drag { linear: [0.05, 0.1, 0.1], quadratic: [0.02, 0.05, 0.05] };
    p.rotor = Rotor { J: 0.1, k: 0.5, c: 0.05 };
    let y = [0.1, 0.2, 0.3, 1.0, 0.5, 0.5, 0.1, 0.0, 0.2, 0.05, 0.0];
    let gait = Gait { mean: 0.0, amplitude: 0.3, period: 2.0, phase: 0.0 };
    let mut drag_only = p;
    drag_only.rotor = Rotor::default();
    let cases = [
        ("drag alone", Model::new(drag_only)),
        ("drag and a free elastic rotor", Model::new(p)),
        ("drag and a torque-driven rotor", Model::with_rotor(p, RotorDrive::Torque(gait))),
        ("drag and a rate-driven rotor", Model::with_rotor(p, RotorDrive::Rate(gait))),
    ];
    // Each case against the ideal fluid measured beside it: 40 rounds of a
    // million evaluations, the cases interleaved, the best round of each (one
    // slow stretch of this shared machine then misses every case alike).
    const N: u32 = 1_000_000;
    let ideal = Model::new(s.params);
    let mut best = [f64::INFINITY; 5];
    for _ in 0..40 {
        best[0] = best[0].min(rhs_secs(&ideal, 1.0, y, N));
        for (k, (_, model)) in cases.iter().enumerate() {
            best[k + 1] = best[k + 1].min(rhs_secs(model, 1.0, y, N));
        }
    }
    println!(
        "beyond: the ideal fluid's right-hand side beside them {:.1} ns (alone, above: {:.1} ns)",
        best[0] * 1e9 / N as f64,
        1e9 / plain_rhs
    );
    for (k, (what, _)) in cases.iter().enumerate() {
        println!(
            "beyond: one right-hand side with {what} {:.1} ns, {:.2}x the ideal fluid's (target <= 1.3x)",
            best[k + 1] * 1e9 / N as f64,
            best[k + 1] / best[0]
        );
    }
    let mut drag = s.clone();
    drag.params.drag = Drag { linear: [0.05, 0.1, 0.1], quadratic: [0.02, 0.05, 0.05] };
    let (native_secs, (y_end, stats)) = best_of(20, || integrate_forward(&drag, T_END, TOL).expect("integrates"));
    println!(
        "beyond: fig-3.4.14 with linear and quadratic drag over [0, {T_END}]: {:.3} ms, {} evaluations",
        native_secs * 1e3,
        stats.evaluations
    );
    let Some((_, first)) = scipy(&drag, &y_end, native_secs, stats.evaluations, 1, true) else { return };
    let mut run = drag.clone();
    run.samples = Some(chaplygin_sleigh::sim::scenario::Samples::Times(vec![0.0, T_END]));
    run.t_start = 0.0;
    run.t_end = T_END;
    let file = std::env::temp_dir().join("sleigh-bench-drag.json");
    std::fs::write(&file, run.to_json_pretty()).expect("a temporary file");
    // Both processes in three rounds, interleaved, the best of each: this
    // machine's pace drifts by a third within minutes, and one SciPy process
    // against the best of a few `sleigh run`s read anywhere from 200x to 360x.
    let (mut python_process, mut sleigh_process) = (first, f64::INFINITY);
    for round in 0..3 {
        if round > 0
            && let Some((_, p)) = scipy(&drag, &y_end, native_secs, stats.evaluations, 1, false)
        {
            python_process = python_process.min(p);
        }
        let (secs, _) = best_of(10, || {
            Command::new(env!("CARGO_BIN_EXE_sleigh")).arg("run").arg(&file).output().expect("sleigh runs")
        });
        sleigh_process = sleigh_process.min(secs);
    }
    println!(
        "beyond: whole process, the SciPy peer (python, SciPy's import, one run; best of 3) {:.0} ms against \
         sleigh run (best of 30) {:.1} ms: {:.0}x (target >= 300x)",
        python_process * 1e3,
        sleigh_process * 1e3,
        python_process / sleigh_process
    );
}

/// The SciPy peer's best time for the run over `reps` and its whole process's
/// wall time, if it ran; `print`: its lines against the native run's.
fn scipy(
    s: &chaplygin_sleigh::sim::Scenario,
    y_end: &[f64],
    native_secs: f64,
    native_evals: u64,
    reps: usize,
    print: bool,
) -> Option<(f64, f64)> {
    let started = Instant::now();
    let sim = Simulation::of(s, Direction::Forward, T_END, TOL);
    let y0 = &sim.state()[..7];
    let job = serde_json::json!({"params": s.params, "y0": y0, "t_end": T_END, "rtol": TOL.rtol, "atol": TOL.atol, "reps": reps});
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/scipy_dop853.py");
    // `make bench` sets up a virtual environment with SciPy and names its python.
    let python = std::env::var("SLEIGH_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let child =
        Command::new(&python).arg(script).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn();
    let Ok(mut child) = child else {
        println!("scipy: NOT RUN: cannot start {python} (make bench sets up SciPy in a virtual environment)");
        return None;
    };
    if let Some(mut stdin) = child.stdin.take() {
        let _ = stdin.write_all(job.to_string().as_bytes());
    }
    let out = match child.wait_with_output() {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            println!(
                "scipy: NOT RUN: {} ({python}; make bench installs SciPy in a virtual environment)",
                String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("python failed")
            );
            return None;
        }
        Err(e) => {
            println!("scipy: NOT RUN: {e}");
            return None;
        }
    };
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(&out.stdout) else {
        println!("scipy: NOT RUN: unreadable output from {python}");
        return None;
    };
    let secs = v["seconds"].as_f64().unwrap_or(f64::NAN);
    let nfev = v["nfev"].as_u64().unwrap_or(0);
    let diff = v["y"]
        .as_array()
        .map(|ys| ys.iter().zip(y_end).map(|(a, b)| (a.as_f64().unwrap_or(f64::NAN) - b).abs()).fold(0.0, f64::max))
        .unwrap_or(f64::NAN);
    let process = started.elapsed().as_secs_f64();
    if print {
        println!(
            "scipy DOP853 (python RHS): {:.1} ms, {nfev} evaluations (native {native_evals}); final states differ by {diff:.1e}",
            secs * 1e3
        );
        println!("ratio scipy / native: {:.0}x (target >= 100x)", secs / native_secs);
    }
    Some((secs, process))
}

/// `sleigh sweep`'s engine on 16 cells of the same run (fig-3.4.14 with alpha
/// from 0.15 to 0.25, t in [0, 2000], the same tolerance): time per trajectory
/// on one thread against the SciPy peer's one run, and the parallel efficiency
/// on every core (t1 / (threads · tN)).
fn sweep(s: &chaplygin_sleigh::sim::Scenario, scipy_secs: Option<f64>) {
    use chaplygin_sleigh::sim::explore::sweep::{DEFAULT_OBSERVE, Observable, Sweep, Vary};
    use rayon::prelude::*;
    let sweep = Sweep {
        base: s.clone(),
        vary: vec![Vary::parse("alpha=0.15:0.25:16").expect("a valid range")],
        observe: Observable::parse_list(DEFAULT_OBSERVE).expect("valid names"),
        t_end: T_END,
        tol: TOL,
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut secs = Vec::new();
    for threads in [1, cores] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
        let (t, rows) =
            best_of(3, || pool.install(|| (0..sweep.len()).into_par_iter().map(|i| sweep.row(i)).collect::<Vec<_>>()));
        assert!(rows.iter().all(|r| r.ends_with(',')), "every cell ran");
        secs.push(t);
    }
    let per = secs[0] / sweep.len() as f64;
    let ratio =
        scipy_secs.map_or("SciPy not run".to_string(), |sp| format!("{:.0}x SciPy's run (target >= 100x)", sp / per));
    println!(
        "sweep: 16 cells of fig-3.4.14 over [0, {T_END}]: {:.2} ms per trajectory on 1 thread, {ratio}",
        per * 1e3
    );
    println!(
        "sweep: {cores} threads {:.1} ms vs 1 thread {:.1} ms: parallel efficiency {:.0}% (target >= 85% on 2)",
        secs[1] * 1e3,
        secs[0] * 1e3,
        100.0 * secs[0] / (cores as f64 * secs[1])
    );
}

/// A parameter map as the page computes it (fig-3.4.15, net displacement over
/// alpha × a, T = 200, all three levels): cells per second on one thread. The
/// page's own times are printed by its test (tests/browser/map.test.mjs).
fn map() {
    use chaplygin_sleigh::sim::explore::map::{Axis, LEVELS, Map, MapSpec};
    use chaplygin_sleigh::sim::explore::sweep::{Observable, Target};
    let base = presets::find("fig-3.4.15").expect("preset exists").scenario;
    let axis = |name, from, to| Axis { target: Target::parse(name).expect("a scenario number"), from, to };
    let spec = MapSpec {
        x: axis("alpha", -std::f64::consts::PI, std::f64::consts::PI),
        y: axis("a", -1.0, 1.0),
        observe: Observable::Net,
        t_end: 200.0,
    };
    let mut map = Map::new(base.clone(), spec, TOL);
    let t0 = Instant::now();
    let mut cells = 0;
    let mut coarse = None;
    while !map.complete() {
        cells += map.step(&mut || true);
        if coarse.is_none() && map.shown().is_some() {
            coarse = Some(t0.elapsed().as_secs_f64());
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "map: net over alpha x a (fig-3.4.15, T = 200), {cells} cells ({:?} per side): {:.0} cells/s on one thread; 16x16 after {:.2} s, 64x64 after {:.2} s of compute",
        LEVELS,
        cells as f64 / secs,
        coarse.unwrap_or(f64::NAN),
        secs
    );
    // The same cells on every core: each level is a sweep (`MapSpec::level_sweep`).
    use rayon::prelude::*;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let t0 = Instant::now();
    let mut all = 0;
    for n in LEVELS {
        let sweep = spec.level_sweep(&base, TOL, n);
        let values: Vec<_> = (0..sweep.len())
            .into_par_iter()
            .map(|i| sweep.observe_cell(&sweep.scenario(&sweep.values(i))).ok())
            .collect();
        all += values.len();
    }
    let par = t0.elapsed().as_secs_f64();
    println!(
        "map: the same {all} cells on all {cores} threads (rayon): {:.0} cells/s, {:.2}x one thread ({:.0}% parallel efficiency)",
        all as f64 / par,
        secs / par,
        100.0 * secs / par / cores as f64
    );
}

/// The panel method: its convergence on a 4:1 ellipse against the closed form
/// (docs/BENCHMARKS.md's table), and the time to find a body's numbers at the default
/// resolution (a NACA foil; each repetition a new chord, so nothing is reused).
fn shapes() {
    use chaplygin_sleigh::sim::model::panel_method::{self, PANELS, tensor_of_panels};
    use chaplygin_sleigh::sim::model::shape::{Body, Naca4, intern};
    let (a, b) = (2.0, 0.5);
    let pi = std::f64::consts::PI;
    let exact =
        [[pi * (a * a - b * b) * (a * a - b * b) / 8.0, 0.0, 0.0], [0.0, pi * b * b, 0.0], [0.0, 0.0, pi * a * a]];
    let ellipse = |n: usize| Body::Ellipse { A: a, B: b }.outline(n).unwrap_or_default();
    let err = |f: [[f64; 3]; 3]| {
        let worst = (0..9).map(|k| (f[k / 3][k % 3] - exact[k / 3][k % 3]).abs()).fold(0.0, f64::max);
        worst / (pi * a * a)
    };
    println!(
        "panel method on a 4:1 ellipse, largest error of F / largest entry: panels | flat panels | Richardson (N/2, N)"
    );
    for n in [32, 64, 128, 256, 512] {
        let plain = err(tensor_of_panels(&ellipse(n), glam::DVec2::ZERO));
        let rich = err(panel_method::added_mass(ellipse, glam::DVec2::ZERO, n));
        println!("  {n:>4} | {plain:.2e} | {rich:.2e}");
    }
    let mut chord = 3.0;
    let (secs, _) = best_of(10, || {
        chord += 1e-3;
        let foil =
            Body::Naca4(Naca4 { code: Some("2412".into()), thickness: None, camber: None, camber_at: None, chord });
        intern(&foil).expect("a valid foil")
    });
    println!(
        "panel method: a NACA 2412's numbers at the default {PANELS} (+{}) panels: {:.2} ms natively (target in the page: <= 15 ms)",
        PANELS / 2,
        secs * 1e3
    );
}

fn wasm(native_secs: f64, native_rhs: f64) {
    let root = env!("CARGO_MANIFEST_DIR");
    let target_dir =
        format!("{}/wasm-bench", std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| format!("{root}/target")));
    let build = Command::new(env!("CARGO"))
        .args(["build", "--release", "--target", "wasm32-unknown-unknown", "--manifest-path"])
        .arg(format!("{root}/bench/wasm/Cargo.toml"))
        .arg("--target-dir")
        .arg(&target_dir)
        // As the Makefile builds it for the page's worker (WASM_CORE).
        .args(["--config", r#"target.wasm32-unknown-unknown.rustflags=["-C", "target-feature=+simd128"]"#])
        .stderr(Stdio::null())
        .status();
    if !matches!(build, Ok(s) if s.success()) {
        println!(
            "wasm32: skipped (the wasm32-unknown-unknown target did not build; `rustup target add wasm32-unknown-unknown`)"
        );
        return;
    }
    let wasm = format!("{target_dir}/wasm32-unknown-unknown/release/sleigh_wasm_bench.wasm");
    let out = Command::new("node").arg(format!("{root}/bench/wasm/run.mjs")).arg(&wasm).output();
    let Ok(out) = out.map_err(|e| println!("wasm32: skipped (node: {e})")) else { return };
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(&out.stdout) else {
        println!("wasm32: skipped ({})", String::from_utf8_lossy(&out.stderr).trim());
        return;
    };
    let secs = v["run_seconds"].as_f64().unwrap_or(f64::NAN);
    let rhs = v["rhs_per_second"].as_f64().unwrap_or(f64::NAN);
    println!(
        "wasm32 under node: map cells (the 16x16 level of the map above, one thread): {:.0} cells/s",
        v["map_cells_per_second"].as_f64().unwrap_or(f64::NAN)
    );
    println!(
        "wasm32 under node: panel method, a NACA 2412's numbers: {:.2} ms (target in the page: <= 15 ms)",
        v["panel_ms"].as_f64().unwrap_or(f64::NAN)
    );
    println!(
        "wasm32 under node: {:.3} ms for the run ({} evaluations), {:.1} M evaluations/s",
        secs * 1e3,
        v["evaluations"],
        rhs / 1e6
    );
    println!(
        "ratio wasm32 / native: run {:.2}x, right-hand side {:.2}x (target <= 2x)",
        secs / native_secs,
        native_rhs / rhs
    );
}
