//! A world-frame Lagrange–d'Alembert check's pieces, written from MODEL.md's
//! geometry with no use of the crate's inertia: the ellipse's plate and fluid,
//! a mass matrix by polarization, a dense solve.

use chaplygin_sleigh::sim::Params;

/// The plate's I_C and the fluid's Kirchhoff tensor, ordered (rotation, f1, f2):
/// the ellipse's from Lamb's closed form, a tensor body's as given.
pub fn plate_and_fluid(p: &Params) -> (f64, [[f64; 3]; 3]) {
    use chaplygin_sleigh::sim::model::shape::Shape;
    use std::f64::consts::PI;
    match p.body.shape {
        Shape::Tensor { i_c, f } => (i_c, f),
        _ => {
            let i_c = p.M * (p.A * p.A + p.B * p.B) / 4.0;
            let rho_f = p.eps * p.M / (PI * p.A * p.B);
            let (ma, mb, jf) =
                (PI * rho_f * p.B * p.B, PI * rho_f * p.A * p.A, PI * rho_f * (p.A * p.A - p.B * p.B).powi(2) / 8.0);
            (i_c, [[jf, 0.0, 0.0], [0.0, ma, 0.0], [0.0, 0.0, mb]])
        }
    }
}

/// The mass matrix of a kinetic energy `t(q')` quadratic in q', by polarization.
pub fn mass_matrix<const K: usize>(t: impl Fn(&[f64; K]) -> f64) -> [[f64; K]; K] {
    let e = |i: usize| {
        let mut v = [0.0; K];
        v[i] = 1.0;
        v
    };
    let mut m = [[0.0; K]; K];
    for i in 0..K {
        for j in 0..K {
            let mut s = e(i);
            s[j] += 1.0;
            m[i][j] = if i == j { 2.0 * t(&e(i)) } else { t(&s) - t(&e(i)) - t(&e(j)) };
        }
    }
    m
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting.
pub fn solve<const K: usize>(mut a: [[f64; K]; K], mut b: [f64; K]) -> [f64; K] {
    for c in 0..K {
        let piv = (c..K).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap();
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..K {
            let f = a[r][c] / a[c][c];
            for k in c..K {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; K];
    for c in (0..K).rev() {
        x[c] = (b[c] - (c + 1..K).map(|k| a[c][k] * x[k]).sum::<f64>()) / a[c][c];
    }
    x
}
