//! Poincaré sections: the states where a run crosses a surface `column = value`
//! (in a chosen direction). Crossings are bracketed on every step's dense output
//! (sampled inside the step too, so two crossings in one step are both seen) and
//! bisected there; then the state is taken by stepping onto the crossing time from
//! the last checkpoint (the interpolant alone is up to 8 times less accurate) and
//! the time is corrected by secant steps until the surface's value there is below
//! [`SURFACE_TOL`]. The run itself is not disturbed: it goes on from its own steps.

use crate::sim::explore::sweep::RunColumn;
use crate::sim::motion::simulation::{Direction, Simulation};
use crate::sim::motion::trajectory::{MAX_STEPS, RunError, Sample, Trajectory};
use crate::sim::scenario::{Mode, Scenario};
use crate::sim::{Observables, Tolerance};

/// Largest |column − value| at a reported crossing.
pub const SURFACE_TOL: f64 = 1e-9;
/// Points per step at which the surface is looked for, besides the step's ends.
const PROBES: usize = 4;
/// Seconds of the run between checkpoints (where the exact states are stepped from).
const CHUNK: f64 = 1.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// From below the value to at or above it.
    Up,
    Down,
    Both,
}

impl Crossing {
    pub fn parse(text: &str) -> Option<Crossing> {
        match text {
            "up" => Some(Crossing::Up),
            "down" => Some(Crossing::Down),
            "both" => Some(Crossing::Both),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Crossing::Up => "up",
            Crossing::Down => "down",
            Crossing::Both => "both",
        }
    }

    /// Whether going from g(a) to g(b) (g = column − value) is such a crossing.
    fn between(self, ga: f64, gb: f64) -> bool {
        let up = ga < 0.0 && gb >= 0.0;
        let down = ga > 0.0 && gb <= 0.0;
        match self {
            Crossing::Up => up,
            Crossing::Down => down,
            Crossing::Both => up || down,
        }
    }
}

/// A section as the app records it live: the surface, the direction, and the
/// plane of two run columns its points are shown in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionSpec {
    pub surface: Surface,
    pub direction: Crossing,
    pub x: RunColumn,
    pub y: RunColumn,
}

impl Default for SectionSpec {
    /// r = 0 going up, shown in the p1–p2 plane.
    fn default() -> Self {
        let surface = Surface { column: RunColumn::R, value: 0.0 };
        Self { surface, direction: Crossing::Up, x: RunColumn::P1, y: RunColumn::P2 }
    }
}

/// The surface `column = value`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    pub column: RunColumn,
    pub value: f64,
}

impl Surface {
    /// `NAME=VALUE`, NAME a run column but t.
    pub fn parse(text: &str) -> Result<Surface, String> {
        let (name, value) = text.split_once('=').ok_or_else(|| format!("expected NAME=VALUE, got {text:?}"))?;
        let column = RunColumn::parse(name.trim()).ok_or_else(|| {
            format!(
                "{name:?} is not a run column; one of {}",
                crate::sim::explore::sweep::DEFAULT_OBSERVE.replace(',', ", ")
            )
        })?;
        let value = value
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{name}: the value must be a finite number, got {value:?}"))?;
        Ok(Surface { column, value })
    }

    fn g(&self, o: &Observables) -> f64 {
        self.column.of(o) - self.value
    }
}

/// The times in the step [t0, t1] where the run crosses `surface` in `direction`,
/// from the step's dense output `at`: probed at `PROBES` inner points (so two
/// crossings in one step are both seen) and bisected to the last bit.
pub fn crossings_in_step(
    surface: Surface,
    direction: Crossing,
    t0: f64,
    t1: f64,
    at: &mut dyn FnMut(f64) -> Observables,
) -> Vec<f64> {
    let mut found = Vec::new();
    let mut g = |t: f64| surface.g(&at(t));
    let mut prev = (t0, g(t0));
    for k in 1..=PROBES + 1 {
        let t = if k == PROBES + 1 { t1 } else { t0 + (t1 - t0) * k as f64 / (PROBES + 1) as f64 };
        let gt = g(t);
        if direction.between(prev.1, gt) {
            let (mut lo, mut hi, glo) = (prev.0, t, prev.1);
            for _ in 0..80 {
                let m = 0.5 * (lo + hi);
                if g(m) * glo > 0.0 { lo = m } else { hi = m }
            }
            found.push(hi);
        }
        prev = (t, gt);
    }
    found
}

