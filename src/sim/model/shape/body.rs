//! A body as a scenario file gives it (`params.body`): the kinds of [`Body`],
//! their numbers, and their checks, with errors that name the key.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::outline::{crossing, mass_properties};
use crate::sim::FieldError;

/// A body as a scenario file gives it (`params.body`). Lengths are in the body's
/// axes: x along f1, y along f2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Body {
    /// The elliptic plate of semi-axes A (along f1) and B: the same as top-level
    /// `A`, `B`, with its closed-form fluid tensor.
    #[allow(non_snake_case)]
    Ellipse { A: f64, B: f64 },
    /// Vertices in order (either way round), at least 3, not crossing.
    Polygon(Vec<DVec2>),
    /// A NACA 4-digit foil along f1: `code` ("2412": 2% camber at 40% chord, 12%
    /// thick) or `thickness`, `camber`, `camber_at` (fractions of the chord).
    Naca4(Naca4),
    /// The Joukowski image of a circle through `a` centred at `a (-thickness, camber)`:
    /// chord about 4a, a cusped trailing edge at +2a.
    Joukowski { a: f64, thickness: f64, camber: f64 },
    /// Two half-discs of `radius` joined by straight sides `length` long.
    Stadium { length: f64, radius: f64 },
    /// A `width` × `height` rectangle with corners rounded to `radius`.
    RoundedRectangle { width: f64, height: f64, radius: f64 },
    /// A fish-like profile `length` long and `thickness` × length at its widest:
    /// a round head, widest a quarter along, a slender tail.
    Fish { length: f64, thickness: f64 },
    /// Added masses measured or computed elsewhere (CFD, experiment): the plate's
    /// `I_C` about its centroid and the fluid's `F`, dimensional, about the
    /// centroid, ordered (rotation, f1, f2). `eps` does not apply; `A`, `B` only
    /// size the ellipse drawn for it.
    Tensor(TensorBody),
}

