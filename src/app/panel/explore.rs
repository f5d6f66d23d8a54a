//! The panel's tools for exploring around the running sleigh: a "what if" twin
//! with one thing changed, and an ensemble of sleighs from a cloud around it.

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::lab::command::LabCommand;

use crate::app::scene::overlays::TWIN_COLOUR;
use crate::sim::scenario::whatif::{Change, ParamId};

/// "What if": a twin sleigh from the same state with one change, in orange.
pub fn what_if(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("What if").strong()).on_hover_text(
        "Duplicate the running sleigh with one thing changed and run both from the same state; the twin is orange \
         in the scene and in the plots. Reset starts both again from the initial conditions.",
    );
    let mut change = app.view.twin_change;
    ui.horizontal(|ui| {
        let kinds = ["fluid off", "mass moved", "parameter nudged"];
        let current = match change {
            Change::FluidOff => 0,
            Change::MassMoved(_) => 1,
            Change::Nudge(..) => 2,
        };
        egui::ComboBox::new("what if kind", "change").selected_text(kinds[current]).show_ui(ui, |ui| {
            for (k, label) in kinds.iter().enumerate() {
                if ui.selectable_label(current == k, *label).clicked() && current != k {
                    change = [Change::FluidOff, Change::MassMoved(0.5), Change::default_nudge()][k];
                }
            }
        });
        match &mut change {
            Change::FluidOff => {}
            Change::MassMoved(d) => {
                ui.add(egui::DragValue::new(d).range(-4.0..=4.0).speed(0.01).prefix("by "));
            }
            Change::Nudge(which, by) => {
                egui::ComboBox::new("what if param", "by").width(60.0).selected_text(which.name()).show_ui(ui, |ui| {
                    for n in ParamId::all() {
                        ui.selectable_value(which, n, n.name());
                    }
                });
                ui.add(egui::DragValue::new(by).speed(0.01));
            }
        }
    });
    if change != app.view.twin_change {
        out.push(Action::Ui(UiAction::ChooseTwin(change)));
    }
    let twin = app.lab.twin();
    ui.horizontal(|ui| {
        let label = if twin.is_some() { "Restart twin" } else { "Start twin" };
        if ui.button(label).on_hover_text("From the running sleigh's state now").clicked() {
            out.push(Action::Lab(LabCommand::StartTwin(change)));
        }
        if ui.add_enabled(twin.is_some(), egui::Button::new("Stop twin")).clicked() {
            out.push(Action::Lab(LabCommand::StopTwin));
        }
    });
    if ui
        .button("Parameter map…")
        .on_hover_text("Colour a grid of two numbers by what the sleigh does there; click a cell to load it")
        .clicked()
    {
        out.push(Action::Ui(UiAction::ShowMap(!app.ui.show_map)));
    }
    if ui
        .button("Orbit diagram…")
        .on_hover_text("One number across, a variable at the run's section crossings up: the bifurcation picture")
        .clicked()
    {
        out.push(Action::Ui(UiAction::ShowOrbit(!app.ui.show_orbit)));
    }
    if ui
        .button("Poincaré section…")
        .on_hover_text("Where the running sleigh crosses a surface, accumulated as it runs")
        .clicked()
    {
        out.push(Action::Ui(UiAction::ShowSection(!app.ui.show_section)));
    }
    if let Some(t) = twin {
        let (a, b) = (app.lab.observe(), t.run.observe());
        let text = match &t.run.error {
            Some(e) => format!("the twin stopped: {e}"),
            None => format!(
                "Twin ({}): {:.2} apart, E {:.6}",
                t.change.describe(),
                a.position().distance(b.position()),
                b.energy
            ),
        };
        ui.label(egui::RichText::new(text).color(TWIN_COLOUR));
    }
}

/// Ensembles: N sleighs from a spread in one number (or a disc in p1, p2),
/// started with the sleigh at t = 0, drawn as dots coloured by their value.
pub fn ensemble(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    use crate::sim::explore::ensemble::{MAX_MEMBERS, SPREADS, Spread};
    ui.label(egui::RichText::new("Ensemble").strong()).on_hover_text(
        "Many sleighs started from a cloud around the scenario, run in lockstep with it: watch nearby starts \
         stay together or fly apart. Start resets to t = 0.",
    );
    let before = app.ui.ensemble_form;
    let mut f = before;
    ui.horizontal(|ui| {
        ui.add(egui::DragValue::new(&mut f.n).range(1..=MAX_MEMBERS).prefix("N "));
        let name = |s: &Spread| match s {
            Spread::Along(t, _) => t.key().to_string(),
            Spread::Disc(_) => "disc p1, p2".to_string(),
        };
        egui::ComboBox::new("ensemble spread", "±").width(70.0).selected_text(name(&f.spread)).show_ui(ui, |ui| {
            let width = match f.spread {
                Spread::Along(_, w) | Spread::Disc(w) => w,
            };
            for t in SPREADS {
                if ui.selectable_label(name(&f.spread) == t.key(), t.key()).clicked() {
                    f.spread = Spread::Along(t, width);
                }
            }
            if ui.selectable_label(matches!(f.spread, Spread::Disc(_)), "disc p1, p2").clicked() {
                f.spread = Spread::Disc(width);
            }
        });
        match &mut f.spread {
            Spread::Along(_, w) | Spread::Disc(w) => {
                ui.add(egui::DragValue::new(w).range(0.0..=10.0).speed(0.001).prefix("width "));
            }
        }
    });
    if f != before {
        out.push(Action::Ui(UiAction::SetEnsembleForm(f)));
    }
    let ens = app.lab.ensemble();
    ui.horizontal(|ui| {
        if ui.button(if ens.is_some() { "Restart ensemble" } else { "Start ensemble" }).clicked() {
            out.push(Action::Lab(LabCommand::StartEnsemble(f)));
        }
        if ui.add_enabled(ens.is_some(), egui::Button::new("Stop ensemble")).clicked() {
            out.push(Action::Lab(LabCommand::StopEnsemble));
        }
    });
    if let Some(e) = ens {
        let spread = e.bands.back().map_or(0.0, |b| b.spread);
        let growth = e.growth_rate().map_or("—".to_string(), |g| format!("{g:+.4}/s"));
        let skipped = if e.skipped > 0 { format!(" ({} out of range, left out)", e.skipped) } else { String::new() };
        ui.label(format!(
            "Ensemble: {} members{skipped}, spread of positions {spread:.4}, growth {growth}; coloured by {} (legend in the scene)",
            e.len(),
            e.colour_label()
        ));
        if let Some(line) = where_members_run(e, app.lab.t()) {
            ui.label(line);
        }
    }
}

/// Where the members run, when the workers do, and how far behind the
/// sleigh their last round is (the frame's members are always with it).
fn where_members_run(e: &crate::lab::ensemble::Ensemble, t: f64) -> Option<String> {
    let (workers, _) = e.away()?;
    let by = if workers == 1 { "1 worker".to_string() } else { format!("{workers} workers") };
    let behind = t - e.t();
    Some(if behind > 0.1 {
        format!("Members run in {by}, shown at t = {:.1} s, {behind:.1} s behind the sleigh", e.t())
    } else {
        format!("Members run in {by}, with the sleigh")
    })
}
