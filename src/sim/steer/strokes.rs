//! How [`Planner::Pump`](super::Planner::Pump) pumps once it has chosen to:
//! the chosen swing starts, and while it plays each next window of the pump
//! is searched for the strokes that leave the most kinetic energy at its end
//! (docs/STEERING.md, *Pumping by searched strokes*).

use glam::DVec2;

use super::search::{Point, Stepped, simplex_about};
use super::{Controller, SAMPLE_DT, locked_kinetic_energy, position};
use crate::sim::model::actuator::TargetPath;
use crate::sim::motion::simulation::Simulation;

/// Seconds of pumping one search plans.
pub(super) const STROKE_WINDOW: f64 = 20.0;
/// A window shorter than this (the pump's last seconds) is not searched.
pub(super) const STROKE_WINDOW_MIN: f64 = 5.0;
/// Strokes in a window: the target at two levels in turn, each for a free time.
const STROKES: usize = 10;
/// Predictions one window's search may spend (about 10 ms natively, some
/// 60 Nelder-Mead iterations: in a scratch run that left fig-4.4.1 with 4.6
/// times its energy after 80 s, 4 starts of 300 iterations with 5.5 times).
const STROKE_EVALS: usize = 100;
/// Seconds the mass is held after a window before its energy is read (the
/// actuator settles in about one).
const STROKE_SETTLE: f64 = 4.0;
/// The first simplex: every stroke this long, seconds, the levels at r_min
/// and the middle of the bounds; its steps in a duration and a level.
const STROKE_START: f64 = 2.0;
const STROKE_STEP_T: f64 = 1.0;
const STROKE_STEP_R: f64 = 0.75;

/// One window's search: Nelder-Mead ([`Stepped`]) over the two levels and the
/// [`STROKES`] durations, scored by the locked kinetic energy a prediction of
/// them leaves once the mass is held, against the plan being played over the
/// same window.
#[derive(Clone)]
pub(super) struct StrokeSearch {
    window: Window,
    nm: Stepped,
    /// The score of the plan being played over the window (scored first).
    played: Option<f64>,
    /// The best strokes so far and their score.
    best: Option<(f64, Point)>,
}

impl std::fmt::Debug for StrokeSearch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StrokeSearch")
            .field("w0", &self.window.w0)
            .field("end", &self.window.end)
            .field("scores", &self.nm.scores())
            .finish()
    }
}

/// What a finished search found: the window's commands, the predicted
/// contact points every [`SAMPLE_DT`] after its start, where the mass is at
/// its end, and when the sleigh would reach the goal if the pump stopped
/// there (the held-mass estimate the choice to pump made).
pub(super) struct Strokes {
    pub(super) commands: Vec<[f64; 2]>,
    pub(super) points: Vec<DVec2>,
    pub(super) r_end: f64,
    pub(super) arrival: f64,
}

/// A window of the pump and where it starts from: what a search's scores
/// are predicted from (apart from the search, so scoring borrows it alone).
#[derive(Clone)]
struct Window {
    /// The sleigh predicted at the window's start under the plan being played.
    from: Simulation,
    /// The window, `[w0, end)`.
    w0: f64,
    end: f64,
}

impl Window {
    /// The commands the numbers stand for: levels clamped to the bounds, each
    /// stroke at least 0.2 s, up to the window's end.
    fn commands(&self, ctl: &Controller, x: &[f64]) -> Vec<[f64; 2]> {
        let lim = ctl.config.limits;
        let (lo, hi) = (lim.clamp(x[0]), lim.clamp(x[1]));
        let mut t = self.w0;
        let mut c = Vec::with_capacity(STROKES);
        for (k, d) in x[2..].iter().enumerate() {
            if t >= self.end {
                break;
            }
            c.push([t, if k % 2 == 0 { hi } else { lo }]);
            t += d.abs().max(0.2);
        }
        c
    }

    /// The sleigh after the window, `commands` played from its start (none:
    /// the plan being played), sampling contact points into `points`.
    fn play(
        &self,
        ctl: &Controller,
        commands: Option<&[[f64; 2]]>,
        points: Option<&mut Vec<DVec2>>,
    ) -> Option<Simulation> {
        let mut s = ctl.ahead(&self.from, super::PREDICTION_STEPS);
        if let Some(c) = commands {
            let now = s.r_target().unwrap_or(0.0);
            s.set_target_path(TargetPath::rate_limited(self.w0, now, c, ctl.config.limits.rate));
        }
        match points {
            Some(points) => {
                let n = ((self.end - self.w0) / SAMPLE_DT).ceil() as usize;
                for i in 1..=n {
                    s.advance_to((self.w0 + i as f64 * SAMPLE_DT).min(self.end)).ok()?;
                    points.push(position(&s));
                }
            }
            None => {
                s.advance_to(self.end).ok()?;
            }
        }
        Some(s)
    }

    /// `s`, played to the window's end, once the mass is held there
    /// [`STROKE_SETTLE`] more.
    fn held(&self, mut s: Simulation) -> Option<Simulation> {
        let r = s.observe().r;
        s.set_target(r);
        s.advance_to(self.end + STROKE_SETTLE).ok()?;
        Some(s)
    }

