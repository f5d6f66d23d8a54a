//! The lab's frame: simulated time advanced by real time and speed within the
//! frame's CPU budget, sampling the trail and the plots, steering after every
//! sample, then the hints and what background work (a map, an orbit diagram)
//! the budget leaves room for.

use web_time::{Duration, Instant};

use super::{FRAME_BUDGET, Lab, SAMPLE_DT, steering};

/// Frames further apart than this are slow (20 a second: a software renderer):
/// a map's coarse level may then take up to a frame's whole interval.
const SLOW_FRAME: f64 = 0.05;
/// The most a slow frame spends on a map's coarse level, its first picture.
/// In the software-rendered page its 256 cells took three frames of 50 ms
/// (half an interval, capped), drawn 0.6-1.1 s after the window's frame; the
/// issue asks for 0.5 s.
const COARSE_SLICE: f64 = 0.25;

/// The least a frame `real_dt` after the last gives maps and orbit diagrams:
/// half its interval, at most 50 ms, or for a map's coarse level on a slow
/// frame the whole interval, at most [`COARSE_SLICE`].
fn background_slice(real_dt: f64, coarse: bool) -> Duration {
    let secs =
        if coarse && real_dt > SLOW_FRAME { real_dt.min(COARSE_SLICE) } else { (0.5 * real_dt).clamp(0.0, 0.05) };
    Duration::from_secs_f64(secs)
}

/// What the frames' steering re-plans took, for the page test: whether the
/// planning spread over frames keeps to its budget in a real browser.
#[cfg(any(test, feature = "test-hook"))]
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanRecord {
    /// The most any one frame has spent planning, and how many planning steps
    /// that frame took: one long step is the browser's time, not the planner's.
    pub frame_max: Duration,
    pub frame_max_steps: usize,
    /// That frame's longest planning step ([`steering::PlanBudget::longest_step`]).
    pub frame_max_step: Duration,
    /// Frames that planned, and those of them that went over the budget by
    /// more than [`steering::PLAN_OVERRUN`]: the maximum alone may be one frame
    /// the machine stalled.
    pub frames: usize,
    pub frames_over: usize,
}

#[cfg(any(test, feature = "test-hook"))]
impl PlanRecord {
    fn add(&mut self, planning: &steering::PlanBudget, budget: Duration) {
        if planning.steps() > 0 {
            self.frames += 1;
            self.frames_over += (planning.spent() > budget + steering::PLAN_OVERRUN) as usize;
        }
        if planning.spent() > self.frame_max {
            (self.frame_max, self.frame_max_steps, self.frame_max_step) =
                (planning.spent(), planning.steps(), planning.longest_step());
        }
    }
}

/// What a frame did, for the readouts and the benchmark.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameReport {
    /// Simulated time advanced.
    pub advanced: f64,
    /// The frame ran out of budget before reaching the time it aimed for.
    pub lagging: bool,
    pub samples: usize,
    /// The main sleigh's integration failed this frame (it stays where it was).
    pub failure: Option<String>,
    /// CPU time the sleigh's advance took.
    pub spent: Duration,
    /// The part of it the steering's re-plans took.
    pub planning: Duration,
}

impl Lab {
    /// One single step of [`SAMPLE_DT`] (the "step" button, also while paused).
    pub fn single_step(&mut self) -> FrameReport {
        self.advance_by(SAMPLE_DT, FRAME_BUDGET)
    }

    /// One frame: advances by `real_dt * speed` of simulated time, sampling every
    /// [`SAMPLE_DT`], stopping early if the frame's CPU budget runs out, then
    /// updates the hints. The budget is the frame's one scheduler: the running
    /// sleigh (with its twin and its steering plans) takes what it needs first,
    /// a parameter map what is left, or half the frame's interval where frames
    /// are slow (at least one cell a frame).
    pub fn frame(&mut self, real_dt: f64, budget: Duration) -> FrameReport {
        self.frame_at(real_dt, budget, Instant::now())
    }

    /// [`Lab::frame`] with the clock the hints' throttle reads (tests inject one).
    pub fn frame_at(&mut self, real_dt: f64, budget: Duration, now: Instant) -> FrameReport {
        let start = Instant::now();
        let report = self.frame_work(real_dt, budget, now);
        self.frame_cpu = start.elapsed();
        report
    }

