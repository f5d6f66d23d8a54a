//! The body's shape in the panel: a picker (ellipse, foil, Joukowski, stadium,
//! fish, polygon) with each shape's own sliders, and the switch into outline
//! editing for a polygon. It reads the app and returns actions; a new body
//! applies to the running sleigh (velocities kept), as a parameter change does.

use crate::sim::model::limits::Range;
use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::app::panel::{add, slider};
use crate::lab::command::LabCommand;
use crate::sim::model::shape::{Body, Naca4};

/// The kinds the picker offers, with the body each starts from.
fn starts(a: f64, b: f64) -> [(&'static str, Body); 6] {
    [
        ("ellipse", Body::Ellipse { A: a, B: b }),
        (
            "foil (NACA)",
            Body::Naca4(Naca4 {
                code: None,
                thickness: Some(0.12),
                camber: Some(0.02),
                camber_at: Some(0.4),
                chord: 4.0,
            }),
        ),
        ("Joukowski", Body::Joukowski { a: 1.0, thickness: 0.1, camber: 0.05 }),
        ("stadium", Body::Stadium { length: 2.0, radius: 0.6 }),
        ("fish", Body::Fish { length: 4.0, thickness: 0.22 }),
        ("polygon", Body::polygon(&HULL)),
    ]
}

/// The polygon a new outline starts from: a small hull, bow at +f1.
const HULL: [[f64; 2]; 6] = [[2.0, 0.0], [1.0, 0.8], [-1.5, 0.7], [-2.0, 0.0], [-1.5, -0.7], [1.0, -0.8]];

fn name(body: &Body) -> &'static str {
    match body {
        Body::Ellipse { .. } => "ellipse",
        Body::Naca4(_) => "foil (NACA)",
        Body::Joukowski { .. } => "Joukowski",
        Body::Stadium { .. } => "stadium",
        Body::Fish { .. } => "fish",
        Body::Polygon(_) => "polygon",
        Body::RoundedRectangle { .. } => "rounded rectangle",
        Body::Tensor(_) => "tensor (given)",
    }
}

/// The picker and the shape's sliders. Returns whether the body is the ellipse
/// (whose A and B sliders the panel then shows).
pub fn picker(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) -> bool {
    let p = app.lab.sim().model().params;
    let current = p.body.body().unwrap_or(Body::Ellipse { A: p.A, B: p.B });
    ui.horizontal(|ui| {
        egui::ComboBox::new("body shape", "shape").selected_text(name(&current)).show_ui(ui, |ui| {
            for (label, start) in starts(p.A, p.B) {
                if ui.selectable_label(name(&current) == label, label).clicked() && name(&current) != label {
                    out.push(Action::Lab(LabCommand::SetBody(start)));
                }
            }
        });
    });
    let mut body = current.clone();
    if !matches!(body, Body::Polygon(_) | Body::Tensor(_))
        && ui
            .button("Edit as polygon")
            .on_hover_text("This outline as 24 vertices you can drag, add and remove")
            .clicked()
        && let Some(v) = body.outline(24)
    {
        out.push(Action::Lab(LabCommand::SetBody(Body::Polygon(v))));
        out.push(Action::Ui(UiAction::EditOutline(true)));
    }
    match &mut body {
        Body::Ellipse { .. } => return true,
        Body::Naca4(n) => {
            let (mut t, mut c, mut at) = n.numbers().unwrap_or((0.12, 0.0, 0.4));
            let mut changed = false;
            for (v, range, label) in [
                (&mut n.chord, Range::new(0.5, 8.0), "chord"),
                (&mut t, Range::new(0.02, 0.4), "thickness"),
                (&mut c, Range::new(0.0, 0.09), "camber"),
                (&mut at, Range::new(0.1, 0.9), "camber at"),
            ] {
                let r = add(ui, label, slider(v, range, label));
                crate::app::platform::test_hook::track(label, r.rect);
                changed |= r.changed();
            }
            if changed {
                *n = Naca4 { code: None, thickness: Some(t), camber: Some(c), camber_at: Some(at), chord: n.chord };
            }
        }
        Body::Joukowski { a, thickness, camber } => {
            add(ui, "size a", slider(a, Range::new(0.2, 2.0), "size a")).on_hover_text("Chord about 4a");
            add(ui, "thickness", slider(thickness, Range::new(0.01, 0.4), "thickness"));
            add(ui, "camber", slider(camber, Range::new(0.0, 0.4), "camber"));
        }
        Body::Stadium { length, radius } => {
            add(ui, "length", slider(length, Range::new(0.0, 6.0), "length")).on_hover_text("Of the straight sides");
            add(ui, "radius", slider(radius, Range::new(0.1, 2.0), "radius"));
        }
        Body::RoundedRectangle { width, height, radius } => {
            add(ui, "width", slider(width, Range::new(0.2, 8.0), "width"));
            add(ui, "height", slider(height, Range::new(0.2, 8.0), "height"));
            let most = 0.5 * width.min(*height);
            add(ui, "corner radius", slider(radius, Range::new(0.0, most), "corner radius"));
        }
        Body::Fish { length, thickness } => {
            add(ui, "length", slider(length, Range::new(0.5, 8.0), "length"));
            add(ui, "thickness", slider(thickness, Range::new(0.05, 0.5), "thickness"))
                .on_hover_text("Widest, as a fraction of the length");
        }
        Body::Polygon(v) => {
            let mut editing = app.ui.edit_outline;
            let tip = "Drag a vertex to move it, click an edge to add one, double-click a vertex to remove it";
            if ui.checkbox(&mut editing, format!("Edit outline ({} vertices)", v.len())).on_hover_text(tip).changed() {
                out.push(Action::Ui(UiAction::EditOutline(editing)));
            }
        }
        Body::Tensor(_) => {
            ui.label("A tensor body from a file: its numbers are in About the model.");
        }
    }
    if body != current {
        out.push(Action::Lab(LabCommand::SetBody(body)));
    }
    false
}
