//! The bounds a scenario's numbers must keep, and [`Allowed`], the values a
//! field accepts: shared by the parameters' table and the bodies' checks.

pub use crate::sim::range::Range;

/// Bound on every length, mass and stiffness: far beyond any physical use, it keeps
/// squares and products of parameters finite.
pub const PARAM_LIMIT: f64 = 1e6;
/// Smallest M, A, B: they must be positive, and this keeps ratios such as B / A
/// (in the added mass) finite.
pub const POSITIVE_MIN: f64 = 1e-6;
/// Largest |alpha| in radians: any angle, kept away from where sin/cos lose digits.
pub const ANGLE_LIMIT: f64 = 1e3;

/// The values a field accepts; its message names the range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Allowed {
    /// In [POSITIVE_MIN, PARAM_LIMIT].
    Positive,
    /// In [0, PARAM_LIMIT].
    NonNegative,
    /// 0, or in [POSITIVE_MIN, PARAM_LIMIT] (a lighter internal mass makes the
    /// spring's frequency sqrt(k / m) needlessly extreme).
    ZeroOrPositive,
    /// In [-PARAM_LIMIT, PARAM_LIMIT].
    Signed,
    /// A finite angle in radians in [-ANGLE_LIMIT, ANGLE_LIMIT].
    Angle,
    /// In [lo, hi] (the actuator's rate, the view's speed and zoom).
    Within(Range),
}

impl Allowed {
    /// The range in words: `in [0, 1e6]`.
    pub fn range(self) -> String {
        let lim = PARAM_LIMIT;
        match self {
            Allowed::Positive => format!("in [{POSITIVE_MIN:e}, {lim:e}]"),
            Allowed::NonNegative => format!("in [0, {lim:e}]"),
            Allowed::ZeroOrPositive => format!("0 or in [{POSITIVE_MIN:e}, {lim:e}]"),
            Allowed::Signed => format!("in [-{lim:e}, {lim:e}]"),
            Allowed::Angle => format!("a finite angle in radians in [-{ANGLE_LIMIT:e}, {ANGLE_LIMIT:e}]"),
            Allowed::Within(Range { lo, hi }) => format!("in [{lo:e}, {hi:e}]"),
        }
    }

    pub fn contains(self, v: f64) -> bool {
        let lim = PARAM_LIMIT;
        v.is_finite()
            && match self {
                Allowed::Positive => (POSITIVE_MIN..=lim).contains(&v),
                Allowed::NonNegative => (0.0..=lim).contains(&v),
                Allowed::ZeroOrPositive => v == 0.0 || (POSITIVE_MIN..=lim).contains(&v),
                Allowed::Signed => v.abs() <= lim,
                Allowed::Angle => v.abs() <= ANGLE_LIMIT,
                Allowed::Within(r) => r.contains(v),
            }
    }

    /// `Ok`, or the message that follows the field's path: `must be in [0, 1e6], got -1`.
    pub fn check(self, v: f64) -> Result<(), String> {
        if self.contains(v) {
            return Ok(());
        }
        // Below zero, "at least 0" is what a user needs to hear about the mass.
        let range = match self {
            Allowed::ZeroOrPositive if v < 0.0 || v.is_nan() => Allowed::NonNegative.range(),
            _ => self.range(),
        };
        Err(format!("must be {range}, got {v}"))
    }
}
