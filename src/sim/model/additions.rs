//! Beyond the ideal fluid (MODEL.md, last section): the mass on any straight
//! track, an internal rotor, drag at the centroid, and the periodic gaits that
//! drive the mass and the rotor. Each is zero or none by default, so a scenario
//! without them is the ideal-fluid sleigh it always was.

use serde::{Deserialize, Serialize};

use crate::sim::FieldError;
use crate::sim::math;

/// The mass's track in the blade frame: it sits at
/// `P + (d1 + r cos beta) e1 + (d2 + r sin beta) e2` (MODEL.md's d1, d2, beta).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Track {
    /// d1: the track's origin along the blade.
    #[serde(default)]
    pub along: f64,
    /// d2: the track's origin across the blade.
    #[serde(default)]
    pub across: f64,
    /// beta: the track's angle from the blade.
    #[serde(default)]
    pub angle: f64,
}

impl Track {
    pub fn is_zero(&self) -> bool {
        *self == Track::default()
    }
}

/// A balanced flywheel at angle psi to the body: inertia `J_r`, an optional
/// torsion spring `k_psi` and bearing damper `c_psi`.
#[allow(non_snake_case)] // J is MODEL.md's J_r, as the file writes it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    #[serde(default)]
    pub J: f64,
    #[serde(default)]
    pub k: f64,
    #[serde(default)]
    pub c: f64,
}

impl Rotor {
    pub fn is_zero(&self) -> bool {
        *self == Rotor::default()
    }
}

/// Drag on the body's twist at its centroid, in body axes ordered as F
/// (rotation, f1, f2): `f = -(linear w + quadratic |w| w)` component-wise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drag {
    #[serde(default)]
    pub linear: [f64; 3],
    #[serde(default)]
    pub quadratic: [f64; 3],
}

impl Drag {
    pub fn is_zero(&self) -> bool {
        *self == Drag::default()
    }
}

/// Drag as the sleigh's velocities (omega, u) feel it: the twist at the
/// centroid is `w = J (omega, u)`, J's rows (1, 0), (-b, cos alpha),
/// (a, sin alpha), and the momenta's rates gain `J^T f`. Formed once a model:
/// the linear part as the 2x2 matrix `J^T L J`, the quadratic weights with J
/// in them, so the right-hand side's chain from the velocities to the rates is
/// short (with a fast sine, the drag's time was that chain's latency).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BladeDrag {
    /// J's rows 2 and 3 (row 1 is (1, 0)).
    j: [[f64; 2]; 2],
    /// `J^T L J`.
    linear: [[f64; 2]; 2],
    /// Row k of `J^T diag(q)`'s columns: the weights of `|w_k| w_k` in each rate.
    quad: [[f64; 3]; 2],
}

impl BladeDrag {
    pub fn new(drag: &Drag, a: f64, b: f64, (sa, ca): (f64, f64)) -> Self {
        let rows = [[1.0, 0.0], [-b, ca], [a, sa]];
        let (l, q) = (drag.linear, drag.quadratic);
        let linear = [0, 1].map(|i| [0, 1].map(|j| (0..3).map(|k| rows[k][i] * l[k] * rows[k][j]).sum()));
        let quad = [0, 1].map(|i| [0, 1, 2].map(|k| rows[k][i] * q[k]));
        Self { j: [rows[1], rows[2]], linear, quad }
    }

    /// The rates `J^T f` it adds to p1 and p2 at (omega, u). The power it
    /// takes is `-(omega, u) . J^T f` (= -w . f).
    #[inline(always)]
    pub fn rates(&self, omega: f64, u: f64) -> (f64, f64) {
        let [j1, j2] = self.j;
        let w1 = j1[0] * omega + j1[1] * u;
        let w2 = j2[0] * omega + j2[1] * u;
        let s = [omega.abs() * omega, w1.abs() * w1, w2.abs() * w2];
        let [l1, l2] = self.linear;
        let [q1, q2] = self.quad;
        let f1 = -(l1[0] * omega + l1[1] * u) - (q1[0] * s[0] + q1[1] * s[1] + q1[2] * s[2]);
        let f2 = -(l2[0] * omega + l2[1] * u) - (q2[1] * s[1] + q2[2] * s[2]);
        (f1, f2)
    }
}

/// A periodic command: `mean + amplitude sin(2 pi t / period + phase)`, the
/// mass's target or the rotor's torque or rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gait {
    #[serde(default)]
    pub mean: f64,
    #[serde(default)]
    pub amplitude: f64,
    pub period: f64,
    #[serde(default)]
    pub phase: f64,
}

/// Largest gait amplitude or mean: as for the parameters, far beyond any use.
const GAIT_LIMIT: f64 = crate::sim::model::limits::PARAM_LIMIT;
/// The allowed gait periods: positive, and short enough that a run sees a cycle.
pub const PERIOD_RANGE: crate::sim::range::Range = crate::sim::range::Range::new(1e-6, 1e6);

impl Gait {
    #[inline]
    fn angle(&self, t: f64) -> f64 {
        std::f64::consts::TAU * t / self.period + self.phase
    }