    fn frame_work(&mut self, real_dt: f64, budget: Duration, now: Instant) -> FrameReport {
        let report = if self.playing && self.main.error.is_none() {
            // A long pause (hidden tab) must not turn into a burst of work.
            self.advance_by(real_dt.clamp(0.0, 0.1) * self.speed, budget)
        } else {
            FrameReport::default()
        };
        let held = self.held_r().filter(|_| self.held_mass_hidden().is_none());
        self.hints.update(&self.scenario, self.main.sim(), held, now);
        let pooled = self.pump_pool();
        if self.background_work() {
            // What the sleigh left of the budget, or half the frame's interval where
            // frames are slow anyway (a software-rendered page), at most 50 ms:
            // maps and orbit diagrams fill in at the page's own pace, the map first.
            // Where frames are slower still, a map's coarse level (its first
            // picture) may take a whole interval ([`background_slice`]).
            let coarse = self.map.as_ref().is_some_and(|m| m.busy() && m.handing_level() == 0);
            let deadline = Instant::now() + budget.saturating_sub(report.spent).max(background_slice(real_dt, coarse));
            let mut out_of_time = || Instant::now() >= deadline;
            if let Some(map) = self.map.as_mut().filter(|m| m.busy()) {
                // With a pool the frame takes the coarse level only; the coarse
                // level's longer slice is for it alone.
                map.step_up_to(if pooled || coarse { 1 } else { usize::MAX }, &mut out_of_time);
            } else if let Some(orbit) = self.orbit.as_mut().filter(|o| !o.complete() && !pooled) {
                orbit.step(&mut out_of_time);
            }
        }
        report
    }

    fn advance_by(&mut self, dt: f64, budget: Duration) -> FrameReport {
        let start = Instant::now();
        let t0 = self.t();
        let goal = t0 + dt;
        let mut report = FrameReport::default();
        let mut planning = steering::PlanBudget::new(self.plan_budget);
        while self.t() < goal {
            let t = self.next_sample.max(self.t()).min(goal);
            let section = self.section.as_mut().map(|s| (&s.spec, &mut s.main));
            if let Err(e) = self.main.advance_to(t, section) {
                report.failure = Some(format!("{e}; the sleigh stays at its last valid state (reset to go on)"));
                self.playing = false;
                break;
            }
            if let Some(twin) = &mut self.twin {
                // A failure stops the twin only; the panel says why.
                let section = self.section.as_mut().map(|s| (&s.spec, &mut s.twin));
                let _ = twin.run.advance_to(t, section);
            }
            if let Some(ens) = &mut self.ensemble {
                ens.advance_to(t);
            }
            self.steering.after_sample(self.main.sim_mut(), &mut planning);
            if self.after_race_sample() {
                break;
            }
            self.hints.after_sample(&self.scenario, self.main.sim(), self.steering.controller.is_some());
            if t >= self.next_sample {
                self.record();
                report.samples += 1;
                self.next_sample = t + SAMPLE_DT;
            }
            if start.elapsed() > budget {
                report.lagging = self.t() < goal;
                break;
            }
        }
        report.advanced = self.t() - t0;
        report.spent = start.elapsed();
        report.planning = planning.spent();
        #[cfg(any(test, feature = "test-hook"))]
        self.plan_record.add(&planning, self.plan_budget);
        self.spent = report.spent;
        self.lagging = report.lagging;
        report
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fast frames give the coarse level what they give any cells; slow ones
    /// their whole interval, capped, where others get half of it, capped lower.
    #[test]
    fn a_slow_frame_gives_the_coarse_level_its_interval() {
        let ms = |dt, coarse| background_slice(dt, coarse).as_secs_f64() * 1e3;
        // A Duration holds whole nanoseconds.
        let close = |a: f64, b: f64| (a - b).abs() < 1e-5;
        assert!(close(ms(1.0 / 60.0, true), ms(1.0 / 60.0, false)));
        assert!(close(ms(1.0 / 60.0, false), 500.0 / 60.0));
        assert!(close(ms(0.2, false), 50.0) && close(ms(0.2, true), 200.0));
        assert!(close(ms(2.0, true), COARSE_SLICE * 1e3) && close(ms(2.0, false), 50.0));
        assert!(close(ms(-1.0, true), 0.0), "a clock that went back gives nothing");
    }
}
