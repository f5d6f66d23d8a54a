//! `sleigh._core`: the simulation core behind the `sleigh` Python package.
//!
//! Every function takes the scenario as the JSON the CLI reads and returns the
//! CLI's own bytes (CSV or JSON text), so the package and `sleigh` agree to the
//! last bit; `table` turns a CSV into NumPy columns (Rust's correctly rounded
//! parse of Rust's shortest round-trip print: the same f64s). Long calls run on
//! a thread of their own with the GIL released, while the calling thread checks
//! for Ctrl-C and reports progress every [`POLL`].

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::Duration;

use chaplygin_sleigh::sim::explore::cycle::{self as cycles, CycleError};
use chaplygin_sleigh::sim::explore::section::SectionOn;
use chaplygin_sleigh::sim::explore::sweep::{DEFAULT_OBSERVE, Observable, Sweep, Target, Vary};
use chaplygin_sleigh::sim::model::body_report;
use chaplygin_sleigh::sim::scenario::{presets as preset_list, target};
use chaplygin_sleigh::sim::steer as steering;
use chaplygin_sleigh::sim::{self, FieldError, RunError, Scenario, Tolerance, motion::csv};
use glam::DVec2;
use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;

create_exception!(
    _core,
    SleighError,
    PyValueError,
    "Bad input. The message starts with the field's full path (`params.A: must be in ...`)."
);
create_exception!(
    _core,
    IntegrationError,
    SleighError,
    "The scenario was valid but its integration failed (the CLI's exit status 1)."
);

/// How often a long call looks up from its work: Ctrl-C and progress.
const POLL: Duration = Duration::from_millis(50);

fn bad(message: impl Into<String>) -> PyErr {
    SleighError::new_err(message.into())
}

fn field(e: FieldError) -> PyErr {
    bad(e.to_string())
}

fn run_error(e: RunError) -> PyErr {
    match e {
        RunError::Invalid(e) => field(e),
        e => IntegrationError::new_err(e.to_string()),
    }
}

fn load(json: &str) -> PyResult<Scenario> {
    Scenario::from_json(json).map_err(field)
}

/// The tolerance, each number defaulting to `default`'s, checked and named.
fn tolerance(rtol: Option<f64>, atol: Option<f64>, default: Tolerance) -> PyResult<Tolerance> {
    let tol = Tolerance::new(rtol.unwrap_or(default.rtol), atol.unwrap_or(default.atol));
    tol.validate().map_err(field)?;
    Ok(tol)
}

/// What a long call shares with the thread that waits on it.
#[derive(Default)]
struct Control {
    cancel: AtomicBool,
    done: AtomicUsize,
}

impl Control {
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
    fn tick(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }
}

/// Runs `work` on a thread of its own with the GIL released. Every [`POLL`]
/// the calling thread takes the GIL back to call `progress(done, total)` and
/// to check for signals: Ctrl-C raises `KeyboardInterrupt` at once and tells
/// the work to stop (a sweep stops after the cells in flight; a single run
/// finishes on its own and is dropped).
fn interruptible<R: Send + 'static>(
    py: Python<'_>,
    total: usize,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Control) -> R + Send + 'static,
) -> PyResult<R> {
    let control = Arc::new(Control::default());
    let (tx, mut rx) = mpsc::channel();
    let shared = Arc::clone(&control);
    std::thread::Builder::new()
        .name("sleigh".into())
        .spawn(move || {
            let _ = tx.send(work(&shared));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
    let mut reported = usize::MAX;
    loop {
        // The receiver travels into the GIL-free closure and back (it is Send, not Sync).
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        let stop = |e: PyErr| {
            control.cancel.store(true, Ordering::Relaxed);
            e
        };
        if let Some(callback) = progress {
            let done = control.done.load(Ordering::Relaxed).min(total);
            let done = if got.is_ok() { total } else { done };
            if done != reported {
                callback.call1((done, total)).map_err(stop)?;
                reported = done;
            }
        }
        match got {
            Ok(r) => return Ok(r),
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err("the computation stopped unexpectedly (a bug: please report it)"));
            }
        }
        py.check_signals().map_err(stop)?;
    }
}

/// The presets as (name, title) pairs, in the CLI's order.
#[pyfunction]
fn presets() -> Vec<(String, String)> {
    preset_list::all().iter().map(|p| (p.name.to_string(), p.description.to_string())).collect()
}

/// A preset's scenario as JSON (`sleigh show --preset NAME`).
#[pyfunction]
fn preset(name: &str) -> PyResult<String> {
    let p = preset_list::find(name)
        .ok_or_else(|| bad(format!("preset: no preset named {name:?}; sleigh.presets() lists them")))?;
    Ok(p.scenario.to_json_pretty())
}

