//! Bodies of any shape (MODEL.md, "Bodies of any shape"): the outline in the
//! body's own axes (f1, f2), its area, centroid and moment about the centroid
//! (shoelace formulas), and the fluid's added-mass tensor from the panel method
//! (`sim::panel`), or a tensor given outright.
//!
//! A body's numbers are computed once, when it is first met, and kept in a
//! process-wide table, so that `Params` stays a small `Copy` value: it carries a
//! [`BodyRef`] — the table's index and the numbers the equations need — and the
//! outline is looked up only to draw it, edit it or write it to a file.

use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

use crate::sim::FieldError;
use crate::sim::model::panel_method;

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
    Polygon(Vec<[f64; 2]>),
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

/// What the equations need of a body, per unit plate mass and unit fluid density
/// where it scales with them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Shape {
    /// MODEL.md's closed form from `A`, `B`.
    #[default]
    Ellipse,
    /// An outline: its area S, its moment about the centroid per unit mass
    /// (`I_C = M i_c`) and the fluid tensor for unit density (`F = eps M / S f`).
    Outline { area: f64, i_c: f64, f: [[f64; 3]; 3] },
    /// Given outright (dimensional).
    Tensor { i_c: f64, f: [[f64; 3]; 3] },
}

/// A body as `Params` carries it: an index into the table of bodies met so far
/// (0: the ellipse of `A`, `B`) and its [`Shape`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyRef {
    id: u32,
    pub shape: Shape,
}

/// A body with everything computed from it.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaped {
    pub body: Body,
    /// The outline relative to its centroid, counter-clockwise, for drawing
    /// (empty for a tensor body).
    pub outline: Vec<[f64; 2]>,
    /// The centroid in the body's given coordinates (None for a tensor body).
    pub centroid: Option<[f64; 2]>,
    pub area: f64,
    pub shape: Shape,
    /// Half the outline's extent along f1 and f2 (a tensor body's A, B).
    pub half_extent: [f64; 2],
    /// CPU milliseconds its numbers took (NaN where there is no clock).
    pub compute_ms: f64,
}

static TABLE: Mutex<Vec<Arc<Shaped>>> = Mutex::new(Vec::new());

/// Points a smooth outline is drawn with.
const DRAWN: usize = 160;
/// Points its area, centroid and moment are taken from (polygon error ~1/N²).
const MASS_POINTS: usize = 4096;
/// Most vertices a polygon body may have.
pub const MAX_VERTICES: usize = 2000;

impl BodyRef {
    pub fn is_ellipse(&self) -> bool {
        self.id == 0
    }

    /// The body's index in the table (0: the ellipse): equal ids, equal outlines.
    pub fn id(&self) -> u32 {
        self.id
    }

    /// The body and what was computed from it (None for the ellipse).
    pub fn shaped(&self) -> Option<Arc<Shaped>> {
        if self.id == 0 {
            return None;
        }
        TABLE.lock().unwrap_or_else(|e| e.into_inner()).get(self.id as usize - 1).cloned()
    }

    /// The body's definition (None for the ellipse of `A`, `B`).
    pub fn body(&self) -> Option<Body> {
        self.shaped().map(|s| s.body.clone())
    }
}

/// Computes a body's numbers (or finds them, if it was met before) and returns
/// its reference. The ellipse gives the plain reference; its `A`, `B` are the
/// caller's to set.
pub fn intern(body: &Body) -> Result<BodyRef, FieldError> {
    if let Body::Ellipse { .. } = body {
        return Ok(BodyRef::default());
    }
    {
        let table = TABLE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = table.iter().position(|s| s.body == *body) {
            return Ok(BodyRef { id: k as u32 + 1, shape: table[k].shape });
        }
    }
    // Computed without the lock (it takes milliseconds); another thread may have
    // added the same body meanwhile, and then its entry is the one.
    let shaped = compute(body)?;
    let mut table = TABLE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(k) = table.iter().position(|s| s.body == *body) {
        return Ok(BodyRef { id: k as u32 + 1, shape: table[k].shape });
    }
    let shape = shaped.shape;
    table.push(Arc::new(shaped));
    Ok(BodyRef { id: table.len() as u32, shape })
}

fn bad(what: &str, message: impl Into<String>) -> FieldError {
    FieldError::new(format!("body.{what}"), message)
}

