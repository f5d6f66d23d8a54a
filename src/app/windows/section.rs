//! The Poincaré section window: the surface (a run column at a value, a
//! direction) and the plane to show it in; *Record* accumulates the running
//! sleigh's crossings (the twin's in orange) as it runs. It reads the app and
//! returns actions.

use eframe::egui;
use egui_plot::{Legend, Plot, Points};

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::app::panel::run_column_menu;
use crate::app::scene::overlays::TWIN_COLOUR;
use crate::lab::command::LabCommand;
use crate::lab::live_section::SectionSpec;
use crate::sim::explore::section::Crossing;

pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let window = crate::app::windows::ToolWindow { title: "Poincaré section", slot: 2, width: 380.0, resizable: true };
    window.show(app, ctx, app.ui.show_section, UiAction::ShowSection(false), |ui, out| {
        let before: SectionSpec = app.ui.section_form;
        let mut f = before;
        ui.horizontal(|ui| {
            ui.label("where");
            run_column_menu(ui, "section surface", &mut f.surface.column);
            ui.add(egui::DragValue::new(&mut f.surface.value).speed(0.01).prefix("= "));
            egui::ComboBox::new("section direction", "")
                .width(60.0)
                .selected_text(format!("{:?}", f.direction).to_lowercase())
                .show_ui(ui, |ui| {
                    for d in [Crossing::Up, Crossing::Down, Crossing::Both] {
                        ui.selectable_value(&mut f.direction, d, format!("{d:?}").to_lowercase());
                    }
                });
        });
        ui.horizontal(|ui| {
            ui.label("shown in");
            run_column_menu(ui, "section x", &mut f.x);
            ui.label("–");
            run_column_menu(ui, "section y", &mut f.y);
        });
        if f != before {
            out.push(Action::Ui(UiAction::SetSectionForm(f)));
        }
        let recording = app.lab.section();
        ui.horizontal(|ui| {
            let label = if recording.is_some_and(|s| s.spec == f) { "Recording" } else { "Record" };
            if ui.button(label).on_hover_text("Add the crossings from now on, as the sleigh runs").clicked() {
                out.push(Action::Lab(LabCommand::RecordSection(f)));
            }
            if ui.add_enabled(recording.is_some(), egui::Button::new("Stop")).clicked() {
                out.push(Action::Lab(LabCommand::StopSection));
            }
            if ui.add_enabled(recording.is_some(), egui::Button::new("Clear")).clicked() {
                out.push(Action::Lab(LabCommand::ClearSection));
            }
            if ui.add_enabled(recording.is_some(), egui::Button::new("Export section CSV")).clicked() {
                out.push(Action::Ui(UiAction::ExportSectionCsv));
            }
        });
        let Some(s) = recording else {
            ui.label("Record, then let the sleigh run (a higher speed fills the section faster).");
            return;
        };
        ui.label(format!("{} crossings ({} of the twin)", s.main.xy.len(), s.twin.xy.len()));
        let r = Plot::new("section").legend(Legend::default()).height(280.0).show(ui, |plot| {
            plot.points(Points::new(format!("{}–{}", s.spec.x.name(), s.spec.y.name()), s.main.xy.clone()).radius(1.5));
            if !s.twin.xy.is_empty() {
                plot.points(Points::new("twin", s.twin.xy.clone()).radius(1.5).color(TWIN_COLOUR));
            }
            plot.pointer_coordinate()
        });
        crate::app::platform::test_hook::track("section", r.response.rect);
        if r.response.clicked()
            && let Some(p) = r.inner
        {
            out.push(Action::Lab(LabCommand::SeedSection { x: p.x, y: p.y }));
        }
        ui.label(
            egui::RichText::new("Click the section to start a sleigh there at the same energy (free mode).").small(),
        );
    })
}
