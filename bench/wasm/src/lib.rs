//! Exports the benchmark's workloads as plain functions (no wasm-bindgen), so Node
//! can time them with nothing but WebAssembly.instantiate.

use chaplygin_sleigh::sim::{Drive, Model, Tolerance, motion::trajectory::integrate_forward, scenario::presets};
use std::hint::black_box;

/// fig-3.4.14's run over [0, 2000] at rtol 1e-10; returns the evaluation count
/// (negative on failure).
#[unsafe(no_mangle)]
pub extern "C" fn run_fig_3_4_14() -> f64 {
    let Some(p) = presets::find("fig-3.4.14") else { return -1.0 };
    match integrate_forward(&p.scenario, 2000.0, Tolerance::new(1e-10, 1e-12)) {
        Ok((_, stats)) => stats.evaluations as f64,
        Err(_) => -2.0,
    }
}

/// `n` right-hand-side evaluations on a fig-3.4.14 state, each whole vector
/// observed (as natively); returns a checksum.
#[unsafe(no_mangle)]
pub extern "C" fn rhs_loop(n: u32) -> f64 {
    let Some(p) = presets::find("fig-3.4.14") else { return -1.0 };
    let model = Model::new(p.scenario.params);
    let mut y = [0.1, 0.2, 0.3, 1.0, 0.5, 0.5, 0.1, 0.0, 0.0, 0.0, 0.0];
    let mut sum = 0.0;
    for _ in 0..n {
        let d = model.rhs(0.0, black_box(&y), &Drive::Spring);
        sum += black_box(d).iter().sum::<f64>();
        y[2] += 1e-9;
    }
    sum
}

/// The 16×16 level of the parameter map the native benchmark times (fig-3.4.15,
/// net displacement over alpha × a, T = 200); returns the cells computed
/// (negative on failure).
#[unsafe(no_mangle)]
pub extern "C" fn map_cells() -> f64 {
    use chaplygin_sleigh::sim::explore::map::{Axis, Map, MapSpec};
    use chaplygin_sleigh::sim::explore::sweep::{Observable, Target};
    let (Some(p), Some(alpha), Some(a)) = (presets::find("fig-3.4.15"), Target::parse("alpha"), Target::parse("a"))
    else {
        return -1.0;
    };
    let spec = MapSpec {
        x: Axis { target: alpha, from: -std::f64::consts::PI, to: std::f64::consts::PI },
        y: Axis { target: a, from: -1.0, to: 1.0 },
        observe: Observable::Net,
        t_end: 200.0,
    };
    let mut map = Map::new(p.scenario, spec, Tolerance::default());
    let mut cells = 0;
    while map.shown().is_none() {
        cells += map.step(&mut || true);
    }
    cells as f64
}

/// A NACA 2412 foil's numbers (the panel method at its default resolution), for
/// chord `chord` (vary it so nothing is reused); returns F_22 (negative on failure).
#[unsafe(no_mangle)]
pub extern "C" fn panel_foil(chord: f64) -> f64 {
    use chaplygin_sleigh::sim::model::shape::{Body, Naca4, Shape, intern};
    let foil = Body::Naca4(Naca4 { code: Some("2412".into()), thickness: None, camber: None, camber_at: None, chord });
    match intern(&foil) {
        Ok(r) => match r.shape {
            Shape::Outline { f, .. } => f[2][2],
            _ => -2.0,
        },
        Err(_) => -1.0,
    }
}
