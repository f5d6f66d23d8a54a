//! The actuator's target schedule: piecewise constant, on intervals closed on the
//! left, the first target holding before the first time.

use serde::{Deserialize, Serialize};

/// `[[t0, r0], [t1, r1], ...]` with strictly increasing times (checked by
/// [`crate::sim::Scenario::validate`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Schedule(pub Vec<[f64; 2]>);

impl Schedule {
    /// A single target from the start.
    pub fn constant(r: f64) -> Self {
        Self(vec![[0.0, r]])
    }

    /// The target in effect at `t`: the last entry with `t_i <= t`, else the first.
    pub fn target_at(&self, t: f64) -> f64 {
        let i = self.0.partition_point(|e| e[0] <= t);
        self.0[i.saturating_sub(1)][1]
    }

    /// The first switch time strictly after `t` (where the target may change).
    pub fn next_switch_after(&self, t: f64) -> Option<f64> {
        let i = self.0.partition_point(|e| e[0] <= t);
        self.0.get(i).map(|e| e[0])
    }

    /// The switch times, for drawing them on plots and trails.
    pub fn switch_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.0.iter().map(|e| e[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_on_the_left_first_holds_before() {
        let s = Schedule(vec![[0.0, 1.0], [10.0, 0.4], [30.0, 2.0]]);
        assert_eq!(s.target_at(-5.0), 1.0);
        assert_eq!(s.target_at(0.0), 1.0);
        assert_eq!(s.target_at(9.999), 1.0);
        assert_eq!(s.target_at(10.0), 0.4);
        assert_eq!(s.target_at(29.0), 0.4);
        assert_eq!(s.target_at(30.0), 2.0);
        assert_eq!(s.target_at(1e9), 2.0);
        assert_eq!(s.next_switch_after(0.0), Some(10.0));
        assert_eq!(s.next_switch_after(10.0), Some(30.0));
        assert_eq!(s.next_switch_after(30.0), None);
        assert_eq!(Schedule(vec![[5.0, 3.0]]).target_at(0.0), 3.0);
    }
}
