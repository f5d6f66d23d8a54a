//! The fluid's added mass for any outline, by a boundary-element (panel) method:
//! Kirchhoff's tensor `F_ij = -rho_F ∮ phi_i n_j ds` (MODEL.md, "Bodies of any
//! shape") from the exterior Neumann problems `d phi_j / dn = n_j`, ordered
//! (rotation about the centroid, f1, f2), for unit fluid density.
//!
//! The direct formulation: on the outline, Green's identity for the exterior gives
//! `phi(x) / 2 + (1/2π) ∮ phi(y) ∂/∂n_y ln|x − y| ds_y = (1/2π) ∮ ln|x − y| n_j(y) ds_y`.
//! `phi` is taken constant on each flat panel (collocated at its midpoint) and the
//! kernels are integrated over each panel in closed form, so the only error is the
//! panels' size: it falls as 1/N² on a smooth outline (measured: 2.9e-4, 7.4e-5,
//! 1.9e-5 of the largest entry at 128, 256, 512 panels on a 4:1 ellipse), and
//! Richardson extrapolation over N/2 and N panels ([`added_mass`]) takes it to
//! 1e-6. Panels are graded towards a polygon's corners, where the potential's
//! gradient is singular.
//!
//! The dense solve is hand-written Gaussian elimination with partial pivoting: at
//! these sizes (a few hundred unknowns, three right-hand sides) a linear-algebra
//! crate is no faster and would add to the page's download.
use crate::sim::math;
use glam::DVec2;

/// Panels at the default resolution (Richardson with half as many).
pub const PANELS: usize = 256;

/// A flat panel: its midpoint, unit tangent, outward normal and length.
type Panel = ([f64; 2], [f64; 2], [f64; 2], f64);

/// Kirchhoff's tensor for unit fluid density about `centroid`, from the panels
/// between consecutive points of `outline` (closed, counter-clockwise), ordered
/// (rotation, f1, f2).
pub fn tensor_of_panels(outline: &[DVec2], centroid: DVec2) -> [[f64; 3]; 3] {
    let n = outline.len();
    let seg = |i: usize| (outline[i], outline[(i + 1) % n]);
    // Per panel: midpoint, unit tangent, outward normal (into the fluid), length.
    let panels: Vec<Panel> = (0..n)
        .map(|i| {
            let (a, b) = seg(i);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = math::hypot(dx, dy).max(f64::MIN_POSITIVE);
            let t = [dx / len, dy / len];
            ([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], t, [t[1], -t[0]], len)
        })
        .collect();
    // The right-hand sides' normal components at each panel: n_w, n_1, n_2.
    let normals: Vec<[f64; 3]> = panels
        .iter()
        .map(|(mid, _, nrm, _)| {
            let rho = [mid[0] - centroid[0], mid[1] - centroid[1]];
            [rho[0] * nrm[1] - rho[1] * nrm[0], nrm[0], nrm[1]]
        })
        .collect();
    let mut a = vec![0.0; n * n];
    let mut rhs = vec![[0.0; 3]; n];
    let two_pi = std::f64::consts::TAU;
    for (i, (x, ..)) in panels.iter().enumerate() {
        a[i * n + i] = 0.5;
        for (j, (_, t, nrm, len)) in panels.iter().enumerate() {
            let (start, _) = seg(j);
            let d = [x[0] - start[0], x[1] - start[1]];
            let s = d[0] * t[0] + d[1] * t[1];
            let h = d[0] * nrm[0] + d[1] * nrm[1];
            let (s1, s2) = (s, s - len);
            // ∫ ln|x − y| ds over the panel, and ∫ ∂/∂n_y ln|x − y| ds (the angle
            // the panel subtends, zero on its own line).
            let single = log_integral(s1, h) - log_integral(s2, h);
            let double = if i == j || h.abs() < 1e-300 { 0.0 } else { -(math::atan(s1 / h) - math::atan(s2 / h)) };
            a[i * n + j] += double / two_pi;
            for k in 0..3 {
                rhs[i][k] += single / two_pi * normals[j][k];
            }
        }
    }
    let phi = solve(n, &mut a, rhs);
    let mut f = [[0.0; 3]; 3];
    for (p, ((.., len), nj)) in phi.iter().zip(panels.iter().zip(&normals)) {
        for i in 0..3 {
            for j in 0..3 {
                f[i][j] -= p[i] * nj[j] * len;
            }
        }
    }
    // Symmetric in exact arithmetic; the discretisation leaves a small asymmetry.
    for i in 0..3 {
        for j in 0..i {
            let m = 0.5 * (f[i][j] + f[j][i]);
            (f[i][j], f[j][i]) = (m, m);
        }
    }
    f
}