/// `s`'s sleigh from t = 0 forward up to `t_end`, once the scenario, the
/// tolerance and the end time are checked.
fn forward_to(s: &Scenario, t_end: f64, tol: Tolerance) -> Result<Simulation, RunError> {
    s.validate()?;
    tol.validate()?;
    crate::sim::explore::sweep::check_t_end(t_end)?;
    let mut sim = Simulation::of(s, Direction::Forward, t_end, tol);
    sim.set_max_steps(MAX_STEPS);
    Ok(sim)
}

/// What `sleigh section --surface TEXT --direction DIR` (and `sleigh.section`)
/// takes the crossings on: a surface crossed in a direction, or `phase=PHI`, the
/// stroboscopic section once a gait period (the direction then does not apply).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SectionOn {
    Surface(Surface, Crossing),
    Phase(f64),
}

impl SectionOn {
    /// Parses the two texts; errors name `surface` or `direction`.
    pub fn parse(surface: &str, direction: &str) -> Result<SectionOn, crate::sim::FieldError> {
        use crate::sim::FieldError;
        if let Some(phase) = surface.trim().strip_prefix("phase=") {
            let phi = phase.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                FieldError::new("surface", format!("phase must be a finite number of radians, got {phase:?}"))
            })?;
            return Ok(SectionOn::Phase(phi));
        }
        let on = Surface::parse(surface).map_err(|e| FieldError::new("surface", e))?;
        let way = Crossing::parse(direction)
            .ok_or_else(|| FieldError::new("direction", format!("must be up, down or both, got {direction:?}")))?;
        Ok(SectionOn::Surface(on, way))
    }

    /// The first `count` crossings (or gait periods) forward from 0 up to `t_end`.
    pub fn run(self, s: &Scenario, count: usize, t_end: f64, tol: Tolerance) -> Result<Trajectory, RunError> {
        match self {
            SectionOn::Surface(on, way) => section(s, on, way, count, t_end, tol),
            SectionOn::Phase(phi) => stroboscopic(s, phi, count, t_end, tol),
        }
    }
}

/// The first `count` crossings of `surface` forward from t = 0 up to `t_end`.
pub fn section(
    s: &Scenario,
    surface: Surface,
    direction: Crossing,
    count: usize,
    t_end: f64,
    tol: Tolerance,
) -> Result<Trajectory, RunError> {
    let mut sim = forward_to(s, t_end, tol)?;
    let mut samples = Vec::new();
    while sim.t() < t_end && samples.len() < count {
        let checkpoint = sim.clone();
        let mut found: Vec<f64> = Vec::new();
        let mut on_step = |t0: f64, t1: f64, at: &mut dyn FnMut(f64) -> Observables| {
            found.extend(crossings_in_step(surface, direction, t0, t1, at));
        };
        let until = (sim.t() + CHUNK).min(t_end);
        sim.advance_to_observed(until, &mut on_step)?;
        // The stepper runs up to a step ahead of `until`: a crossing found there is
        // kept (that step is not observed again), and stepped onto from here too.
        found.retain(|&t| t > checkpoint.t());
        for t in found {
            if samples.len() == count {
                break;
            }
            let (t, o, r_target) = settle(&checkpoint, surface, t)?;
            samples.push(Sample::of(s, t, o, r_target));
        }
    }
    Ok(Trajectory { samples, columns: crate::sim::motion::csv::Columns::of(s), stats: sim.stats() })
}

/// The stroboscopic section of a periodically driven sleigh: its state once a
/// gait period, at times `(k + phase / 2 pi) P` after 0 (`--surface phase=0`),
/// each stepped onto exactly.
pub fn stroboscopic(
    s: &Scenario,
    phase: f64,
    count: usize,
    t_end: f64,
    tol: Tolerance,
) -> Result<Trajectory, RunError> {
    let mut sim = forward_to(s, t_end, tol)?;
    let period = crate::sim::explore::cycle::period(s)?;
    let offset = phase.rem_euclid(std::f64::consts::TAU) / std::f64::consts::TAU;
    let mut samples = Vec::new();
    for k in 0.. {
        let t = (k as f64 + offset) * period;
        if samples.len() == count || t > t_end {
            break;
        }
        if t <= 0.0 {
            continue;
        }
        sim.advance_to_exactly(t)?;
        samples.push(Sample::of(s, t, sim.observe(), sim.r_target()));
    }
    Ok(Trajectory { samples, columns: crate::sim::motion::csv::Columns::of(s), stats: sim.stats() })
}