    /// The score of `commands` (none: the plan being played): the kinetic
    /// energy they leave once the mass is held, negated.
    fn score(&self, ctl: &Controller, commands: Option<&[[f64; 2]]>) -> f64 {
        self.play(ctl, commands, None).and_then(|s| self.held(s)).map_or(f64::INFINITY, |s| -locked_kinetic_energy(&s))
    }
}

impl StrokeSearch {
    /// The window searched, `[w0, end)`.
    pub(super) fn span(&self) -> (f64, f64) {
        (self.window.w0, self.window.end)
    }

    /// Steps the search while `more()` allows; whether it is done.
    pub(super) fn run(&mut self, ctl: &Controller, more: &mut dyn FnMut() -> bool) -> bool {
        let Self { window, nm, played, best, .. } = self;
        if played.is_none() {
            if !more() {
                return false;
            }
            *played = Some(window.score(ctl, None));
        }
        nm.run(&mut |x| {
            if !more() {
                return None;
            }
            let e = window.score(ctl, Some(&window.commands(ctl, &x.0)));
            if best.as_ref().is_none_or(|b| e < b.0) {
                *best = Some((e, x.clone()));
            }
            Some(e)
        })
    }

    /// The strokes found, if they pump more than the plan being played.
    pub(super) fn better(&self, ctl: &Controller) -> Option<Strokes> {
        let (e, x) = self.best.as_ref()?;
        if *e >= self.played.unwrap_or(f64::NEG_INFINITY) {
            return None;
        }
        let w = &self.window;
        let commands = w.commands(ctl, &x.0);
        let mut points = Vec::new();
        let s = w.play(ctl, Some(&commands), Some(&mut points))?;
        let held = w.held(s.clone())?;
        let arrival = held.t() + ctl.estimate_to_go(&held);
        Some(Strokes { commands, points, r_end: ctl.config.limits.clamp(s.observe().r), arrival })
    }
}

impl Controller {
    /// The search for the window `[w0, end)` of the pump `sim` is playing:
    /// its start predicted from `sim`.
    pub(super) fn stroke_search(&self, sim: &Simulation, w0: f64, end: f64) -> Option<StrokeSearch> {
        let mut from = self.ahead(sim, super::PREDICTION_STEPS);
        from.advance_to(w0).ok()?;
        let lim = self.config.limits;
        let mut x0 = vec![lim.r_min, 0.5 * (lim.r_min + lim.r_max)];
        x0.extend([STROKE_START; STROKES]);
        let simplex = simplex_about(&x0, |j, _| if j >= 2 { STROKE_STEP_T } else { STROKE_STEP_R });
        Some(StrokeSearch {
            window: Window { from, w0, end },
            nm: Stepped::new(simplex, STROKE_EVALS, Vec::new()),
            played: None,
            best: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::steer::test_start;
    use crate::sim::steer::{Config, Limits};

    /// fig-4.4.1 from its start with the swing the pump starts with playing.
    fn swinging() -> Simulation {
        let mut sim = test_start("fig-4.4.1", |_| {});
        let lim = Limits::default();
        let swing: Vec<[f64; 2]> =
            (0..40).map(|k| [k as f64 * 6.0, if k % 2 == 0 { 0.0 } else { lim.r_min }]).collect();
        let now = sim.r_target().unwrap();
        sim.set_target_path(TargetPath::rate_limited(0.0, now, &swing, lim.rate));
        sim
    }

    /// The second window of a pump, searched: its strokes leave more than 1.15
    /// times the kinetic energy the swing does there (1.26 measured),
    /// within the bounds and the window, within the search's budget; searched
    /// a few scores per call, as the app spreads it, it finds the same strokes.
    #[test]
    fn searched_strokes_pump_more_than_the_swing() {
        let sim = swinging();
        let ctl = Controller::new(DVec2::new(-20.9, -4.6), Config::default()).unwrap();
        let lim = ctl.config.limits;
        let mut at_once = ctl.stroke_search(&sim, 20.0, 40.0).unwrap();
        assert!(at_once.run(&ctl, &mut || true));
        let (played, best) = (-at_once.played.unwrap(), -at_once.best.as_ref().unwrap().0);
        assert!(best > 1.15 * played, "strokes {best}, swing {played}");
        assert!(at_once.nm.scores() <= at_once.nm.cap(), "{} scores", at_once.nm.scores());
        let found = at_once.better(&ctl).expect("better than the swing");
        assert!(found.commands.iter().all(|c| (lim.r_min..=lim.r_max).contains(&c[1]) && (20.0..40.0).contains(&c[0])));
        assert_eq!(found.points.len(), 80, "a point every SAMPLE_DT");
        assert!(found.arrival.is_finite());

        let mut spread = ctl.stroke_search(&sim, 20.0, 40.0).unwrap();
        let (mut calls, mut rounds) = (0, 0);
        while !spread.run(&ctl, &mut || {
            calls += 1;
            calls % 5 != 0
        }) {
            rounds += 1;
        }
        assert!(rounds > 10, "spread over {rounds} calls");
        assert_eq!(spread.better(&ctl).unwrap().commands, found.commands);
    }
}
