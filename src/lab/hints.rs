//! What the scene draws to explain the motion, derived from the lab's state in one
//! place: the past trail (t < 0), the circle or line a held mass heads for, and the
//! schedule's switch points. The past and the heading are updated once per frame
//! by [`Hints::update`]; while what they depend on keeps changing (a slider or the
//! mass being dragged) they are recomputed at most every [`RECOMPUTE_EVERY`], and
//! at once when it holds still for a frame. The clock is passed in, so tests can
//! count recomputations without a wall clock.

use web_time::{Duration, Instant};

use crate::sim::motion::limit::{Limit, predict_limit};
use crate::sim::{Initial, Mode, Params, PathPoint, Scenario, Simulation, Tolerance};

/// Real time between recomputations while the user keeps changing what they
/// depend on.
pub const RECOMPUTE_EVERY: Duration = Duration::from_millis(60);
/// Past trail: points per simulated second (at most [`PAST_POINTS`]).
pub const PAST_DENSITY: f64 = 20.0;
pub const PAST_POINTS: usize = 4000;
/// The swim readout's step budgets (the transient, one period's flow): where
/// `sleigh cycle` would grind for seconds, the page says no cycle was found.
pub const SWIM_RUN_STEPS: u64 = 100_000;
pub const SWIM_FLOW_STEPS: u64 = 10_000;

/// A value derived from a key (what it depends on), recomputed under the throttle.
#[derive(Clone, Debug)]
struct Derived<K, V> {
    /// The key the value was computed for, and the value.
    value: Option<(K, V)>,
    at: Option<Instant>,
    /// The key of the previous frame: the same key twice means the user stopped.
    seen: Option<K>,
    computed: u64,
}

impl<K, V> Default for Derived<K, V> {
    fn default() -> Self {
        Self { value: None, at: None, seen: None, computed: 0 }
    }
}

impl<K: PartialEq + Clone, V> Derived<K, V> {
    fn update(&mut self, key: K, now: Instant, compute: impl FnOnce(&K) -> V) {
        let fresh = self.value.as_ref().is_some_and(|(k, _)| *k == key);
        let due = self.at.is_none_or(|at| now.saturating_duration_since(at) >= RECOMPUTE_EVERY);
        let settled = self.seen.as_ref() == Some(&key);
        if !fresh && (due || settled) {
            self.value = Some((key.clone(), compute(&key)));
            self.at = Some(now);
            self.computed += 1;
        }
        self.seen = Some(key);
    }

    fn value(&self) -> Option<&V> {
        self.value.as_ref().map(|(_, v)| v)
    }
}

/// A gait-driven sleigh's periodic steady state, as `sleigh cycle` finds it.
#[derive(Clone, Debug, PartialEq)]
pub struct Swim {
    pub period: f64,
    pub mean_u: f64,
    pub mean_omega: f64,
    /// mean_u / mean_omega; None when it swims straight.
    pub radius: Option<f64>,
    /// The cycle in the (u, omega) plane, over one period.
    pub orbit: Vec<[f64; 2]>,
}

/// What the swim readout depends on: the scenario with the live parameters
/// and the live gait.
#[derive(Clone, Debug, PartialEq)]
struct SwimKey(Scenario);

/// What the past trail depends on.
#[derive(Clone, Debug, PartialEq)]
struct PastKey {
    params: Params,
    initial: Initial,
    mode: Mode,
    t_start: f64,
}

#[derive(Clone, Debug, Default)]
pub struct Hints {
    past: Derived<PastKey, Vec<PathPoint>>,
    heading: Derived<(Params, f64), Option<Limit>>,
    /// Only for a sleigh that dissipates and is driven periodically: without
    /// dissipation nothing attracts, and the search can only fail, slowly.
    swim: Derived<SwimKey, Option<Result<Swim, String>>>,
    /// Whether the mass is held now (else no heading is shown).
    held: bool,
    /// The contact point at each switch of the scenario's schedule so far.
    switch_marks: Vec<PathPoint>,
}

impl Hints {
    /// Once per frame: recompute what is stale, within the throttle.
    pub fn update(&mut self, scenario: &Scenario, sim: &Simulation, held_r: Option<f64>, now: Instant) {
        let key = PastKey {
            params: scenario.params,
            initial: scenario.initial,
            mode: scenario.mode.clone(),
            t_start: scenario.t_start,
        };
        self.past.update(key, now, |_| {
            let span = -scenario.t_start;
            let points = ((span * PAST_DENSITY) as usize).clamp(2, PAST_POINTS);
            // The picture only: a looser tolerance than the run's keeps edits fluid.
            crate::sim::motion::trajectory::past_path(scenario, Tolerance::new(1e-9, 1e-11), points).unwrap_or_default()
        });
        if dissipates(&sim.model().params) && scenario.t_start == 0.0 {
            let mut live = scenario.clone();
            live.params = sim.model().params;
            if let (Mode::Driven(d), Some(g)) = (&mut live.mode, sim.gait()) {
                d.gait = Some(*g);
            }
            self.swim.update(SwimKey(live), now, |SwimKey(s)| swim(s));
        } else {
            // Not a swimmer: no key to build (a scenario's copy) every frame.
            self.swim = Derived::default();
        }
        self.held = held_r.is_some();
        if let Some(r) = held_r {
            self.heading.update((sim.model().params, r), now, |&(_, r)| predict_limit(sim, r));
        }
    }