/// The state on the surface near `t`: stepped onto from the checkpoint, the time
/// corrected by secant steps on the surface's value.
fn settle(checkpoint: &Simulation, surface: Surface, t: f64) -> Result<(f64, Observables, Option<f64>), RunError> {
    let exact = |t: f64| -> Result<(Observables, Option<f64>), RunError> {
        let mut c = checkpoint.clone();
        c.advance_to_exactly(t)?;
        Ok((c.observe(), c.r_target()))
    };
    let (mut t1, (mut o1, mut r1)) = (t, exact(t)?);
    let mut g1 = surface.g(&o1);
    let mut t0 = t + 1e-7;
    let mut g0 = surface.g(&exact(t0)?.0);
    for _ in 0..8 {
        if g1.abs() <= 0.01 * SURFACE_TOL || g1 == g0 {
            break;
        }
        let t2 = t1 - g1 * (t1 - t0) / (g1 - g0);
        if !(t2.is_finite() && t2 > checkpoint.t()) {
            break;
        }
        (t0, g0) = (t1, g1);
        t1 = t2;
        (o1, r1) = exact(t1)?;
        g1 = surface.g(&o1);
    }
    Ok((t1, o1, r1))
}

/// The reduced numbers a seed can set: (p1, p2, r, r_dot), by run column.
const REDUCED: [&str; 4] = ["p1", "p2", "r", "r_dot"];

