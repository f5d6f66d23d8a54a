//! The orbit diagram window: one scenario number across, the values of a
//! variable at the run's section crossings after a transient up (`sim::explore::orbit`),
//! filled in column by column within the frame budget; a click loads the sleigh of
//! the column under the pointer. It reads the app and returns actions.

use eframe::egui;
use egui_plot::{Plot, Points, VLine};

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::app::panel::run_column_menu;
use crate::lab::command::LabCommand;
use crate::sim::explore::orbit::COLUMNS;
use crate::sim::explore::sweep::Target;
use crate::sim::model::params::ParamId;

pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let window = crate::app::windows::ToolWindow { title: "Orbit diagram", slot: 1, width: 420.0, resizable: true };
    window.show(app, ctx, app.ui.show_orbit, UiAction::ShowOrbit(false), |ui, out| {
        let before = app.ui.orbit_form;
        let mut f = before;
        ui.horizontal(|ui| {
            let name = crate::app::windows::map::name;
            egui::ComboBox::new("orbit x", "across").width(60.0).selected_text(name(f.x.target)).show_ui(ui, |ui| {
                let params = ParamId::all().map(Target::Param);
                let gaits = crate::app::windows::map::targets(app.lab.scenario())
                    .into_iter()
                    .filter(|t| matches!(t, Target::MassGait(_) | Target::RotorGait { .. }));
                for t in params.chain(gaits) {
                    if ui.selectable_label(t == f.x.target, name(t)).clicked() {
                        f.x.target = t;
                    }
                }
            });
            ui.add(egui::DragValue::new(&mut f.x.from).speed(0.01).prefix("from "));
            ui.add(egui::DragValue::new(&mut f.x.to).speed(0.01).prefix("to "));
        });
        ui.horizontal(|ui| {
            ui.label("up:");
            run_column_menu(ui, "orbit y", &mut f.y);
            match &mut f.phase {
                None => {
                    ui.label("where");
                    run_column_menu(ui, "orbit surface", &mut f.surface.column);
                    ui.add(egui::DragValue::new(&mut f.surface.value).speed(0.01).prefix("= "));
                    ui.label("going up");
                }
                Some(phi) => {
                    ui.label("once a gait period, at phase");
                    ui.add(egui::DragValue::new(phi).speed(0.01).suffix(" rad"));
                }
            }
        });
        // A sleigh driven by a gait has a stroboscopic section.
        if crate::sim::explore::cycle::period(app.lab.scenario()).is_ok() {
            let mut strobe = f.phase.is_some();
            if ui
                .checkbox(&mut strobe, "Once a gait period (stroboscopic)")
                .on_hover_text("Each column's state once a gait period after the transient: one point on a limit cycle")
                .changed()
            {
                f.phase = strobe.then_some(0.0);
            }
        }
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut f.transient).range(0.0..=1e4).speed(1.0).prefix("after t = "));
            ui.add(egui::DragValue::new(&mut f.count).range(1..=1000).prefix("keep "));
            ui.add(egui::DragValue::new(&mut f.t_end).range(1.0..=1e5).speed(1.0).prefix("until "));
        });
        if f != before {
            out.push(Action::Ui(UiAction::SetOrbitForm(f)));
        }
        ui.horizontal(|ui| {
            if ui.button("Compute orbit").on_hover_text("Over the current scenario, column by column").clicked() {
                out.push(Action::Lab(LabCommand::OpenOrbit(f)));
            }
            if ui.add_enabled(app.lab.orbit().is_some(), egui::Button::new("Clear orbit")).clicked() {
                out.push(Action::Lab(LabCommand::CloseOrbit));
            }
        });
        let Some(orbit) = app.lab.orbit() else {
            ui.label("Choose the number across and the section, then Compute orbit.");
            return;
        };
        let done = if orbit.complete() { "done".to_string() } else { format!("{:.0}%", 100.0 * orbit.progress()) };
        ui.label(format!("{} points, {COLUMNS} columns: {done}", orbit.points.len()));
        if let Some((why, n)) = &orbit.failed {
            ui.label(egui::RichText::new(format!("{n} columns failed: {why}")).small());
        }
        let spec = orbit.spec;
        let here = match spec.x.target {
            t @ Target::Param(_) => Some(t.get(app.lab.scenario())),
            _ => None,
        };
        let r = Plot::new("orbit").height(260.0).show(ui, |plot| {
            plot.points(Points::new(spec.y.name(), orbit.points.clone()).radius(1.2));
            if let Some(x) = here {
                plot.vline(VLine::new("the sleigh", x));
            }
            plot.pointer_coordinate()
        });
        crate::app::platform::test_hook::track("orbit", r.response.rect);
        if r.response.clicked()
            && let Some(p) = r.inner
        {
            let c = ((p.x - spec.x.from) / (spec.x.to - spec.x.from) * COLUMNS as f64).floor();
            if (0.0..COLUMNS as f64).contains(&c) {
                out.push(Action::Lab(LabCommand::LoadOrbitColumn(c as usize)));
            }
        }
        ui.label(egui::RichText::new("Click a column to load its sleigh.").small());
    })
}