fn positive(what: &str, name: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 && v <= crate::sim::model::params::PARAM_LIMIT {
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

/// Area, centroid and polar moment about the centroid (per unit area) of a
/// closed polygon; the area is signed (positive counter-clockwise).
pub fn mass_properties(p: &[[f64; 2]]) -> (f64, [f64; 2], f64) {
    let (mut a2, mut cx, mut cy, mut ixx, mut iyy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % p.len()]);
        let c = x0 * y1 - x1 * y0;
        a2 += c;
        cx += (x0 + x1) * c;
        cy += (y0 + y1) * c;
        ixx += (y0 * y0 + y0 * y1 + y1 * y1) * c;
        iyy += (x0 * x0 + x0 * x1 + x1 * x1) * c;
    }
    let area = 0.5 * a2;
    let centroid = [cx / (6.0 * area), cy / (6.0 * area)];
    // Second moments about the origin, moved to the centroid (parallel axes).
    let polar = (ixx + iyy) / 12.0 / area - (centroid[0].powi(2) + centroid[1].powi(2));
    (area, centroid, polar)
}

/// Whether any two non-neighbouring edges of the closed polygon cross; the
/// first such pair.
fn crossing(p: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = p.len();
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 1..n {
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
            if o1 * o2 <= 0.0 && o3 * o4 <= 0.0 && !(o1 == 0.0 && o2 == 0.0) {
                return Some((i, j));
            }
        }
    }
    None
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
                let scale = f.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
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
                        "must be positive definite (a fluid adds inertia, it never removes it)",
                    ));
                }
                Ok(())
            }
        }
    }

    /// The outline as a closed counter-clockwise polygon of about `n` points, in
    /// the body's coordinates (None for a tensor body).
    pub fn outline(&self, n: usize) -> Option<Vec<[f64; 2]>> {
        use std::f64::consts::{PI, TAU};
        let n = n.max(8);
        let ring = |f: &dyn Fn(f64) -> [f64; 2]| (0..n).map(|k| f(k as f64 / n as f64)).collect::<Vec<_>>();
        let pts = match self {
            Body::Ellipse { A, B } => ring(&|s| [A * (TAU * s).cos(), B * (TAU * s).sin()]),
            Body::Polygon(v) => panel_method::graded(&counter_clockwise(v), n),
            Body::Naca4(foil) => {
                let (t, m, p) = foil.numbers().ok()?;
                let c = foil.chord;
                let half = n / 2;
                let surface = |beta: f64, upper: bool| {
                    let x = 0.5 * (1.0 - beta.cos());
                    let yt = 5.0
                        * t
                        * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3) - 0.1036 * x.powi(4));
                    let (yc, slope) = if m == 0.0 {
                        (0.0, 0.0)
                    } else if x < p {
                        (m / (p * p) * (2.0 * p * x - x * x), 2.0 * m / (p * p) * (p - x))
                    } else {
                        (
                            m / (1.0 - p).powi(2) * (1.0 - 2.0 * p + 2.0 * p * x - x * x),
                            2.0 * m / (1.0 - p).powi(2) * (p - x),
                        )
                    };
                    let th = slope.atan();
                    let s = if upper { 1.0 } else { -1.0 };
                    [c * (x - s * yt * th.sin() - 0.5), c * (yc + s * yt * th.cos())]
                };
                // From the trailing edge over the top to the nose, then under it back.
                let mut v: Vec<[f64; 2]> =
                    (0..half).map(|k| surface(PI * (1.0 - k as f64 / half as f64), true)).collect();
                v.extend((0..half).map(|k| surface(PI * k as f64 / half as f64, false)));
                v
            }
            Body::Joukowski { a, thickness, camber } => {
                let (mx, my) = (-a * thickness, a * camber);
                let r = (a - mx).hypot(my);
                let start = (-my).atan2(a - mx);
                ring(&|s| {
                    let t = start + TAU * s;
                    let (zx, zy) = (mx + r * t.cos(), my + r * t.sin());
                    let d = zx * zx + zy * zy;
                    [zx + a * a * zx / d, zy - a * a * zy / d]
                })
            }
            Body::Stadium { length, radius } => rounded_rectangle(length + 2.0 * radius, 2.0 * radius, *radius, n),
            Body::RoundedRectangle { width, height, radius } => rounded_rectangle(*width, *height, *radius, n),
            Body::Fish { length, thickness } => {
                let half = n / 2;
                // Half-width: a round head (sqrt), widest a quarter along, a slender tail.
                let w = |x: f64| x.sqrt() * (1.0 - x).powf(1.5) / (0.25f64.sqrt() * 0.75f64.powf(1.5));
                let at = |beta: f64, s: f64| {
                    let x = 0.5 * (1.0 - beta.cos());
                    [length * (0.5 - x), s * 0.5 * thickness * length * w(x)]
                };
                // Nose at +f1: from the nose over the top (+f2) to the tail, then back under it.
                let mut v: Vec<[f64; 2]> = (0..half).map(|k| at(PI * k as f64 / half as f64, -1.0)).collect();
                v.extend((0..half).map(|k| at(PI * (1.0 - k as f64 / half as f64), 1.0)));
                v
            }
            Body::Tensor(_) => return None,
        };
        Some(counter_clockwise(&pts))
    }
}

