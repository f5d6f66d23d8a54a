//! Editing a polygon body's outline in the scene: drag a vertex to move it,
//! click an edge to add a vertex there, double-click a vertex to remove it (at
//! least 3 stay). Each edit is an `Action::Lab(LabCommand::SetOutline)`; the lab keeps the other
//! vertices where they are. Also draws the vertex handles.

use eframe::egui;
use glam::DVec2;

use crate::app::actions::Action;
use crate::app::scene::{Camera, Geometry};
use crate::lab::Lab;
use crate::lab::command::LabCommand;
use crate::sim::model::shape::Body;

/// A press or click within this many points of a vertex or an edge takes it.
const PICK_PX: f64 = 10.0;

/// The polygon being edited: its vertices in the body's coordinates, and the
/// maps from them to the world and back.
struct Editing {
    vertices: Vec<DVec2>,
    centroid: DVec2,
    centre: DVec2,
    f1: DVec2,
}

impl Editing {
    fn of(lab: &Lab) -> Option<Self> {
        let params = lab.sim().model().params;
        let shaped = params.body.shaped()?;
        let Body::Polygon(vertices) = &shaped.body else { return None };
        let g = Geometry::new(&params, &lab.observe());
        let centroid = shaped.centroid?;
        Some(Self { vertices: vertices.clone(), centroid, centre: g.centre, f1: DVec2::from_angle(g.body_angle) })
    }

    fn world(&self, v: DVec2) -> DVec2 {
        let d = v - self.centroid;
        self.centre + d.x * self.f1 + d.y * self.f1.perp()
    }

    fn body(&self, w: DVec2) -> DVec2 {
        let d = w - self.centre;
        self.centroid + DVec2::new(d.dot(self.f1), d.dot(self.f1.perp()))
    }

    /// The vertex within `PICK_PX` of `w`, nearest first.
    fn vertex_at(&self, w: DVec2, zoom: f64) -> Option<usize> {
        let d = |k: &usize| self.world(self.vertices[*k]).distance(w);
        (0..self.vertices.len()).filter(|k| d(k) * zoom < PICK_PX).min_by(|a, b| d(a).total_cmp(&d(b)))
    }

    /// The edge within `PICK_PX` of `w`: the index of its first vertex.
    fn edge_at(&self, w: DVec2, zoom: f64) -> Option<usize> {
        let n = self.vertices.len();
        let dist = |k: usize| {
            let (a, b) = (self.world(self.vertices[k]), self.world(self.vertices[(k + 1) % n]));
            let t = ((w - a).dot(b - a) / (b - a).length_squared().max(1e-300)).clamp(0.0, 1.0);
            (a + t * (b - a)).distance(w)
        };
        (0..n).filter(|&k| dist(k) * zoom < PICK_PX).min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
    }
}

/// The scene's pointer while the outline is edited; returns whether it took the
/// input (then the scene neither pans nor steers with it).
pub fn input(
    lab: &Lab,
    camera: &Camera,
    world: &dyn Fn(egui::Pos2) -> DVec2,
    ui: &egui::Ui,
    response: &egui::Response,
    out: &mut Vec<Action>,
) -> bool {
    let Some(e) = Editing::of(lab) else { return false };
    let id = response.id.with("dragging vertex");
    let mut dragged: Option<usize> = ui.data(|d| d.get_temp(id)).flatten();
    if response.drag_started()
        && let Some(p) = ui.input(|i| i.pointer.press_origin())
    {
        dragged = e.vertex_at(world(p), camera.zoom);
    }
    let mut took = dragged.is_some();
    let moving = response.dragged() || response.drag_stopped();
    if let (Some(k), true, Some(p)) = (dragged, moving, response.interact_pointer_pos()) {
        let mut v = e.vertices.clone();
        if k < v.len() {
            v[k] = e.body(world(p));
            out.push(Action::Lab(LabCommand::SetOutline(v)));
        }
    }
    if response.drag_stopped() {
        dragged = None;
    }
    ui.data_mut(|d| d.insert_temp(id, dragged));
    if let Some(p) = response.interact_pointer_pos() {
        let w = world(p);
        if response.double_clicked() {
            if let Some(k) = e.vertex_at(w, camera.zoom).filter(|_| e.vertices.len() > 3) {
                let mut v = e.vertices.clone();
                v.remove(k);
                out.push(Action::Lab(LabCommand::SetOutline(v)));
            }
            took = true;
        } else if response.clicked() {
            if e.vertex_at(w, camera.zoom).is_none()
                && let Some(k) = e.edge_at(w, camera.zoom)
            {
                let mut v = e.vertices.clone();
                v.insert(k + 1, e.body(w));
                out.push(Action::Lab(LabCommand::SetOutline(v)));
            }
            took = true;
        }
    }
    took
}

/// The vertex handles and a line saying how to edit.
pub fn draw(lab: &Lab, at: &dyn Fn(DVec2) -> egui::Pos2, painter: &egui::Painter, rect: egui::Rect) {
    let Some(e) = Editing::of(lab) else { return };
    let colour = egui::Color32::from_rgb(255, 220, 120);
    for v in &e.vertices {
        painter.circle(at(e.world(*v)), 4.5, egui::Color32::from_black_alpha(160), egui::Stroke::new(1.5, colour));
    }
    painter.text(
        rect.left_top() + egui::vec2(12.0, 10.0),
        egui::Align2::LEFT_TOP,
        "Editing the outline: drag a vertex, click an edge to add one, double-click a vertex to remove it",
        egui::FontId::proportional(13.0),
        colour,
    );
}