    /// After every sample: a switch of the schedule passed since the last one is
    /// marked where the sleigh is (per sample, not per frame, so the mark is
    /// within a sample of the switch at any speed).
    pub fn after_sample(&mut self, scenario: &Scenario, sim: &Simulation, steering: bool) {
        if let Mode::Driven(d) = &scenario.mode
            && !steering
        {
            let t = sim.t();
            let passed = d.schedule.switch_times().filter(|&s| s > 0.0 && s <= t).count();
            if passed > self.switch_marks.len() && sim.target_path().is_some() {
                self.switch_marks.push(PathPoint { p: sim.observe().position(), t });
            }
        }
    }

    /// The sleigh started again: no switch has passed.
    pub fn restart(&mut self) {
        self.switch_marks.clear();
    }

    /// The contact point's path for t in [t_start, 0], from 0 down.
    pub fn past(&self) -> &[PathPoint] {
        self.past.value().map_or(&[], Vec::as_slice)
    }

    /// The circle or line the sleigh heads for while the mass is held (the last
    /// one predicted, while the throttle holds a newer one back).
    pub fn heading(&self) -> Option<Limit> {
        if self.held { self.heading.value().copied().flatten() } else { None }
    }

    /// The limit cycle the sleigh swims on: None if it is not a dissipative
    /// sleigh driven periodically, else the cycle or why none was found.
    pub fn swim(&self) -> Option<&Result<Swim, String>> {
        self.swim.value().and_then(Option::as_ref)
    }

    pub fn switch_marks(&self) -> &[PathPoint] {
        &self.switch_marks
    }

    /// How many times the heading has been predicted (tests count them).
    pub fn heading_predictions(&self) -> u64 {
        self.heading.computed
    }
}

/// Whether anything takes energy out: drag, the mass's damper, the rotor's.
fn dissipates(p: &Params) -> bool {
    !p.drag.is_zero() || p.c > 0.0 || (p.rotor.J > 0.0 && p.rotor.c > 0.0)
}

/// The swim readout's cycle, at the run's default tolerance (the cycle
/// finder's own 1e-12 costs ten to thirty times more and changes the fifth digit).
fn swim(s: &Scenario) -> Option<Result<Swim, String>> {
    use crate::sim::explore::cycle;
    if !dissipates(&s.params) || s.t_start != 0.0 || cycle::period(s).is_err() {
        return None;
    }
    Some(
        // A frame's worth: the swimmers take a few hundred steps a period and
        // a few thousand for the transient.
        cycle::find_within(s, None, Tolerance::default(), SWIM_RUN_STEPS, SWIM_FLOW_STEPS)
            .map(|c| Swim {
                period: c.period,
                mean_u: c.mean_u,
                mean_omega: c.mean_omega,
                radius: c.radius,
                orbit: c.orbit,
            })
            .map_err(|e| e.to_string()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The readout: the swimmer's cycle; none for a sleigh that does not
    /// dissipate; and, where dissipation is too weak for a cycle to be found
    /// within its budgets, an answer all the same (not seconds of search).
    #[test]
    fn the_swim_readout_finds_the_cycle_or_gives_up_within_its_budget() {
        let find = |name: &str| crate::sim::scenario::presets::find(name).unwrap().scenario;
        let Some(Ok(c)) = swim(&find("ellipse-swimmer")) else { panic!("a cycle") };
        assert!((c.mean_u - 0.5064255777643863).abs() < 1e-6);
        assert_eq!(swim(&find("fermi")), None, "nothing dissipates");
        let mut weak = find("fermi");
        weak.params.drag.linear = [1e-6; 3];
        assert!(swim(&weak).is_some(), "an answer: a cycle or why none was found");
    }

    #[test]
    fn a_dragged_key_is_recomputed_at_most_once_per_period_and_at_once_when_it_stops() {
        let mut d: Derived<f64, f64> = Derived::default();
        let t0 = Instant::now();
        let frame = Duration::from_millis(16);
        // One second of a drag: the key changes every frame.
        for k in 0..60u32 {
            d.update(k as f64, t0 + frame * k, |&x| x);
        }
        let periods = (60.0 * 16.0 / RECOMPUTE_EVERY.as_millis() as f64).ceil() as u64;
        assert!(d.computed <= periods + 1, "{} recomputations in 60 frames", d.computed);
        assert!(d.computed >= periods - 1, "but it does keep up: {}", d.computed);
        // The drag stops on 59: the next frame computes it.
        d.update(59.0, t0 + frame * 60, |&x| x);
        assert_eq!(d.value(), Some(&59.0));
    }
}
