//! Physical parameters of the sleigh (MODEL.md "Geometry" and "Beyond the ideal
//! fluid") and their table; the inertia they imply is `sim::model::inertia`.
#![allow(non_snake_case)] // M, A, B, mA, mB, J_F, I_C are MODEL.md's names.

use serde::{Deserialize, Serialize};

pub use crate::sim::model::additions::{Drag, Rotor, Track};
pub(crate) use crate::sim::model::field::field;
pub use crate::sim::model::field::{Field, FieldId, Group};
pub use crate::sim::model::inertia::{Inertia, Locked, solve2};
pub use crate::sim::model::limits::{ANGLE_LIMIT, Allowed, PARAM_LIMIT, POSITIVE_MIN, Range};
use crate::sim::model::shape::{Body, BodyRef};

/// The body, the internal mass and the fluid. Names and meanings are MODEL.md's.
/// The body is the ellipse of `A`, `B` unless `body` says otherwise (a file's
/// `params.body`, see `sim::model::shape`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ParamsFile", into = "ParamsFile")]
pub struct Params {
    /// Mass of the plate.
    pub M: f64,
    /// Semi-axis along the body axis f1 (the ellipse's; another body's half
    /// length along f1, used only to size what is drawn).
    pub A: f64,
    /// Semi-axis along f2.
    pub B: f64,
    /// Offset of the centroid (the ellipse's centre) from the contact point along f1.
    pub a: f64,
    /// Offset along f2.
    pub b: f64,
    /// Angle of the blade from the body axis f1.
    pub alpha: f64,
    /// The internal point mass on the blade line.
    pub m: f64,
    /// Spring constant, U(r) = k r^2 / 2.
    pub k: f64,
    /// Fluid density as a multiple of the plate's (0: vacuum, 1: the dissertation).
    pub eps: f64,
    /// The body when it is not the ellipse of `A`, `B`.
    pub body: BodyRef,
    /// Damper on the mass's spring, acting on a free mass only (MODEL.md's c).
    pub c: f64,
    /// The mass's straight track in the body (the blade line by default).
    pub track: Track,
    /// The internal rotor (none when its J is 0).
    pub rotor: Rotor,
    /// Drag at the centroid (none by default: the ideal fluid).
    pub drag: Drag,
}

/// `Params` as a scenario file holds them: `A`, `B` for the ellipse, or a
/// `body` of another shape (whose `A`, `B` may be left out).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamsFile {
    M: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    A: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    B: Option<f64>,
    #[serde(default)]
    a: f64,
    #[serde(default)]
    b: f64,
    #[serde(default)]
    alpha: f64,
    #[serde(default)]
    m: f64,
    #[serde(default = "default_k")]
    k: f64,
    #[serde(default = "default_eps")]
    eps: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    body: Option<Body>,
    #[serde(default, skip_serializing_if = "is_zero")]
    c: f64,
    #[serde(default, skip_serializing_if = "Track::is_zero")]
    track: Track,
    #[serde(default, skip_serializing_if = "Rotor::is_zero")]
    rotor: Rotor,
    #[serde(default, skip_serializing_if = "Drag::is_zero")]
    drag: Drag,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl TryFrom<ParamsFile> for Params {
    type Error = String;

    fn try_from(f: ParamsFile) -> Result<Self, String> {
        let missing = |k: &str| format!("missing field `{k}` (the ellipse's semi-axis; or give `body`)");
        let (body, axes) = match &f.body {
            None => (BodyRef::default(), None),
            Some(Body::Ellipse { A, B }) => (BodyRef::default(), Some((*A, *B))),
            Some(other) => {
                let r = crate::sim::model::shape::intern(other).map_err(|e| format!("{}: {}", e.field, e.message))?;
                let extent = r.shaped().map_or([1.0, 1.0], |s| s.half_extent.to_array());
                (r, Some((f.A.unwrap_or(extent[0]), f.B.unwrap_or(extent[1]))))
            }
        };
        let (A, B) = match axes {
            Some(ab) => ab,
            None => (f.A.ok_or_else(|| missing("A"))?, f.B.ok_or_else(|| missing("B"))?),
        };
        let (c, track, rotor, drag) = (f.c, f.track, f.rotor, f.drag);
        Ok(Params {
            M: f.M,
            A,
            B,
            a: f.a,
            b: f.b,
            alpha: f.alpha,
            m: f.m,
            k: f.k,
            eps: f.eps,
            body,
            c,
            track,
            rotor,
            drag,
        })
    }
}

