//! The panel's links and files: a link to what is on screen, the scenario as
//! JSON, the run as CSV, the scene as PNG, opening a file; and the time span
//! the past trail and the CSV use.

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::app::panel::tracked;
use crate::app::platform::share as platform;
use crate::lab::command::LabCommand;

/// Links and files: copy a link to this run, save or open the scenario, export
/// the run as CSV and the scene as PNG; the time span the past trail and the CSV use.
pub fn share(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("Share & export").strong());
    let tol = app.lab.tol();
    ui.horizontal_wrapped(|ui| {
        let link_tip = "A link holding the whole scenario, the speed and the view; opening it reproduces this run";
        if tracked(ui, "Copy link", link_tip) {
            out.push(Action::Ui(UiAction::CopyLink));
        }
        if tracked(ui, "JSON", "Save the scenario as the JSON file `sleigh run FILE` reads") {
            out.push(Action::Ui(UiAction::ExportJson));
        }
        let tip = if platform::HAS_PICKER {
            "Open a scenario JSON file (or drop one on the page)"
        } else {
            "Open the scenario file named below (or drop one on the window)"
        };
        if tracked(ui, "Open…", tip) {
            out.push(Action::Ui(UiAction::Open));
        }
        let csv_tip = format!(
            "The scenario's run over [t_start, t_end] in the command line's columns, at the tolerance above: \
             the same numbers as `sleigh run FILE.json --rtol {:e} --atol {:e}`",
            tol.rtol, tol.atol
        );
        if tracked(ui, "CSV", csv_tip) {
            out.push(Action::Ui(UiAction::ExportCsv));
        }
        if tracked(ui, "PNG", "Save the scene as a PNG image") {
            out.push(Action::Ui(UiAction::ExportPng));
        }
    });
    if !platform::HAS_PICKER {
        ui.horizontal(|ui| {
            ui.label("file");
            let mut path = app.ui.open_path.clone();
            if ui.add(egui::TextEdit::singleline(&mut path).hint_text("scenario.json").desired_width(220.0)).changed() {
                out.push(Action::Ui(UiAction::SetOpenPath(path)));
            }
        });
    }
    if !app.ui.link.is_empty() {
        let mut shown = app.ui.link.clone();
        ui.add(egui::TextEdit::singleline(&mut shown).desired_width(f32::INFINITY))
            .on_hover_text("The link (select and copy it if the clipboard is not available)");
    }
    let s = app.lab.scenario();
    let (mut past, mut t_end) = (-s.t_start, s.t_end);
    ui.horizontal(|ui| {
        let a = ui.add(egui::DragValue::new(&mut past).range(0.0..=1e4).speed(1.0).prefix("past ")).on_hover_text(
            "Seconds before t = 0 drawn as the dashed past trail (t_start = −past); also the CSV's start",
        );
        let b = ui
            .add(egui::DragValue::new(&mut t_end).range(0.0..=1e5).speed(1.0).prefix("t_end "))
            .on_hover_text("Where the CSV export's run ends");
        if a.changed() || b.changed() {
            out.push(Action::Lab(LabCommand::SetSpan { past, t_end }));
        }
    });
    ui.label(app.ui.file_status.as_deref().unwrap_or("Drop a scenario file here to open it."));
}
