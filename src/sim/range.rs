//! A closed interval, for every room of the core: the integrator's tolerances,
//! the table's ranges and sliders, the view's bounds.

/// A closed interval [lo, hi]: a setting's bounds, a slider's span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
}

impl Range {
    pub const fn new(lo: f64, hi: f64) -> Self {
        Range { lo, hi }
    }

    pub fn contains(self, v: f64) -> bool {
        (self.lo..=self.hi).contains(&v)
    }

    /// `v` brought into the range.
    pub fn clamp(self, v: f64) -> f64 {
        v.clamp(self.lo, self.hi)
    }
}