/// A free-mode sleigh on the section at a point of its plane with energy
/// `energy` (interactive_poincaresos's click): the surface fixes one of p1, p2, r
/// and r_dot, the plane two others, and the energy the last, found by a scan and
/// bisection. Of the states found, the first that crosses in the section's
/// direction is taken. Errors say why there is none.
pub fn seed(
    base: &Scenario,
    surface: Surface,
    direction: Crossing,
    plane: (RunColumn, RunColumn),
    at: (f64, f64),
    energy: f64,
) -> Result<crate::sim::Initial, String> {
    if matches!(base.mode, Mode::Driven(_)) {
        return Err("in driven mode the actuator adds and takes energy, so a point of the section does not fix \
                    a state of one energy; seeding works in free mode"
            .into());
    }
    let names = [surface.column.name(), plane.0.name(), plane.1.name()];
    let Some(unknown) = REDUCED.iter().find(|n| !names.contains(n)) else {
        return Err("the surface and the plane must be three different ones of p1, p2, r, r_dot".into());
    };
    if names.iter().any(|n| !REDUCED.contains(n))
        || names[0] == names[1]
        || names[1] == names[2]
        || names[0] == names[2]
    {
        return Err(format!(
            "seeding needs the surface and the plane among p1, p2, r, r_dot (got {})",
            names.join(", ")
        ));
    }
    let model = crate::sim::Model::new(base.params);
    let mut initial = base.initial;
    // The reduced numbers are initial conditions: set them through their table.
    let set = |i: &mut crate::sim::Initial, name: &str, v: f64| {
        if let Some(f) = crate::sim::scenario::INITIAL.iter().find(|f| f.name == name) {
            (f.set)(i, v);
        }
    };
    set(&mut initial, names[0], surface.value);
    set(&mut initial, names[1], at.0);
    set(&mut initial, names[2], at.1);
    let drive = if base.params.m > 0.0 { crate::sim::Drive::Spring } else { crate::sim::Drive::Held };
    let state = |i: &crate::sim::Initial| {
        model.state_from_momenta(0.0, &drive, (i.x, i.y, i.theta), (i.r, i.r_dot), (i.p1, i.p2), (i.psi, i.psi_dot))
    };
    let g = |v: f64| {
        let mut i = initial;
        set(&mut i, unknown, v);
        model.observe(0.0, &state(&i), &drive).energy - energy
    };
    // The energy grows without bound in every reduced number: scan outwards.
    let scale = (energy.abs().max(1e-3)).sqrt() * 10.0 + 10.0;
    let n = 4000;
    let mut roots = Vec::new();
    let mut prev = (-scale, g(-scale));
    for k in 1..=n {
        let v = -scale + 2.0 * scale * k as f64 / n as f64;
        let gv = g(v);
        if prev.1 == 0.0 || prev.1 * gv < 0.0 {
            let (mut lo, mut hi) = (prev.0, v);
            for _ in 0..100 {
                let m = 0.5 * (lo + hi);
                if g(m) * g(lo) > 0.0 { lo = m } else { hi = m }
            }
            roots.push(0.5 * (lo + hi));
        }
        prev = (v, gv);
    }
    if roots.is_empty() {
        return Err(format!(
            "no state of energy {energy:.6} has {} = {:.4}, {} = {:.4} on this section",
            names[1], at.0, names[2], at.1
        ));
    }
    // The one crossing the surface the section's way.
    let rate = |v: f64| {
        let mut i = initial;
        set(&mut i, unknown, v);
        let y = state(&i);
        let d = model.rhs(0.0, &y, &drive);
        let o = model.observe(0.0, &y, &drive);
        match names[0] {
            "p1" => d[crate::sim::model::dynamics::slot::P1],
            "p2" => d[crate::sim::model::dynamics::slot::P2],
            "r" => o.r_dot,
            _ => f64::NAN,
        }
    };
    let fits = |v: &&f64| {
        let r = rate(**v);
        r.is_nan() || direction.between(-r.signum(), r.signum()) || direction == Crossing::Both
    };
    let v = roots.iter().find(fits).ok_or_else(|| "the states of that energy there cross the other way".to_string())?;
    set(&mut initial, unknown, *v);
    Ok(initial)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    #[test]
    fn surfaces_and_directions_parse() {
        let s = Surface::parse("p1=0.5").unwrap();
        assert_eq!((s.column.name(), s.value), ("p1", 0.5));
        assert!(Surface::parse("t=0").is_err(), "time is not a surface");
        assert!(Surface::parse("r=inf").is_err());
        assert!(Crossing::Up.between(-1.0, 0.0) && !Crossing::Up.between(1.0, -1.0));
        assert!(Crossing::Both.between(1.0, -1.0) && Crossing::parse("sideways").is_none());
    }

    /// Every crossing lies on the surface, in the direction asked, in time order,
    /// and none is missed against a fine sampling of the same run.
    #[test]
    fn crossings_are_on_the_surface_and_none_is_missed() {
        let s = presets::find("fig-3.4.15").unwrap().scenario;
        let tol = Tolerance::new(1e-10, 1e-12);
        let surface = Surface::parse("r=0").unwrap();
        let got = section(&s, surface, Crossing::Up, 1000, 60.0, tol).unwrap();
        assert!(got.samples.len() > 5);
        for w in got.samples.windows(2) {
            assert!(w[0].t < w[1].t);
        }
        for c in &got.samples {
            assert!(c.obs.r.abs() <= SURFACE_TOL, "t = {}: r = {}", c.t, c.obs.r);
            assert!(c.obs.r_dot > 0.0, "going up");
        }
        // An independent bracketing on fine steps of a whole run.
        let mut fine = s.clone();
        fine.t_start = 0.0;
        fine.t_end = 60.0;
        fine.samples =
            Some(crate::sim::scenario::Samples::Grid(crate::sim::scenario::Grid { from: 0.0, to: 60.0, every: 0.001 }));
        let run = crate::sim::run(&fine, tol).unwrap();
        let brackets: Vec<f64> = run
            .samples
            .windows(2)
            .filter(|w| w[0].obs.r < 0.0 && w[1].obs.r >= 0.0)
            .map(|w| w[0].t + (w[1].t - w[0].t) * (-w[0].obs.r) / (w[1].obs.r - w[0].obs.r))
            .collect();
        assert_eq!(brackets.len(), got.samples.len());
        for (b, c) in brackets.iter().zip(&got.samples) {
            assert!((b - c.t).abs() < 1e-6, "{b} vs {}", c.t);
        }
        let both = section(&s, surface, Crossing::Both, 3, 60.0, tol).unwrap();
        assert_eq!(both.samples.len(), 3, "stops at the count");
    }

    /// A seed at a crossing's own point is that crossing's state: clicking where
    /// the orbit passed starts the same orbit.
    #[test]
    fn a_seed_at_a_crossing_is_that_crossing() {
        let s = presets::find("fig-3.4.7").unwrap().scenario;
        let tol = Tolerance::new(1e-10, 1e-12);
        let surface = Surface::parse("r=0").unwrap();
        let crossings = section(&s, surface, Crossing::Up, 3, 100.0, tol).unwrap();
        let c = crossings.samples[2].obs;
        let plane = (RunColumn::parse("p1").unwrap(), RunColumn::parse("p2").unwrap());
        let i = seed(&s, surface, Crossing::Up, plane, (c.p1, c.p2), c.energy).unwrap();
        assert!((i.r_dot - c.r_dot).abs() < 1e-9, "{} vs {}", i.r_dot, c.r_dot);
        assert_eq!((i.p1, i.p2, i.r), (c.p1, c.p2, 0.0));
        let far = seed(&s, surface, Crossing::Up, plane, (50.0, 50.0), c.energy).unwrap_err();
        assert!(far.contains("no state of energy"), "{far}");
        let driven = presets::find("fig-4.2.1").unwrap().scenario;
        assert!(seed(&driven, surface, Crossing::Up, plane, (1.0, 1.0), 1.0).unwrap_err().contains("driven mode"));
    }
}