    /// Its value at `t`.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        self.mean + self.wave(t)
    }

    /// Its swing about the mean at `t`: what a steering plan keeps while it
    /// moves the mean.
    #[inline]
    pub fn wave(&self, t: f64) -> f64 {
        self.amplitude * math::sin(self.angle(t))
    }

    /// Its rate of change at `t`.
    #[inline]
    pub fn rate(&self, t: f64) -> f64 {
        self.amplitude * std::f64::consts::TAU / self.period * math::cos(self.angle(t))
    }

    /// Checks each number, naming it under `prefix` (`mode.driven.gait.period`).
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        for (name, v) in [("mean", self.mean), ("amplitude", self.amplitude), ("phase", self.phase)] {
            if !(v.is_finite() && v.abs() <= GAIT_LIMIT) {
                return Err(FieldError::new(
                    format!("{prefix}.{name}"),
                    format!("must be in [-{GAIT_LIMIT:e}, {GAIT_LIMIT:e}], got {v}"),
                ));
            }
        }
        if !PERIOD_RANGE.contains(self.period) {
            return Err(FieldError::new(
                format!("{prefix}.period"),
                format!("must be in [{:e}, {:e}], got {}", PERIOD_RANGE.lo, PERIOD_RANGE.hi, self.period),
            ));
        }
        Ok(())
    }
}

/// How the rotor turns: `"free"` (on its spring, if any), driven by a motor
/// torque `{"torque": GAIT}`, or by its rate `{"rate": GAIT}` (a servo).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotorDrive {
    #[default]
    Free,
    Torque(Gait),
    Rate(Gait),
}

impl RotorDrive {
    pub fn is_free(&self) -> bool {
        matches!(self, RotorDrive::Free)
    }

    /// The gait, if the rotor is driven.
    pub fn gait(&self) -> Option<&Gait> {
        match self {
            RotorDrive::Free => None,
            RotorDrive::Torque(g) | RotorDrive::Rate(g) => Some(g),
        }
    }

    /// The gait, if it drives a rotor that is there (`rotor.J > 0`): what
    /// a swimmer is steered by when its mass is not actuated.
    pub fn gait_on(&self, rotor: &Rotor) -> Option<&Gait> {
        self.gait().filter(|_| rotor.J > 0.0)
    }

    /// Its key in the file and the link: `torque` or `rate`.
    pub fn kind(&self) -> &'static str {
        match self {
            RotorDrive::Free => "free",
            RotorDrive::Torque(_) => "torque",
            RotorDrive::Rate(_) => "rate",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MODEL.md's drag on the twist `w` at the centroid, component by component.
    fn twist_force(drag: &Drag, w: [f64; 3]) -> [f64; 3] {
        let (l, q) = (drag.linear, drag.quadratic);
        [0, 1, 2].map(|k| -(l[k] * w[k] + q[k] * w[k].abs() * w[k]))
    }

    /// The folded drag is MODEL.md's: `J^T f(J xi)` with the twist at the
    /// centroid, and its power `-w . f`, for a blade off the axis and turned.
    #[test]
    fn the_folded_drag_is_the_twists() {
        let drag = Drag { linear: [0.05, 0.1, 0.3], quadratic: [0.02, 0.07, 0.05] };
        let (a, b, alpha) = (0.4, -0.3, 0.7_f64);
        let folded = BladeDrag::new(&drag, a, b, (alpha.sin(), alpha.cos()));
        for (omega, u) in [(0.3, 1.2), (-0.8, 0.4), (0.0, -2.0), (1.5, 0.0)] {
            let w = [omega, -b * omega + alpha.cos() * u, a * omega + alpha.sin() * u];
            let f = twist_force(&drag, w);
            let want = (f[0] - b * f[1] + a * f[2], alpha.cos() * f[1] + alpha.sin() * f[2]);
            let (f1, f2) = folded.rates(omega, u);
            assert!((f1 - want.0).abs() < 1e-14 && (f2 - want.1).abs() < 1e-14, "{:?} against {want:?}", (f1, f2));
            let power = -(w[0] * f[0] + w[1] * f[1] + w[2] * f[2]);
            assert!((-(omega * f1 + u * f2) - power).abs() < 1e-14);
        }
    }

    #[test]
    fn a_gait_and_its_rate() {
        let g = Gait { mean: 0.5, amplitude: 2.0, period: 4.0, phase: 0.3 };
        let h = 1e-6;
        for t in [0.0, 0.7, 3.9, -2.0] {
            let fd = (g.at(t + h) - g.at(t - h)) / (2.0 * h);
            assert!((fd - g.rate(t)).abs() < 1e-8, "t = {t}");
        }
        assert!((g.at(4.0) - g.at(0.0)).abs() < 1e-14, "periodic");
        assert!(g.validate("x").is_ok());
    }

    #[test]
    fn bad_periods_are_named() {
        let g = Gait { mean: 0.0, amplitude: 1.0, period: 0.0, phase: 0.0 };
        assert_eq!(g.validate("rotor_drive.rate").unwrap_err().field, "rotor_drive.rate.period");
        let g = Gait { period: 1.0, mean: f64::NAN, ..g };
        assert_eq!(g.validate("mode.driven.gait").unwrap_err().field, "mode.driven.gait.mean");
    }

    #[test]
    fn the_rotor_drive_reads_as_the_issue_writes_it() {
        let free: RotorDrive = serde_json::from_str(r#""free""#).unwrap();
        assert!(free.is_free());
        let rate: RotorDrive = serde_json::from_str(r#"{"rate": {"amplitude": 2, "period": 3}}"#).unwrap();
        assert_eq!(rate, RotorDrive::Rate(Gait { mean: 0.0, amplitude: 2.0, period: 3.0, phase: 0.0 }));
        assert!(serde_json::from_str::<RotorDrive>(r#"{"spin": {"period": 3}}"#).is_err());
    }
}
