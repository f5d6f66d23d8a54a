//! Whether to pump energy in before steering, and for how long: [`PumpSearch`]
//! plays candidate swings of the mass ahead and prices each pumping time with
//! the held-mass estimate of the rest (docs/STEERING.md, *Pumping only for far
//! goals*). The strokes that then replace the swing are `strokes.rs`.

use glam::DVec2;

use super::{Controller, PREDICTION_STEPS, Prediction, SAMPLE_DT, position};
use crate::sim::model::actuator::TargetPath;
use crate::sim::motion::simulation::Simulation;

/// The pumping swings tried: from r_min to this fraction of the bounds' span
/// and back, every so many seconds (the best measured on fig-4.4.1; STEERING.md).
const PUMP_SWINGS: [(f64, f64); 2] = [(0.5, 6.0), (0.42, 4.0)];
/// Pumping times tried, seconds (steering at once is always a candidate).
const PUMP_TIMES: [f64; 8] = [25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0, 200.0];
/// The most simulated seconds of a swing one step of the pumping search plays,
/// so a frame's planning budget is overshot by little (a step is about 0.1 ms
/// natively).
const PUMP_STEP: f64 = 5.0;
/// Goals the walk puts nearer than this many seconds are steered to at once,
/// without trying the swings: on fig-4.4.1's 32 goals pumping paid for every
/// goal above it and lost for most below, where the walk's estimate runs 1.1 to
/// 2.4 times long (STEERING.md).
const PUMP_WALK_MIN: f64 = 280.0;

/// [`Planner::Pump`](super::Planner::Pump)'s search, a step at a time so the app can spread it over
/// frames: for each swing, for each pumping time, the swing played on to that
/// time from a snapshot, then the mass held half a period and the closed form's
/// estimate of the rest. The best total so far is kept, with its plan.
#[derive(Clone, Debug)]
pub(super) struct PumpSearch {
    pub(super) t0: f64,
    from: Simulation,
    swings: Vec<(f64, f64)>,
    swing: Option<Swing>,
    best_cost: f64,
    pub(super) best: Option<Prediction>,
    pub(super) ms: f64,
    /// Frames (calls) that took a step.
    pub(super) frames: usize,
}

/// One swing being played ahead: its commands, the path so far, and the next
/// of [`PUMP_TIMES`] to stop at.
#[derive(Clone, Debug)]
struct Swing {
    s: Simulation,
    half: f64,
    commands: Vec<[f64; 2]>,
    points: Vec<DVec2>,
    next: usize,
}

impl PumpSearch {
    pub(super) fn new(ctl: &Controller, sim: &Simulation) -> Self {
        let best_cost = ctl.estimate_to_go(sim);
        let mut swings = if best_cost < PUMP_WALK_MIN { Vec::new() } else { PUMP_SWINGS.to_vec() };
        swings.reverse();
        Self { t0: sim.t(), from: sim.clone(), swings, swing: None, best_cost, best: None, ms: 0.0, frames: 0 }
    }

