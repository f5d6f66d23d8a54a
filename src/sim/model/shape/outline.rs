//! Outlines: each kind of body as a closed counter-clockwise polygon, and the
//! polygon geometry the rest uses (area, centroid and moment by the shoelace
//! formulas, self-crossing, inside or out).

use super::Body;
use crate::sim::math;
use crate::sim::model::panel_method;
use glam::DVec2;

/// Area, centroid and polar moment about the centroid (per unit area) of a
/// closed polygon; the area is signed (positive counter-clockwise).
pub fn mass_properties(p: &[DVec2]) -> (f64, DVec2, f64) {
    let (mut a2, mut cx, mut cy, mut ixx, mut iyy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let (DVec2 { x: x0, y: y0 }, DVec2 { x: x1, y: y1 }) = (p[i], p[(i + 1) % p.len()]);
        let c = x0 * y1 - x1 * y0;
        a2 += c;
        cx += (x0 + x1) * c;
        cy += (y0 + y1) * c;
        ixx += (y0 * y0 + y0 * y1 + y1 * y1) * c;
        iyy += (x0 * x0 + x0 * x1 + x1 * x1) * c;
    }
    let area = 0.5 * a2;
    let centroid = DVec2::new(cx / (6.0 * area), cy / (6.0 * area));
    // Second moments about the origin, moved to the centroid (parallel axes).
    let polar = (ixx + iyy) / 12.0 / area - (centroid[0].powi(2) + centroid[1].powi(2));
    (area, centroid, polar)
}

/// Whether any two non-neighbouring edges of the closed polygon cross; the
/// first such pair.
pub(super) fn crossing(p: &[DVec2]) -> Option<(usize, usize)> {
    let n = p.len();
    let orient = |a: DVec2, b: DVec2, c: DVec2| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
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
    /// The outline as a closed counter-clockwise polygon of about `n` points, in
    /// the body's coordinates (None for a tensor body).
    pub fn outline(&self, n: usize) -> Option<Vec<DVec2>> {
        use std::f64::consts::{PI, TAU};
        let n = n.max(8);
        let ring = |f: &dyn Fn(f64) -> DVec2| (0..n).map(|k| f(k as f64 / n as f64)).collect::<Vec<_>>();
        let pts = match self {
            Body::Ellipse { A, B } => ring(&|s| DVec2::new(A * math::cos(TAU * s), B * math::sin(TAU * s))),
            Body::Polygon(v) => panel_method::graded(&counter_clockwise(v), n),
            Body::Naca4(foil) => {
                let (t, m, p) = foil.numbers().ok()?;
                let c = foil.chord;
                let half = n / 2;
                let surface = |beta: f64, upper: bool| {
                    let x = 0.5 * (1.0 - math::cos(beta));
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
                    let th = math::atan(slope);
                    let s = if upper { 1.0 } else { -1.0 };
                    DVec2::new(c * (x - s * yt * math::sin(th) - 0.5), c * (yc + s * yt * math::cos(th)))
                };
                // From the trailing edge over the top to the nose, then under it back.
                let mut v: Vec<DVec2> = (0..half).map(|k| surface(PI * (1.0 - k as f64 / half as f64), true)).collect();
                v.extend((0..half).map(|k| surface(PI * k as f64 / half as f64, false)));
                v
            }
            Body::Joukowski { a, thickness, camber } => {
                let (mx, my) = (-a * thickness, a * camber);
                let r = math::hypot(a - mx, my);
                let start = math::atan2(-my, a - mx);
                ring(&|s| {
                    let t = start + TAU * s;
                    let (zx, zy) = (mx + r * math::cos(t), my + r * math::sin(t));
                    let d = zx * zx + zy * zy;
                    DVec2::new(zx + a * a * zx / d, zy - a * a * zy / d)
                })
            }
            Body::Stadium { length, radius } => rounded_rectangle(length + 2.0 * radius, 2.0 * radius, *radius, n),
            Body::RoundedRectangle { width, height, radius } => rounded_rectangle(*width, *height, *radius, n),
            Body::Fish { length, thickness } => {
                let half = n / 2;
                // Half-width: a round head (sqrt), widest a quarter along, a slender tail.
                let w = |x: f64| x.sqrt() * math::pow(1.0 - x, 1.5) / (0.25f64.sqrt() * math::pow(0.75, 1.5));
                let at = |beta: f64, s: f64| {
                    let x = 0.5 * (1.0 - math::cos(beta));
                    DVec2::new(length * (0.5 - x), s * 0.5 * thickness * length * w(x))
                };
                // Nose at +f1: from the nose over the top (+f2) to the tail, then back under it.
                let mut v: Vec<DVec2> = (0..half).map(|k| at(PI * k as f64 / half as f64, -1.0)).collect();
                v.extend((0..half).map(|k| at(PI * (1.0 - k as f64 / half as f64), 1.0)));
                v
            }
            Body::Tensor(_) => return None,
        };
        Some(counter_clockwise(&pts))
    }
}

/// The same polygon, counter-clockwise.
pub(super) fn counter_clockwise(v: &[DVec2]) -> Vec<DVec2> {
    let mut v = v.to_vec();
    if mass_properties(&v).0 < 0.0 {
        v.reverse();
    }
    v
}

/// A rounded rectangle centred on the origin, sampled evenly along its perimeter.
fn rounded_rectangle(w: f64, h: f64, r: f64, n: usize) -> Vec<DVec2> {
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
                    return DVec2::new(base[0] + r * math::cos(out), base[1] + r * math::sin(out));
                }
                s -= len;
                if s < arc {
                    let angle = FRAC_PI_2 * q as f64 + s / r.max(1e-300);
                    return DVec2::new(b[0] + r * math::cos(angle), b[1] + r * math::sin(angle));
                }
                s -= arc;
            }
            DVec2::new(hx + r, -hy)
        })
        .collect()
}

/// Whether `q` lies inside the closed polygon (even–odd rule).
pub fn inside(poly: &[DVec2], q: DVec2) -> bool {
    let mut c = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a[1] > q[1]) != (b[1] > q[1]) && q[0] < a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            c = !c;
        }
    }
    c
}
