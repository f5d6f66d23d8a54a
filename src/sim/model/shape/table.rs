//! The process-wide table of bodies met so far: a body's numbers are computed
//! once ([`intern`]) and `Params` carries a [`BodyRef`] into the table.

use glam::DVec2;
use std::sync::{Arc, Mutex};

use super::Body;
use super::outline::{counter_clockwise, mass_properties};
use crate::sim::FieldError;
use crate::sim::model::panel_method;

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
    pub outline: Vec<DVec2>,
    /// The centroid in the body's given coordinates (None for a tensor body).
    pub centroid: Option<DVec2>,
    pub area: f64,
    pub shape: Shape,
    /// Half the outline's extent along f1 and f2 (a tensor body's A, B).
    pub half_extent: DVec2,
    /// CPU milliseconds its numbers took (NaN where there is no clock).
    pub compute_ms: f64,
}

static TABLE: Mutex<Vec<Arc<Shaped>>> = Mutex::new(Vec::new());

/// Points a smooth outline is drawn with.
const DRAWN: usize = 160;
/// Points its area, centroid and moment are taken from (polygon error ~1/N²).
const MASS_POINTS: usize = 4096;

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
        crate::sim::locked(&TABLE).get(self.id as usize - 1).cloned()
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
        let table = crate::sim::locked(&TABLE);
        if let Some(k) = table.iter().position(|s| s.body == *body) {
            return Ok(BodyRef { id: k as u32 + 1, shape: table[k].shape });
        }
    }
    // Computed without the lock (it takes milliseconds); another thread may have
    // added the same body meanwhile, and then its entry is the one.
    let shaped = compute(body)?;
    let mut table = crate::sim::locked(&TABLE);
    if let Some(k) = table.iter().position(|s| s.body == *body) {
        return Ok(BodyRef { id: k as u32 + 1, shape: table[k].shape });
    }
    let shape = shaped.shape;
    table.push(Arc::new(shaped));
    Ok(BodyRef { id: table.len() as u32, shape })
}

fn compute(body: &Body) -> Result<Shaped, FieldError> {
    let elapsed = crate::sim::clock::stopwatch();
    body.validate()?;
    if let Body::Tensor(t) = body {
        let f = t.F;
        let half_extent = DVec2::new(t.A.unwrap_or(1.0), t.B.unwrap_or(1.0));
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
    let drawn: Vec<DVec2> = match body {
        Body::Polygon(v) => counter_clockwise(v),
        _ => body.outline(DRAWN).unwrap_or_default(),
    };
    let outline: Vec<DVec2> = drawn.iter().map(|p| DVec2::new(p[0] - centroid[0], p[1] - centroid[1])).collect();
    let half_extent = DVec2::from_array([0, 1].map(|k| outline.iter().fold(0.0f64, |m, p| m.max(p[k].abs()))));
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
