//! What the sleigh does, in one short sentence for screen readers: the page puts
//! it in an `aria-live="polite"` region (eframe builds no accessibility tree on
//! the web). Said only when it changes, and at most once every [`EVERY`] seconds.

use crate::lab::Lab;
use crate::sim::steer::Status;

/// Fewest real seconds between two sentences.
pub const EVERY: f64 = 2.0;

/// Below this speed the sleigh counts as at rest, below this turning rate as
/// going straight.
const STILL: f64 = 1e-3;

/// The sentence for the lab now: how it moves (straight, circling which way at
/// what radius, spinning in place), then the mass or the steering.
pub fn describe(lab: &Lab) -> String {
    let o = lab.observe();
    let (u, w) = (o.u, o.omega);
    let motion = if u.abs() < STILL && w.abs() < STILL {
        "at rest".to_string()
    } else if u.abs() < STILL {
        format!("spinning in place {}", turning(w))
    } else if (w / u).abs() < 1e-3 {
        format!("going straight {} at speed {:.2}", if u > 0.0 { "forward" } else { "backward" }, u.abs())
    } else {
        format!("circling {}, radius {:.1}, speed {:.2}", turning(w), (u / w).abs(), u.abs())
    };
    let mut s = motion;
    if let Some(ctl) = &lab.steering().controller {
        match ctl.status {
            Status::Reached { t } => s.push_str(&format!("; the goal was reached at t = {t:.0} s")),
            Status::Steering => {
                let d = o.position().distance(ctl.goal);
                if ctl.pump_until.is_some_and(|until| lab.t() < until) {
                    s.push_str(&format!("; pumping energy in, then steering to the goal, {d:.0} away"));
                } else {
                    s.push_str(&format!("; steering to the goal, {d:.0} away"));
                }
            }
        }
    } else if let Some(r) = lab.held_r() {
        s.push_str(&format!("; the mass is held at r = {r:.1}"));
    }
    if !lab.playing {
        s.push_str(" (paused)");
    }
    s
}

/// Which way a turning rate omega turns (positive: counter-clockwise, as the plane's axes).
fn turning(omega: f64) -> &'static str {
    if omega > 0.0 { "counter-clockwise" } else { "clockwise" }
}

/// The last sentence said and when (real seconds), deciding whether to say a new one.
#[derive(Clone, Debug, Default)]
pub struct Narrator {
    last: String,
    at: Option<f64>,
}

impl Narrator {
    /// The sentence to say now, if the last one is old enough and it changed;
    /// `describe` is asked only then (a frame would otherwise format a
    /// sentence it drops).
    pub fn next(&mut self, describe: impl FnOnce() -> String, now: f64) -> Option<String> {
        if self.at.is_some_and(|t| now - t < EVERY) {
            return None;
        }
        let sentence = describe();
        if sentence == self.last {
            return None;
        }
        self.last = sentence.clone();
        self.at = Some(now);
        Some(sentence)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use web_time::Duration;

    #[test]
    fn the_sentence_follows_the_motion_and_the_mass() {
        let mut lab = Lab::from_preset("fig-3.4.15");
        assert!(describe(&lab).starts_with("circling counter-clockwise, radius"), "{}", describe(&lab));
        lab.playing = false;
        assert!(describe(&lab).ends_with("(paused)"));
        lab.move_mass(1.2, true);
        assert!(describe(&lab).contains("the mass is held at r = 1.2"), "{}", describe(&lab));
        let mut lab = Lab::from_preset("fig-4.2.1");
        lab.steer_to(glam::DVec2::new(3.0, 4.0)).unwrap();
        lab.frame(0.1, Duration::from_secs(1));
        assert!(describe(&lab).contains("steering to the goal, 5 away"), "{}", describe(&lab));
    }

    #[test]
    fn a_sentence_is_said_once_and_not_more_often_than_every_two_seconds() {
        let mut n = Narrator::default();
        assert_eq!(n.next(|| "a".into(), 0.0).as_deref(), Some("a"));
        assert_eq!(n.next(|| "a".into(), 5.0), None, "unchanged");
        assert_eq!(n.next(|| "b".into(), 5.5).as_deref(), Some("b"));
        assert_eq!(n.next(|| "c".into(), 6.0), None, "too soon");
        assert_eq!(n.next(|| panic!("described too soon"), 6.5), None);
        assert_eq!(n.next(|| "c".into(), 7.6).as_deref(), Some("c"));
    }
}
