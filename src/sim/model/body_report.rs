//! What `sleigh shape` prints and the app's model info shows about the body of
//! a scenario's parameters: it reads both `params` and `shape`, which import
//! nothing of it.

use glam::DVec2;
use serde::Serialize;

use crate::sim::model::panel_method;
use crate::sim::model::shape::{Shape, inside};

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
    pub centroid: Option<DVec2>,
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
    let contact = DVec2::new(-p.a, -p.b);
    match p.body.shaped() {
        None => {
            let area = std::f64::consts::PI * p.A * p.B;
            Report {
                body: "ellipse",
                method: "closed form (Lamb)".into(),
                area,
                centroid: Some(DVec2::ZERO),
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