impl From<Params> for ParamsFile {
    fn from(p: Params) -> Self {
        let body = p.body.body();
        // Another body's A, B only size the drawing: written only for the ellipse.
        let (A, B) = if body.is_none() { (Some(p.A), Some(p.B)) } else { (None, None) };
        let (c, track, rotor, drag) = (p.c, p.track, p.rotor, p.drag);
        ParamsFile {
            M: p.M,
            A,
            B,
            a: p.a,
            b: p.b,
            alpha: p.alpha,
            m: p.m,
            k: p.k,
            eps: p.eps,
            body,
            c,
            track,
            rotor,
            drag,
        }
    }
}

fn default_k() -> f64 {
    1.0
}

fn default_eps() -> f64 {
    1.0
}

impl Default for Params {
    /// The scenario-file example of the CLI: an elliptic sleigh with a blade offset.
    fn default() -> Self {
        Self {
            M: 2.0,
            A: 2.0,
            B: 1.0,
            a: 0.2,
            b: 0.0,
            alpha: 0.0,
            m: 1.0,
            k: 1.0,
            eps: 1.0,
            body: BodyRef::default(),
            c: 0.0,
            track: Track::default(),
            rotor: Rotor::default(),
            drag: Drag::default(),
        }
    }
}

/// A parameter of [`PARAMS`], stored by its place and written by its name.
pub type ParamId = FieldId<Params>;

impl ParamId {
    pub fn all() -> impl Iterator<Item = ParamId> {
        FieldId::every(PARAMS)
    }

    pub fn param(name: &str) -> Option<ParamId> {
        FieldId::by_name(PARAMS, name)
    }
}

impl<'de> Deserialize<'de> for ParamId {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        ParamId::param(&name).ok_or_else(|| serde::de::Error::custom(format!("no parameter is called {name:?}")))
    }
}

/// The handles of [`PARAMS`]: the ellipse's semi-axes, the centroid's offset from
/// the contact point, the blade's angle, the plate's mass, the internal mass, its
/// spring and the fluid's density (MODEL.md's A, B, a, b, alpha, M, m, k, eps).
pub const SEMI_AXIS_A: ParamId = FieldId::named(PARAMS, "A");
pub const SEMI_AXIS_B: ParamId = FieldId::named(PARAMS, "B");
pub const OFFSET_A: ParamId = FieldId::named(PARAMS, "a");
pub const OFFSET_B: ParamId = FieldId::named(PARAMS, "b");
pub const ALPHA: ParamId = FieldId::named(PARAMS, "alpha");
pub const PLATE_MASS: ParamId = FieldId::named(PARAMS, "M");
pub const MASS: ParamId = FieldId::named(PARAMS, "m");
pub const SPRING_K: ParamId = FieldId::named(PARAMS, "k");
pub const EPS: ParamId = FieldId::named(PARAMS, "eps");

impl ParamId {
    /// Only the ellipse has them: another body's size comes from its outline.
    pub fn ellipse_only(self) -> bool {
        self == SEMI_AXIS_A || self == SEMI_AXIS_B
    }
}