/// The same polygon, counter-clockwise.
fn counter_clockwise(v: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut v = v.to_vec();
    if mass_properties(&v).0 < 0.0 {
        v.reverse();
    }
    v
}

/// A rounded rectangle centred on the origin, sampled evenly along its perimeter.
fn rounded_rectangle(w: f64, h: f64, r: f64, n: usize) -> Vec<[f64; 2]> {
    use std::f64::consts::FRAC_PI_2;
    let (hx, hy) = (0.5 * w - r, 0.5 * h - r);
    // Four straight sides and four quarter arcs, counter-clockwise from (w/2, -hy).
    let pieces: [(f64, [f64; 2], [f64; 2]); 4] = [
        (2.0 * hy, [hx, -hy], [hx, hy]),
        (2.0 * hx, [hx, hy], [-hx, hy]),
        (2.0 * hy, [-hx, hy], [-hx, -hy]),
        (2.0 * hx, [-hx, -hy], [hx, -hy]),
    ];
    let arc = FRAC_PI_2 * r;
    let perimeter = 4.0 * arc + pieces.iter().map(|p| p.0).sum::<f64>();
    (0..n)
        .map(|k| {
            let mut s = perimeter * k as f64 / n as f64;
            for (q, (len, a, b)) in pieces.iter().enumerate() {
                if s < *len {
                    let f = s / len.max(1e-300);
                    let base = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                    let out = FRAC_PI_2 * q as f64;
                    return [base[0] + r * out.cos(), base[1] + r * out.sin()];
                }
                s -= len;
                if s < arc {
                    let angle = FRAC_PI_2 * q as f64 + s / r.max(1e-300);
                    return [b[0] + r * angle.cos(), b[1] + r * angle.sin()];
                }
                s -= arc;
            }
            [hx + r, -hy]
        })
        .collect()
}

fn compute(body: &Body) -> Result<Shaped, FieldError> {
    let elapsed = crate::sim::clock::stopwatch();
    body.validate()?;
    if let Body::Tensor(t) = body {
        let f = t.F;
        let half_extent = [t.A.unwrap_or(1.0), t.B.unwrap_or(1.0)];
        return Ok(Shaped {
            body: body.clone(),
            outline: Vec::new(),
            centroid: None,
            area: std::f64::consts::PI * half_extent[0] * half_extent[1],
            shape: Shape::Tensor { i_c: t.I_C, f },
            half_extent,
            compute_ms: elapsed(),
        });
    }
    let fine = body.outline(MASS_POINTS).unwrap_or_default();
    let (area, centroid, polar) = match body {
        Body::Polygon(v) => mass_properties(&counter_clockwise(v)),
        _ => mass_properties(&fine),
    };
    let sample = |n: usize| body.outline(n).unwrap_or_default();
    let f = panel_method::added_mass(sample, centroid, panel_method::PANELS);
    let drawn: Vec<[f64; 2]> = match body {
        Body::Polygon(v) => counter_clockwise(v),
        _ => body.outline(DRAWN).unwrap_or_default(),
    };
    let outline: Vec<[f64; 2]> = drawn.iter().map(|p| [p[0] - centroid[0], p[1] - centroid[1]]).collect();
    let half_extent = [0, 1].map(|k| outline.iter().fold(0.0f64, |m, p| m.max(p[k].abs())));
    Ok(Shaped {
        body: body.clone(),
        outline,
        centroid: Some(centroid),
        area,
        shape: Shape::Outline { area, i_c: polar, f },
        half_extent,
        compute_ms: elapsed(),
    })
}

/// A tensor given about another point, or in (surge, sway, yaw) order, brought to
/// the form a tensor body takes (about the centroid, ordered rotation, f1, f2):
/// with `d` the centroid minus the point it was given about, in the body's axes,
/// a velocity (ω, V) at the centroid is (ω, V − ω × d) there, so
/// `F_C = Tᵀ F_P T` with `T = [[1, 0, 0], [d2, 1, 0], [−d1, 0, 1]]`.
pub fn moved_to_centroid(f_at_point: [[f64; 3]; 3], d: [f64; 2]) -> [[f64; 3]; 3] {
    let t = [[1.0, 0.0, 0.0], [d[1], 1.0, 0.0], [-d[0], 0.0, 1.0]];
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (0..3).map(|k| (0..3).map(|l| t[k][i] * f_at_point[k][l] * t[l][j]).sum::<f64>()).sum();
        }
    }
    out
}

