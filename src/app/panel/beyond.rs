//! The panel's sections beyond the ideal fluid (MODEL.md's last section): the
//! mass's track and damper, the rotor and its drive, the drag. Each is folded
//! unless the loaded scenario uses it, so the dissertation's sleighs keep a
//! short panel.

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::Action;
use crate::app::panel::number_sliders;
use crate::sim::model::params::Group;
use crate::sim::scenario::target::Target;

/// The mass's track and the spring's damper.
pub fn track(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    // Folded or open by the scenario loaded, not the live value, so a slider
    // moved to 0 keeps its section open.
    let p = app.lab.scenario().params;
    beyond(ui, "Track and damper", !p.track.is_zero() || p.c > 0.0, |ui| {
        ui.label(
            egui::RichText::new(
                "The mass slides on a straight track from (d1, d2) in the blade's frame, at the angle β to the \
                 blade; the damper c slows a free mass on its spring.",
            )
            .small(),
        );
        number_sliders(app, ui, Group::Mass, |t| matches!(t, Target::Extra(_)), out);
    });
}

/// The internal rotor: its inertia, spring and damper (the rest only once it
/// has an inertia), and how its motor drives it.
pub fn rotor(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let has_rotor = app.lab.sim().model().params.rotor.J > 0.0;
    let open = app.lab.scenario().params.rotor.J > 0.0;
    beyond(ui, "Rotor", open, |ui| rotor_controls(app, ui, has_rotor, out));
}

fn rotor_controls(app: &SleighApp, ui: &mut egui::Ui, has_rotor: bool, out: &mut Vec<Action>) {
    use crate::sim::model::additions::RotorDrive;
    number_sliders(app, ui, Group::Rotor, |t| has_rotor || t.path() == "params.rotor.J", out);
    let drive = match app.lab.sim().model().rotor_drive {
        _ if !has_rotor => {
            "no rotor (J = 0): a flywheel inside the body, turned by a motor, swims the sleigh".to_string()
        }
        RotorDrive::Free => "free: it spins on its own (on its spring, if any)".to_string(),
        RotorDrive::Torque(g) => {
            format!("a motor torque {} + {} sin(2π t / {} + {})", g.mean, g.amplitude, g.period, g.phase)
        }
        RotorDrive::Rate(g) => {
            format!("driven at the rate {} + {} sin(2π t / {} + {})", g.mean, g.amplitude, g.period, g.phase)
        }
    };
    ui.label(egui::RichText::new(format!("Rotor drive: {drive}")).small());
}

/// A section beyond the ideal fluid, folded unless the sleigh uses it (`open`),
/// so the dissertation's sleighs keep a short panel.
fn beyond(ui: &mut egui::Ui, title: &str, open: bool, body: impl FnOnce(&mut egui::Ui)) {
    // One id for each of used and unused (by the scenario loaded): loading a
    // sleigh that uses it opens it.
    egui::CollapsingHeader::new(egui::RichText::new(title).strong())
        .id_salt((title, open))
        .default_open(open)
        .show(ui, body);
}

/// The drag.
pub fn drag(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let drag = !app.lab.scenario().params.drag.is_zero();
    beyond(ui, "Drag", drag, |ui| drag_controls(app, ui, out));
}

/// Linear and quadratic drag, each with a line saying what it means.
fn drag_controls(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("At the centroid, on the turning rate ω and along the body's axes f1, f2.").small());
    ui.label(
        egui::RichText::new(
            "Linear drag resists in proportion to the speed: slow swimming in a thick fluid. It makes the sleigh settle.",
        )
        .small(),
    );
    number_sliders(app, ui, Group::Fluid, |t| t.path().starts_with("params.drag.linear"), out);
    ui.label(
        egui::RichText::new("Quadratic drag grows with the speed squared: the wake of a fast swimmer in water.")
            .small(),
    );
    number_sliders(app, ui, Group::Fluid, |t| t.path().starts_with("params.drag.quadratic"), out);
}