/// The name of the CLI's default preset for `what` (run, cycle, steer).
#[pyfunction]
fn default_preset(what: &str) -> &'static str {
    match what {
        "cycle" => preset_list::ROTOR_PRESET,
        "steer" => "fig-4.4.1",
        _ => preset_list::DEFAULT_PRESET,
    }
}

/// The scenario checked, as the CLI would read it, written back as JSON.
#[pyfunction]
fn check(json: &str) -> PyResult<String> {
    Ok(load(json)?.to_json_pretty())
}

/// The scenario with one number set by its path or bare key: the number is
/// checked against its range here, the whole scenario by [`check`] once every
/// value is in (one value may only make sense with the next, as t_end and samples).
#[pyfunction]
fn set_number(json: &str, key: &str, value: f64) -> PyResult<String> {
    let mut s: Scenario = serde_json::from_str(json).map_err(|e| bad(format!("scenario: {e}")))?;
    let t = Target::parse(key).ok_or_else(|| {
        bad(format!("{key}: not a scenario number; one of {} (or its path, e.g. params.alpha)", target::names()))
    })?;
    t.allowed().check(value).map_err(|e| bad(format!("{}: {e}", t.path())))?;
    t.set(&mut s, value);
    Ok(s.to_json_pretty())
}

/// `sleigh run`: the trajectory as the CLI's CSV.
#[pyfunction]
#[pyo3(signature = (json, rtol=None, atol=None))]
fn run(py: Python<'_>, json: &str, rtol: Option<f64>, atol: Option<f64>) -> PyResult<String> {
    let s = load(json)?;
    let tol = tolerance(rtol, atol, Tolerance::default())?;
    let traj = interruptible(py, 1, None, move |_| sim::run(&s, tol))?.map_err(run_error)?;
    csv_text(|w| csv::write(w, &traj))
}

fn csv_text(f: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>) -> PyResult<String> {
    let mut out = Vec::new();
    f(&mut out).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    String::from_utf8(out).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The sweep a call describes, checked as `sleigh sweep` checks its flags.
fn sweep_of(
    json: &str,
    vary: Vec<String>,
    observe: Option<&str>,
    t_end: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
) -> PyResult<Sweep> {
    let base = load(json)?;
    if vary.is_empty() {
        return Err(bad("vary: give at least one key, e.g. vary={\"alpha\": (-3.14, 3.14, 64)}"));
    }
    let vary = vary.iter().map(|v| Vary::parse(v).map_err(|e| bad(format!("vary: {e}")))).collect::<PyResult<_>>()?;
    let observe =
        Observable::parse_list(observe.unwrap_or(DEFAULT_OBSERVE)).map_err(|e| bad(format!("observe: {e}")))?;
    let tol = tolerance(rtol, atol, Tolerance::default())?;
    let sweep = Sweep { t_end: t_end.unwrap_or(base.t_end), base, vary, observe, tol };
    sweep.validate().map_err(|e| bad(format!("{}: {}", e.field.replace('-', "_"), e.message)))?;
    if sweep.len() > 1 << 32 {
        return Err(bad(format!("vary: {} cells is more than a sweep can hold (2^32)", sweep.len())));
    }
    Ok(sweep)
}

/// How many cells the sweep has (for splitting it into chunks).
#[pyfunction]
#[pyo3(signature = (json, vary, observe=None, t_end=None, rtol=None, atol=None))]
fn sweep_len(
    json: &str,
    vary: Vec<String>,
    observe: Option<&str>,
    t_end: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
) -> PyResult<(usize, String)> {
    let sweep = sweep_of(json, vary, observe, t_end, rtol, atol)?;
    Ok((sweep.len(), sweep.header()))
}

/// `sleigh sweep`: rows `start..end` of the grid (all of it by default) as the
/// CLI's CSV lines, with the header line when `header`.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (json, vary, observe=None, t_end=None, rtol=None, atol=None, threads=None, start=None, end=None, header=true, progress=None))]
fn sweep(
    py: Python<'_>,
    json: &str,
    vary: Vec<String>,
    observe: Option<&str>,
    t_end: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    threads: Option<usize>,
    start: Option<usize>,
    end: Option<usize>,
    header: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let sweep = sweep_of(json, vary, observe, t_end, rtol, atol)?;
    let n = sweep.len();
    let (start, end) = (start.unwrap_or(0), end.unwrap_or(n));
    if start > end || end > n {
        return Err(bad(format!("rows: {start}..{end} is not within the sweep's 0..{n}")));
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    match threads {
        Some(0) => return Err(bad("threads: must be at least 1")),
        Some(t) => pool = pool.num_threads(t),
        None => {}
    }
    let pool = pool.build().map_err(|e| PyRuntimeError::new_err(format!("threads: {e}")))?;
    let rows = interruptible(py, end - start, progress.as_ref(), move |control| {
        pool.install(|| {
            (start..end)
                .into_par_iter()
                .map(|i| {
                    if control.cancelled() {
                        return None;
                    }
                    let row = sweep.row(i);
                    control.tick();
                    Some(row)
                })
                .collect::<Option<Vec<String>>>()
                .map(|rows| (sweep.header(), rows))
        })
    })?;
    let Some((head, rows)) = rows else { return Err(PyRuntimeError::new_err("the sweep was cancelled")) };
    let mut text = String::new();
    if header {
        text.push_str(&head);
        text.push('\n');
    }
    for row in rows {
        text.push_str(&row);
        text.push('\n');
    }
    Ok(text)
}

/// `sleigh section`: the crossings as the CLI's CSV (`phase=PHI`: once a gait period).
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (json, surface="r=0", direction="up", count=100, t_end=None, rtol=None, atol=None))]
fn section(
    py: Python<'_>,
    json: &str,
    surface: &str,
    direction: &str,
    count: usize,
    t_end: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
) -> PyResult<String> {
    let s = load(json)?;
    if count == 0 {
        return Err(bad("count: must be at least 1"));
    }
    let tol = tolerance(rtol, atol, Tolerance::default())?;
    let t_end = t_end.unwrap_or(s.t_end);
    let named = |e: RunError| match e {
        RunError::Invalid(e) if e.field == "t-end" => bad(format!("t_end: {}", e.message)),
        e => run_error(e),
    };
    let on = SectionOn::parse(surface, direction).map_err(field)?;
    let traj = interruptible(py, 1, None, move |_| on.run(&s, count, t_end, tol))?.map_err(named)?;
    csv_text(|w| csv::write(w, &traj))
}

