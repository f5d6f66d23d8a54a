//! Presenter mode (P, `present=1`) and embed mode (`embed=1`): for a projector,
//! everything 1.5× larger in a high-contrast style that survives a washed-out
//! image, with the expert panels hidden and a fullscreen button; for an iframe in
//! slides or a course page, the scene under one minimal bar (play/pause, reset,
//! preset, speed).

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::lab::command::LabCommand;

/// How much larger presenter mode draws everything (text, lines, the scene).
pub const PRESENT_ZOOM: f32 = 1.5;

/// The style for the mode: presenter mode zooms and raises the contrast; off, the
/// app's usual dark style.
pub fn apply_style(ctx: &egui::Context, present: bool) {
    ctx.set_zoom_factor(if present { PRESENT_ZOOM } else { 1.0 });
    let mut v = egui::Visuals::dark();
    if present {
        v.override_text_color = Some(egui::Color32::WHITE);
        v.panel_fill = egui::Color32::BLACK;
        v.window_fill = egui::Color32::from_gray(12);
        v.widgets.inactive.bg_stroke = egui::Stroke::new(1.5, egui::Color32::from_gray(200));
        v.widgets.noninteractive.fg_stroke = egui::Stroke::new(1.5, egui::Color32::WHITE);
        v.selection.bg_fill = egui::Color32::from_rgb(0, 110, 255);
    }
    ctx.set_visuals(v);
}

/// The fullscreen button (presenter mode's panel and the embed bar).
pub fn fullscreen_button(ui: &mut egui::Ui, out: &mut Vec<Action>) {
    if ui.button("Fullscreen").on_hover_text("Fill the screen (Esc leaves it)").clicked() {
        out.push(Action::Ui(UiAction::Fullscreen));
    }
}

/// The embed bar: play/pause, reset, the preset and the speed.
pub fn embed_bar(app: &SleighApp, ui: &mut egui::Ui) -> Vec<Action> {
    let mut out = Vec::new();
    let lab = &app.lab;
    ui.horizontal(|ui| {
        if ui.button(if lab.playing { "Pause" } else { "Play" }).clicked() {
            out.push(Action::Lab(LabCommand::TogglePlay));
        }
        if ui.button("Reset").clicked() {
            out.push(Action::Lab(LabCommand::Reset));
        }
        crate::app::panel::preset_combo(app, ui, &mut out);
        crate::app::panel::speed_slider(app, ui, &mut out);
        fullscreen_button(ui, &mut out);
    });
    out
}