/// `∫ ln sqrt(w² + h²) dw` at `w` (an antiderivative).
fn log_integral(w: f64, h: f64) -> f64 {
    let r2 = w * w + h * h;
    let log = if r2 > 0.0 { 0.5 * math::ln(r2) } else { 0.0 };
    let angle = if h.abs() > 1e-300 { h * math::atan(w / h) } else { 0.0 };
    w * log - w + angle
}

/// Solves `a x = b` for three right-hand sides (Gaussian elimination with partial
/// pivoting; `a` is overwritten).
fn solve(n: usize, a: &mut [f64], mut b: Vec<[f64; 3]>) -> Vec<[f64; 3]> {
    for col in 0..n {
        let pivot = (col..n).max_by(|&p, &q| a[p * n + col].abs().total_cmp(&a[q * n + col].abs())).unwrap_or(col);
        if pivot != col {
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            b.swap(col, pivot);
        }
        let d = a[col * n + col];
        if d == 0.0 {
            continue;
        }
        for row in col + 1..n {
            let f = a[row * n + col] / d;
            if f == 0.0 {
                continue;
            }
            let (upper, lower) = a.split_at_mut(row * n);
            let pivot_row = &upper[col * n..col * n + n];
            for (x, p) in lower[col..n].iter_mut().zip(&pivot_row[col..n]) {
                *x -= f * p;
            }
            let bc = b[col];
            for k in 0..3 {
                b[row][k] -= f * bc[k];
            }
        }
    }
    for col in (0..n).rev() {
        let d = a[col * n + col];
        let mut x = b[col];
        for k in col + 1..n {
            let c = a[col * n + k];
            for r in 0..3 {
                x[r] -= c * b[k][r];
            }
        }
        b[col] = x.map(|v| if d != 0.0 { v / d } else { 0.0 });
    }
    b
}

/// Kirchhoff's tensor of an outline that can be sampled at any number of panels
/// (`sample(n)` gives a closed counter-clockwise outline of n panels), for unit
/// fluid density about `centroid`: Richardson's extrapolation `(4 F(n) − F(n/2)) / 3`
/// of the second-order panel method.
pub fn added_mass(sample: impl Fn(usize) -> Vec<DVec2>, centroid: DVec2, n: usize) -> [[f64; 3]; 3] {
    let fine = tensor_of_panels(&sample(n), centroid);
    let coarse = tensor_of_panels(&sample(n / 2), centroid);
    let mut f = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            f[i][j] = (4.0 * fine[i][j] - coarse[i][j]) / 3.0;
        }
    }
    f
}

/// A polygon's outline at about `n` panels in all, each edge cut in proportion to
/// its length (at least 4 panels) with cosine spacing, so panels shrink towards
/// the corners.
pub fn graded(vertices: &[DVec2], n: usize) -> Vec<DVec2> {
    let len = |i: usize| {
        let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
        math::hypot(b[0] - a[0], b[1] - a[1])
    };
    let total: f64 = (0..vertices.len()).map(len).sum();
    let mut out = Vec::with_capacity(n + 4 * vertices.len());
    for i in 0..vertices.len() {
        let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
        let k = ((n as f64 * len(i) / total).round() as usize).max(4);
        for q in 0..k {
            let s = 0.5 - 0.5 * math::cos(std::f64::consts::PI * q as f64 / k as f64);
            out.push(DVec2::new(a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ellipse(a: f64, b: f64) -> impl Fn(usize) -> Vec<DVec2> {
        move |n| crate::sim::model::shape::Body::Ellipse { A: a, B: b }.outline(n).unwrap_or_default()
    }

    #[test]
    fn a_circle_has_its_displaced_mass_and_no_added_moment() {
        let f = added_mass(ellipse(1.0, 1.0), DVec2::ZERO, PANELS);
        let pi = std::f64::consts::PI;
        assert!((f[1][1] - pi).abs() < 1e-6 && (f[2][2] - pi).abs() < 1e-6, "{f:?}");
        assert!(f[0][0].abs() < 1e-9 && f[1][2].abs() < 1e-9 && f[0][1].abs() < 1e-9, "{f:?}");
    }

    #[test]
    fn the_solve_solves() {
        let mut a = vec![4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 2.0, 5.0];
        let x = solve(3, &mut a, vec![[1.0, 0.0, 2.0], [2.0, 1.0, 0.0], [3.0, 0.0, 1.0]]);
        let a = [4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 2.0, 5.0];
        for k in 0..3 {
            for r in 0..3 {
                let ax: f64 = (0..3).map(|c| a[r * 3 + c] * x[c][k]).sum();
                let b = [[1.0, 0.0, 2.0], [2.0, 1.0, 0.0], [3.0, 0.0, 1.0]][r][k];
                assert!((ax - b).abs() < 1e-12);
            }
        }
    }
}