/// (surge, sway, yaw) order to (rotation, f1, f2) order.
pub fn from_surge_sway_yaw(f: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let order = [2, 0, 1];
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = f[order[i]][order[j]];
        }
    }
    out
}

/// What `sleigh shape` prints and the app's model info shows: the body's numbers
/// for the scenario's `M` and `eps`.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The body's kind (`ellipse`, `polygon`, `naca4`, …).
    pub body: &'static str,
    /// How F was found: the closed form, the panel method, or given.
    pub method: String,
    pub area: f64,
    /// In the body's given coordinates (null for a tensor body).
    pub centroid: Option<[f64; 2]>,
    pub M: f64,
    pub I_C: f64,
    /// The fluid's Kirchhoff tensor about the centroid, ordered (rotation, f1, f2).
    pub F: [[f64; 3]; 3],
    /// The fluid's density, eps M / area (null for a tensor body).
    pub rho_F: Option<f64>,
    /// Whether the blade's contact point (the centroid − (a, b)) lies inside the
    /// outline (null for a tensor body). Outside is allowed, as for the ellipse:
    /// the blade is then on a strut.
    pub contact_inside: Option<bool>,
}

/// The body of `p` reported for its `M` and `eps`.
pub fn report(p: &crate::sim::Params) -> Report {
    let inertia = crate::sim::Inertia::new(p);
    let d = inertia.body_d;
    let f = [
        [d[0][0] - inertia.I_C, d[0][1], d[0][2]],
        [d[1][0], d[1][1] - p.M, d[1][2]],
        [d[2][0], d[2][1], d[2][2] - p.M],
    ];
    let contact = [-p.a, -p.b];
    match p.body.shaped() {
        None => {
            let area = std::f64::consts::PI * p.A * p.B;
            Report {
                body: "ellipse",
                method: "closed form (Lamb)".into(),
                area,
                centroid: Some([0.0, 0.0]),
                M: p.M,
                I_C: inertia.I_C,
                F: f,
                rho_F: Some(p.eps * p.M / area),
                contact_inside: Some((p.a / p.A).powi(2) + (p.b / p.B).powi(2) < 1.0),
            }
        }
        Some(s) => {
            let tensor = matches!(s.shape, Shape::Tensor { .. });
            Report {
                body: s.body.kind(),
                method: if tensor {
                    "given".into()
                } else {
                    format!(
                        "panel method, {} and {} panels, Richardson-extrapolated",
                        panel_method::PANELS / 2,
                        panel_method::PANELS
                    )
                },
                area: s.area,
                centroid: s.centroid,
                M: p.M,
                I_C: inertia.I_C,
                F: f,
                rho_F: (!tensor).then(|| p.eps * p.M / s.area),
                contact_inside: (!tensor).then(|| inside(&s.outline, contact)),
            }
        }
    }
}

/// Whether `q` lies inside the closed polygon (even–odd rule).
pub fn inside(poly: &[[f64; 2]], q: [f64; 2]) -> bool {
    let mut c = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a[1] > q[1]) != (b[1] > q[1]) && q[0] < a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            c = !c;
        }
    }
    c
}

impl Body {
    /// The body as a link value, numbers written by `num`: `naca4:2412:4`,
    /// `polygon:0,0;3,0.4;2,1.5`, `fish:3:0.25`, `tensor:I_C:Fww,Fw1,Fw2,F11,F12,F22`, …
    pub fn to_link(&self, num: fn(f64) -> String) -> String {
        let list = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(":");
        match self {
            Body::Ellipse { .. } => "ellipse".into(),
            Body::Polygon(v) => {
                let pts: Vec<String> = v.iter().map(|p| format!("{},{}", num(p[0]), num(p[1]))).collect();
                format!("polygon:{}", pts.join(";"))
            }
            Body::Naca4(n) => match (&n.code, n.thickness) {
                (Some(code), _) => format!("naca4:{code}:{}", num(n.chord)),
                (None, t) => format!(
                    "naca4:{},{},{}:{}",
                    num(t.unwrap_or(0.12)),
                    num(n.camber.unwrap_or(0.0)),
                    num(n.camber_at.unwrap_or(0.4)),
                    num(n.chord)
                ),
            },
            Body::Joukowski { a, thickness, camber } => format!("joukowski:{}", list(&[*a, *thickness, *camber])),
            Body::Stadium { length, radius } => format!("stadium:{}", list(&[*length, *radius])),
            Body::RoundedRectangle { width, height, radius } => {
                format!("rounded_rectangle:{}", list(&[*width, *height, *radius]))
            }
            Body::Fish { length, thickness } => format!("fish:{}", list(&[*length, *thickness])),
            Body::Tensor(t) => {
                let f = t.F;
                let upper = [f[0][0], f[0][1], f[0][2], f[1][1], f[1][2], f[2][2]];
                let mut v = format!("tensor:{}:{}", num(t.I_C), upper.map(num).join(","));
                if let (Some(a), Some(b)) = (t.A, t.B) {
                    v.push_str(&format!(":{}:{}", num(a), num(b)));
                }
                v
            }
        }
    }

