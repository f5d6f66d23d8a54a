//! The windows over the scene: help with the shortcuts, "About the model", the
//! preset's teaching note and the notice. They read the app and return the
//! actions their buttons (and close boxes) ask for.

use eframe::egui;

use super::actions::Action;
use super::{SleighApp, info};

pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let mut out = Vec::new();
    if app.ui.show_help && !help(ctx) {
        out.push(Action::ToggleHelp);
    }
    if app.ui.show_info {
        let mut open = true;
        egui::Window::new("About the model")
            .open(&mut open)
            .default_width(460.0)
            .vscroll(true)
            .default_height(520.0)
            .show(ctx, |ui| info::show(ui, &app.lab.sim().model().params));
        if !open {
            out.push(Action::ToggleInfo);
        }
    }
    if app.view.show_figure_note
        && let Some(name) = app.lab.preset()
        && let Some(text) = crate::sim::explanations::for_preset(name)
    {
        let mut open = true;
        egui::Window::new(format!("About {name}"))
            .id(egui::Id::unique("figure note"))
            .open(&mut open)
            .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-10.0, 34.0))
            .default_width(320.0)
            .collapsible(true)
            .resizable(false)
            .show(ctx, |ui| {
                ui.label(text);
            });
        if !open {
            out.push(Action::ShowFigureNote(false));
        }
    }
    if let Some(msg) = &app.ui.notice {
        egui::Window::new("Notice").collapsible(false).show(ctx, |ui| {
            ui.label(msg.as_str());
            if ui.button("OK").clicked() {
                out.push(Action::DismissNotice);
            }
        });
    }
    out
}

/// The help window; returns whether it is still open.
fn help(ctx: &egui::Context) -> bool {
    let mut open = true;
    egui::Window::new("Help").open(&mut open).collapsible(false).show(ctx, |ui| {
        egui::Grid::new("keys").show(ui, |ui| {
            for (k, what) in super::shortcuts::KEYS {
                ui.monospace(*k);
                ui.label(*what);
                ui.end_row();
            }
        });
        ui.separator();
        ui.label("Drag empty space to pan, the wheel or a pinch to zoom, the red mass to move it along the blade.");
        ui.label("Drop a scenario JSON file on the window to open it; Copy link shares what is on screen.");
        ui.label(
            "Click-to-go predicts, every quarter second, where each of a few target moves would take the \
             sleigh over the next 40 s and starts the one that gets to the goal soonest; its predicted path \
             is drawn faintly.",
        );
    });
    open
}

/// Where the `k`-th tool window (map, orbit diagram, section) first opens: over
/// the scene's upper left, a little apart from the others, not over the panel.
pub fn over_scene(app: &SleighApp, k: usize) -> egui::Pos2 {
    app.ui.scene_rect.left_top() + egui::vec2(16.0, 16.0) + k as f32 * egui::vec2(28.0, 36.0)
}