impl Body {
    /// A polygon body from its vertices written as `[x, y]` pairs.
    pub fn polygon(vertices: &[[f64; 2]]) -> Body {
        Body::Polygon(vertices.iter().map(|&v| DVec2::from(v)).collect())
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Naca4 {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub code: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camber: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camber_at: Option<f64>,
    pub chord: f64,
}

impl Naca4 {
    /// The foil's (thickness, camber, camber_at), from its code or its numbers.
    pub fn numbers(&self) -> Result<(f64, f64, f64), FieldError> {
        if let Some(code) = &self.code {
            let d: Vec<u32> = code.chars().filter_map(|c| c.to_digit(10)).collect();
            if code.len() != 4 || d.len() != 4 {
                return Err(bad("naca4.code", format!("must be four digits such as \"2412\", got {code:?}")));
            }
            let t = (d[2] * 10 + d[3]) as f64 / 100.0;
            return Ok((t, d[0] as f64 / 100.0, d[1] as f64 / 10.0));
        }
        let t = self.thickness.ok_or_else(|| bad("naca4", "needs a code or a thickness"))?;
        Ok((t, self.camber.unwrap_or(0.0), self.camber_at.unwrap_or(0.4)))
    }
}

#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TensorBody {
    pub I_C: f64,
    pub F: [[f64; 3]; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub A: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub B: Option<f64>,
}

/// Most vertices a polygon body may have.
pub const MAX_VERTICES: usize = 2000;

fn bad(what: &str, message: impl Into<String>) -> FieldError {
    FieldError::new(format!("body.{what}"), message)
}

fn positive(what: &str, name: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 && v <= crate::sim::model::limits::PARAM_LIMIT {
        Ok(())
    } else {
        Err(bad(what, format!("{name} must be positive and at most 1e6, got {v}")))
    }
}

fn fraction(what: &str, name: &str, v: f64, hi: f64) -> Result<(), FieldError> {
    if v.is_finite() && (0.0..=hi).contains(&v) {
        Ok(())
    } else {
        Err(bad(what, format!("{name} must be in [0, {hi}], got {v}")))
    }
}

impl Body {
    /// The key of its kind in the file (`polygon`, `naca4`, …).
    pub fn kind(&self) -> &'static str {
        match self {
            Body::Ellipse { .. } => "ellipse",
            Body::Polygon(_) => "polygon",
            Body::Naca4(_) => "naca4",
            Body::Joukowski { .. } => "joukowski",
            Body::Stadium { .. } => "stadium",
            Body::RoundedRectangle { .. } => "rounded_rectangle",
            Body::Fish { .. } => "fish",
            Body::Tensor(_) => "tensor",
        }
    }

    /// Checks the body's numbers; errors name the key (`body.naca4.chord`).
    pub fn validate(&self) -> Result<(), FieldError> {
        match self {
            Body::Ellipse { A, B } => {
                positive("ellipse", "A", *A)?;
                positive("ellipse", "B", *B)
            }
            Body::Polygon(v) => {
                if v.len() < 3 {
                    return Err(bad("polygon", format!("needs at least 3 vertices, got {}", v.len())));
                }
                if v.len() > MAX_VERTICES {
                    return Err(bad("polygon", format!("at most {MAX_VERTICES} vertices, got {}", v.len())));
                }
                if let Some(k) = v.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
                    return Err(bad(&format!("polygon[{k}]"), "must be two finite numbers"));
                }
                let (area, ..) = mass_properties(v);
                let extent = v.iter().fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
                let flat = area.is_nan() || area.abs() <= 1e-12 * extent.max(1e-300).powi(2);
                if let Some((i, j)) = crossing(v).filter(|_| !flat || v.len() > 3) {
                    return Err(bad(
                        "polygon",
                        format!("crosses itself: edge {i} meets edge {j} (edges count from 0)"),
                    ));
                }
                if flat {
                    return Err(bad("polygon", "has zero area"));
                }
                Ok(())
            }
            Body::Naca4(n) => {
                positive("naca4", "chord", n.chord)?;
                let (t, m, p) = n.numbers()?;
                if !(t.is_finite() && t > 0.0 && t <= 0.5) {
                    return Err(bad("naca4", format!("thickness must be in (0, 0.5], got {t}")));
                }
                fraction("naca4", "camber", m, 0.2)?;
                if m > 0.0 && !(p > 0.05 && p < 0.95) {
                    return Err(bad("naca4", format!("camber_at must be in (0.05, 0.95), got {p}")));
                }
                Ok(())
            }
            Body::Joukowski { a, thickness, camber } => {
                positive("joukowski", "a", *a)?;
                fraction("joukowski", "thickness", *thickness, 0.5)?;
                fraction("joukowski", "camber", *camber, 0.5)?;
                if *thickness == 0.0 {
                    return Err(bad("joukowski", "thickness must be above 0 (0 is a flat plate)"));
                }
                Ok(())
            }
            Body::Stadium { length, radius } => {
                positive("stadium", "radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0 && *length <= 1e6) {
                    return Err(bad("stadium", format!("length must be in [0, 1e6], got {length}")));
                }
                Ok(())
            }
            Body::RoundedRectangle { width, height, radius } => {
                positive("rounded_rectangle", "width", *width)?;
                positive("rounded_rectangle", "height", *height)?;
                fraction("rounded_rectangle", "radius", *radius, 0.5 * width.min(*height))
            }
            Body::Fish { length, thickness } => {
                positive("fish", "length", *length)?;
                if !(thickness.is_finite() && *thickness > 0.0 && *thickness <= 0.6) {
                    return Err(bad("fish", format!("thickness must be in (0, 0.6], got {thickness}")));
                }
                Ok(())
            }
            Body::Tensor(t) => {
                positive("tensor", "I_C", t.I_C)?;
                for (k, v) in [("A", t.A), ("B", t.B)] {
                    if let Some(v) = v {
                        positive("tensor", k, v)?;
                    }
                }
                let f = t.F;
                if f.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(bad("tensor.F", "must hold finite numbers"));
                }
                let scale = f.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
                if scale == 0.0 {
                    // No fluid at all (a sleigh in vacuum given by its tensor).
                    return Ok(());
                }
                for i in 0..3 {
                    for j in 0..i {
                        if (f[i][j] - f[j][i]).abs() > 1e-9 * scale {
                            return Err(bad(
                                "tensor.F",
                                format!("must be symmetric: F[{i}][{j}] = {} but F[{j}][{i}] = {}", f[i][j], f[j][i]),
                            ));
                        }
                    }
                }
                // Positive semi-definite (a fluid adds no negative inertia): leading
                // minors of F + a tiny multiple of the identity.
                let g = |i: usize, j: usize| f[i][j] + if i == j { 1e-12 * scale } else { 0.0 };
                let m1 = g(0, 0);
                let m2 = g(0, 0) * g(1, 1) - g(0, 1) * g(1, 0);
                let m3 = g(0, 0) * (g(1, 1) * g(2, 2) - g(1, 2) * g(2, 1))
                    - g(0, 1) * (g(1, 0) * g(2, 2) - g(1, 2) * g(2, 0))
                    + g(0, 2) * (g(1, 0) * g(2, 1) - g(1, 1) * g(2, 0));
                if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
                    return Err(bad(
                        "tensor.F",
                        "must be positive semidefinite (a fluid adds inertia, it never removes it)",
                    ));
                }
                Ok(())
            }
        }
    }
}
