//! Bodies of any shape (MODEL.md, "Bodies of any shape"): the outline in the
//! body's own axes (f1, f2), its area, centroid and moment about the centroid
//! (shoelace formulas), and the fluid's added-mass tensor from the panel method
//! (`sim::model::panel_method`), or a tensor given outright.
//!
//! A body's numbers are computed once, when it is first met, and kept in a
//! process-wide table, so that `Params` stays a small `Copy` value: it carries a
//! [`BodyRef`] — the table's index and the numbers the equations need — and the
//! outline is looked up only to draw it, edit it or write it to a file.

mod body;
mod link_form;
mod outline;
mod table;

pub use body::{Body, MAX_VERTICES, Naca4, TensorBody};
pub use outline::{inside, mass_properties};
pub use table::{BodyRef, Shape, Shaped, intern};

/// A tensor given about another point, brought to the form a tensor body takes
/// (about the centroid, ordered rotation, f1, f2): with `d` the centroid minus
/// the point it was given about, in the body's axes, a velocity (ω, V) at the
/// centroid is (ω, V − ω × d) there, so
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