/// `sleigh shape`: the body's numbers as the CLI's JSON.
#[pyfunction]
fn shape(json: &str) -> PyResult<String> {
    let s = load(json)?;
    serde_json::to_string_pretty(&body_report::report(&s.params)).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// `sleigh cycle`: the periodic steady state as the CLI's JSON.
#[pyfunction]
#[pyo3(signature = (json, transient=None, rtol=None, atol=None))]
fn cycle(py: Python<'_>, json: &str, transient: Option<f64>, rtol: Option<f64>, atol: Option<f64>) -> PyResult<String> {
    let s = load(json)?;
    let tol = tolerance(rtol, atol, Tolerance::new(1e-12, 1e-14))?;
    let c = interruptible(py, 1, None, move |_| cycles::find(&s, transient, tol))?.map_err(|e| match e {
        CycleError::Invalid(e) => field(e),
        e => IntegrationError::new_err(e.to_string()),
    })?;
    Ok(c.to_json_pretty())
}

/// `sleigh steer`: each goal from the start (or a route of waypoints in one
/// run), as JSON: one object per goal and the CLI's summary numbers.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (json, goals=None, route=false, random=8, seed=1, capture=0.5, t_max=600.0, r_min=None, r_max=None, rate=None, max_work=None, planner="pump", progress=None))]
fn steer(
    py: Python<'_>,
    json: &str,
    goals: Option<Vec<(f64, f64)>>,
    route: bool,
    random: usize,
    seed: u64,
    capture: f64,
    t_max: f64,
    r_min: Option<f64>,
    r_max: Option<f64>,
    rate: Option<f64>,
    max_work: Option<f64>,
    planner: &str,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let s = load(json)?;
    steering::check_steerable(&s.params, &s.rotor_drive).map_err(field)?;
    // The core checks what the command line checks; the messages name keywords.
    let asked = steering::request::Request { t_max, max_work, r_min, r_max, rate, capture, planner };
    let config = asked.config(&s).map_err(field)?;
    let start = DVec2::new(s.initial.x, s.initial.y);
    let goals: Vec<DVec2> = match goals {
        Some(g) => {
            let g: Vec<[f64; 2]> = g.into_iter().map(|(x, y)| [x, y]).collect();
            steering::request::given_goals("goals", &g).map_err(field)?
        }
        None => steering::request::seeded_goals(random, seed, start).map_err(field)?,
    };
    let n = goals.len();
    let tol = Tolerance::default();
    let outcomes = interruptible(py, if route { 1 } else { n }, progress.as_ref(), move |control| {
        if route {
            return steering::steer_route(&s, &goals, config, t_max, tol, max_work).map(Some);
        }
        let mut out = Vec::new();
        for &goal in &goals {
            if control.cancelled() {
                return Ok(None);
            }
            out.push(steering::steer_route(&s, &[goal], config, t_max, tol, max_work)?.remove(0));
            control.tick();
        }
        Ok(Some(out))
    })?
    .map_err(field)?;
    let Some(outcomes) = outcomes else { return Err(PyRuntimeError::new_err("steering was cancelled")) };
    let plan_ms: Vec<f64> = outcomes.iter().flat_map(|o| o.plan_ms.iter().copied()).collect();
    let each: Vec<serde_json::Value> = outcomes
        .iter()
        .map(|o| {
            serde_json::json!({
                "goal": [o.goal.x, o.goal.y],
                "distance": o.goal.distance(start),
                "reached": o.reached,
                "closest": o.closest,
                "replans": o.plan_ms.len(),
                "target_range": [o.target_range.0, o.target_range.1],
                "target_rate": o.target_rate,
                "work_net": o.work_net,
                "work_gross": o.work_gross,
                "budget_spent": o.budget_spent,
                "pumped_until": o.pumped_until,
                "strokes": o.stroke_windows,
            })
        })
        .collect();
    let out = serde_json::json!({
        "goals": each,
        "success": outcomes.iter().filter(|o| o.reached.is_some()).count(),
        "total": outcomes.len(),
        "median_time": steering::median_time(&outcomes, t_max),
        "plan_ms": steering::median(&plan_ms),
    });
    Ok(out.to_string())
}

/// The held-mass limit the app draws: where the sleigh, run to `t`, settles
/// if the mass is held at its r from then on, as JSON (`{"circle": {"center",
/// "radius"}}` with a signed radius, `{"line": {"point", "direction"}}`, or
/// null when it is at rest or has not settled).
#[pyfunction]
#[pyo3(signature = (json, t=0.0, rtol=None, atol=None))]
fn held_mass(py: Python<'_>, json: &str, t: f64, rtol: Option<f64>, atol: Option<f64>) -> PyResult<String> {
    use chaplygin_sleigh::sim::motion::limit::{Limit, predict_limit};
    let s = load(json)?;
    if !(t.is_finite() && (0.0..=s.t_end).contains(&t)) {
        return Err(bad(format!("t: must be in [0, t_end = {}], got {t}", s.t_end)));
    }
    let tol = tolerance(rtol, atol, Tolerance::default())?;
    let limit = interruptible(py, 1, None, move |_| {
        let mut sim = sim::Simulation::forward(&s, tol);
        sim.advance_to(t).map_err(|e| e.to_string())?;
        Ok::<_, String>(predict_limit(&sim, sim.observe().r))
    })?
    .map_err(IntegrationError::new_err)?;
    let out = match limit {
        Some(Limit::Circle { center, radius }) => {
            serde_json::json!({"circle": {"center": [center.x, center.y], "radius": radius}})
        }
        Some(Limit::Line { point, direction }) => {
            serde_json::json!({"line": {"point": [point.x, point.y], "direction": [direction.x, direction.y]}})
        }
        None => serde_json::Value::Null,
    };
    Ok(out.to_string())
}

/// A CSV of the CLI's as (names, columns): NumPy float64 arrays, and a list of
/// strings for the `error` column.
#[pyfunction]
fn table<'py>(py: Python<'py>, csv: &str) -> PyResult<(Vec<String>, Vec<Bound<'py, PyAny>>)> {
    let mut lines = csv.lines();
    let names: Vec<String> = lines.next().unwrap_or_default().split(',').map(str::to_string).collect();
    let mut numbers: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut texts: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    let is_text: Vec<bool> = names.iter().map(|n| n == "error").collect();
    for (row, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(PyRuntimeError::new_err(format!(
                "row {row}: {} cells for {} columns",
                cells.len(),
                names.len()
            )));
        }
        for (k, cell) in cells.into_iter().enumerate() {
            if is_text[k] {
                texts[k].push(cell.to_string());
            } else if cell.is_empty() {
                // A failed sweep cell leaves its observables empty.
                numbers[k].push(f64::NAN);
            } else {
                let v = cell
                    .parse::<f64>()
                    .map_err(|e| PyRuntimeError::new_err(format!("row {row}, {}: {e}", names[k])))?;
                numbers[k].push(v);
            }
        }
    }
    let mut cols = Vec::with_capacity(names.len());
    for k in 0..names.len() {
        if is_text[k] {
            cols.push(PyList::new(py, std::mem::take(&mut texts[k]))?.into_any());
        } else {
            cols.push(PyArray1::from_vec(py, std::mem::take(&mut numbers[k])).into_any());
        }
    }
    Ok((names, cols))
}

/// The module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SleighError", m.py().get_type::<SleighError>())?;
    m.add("IntegrationError", m.py().get_type::<IntegrationError>())?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset, m)?)?;
    m.add_function(wrap_pyfunction!(default_preset, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(set_number, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_len, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(section, m)?)?;
    m.add_function(wrap_pyfunction!(shape, m)?)?;
    m.add_function(wrap_pyfunction!(cycle, m)?)?;
    m.add_function(wrap_pyfunction!(steer, m)?)?;
    m.add_function(wrap_pyfunction!(held_mass, m)?)?;
    m.add_function(wrap_pyfunction!(table, m)?)?;
    Ok(())
}