    /// One step (a swing set up, or played on for at most [`PUMP_STEP`] and,
    /// at a pumping time, scored); true when the search is done.
    pub(super) fn step(&mut self, ctl: &Controller) -> bool {
        let lim = ctl.config.limits;
        let t0 = self.t0;
        let Some(w) = &mut self.swing else {
            let Some((level, half)) = self.swings.pop() else { return true };
            let hi = lim.r_min + (lim.r_max - lim.r_min) * level;
            let end = t0 + PUMP_TIMES[PUMP_TIMES.len() - 1];
            let commands: Vec<[f64; 2]> = (0..)
                .map(|k| [t0 + k as f64 * half, if k % 2 == 0 { hi } else { lim.r_min }])
                .take_while(|c| c[0] < end)
                .collect();
            let mut s = ctl.ahead(&self.from, 10 * PREDICTION_STEPS);
            let now = s.r_target().unwrap_or(0.0);
            s.set_target_path(TargetPath::rate_limited(t0, now, &commands, lim.rate));
            let points = vec![position(&s)];
            self.swing = Some(Swing { s, half, commands, points, next: 0 });
            return false;
        };
        let tp = PUMP_TIMES[w.next];
        let stop = (w.s.t() + PUMP_STEP).min(t0 + tp);
        let mut ok = true;
        while w.s.t() < stop - 1e-9 {
            if w.s.advance_to((w.s.t() + SAMPLE_DT).min(stop)).is_err() {
                ok = false;
                break;
            }
            w.points.push(position(&w.s));
            // Reached while pumping: steering at once gets there no later.
            if ctl.distance(&w.s) <= ctl.config.capture {
                ok = false;
                break;
            }
        }
        if ok && w.s.t() < t0 + tp - 1e-9 {
            // More of the swing to play before this pumping time: next step.
            return false;
        }
        w.next += 1;
        if ok {
            // The swing stops here: the mass is held where it is, and the
            // estimate starts once it has settled.
            let r = lim.clamp(w.s.observe().r);
            let mut held = w.s.clone();
            held.set_target(r);
            if held.advance_to(held.t() + w.half).is_ok() {
                let cost = held.t() - t0 + ctl.estimate_to_go(&held);
                if cost < self.best_cost {
                    let mut c: Vec<[f64; 2]> = w.commands.iter().copied().filter(|c| c[0] < t0 + tp).collect();
                    c.push([t0 + tp, r]);
                    let closest = w.points.iter().map(|p| p.distance(ctl.goal)).fold(f64::INFINITY, f64::min);
                    self.best_cost = cost;
                    self.best = Some(Prediction {
                        commands: c,
                        points: w.points.clone(),
                        cost,
                        closest,
                        closest_t: t0,
                        hit: None,
                    });
                }
            }
        }
        let over = !ok || w.next == PUMP_TIMES.len();
        if over {
            self.swing = None;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::steer::test_start;
    use crate::sim::steer::{CHECK_DT, Limits, locked_kinetic_energy};

    /// A swing of the target between `lo` and `hi` every `half` seconds for
    /// `pump` seconds at the default rate, then the mass held `settle` more:
    /// the sleigh's kinetic energy before and after, with the run checked on
    /// the way (the actuator's limits and the work balance E - E0 = W).
    fn pumped(preset: &str, lo: f64, hi: f64, half: f64, pump: f64, settle: f64) -> (f64, f64) {
        let mut sim = test_start(preset, |_| {});
        let (t0, e0) = (locked_kinetic_energy(&sim), sim.observe().energy);
        let limits = Limits::default();
        let commands: Vec<[f64; 2]> =
            (0..(pump / half) as usize).map(|k| [k as f64 * half, if k % 2 == 0 { hi } else { lo }]).collect();
        let now = sim.r_target().unwrap();
        sim.set_target_path(TargetPath::rate_limited(0.0, now, &commands, limits.rate));
        assert!(sim.target_path().unwrap().max_rate() <= limits.rate * (1.0 + 1e-12));
        let mut k = 0;
        while sim.t() < pump {
            k += 1;
            sim.advance_to(k as f64 * CHECK_DT).unwrap();
            let o = sim.observe();
            assert!(o.r >= limits.r_min - 1e-9 && o.r <= limits.r_max + 1e-9, "r = {} at {}", o.r, sim.t());
        }
        let r = sim.observe().r;
        sim.set_target(r);
        sim.advance_to(pump + settle).unwrap();
        let o = sim.observe();
        assert!((o.energy - e0 - o.work).abs() <= 1e-6 * o.energy.abs().max(1.0), "E - E0 = W");
        (t0, locked_kinetic_energy(&sim))
    }

    /// Moving the mass does work on the sleigh, and on a rotated blade in the
    /// fluid a swing pumps kinetic energy in many times over: fig-4.4.1's
    /// target swung between -3 and 0 every 6 s for 200 s leaves 47 times the
    /// kinetic energy (6.8 times the speed) once the mass is held, and held it
    /// stays. A straight blade (fig-4.2.1) gains under 3 times from the same.
    /// (docs/STEERING.md: what this means for the steering targets.)
    #[test]
    fn a_swinging_mass_pumps_energy_into_a_rotated_blade() {
        let (before, after) = pumped("fig-4.4.1", -3.0, 0.0, 6.0, 200.0, 30.0);
        assert!(after > 20.0 * before, "fig-4.4.1: {before} -> {after}");
        let (_, later) = pumped("fig-4.4.1", -3.0, 0.0, 6.0, 200.0, 60.0);
        assert!((later - after).abs() <= 1e-3 * after, "held, the energy is kept: {after} then {later}");
        let (before, after) = pumped("fig-4.2.1", -3.0, 0.0, 6.0, 200.0, 30.0);
        assert!(after > before && after < 3.0 * before, "fig-4.2.1: {before} -> {after}");
    }
}