    /// Reads [`Body::to_link`]'s form; errors name the `body` key and say the form.
    pub fn from_link(v: &str) -> Result<Body, FieldError> {
        let form = "one of ellipse, polygon:X,Y;X,Y;X,Y…, naca4:CODE:CHORD, naca4:THICKNESS,CAMBER,CAMBER_AT:CHORD, \
                    joukowski:A:THICKNESS:CAMBER, stadium:LENGTH:RADIUS, rounded_rectangle:WIDTH:HEIGHT:RADIUS, \
                    fish:LENGTH:THICKNESS, tensor:I_C:Fww,Fw1,Fw2,F11,F12,F22[:A:B]";
        let shown: String = v.chars().take(40).collect();
        let bad = || FieldError::new("body", format!("must be {form}; got {shown:?}"));
        let num = |t: &str| t.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(bad);
        let nums = |t: &str, sep: char| t.split(sep).map(num).collect::<Result<Vec<f64>, _>>();
        let (kind, rest) = v.split_once(':').unwrap_or((v, ""));
        let body = match kind {
            "ellipse" if rest.is_empty() => Body::Ellipse { A: 1.0, B: 1.0 },
            "polygon" => Body::Polygon(
                rest.split(';')
                    .map(|p| match nums(p, ',')?[..] {
                        [x, y] => Ok([x, y]),
                        _ => Err(bad()),
                    })
                    .collect::<Result<_, _>>()?,
            ),
            "naca4" => {
                let (head, chord) = rest.split_once(':').ok_or_else(bad)?;
                let chord = num(chord)?;
                if head.contains(',') {
                    let [t, c, p] = nums(head, ',')?[..] else { return Err(bad()) };
                    Body::Naca4(Naca4 { code: None, thickness: Some(t), camber: Some(c), camber_at: Some(p), chord })
                } else {
                    Body::Naca4(Naca4 {
                        code: Some(head.to_string()),
                        thickness: None,
                        camber: None,
                        camber_at: None,
                        chord,
                    })
                }
            }
            "joukowski" => match nums(rest, ':')?[..] {
                [a, thickness, camber] => Body::Joukowski { a, thickness, camber },
                _ => return Err(bad()),
            },
            "stadium" => match nums(rest, ':')?[..] {
                [length, radius] => Body::Stadium { length, radius },
                _ => return Err(bad()),
            },
            "rounded_rectangle" => match nums(rest, ':')?[..] {
                [width, height, radius] => Body::RoundedRectangle { width, height, radius },
                _ => return Err(bad()),
            },
            "fish" => match nums(rest, ':')?[..] {
                [length, thickness] => Body::Fish { length, thickness },
                _ => return Err(bad()),
            },
            "tensor" => {
                let parts: Vec<&str> = rest.split(':').collect();
                let (ic, f, ab) = match parts[..] {
                    [ic, f] => (ic, f, None),
                    [ic, f, a, b] => (ic, f, Some((num(a)?, num(b)?))),
                    _ => return Err(bad()),
                };
                let [ww, w1, w2, f11, f12, f22] = nums(f, ',')?[..] else { return Err(bad()) };
                let f = [[ww, w1, w2], [w1, f11, f12], [w2, f12, f22]];
                Body::Tensor(TensorBody { I_C: num(ic)?, F: f, A: ab.map(|x| x.0), B: ab.map(|x| x.1) })
            }
            _ => return Err(bad()),
        };
        body.validate().map_err(|e| FieldError::new("body", format!("{}: {}", e.field, e.message)))?;
        Ok(body)
    }
}
