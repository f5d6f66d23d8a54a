//! Race mode, for teaching: a course of gates to pass in order, first by hand
//! (the keys, the r slider, dragging the mass), then by the controller from the
//! same start; the two times and paths are shown side by side.

use crate::sim::model::limits::Range;
use glam::DVec2;

use crate::sim::Simulation;

/// Gates in a course.
pub const GATES: usize = 3;
/// Each gate lies this far from the one before (the first from the start).
pub const GATE_DISTANCE: Range = Range::new(4.0, 7.0);
/// Points of a leg's path are kept this far apart in time.
const PATH_DT: f64 = 0.25;

/// One way round the course: its path and, once the last gate is passed, its time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Leg {
    pub path: Vec<DVec2>,
    /// Seconds from the start to the last gate.
    pub time: Option<f64>,
    /// Gates passed so far.
    pub passed: usize,
    last_point: f64,
}

impl Leg {
    fn record(&mut self, at: DVec2, t: f64) {
        if self.path.is_empty() || t - self.last_point >= PATH_DT {
            self.path.push(at);
            self.last_point = t;
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The user steers; the clock runs until the last gate.
    ByHand,
    /// The controller flies the course from the same start.
    Controller,
    Done,
}

/// What a sample did to the race.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    Nothing,
    /// The last gate by hand: the controller's turn, from the start.
    HandDone,
    Finished,
}

#[derive(Clone, Debug)]
pub struct Race {
    pub gates: Vec<DVec2>,
    pub phase: Phase,
    pub hand: Leg,
    pub controller: Leg,
    /// The sleigh as the race started (the controller starts from it too).
    pub start: Simulation,
    t0: f64,
}

impl Race {
    /// A course of [`GATES`] gates from the sleigh's position, each
    /// [`GATE_DISTANCE`] from the one before, in directions drawn at random
    /// (seeded, so a class sees the same course).
    pub fn new(start: Simulation, seed: u64) -> Self {
        let mut rng = fastrand::Rng::with_seed(0x7ace ^ seed);
        let o = start.observe();
        let mut at = o.position();
        let mut heading = o.heading().to_angle();
        let gates = (0..GATES)
            .map(|_| {
                let Range { lo, hi } = GATE_DISTANCE;
                // Mostly ahead, so the course is a course and not a zig-zag.
                heading += (rng.f64() - 0.5) * std::f64::consts::PI;
                at += (lo + (hi - lo) * rng.f64()) * DVec2::from_angle(heading);
                at
            })
            .collect();
        let t0 = start.t();
        Self { gates, phase: Phase::ByHand, hand: Leg::default(), controller: Leg::default(), start, t0 }
    }

    /// After every sample: the path grows, a gate within `capture` is passed (in
    /// order), and the last gate ends the leg.
    pub fn after_sample(&mut self, sim: &Simulation, capture: f64) -> Event {
        let (at, t) = (sim.observe().position(), sim.t());
        let leg = match self.phase {
            Phase::ByHand => &mut self.hand,
            Phase::Controller => &mut self.controller,
            Phase::Done => return Event::Nothing,
        };
        leg.record(at, t);
        let n = self.gates.len();
        if leg.passed < n && at.distance(self.gates[leg.passed]) <= capture {
            leg.passed += 1;
        }
        if leg.passed < n {
            return Event::Nothing;
        }
        leg.time = Some(t - self.t0);
        leg.path.push(at);
        if self.phase == Phase::ByHand {
            self.phase = Phase::Controller;
            Event::HandDone
        } else {
            self.phase = Phase::Done;
            Event::Finished
        }
    }

    /// Seconds on the clock of the leg being flown.
    pub fn clock(&self, t: f64) -> f64 {
        t - self.t0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// fig-4.2.1's sleigh (its mass is actuated) as the lab starts it.
    fn sim() -> Simulation {
        crate::lab::Lab::from_preset("fig-4.2.1").sim().clone()
    }

    #[test]
    fn a_course_is_seeded_and_its_gates_are_apart() {
        let (a, b) = (Race::new(sim(), 1), Race::new(sim(), 1));
        assert_eq!(a.gates, b.gates);
        assert_ne!(a.gates, Race::new(sim(), 2).gates);
        let mut from = sim().observe().position();
        for g in &a.gates {
            let d = g.distance(from);
            assert!((GATE_DISTANCE.lo - 1e-9..=GATE_DISTANCE.hi + 1e-9).contains(&d), "{d}");
            from = *g;
        }
    }

    #[test]
    fn gates_count_in_order_and_the_last_ends_the_leg() {
        let s = sim();
        let mut race = Race::new(s.clone(), 3);
        let at = s.observe().position();
        // Standing on the second gate does not pass it before the first.
        race.gates = vec![at + DVec2::X * 100.0, at, at];
        assert_eq!(race.after_sample(&s, 0.5), Event::Nothing);
        assert_eq!(race.hand.passed, 0);
        race.gates = vec![at, at, at];
        let mut events = vec![];
        for _ in 0..3 {
            events.push(race.after_sample(&s, 0.5));
        }
        assert_eq!(events, [Event::Nothing, Event::Nothing, Event::HandDone]);
        assert_eq!(race.phase, Phase::Controller);
        assert_eq!(race.hand.time, Some(0.0));
    }
}