/// MODEL.md's parameters, in the order the panel, the link and the docs show them:
/// the body (A … M), the internal mass (m, k), the fluid (eps).
pub const PARAMS: &[Field<Params>] = &[
    field!(
        Params,
        Body,
        A,
        Allowed::Positive,
        Some(Range::new(0.1, 5.0)),
        "length",
        "Semi-axis of the elliptic plate along its body axis f1 (the ellipse only)"
    ),
    field!(
        Params,
        Body,
        B,
        Allowed::Positive,
        Some(Range::new(0.1, 5.0)),
        "length",
        "Semi-axis of the elliptic plate along f2 (the ellipse only)"
    ),
    field!(
        Params,
        Body,
        a,
        Allowed::Signed,
        Some(Range::new(-3.0, 3.0)),
        "length",
        "Offset of the body's centroid (the ellipse's centre) from the blade contact point along the body axis f1"
    ),
    field!(
        Params,
        Body,
        b,
        Allowed::Signed,
        Some(Range::new(-3.0, 3.0)),
        "length",
        "Offset of the body's centroid from the contact point along f2"
    ),
    field!(
        Params,
        Body,
        alpha,
        Allowed::Angle,
        Some(Range::new(-std::f64::consts::PI, std::f64::consts::PI)),
        "rad",
        "Angle of the blade from the body axis f1"
    ),
    field!(Params, Body, M, Allowed::Positive, Some(Range::new(0.1, 10.0)), "mass", "Mass of the plate"),
    field!(
        Params,
        Mass,
        m,
        Allowed::ZeroOrPositive,
        Some(Range::new(0.0, 5.0)),
        "mass",
        "The point mass sliding along the blade line, at P + r e1"
    ),
    field!(
        Params,
        Mass,
        k,
        Allowed::NonNegative,
        Some(Range::new(0.0, 20.0)),
        "force/length",
        "Spring constant: U(r) = k r² / 2, equilibrium above the contact point"
    ),
    field!(
        Params,
        Fluid,
        eps,
        Allowed::NonNegative,
        Some(Range::new(0.0, 3.0)),
        "ratio",
        "Fluid density as a multiple of the plate's: 0 = vacuum, 1 = the dissertation's ideal fluid"
    ),
];

impl Params {
    /// Checks every field of [`PARAMS`]; errors name the field by its path under
    /// `prefix` (e.g. `params.A`) and give the allowed range.
    pub fn validate(&self, prefix: &str) -> Result<(), crate::sim::FieldError> {
        PARAMS.iter().try_for_each(|f| f.validate(self, prefix))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With no fluid, alpha = 0 and no offsets, I(r) is the dissertation's (2.2.2).
    #[test]
    fn vacuum_inertia_is_the_plate_plus_mass() {
        let p = Params { a: 0.0, b: 0.0, eps: 0.0, ..Params::default() };
        let i = Inertia::new(&p).locked(0.7);
        let ic = p.M * (p.A * p.A + p.B * p.B) / 4.0;
        assert!((i.I11 - (ic + p.m * 0.49)).abs() < 1e-14);
        assert_eq!(i.I12, 0.0);
        assert_eq!(i.I13, p.m * 0.7);
        assert_eq!(i.I22, p.M + p.m);
        assert_eq!(i.I23, 0.0);
    }

    /// MODEL.md difference 2: for alpha != 0 the couplings are
    /// M (a sin(alpha) - b cos(alpha)) and M (a cos(alpha) + b sin(alpha)).
    #[test]
    fn rotated_blade_couplings() {
        let p = Params { a: 0.3, b: -0.2, alpha: 0.7, eps: 0.0, m: 0.0, ..Params::default() };
        let i = Inertia::new(&p).locked(0.0);
        let (s, c) = p.alpha.sin_cos();
        assert!((i.I12 - p.M * (p.a * s - p.b * c)).abs() < 1e-15);
        assert!((i.I13 - p.M * (p.a * c + p.b * s)).abs() < 1e-15);
        assert!((i.I11 - (p.M * (p.A * p.A + p.B * p.B) / 4.0 + p.M * (p.a * p.a + p.b * p.b))).abs() < 1e-14);
    }

    /// The added-mass coefficients of an elliptic cylinder (Lamb; MODEL.md difference 1).
    #[test]
    fn fluid_added_mass() {
        let p = Params::default();
        let i = Inertia::new(&p);
        let rho_f = p.eps * p.M / (std::f64::consts::PI * p.A * p.B);
        let pi = std::f64::consts::PI;
        assert!((i.mA - pi * rho_f * p.B * p.B).abs() < 1e-14);
        assert!((i.mB - pi * rho_f * p.A * p.A).abs() < 1e-14);
        assert!((i.J_F - pi * rho_f * (p.A * p.A - p.B * p.B).powi(2) / 8.0).abs() < 1e-14);
    }
}
