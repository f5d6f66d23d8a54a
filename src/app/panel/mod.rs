//! The side panel: presets, playback, the body, the mass, the fluid, initial
//! conditions and readouts (the tools below them are `tools`). Every slider has a
//! number field and a tooltip; the model's sliders come from the parameter tables
//! (`sim::model::params::PARAMS`, `sim::scenario::INITIAL`, `WN`) by group. The panel reads the app
//! and returns actions; body, mass and fluid changes apply to the running sleigh.

pub mod beyond;
pub mod explore;
pub mod layout;
pub mod presenter;
pub mod shape;
pub mod share;
pub mod steering;

use crate::sim::model::limits::Range;
use eframe::egui::{self, Slider};

use crate::app::actions::{Action, UiAction};
use crate::app::prefs::TRAIL_FADE_RANGE;
use crate::app::scene::overlays::HEADING_COLOUR;
use crate::app::windows::lessons::{self, Control};
use crate::app::{SleighApp, platform::test_hook};
use crate::lab::command::LabCommand;
use crate::sim::link::SPEED_RANGE;
use crate::sim::model::params::Group;
use crate::sim::scenario::target::Target;
use crate::sim::scenario::{Driven, R_SLIDER, WN};
use crate::sim::{Mode, Scenario, Schedule, scenario::presets};

pub(super) fn slider<'a>(value: &'a mut f64, range: Range, label: &str) -> Slider<'a> {
    Slider::new(value, range.lo..=range.hi).text(label).clamping(egui::SliderClamping::Always)
}

/// Adds a slider under an id of its own label, so its identity (and a drag in
/// progress) survives controls appearing or disappearing above it.
pub(super) fn add(ui: &mut egui::Ui, label: &str, s: Slider<'_>) -> egui::Response {
    ui.push_id(label, |ui| ui.add(s)).inner
}

/// A menu of `sleigh run`'s columns (the section windows' surface and plane).
pub(super) fn run_column_menu(ui: &mut egui::Ui, id: &str, c: &mut crate::sim::explore::sweep::RunColumn) {
    use crate::sim::explore::sweep::{DEFAULT_OBSERVE, RunColumn};
    egui::ComboBox::new(id, "").width(60.0).selected_text(c.name()).show_ui(ui, |ui| {
        for col in DEFAULT_OBSERVE.split(',').filter_map(RunColumn::parse) {
            ui.selectable_value(c, col, col.name());
        }
    });
}

/// A scenario number's slider, as its table entry describes it, at `v`; the
/// new value if the user moved it.
fn number_slider(ui: &mut egui::Ui, t: Target, mut v: f64) -> Option<f64> {
    let m = t.meta();
    let range = m.slider?;
    let r = add(ui, m.label, slider(&mut v, range, m.label).logarithmic(m.log)).on_hover_text(m.doc);
    test_hook::track(m.label, r.rect);
    lessons::drawn(Control::Number(t), r.rect);
    r.changed().then_some(v)
}

/// The sliders of the table's numbers in `group` that `shown` keeps, over the
/// running sleigh's parameters and the scenario's initial conditions; a change
/// is one `SetParams` (live) or one `SetInitial` (a reset).
pub(super) fn number_sliders(
    app: &SleighApp,
    ui: &mut egui::Ui,
    group: Group,
    shown: impl Fn(Target) -> bool,
    out: &mut Vec<Action>,
) {
    let before = Scenario { params: app.lab.sim().model().params, ..app.lab.scenario().clone() };
    let mut s = before.clone();
    for t in Target::all().filter(|&t| t.group() == group && shown(t)) {
        if let Some(v) = number_slider(ui, t, t.get(&before)) {
            t.set(&mut s, v);
        }
    }
    if s.params != before.params {
        out.push(Action::Lab(LabCommand::SetParams(s.params)));
    }
    if s.initial != before.initial {
        out.push(Action::Lab(LabCommand::SetInitial(s.initial)));
    }
}

pub fn panel(app: &SleighApp, ui: &mut egui::Ui) -> Vec<Action> {
    let mut out = Vec::new();
    heading(app, ui, &mut out);
    preset_menu(app, ui, &mut out);
    ui.separator();
    playback(app, ui, &mut out);
    ui.separator();
    if app.ui.page_mode.present {
        // Presenter mode: what a class watches; the expert panels wait.
        ui.horizontal(|ui| {
            crate::app::panel::presenter::fullscreen_button(ui, &mut out);
            if ui.button("Leave presenter mode").on_hover_text("P").clicked() {
                out.push(Action::Ui(UiAction::TogglePresent));
            }
        });
        ui.separator();
        body_mass_fluid(app, ui, &mut out);
        caption(app, ui);
        return out;
    }
    share::share(app, ui, &mut out);
    ui.separator();
    body_mass_fluid(app, ui, &mut out);
    ui.separator();
    steering::steering(app, ui, &mut out);
    ui.separator();
    explore::what_if(app, ui, &mut out);
    ui.separator();
    explore::ensemble(app, ui, &mut out);
    ui.separator();
    initial_conditions(app, ui, &mut out);
    ui.separator();
    readouts(app, ui);
    caption(app, ui);
    out
}

/// The title line: the name, About the model, Lessons, and (on a tablet) Hide.
fn heading(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.horizontal_wrapped(|ui| {
        ui.heading("Chaplygin sleigh");
        if ui.button("About the model").on_hover_text("I: the sleigh, the blade, the fluid, the equations").clicked() {
            out.push(Action::Ui(UiAction::ToggleInfo));
        }
        if ui.button("Lessons").on_hover_text("L: guided lessons, step by step").clicked() {
            out.push(Action::Ui(UiAction::ToggleLessons));
        }
        if app.ui.layout == crate::app::panel::layout::Layout::Tablet
            && ui.button("Hide").on_hover_text("Fold the panel away (the Controls button brings it back)").clicked()
        {
            out.push(Action::Ui(UiAction::FoldPanel(true)));
        }
    });
}

/// The presets' menu (the panel and the embed bar): picking one loads it.
pub(super) fn preset_combo(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let current = app.lab.preset().unwrap_or("(edited)");
    egui::ComboBox::from_label("Preset").selected_text(current).show_ui(ui, |ui| {
        for p in presets::all() {
            let chosen = app.lab.preset() == Some(p.name.as_str());
            if ui.selectable_label(chosen, &p.name).on_hover_text(&p.description).clicked() {
                out.push(Action::Ui(UiAction::OpenPreset(p.name.clone())));
            }
        }
    });
}

/// The speed slider (the panel and the embed bar), tracked for the page tests
/// and the lessons.
pub(super) fn speed_slider(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let mut speed = app.lab.speed();
    let r = add(ui, "speed", slider(&mut speed, SPEED_RANGE, "speed").logarithmic(true).suffix("×"))
        .on_hover_text("Simulated seconds per real second (+ / − keys)");
    test_hook::track(lessons::SPEED, r.rect);
    lessons::drawn(Control::Speed, r.rect);
    if r.changed() {
        out.push(Action::Lab(LabCommand::SetSpeed(speed)));
    }
}

fn preset_menu(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        preset_combo(app, ui, out);
        let has_note = app.lab.preset().and_then(crate::sim::scenario::explanations::for_preset).is_some();
        if ui
            .add_enabled(has_note, egui::Button::new("About this figure"))
            .on_hover_text("What the figure shows and what to look for")
            .clicked()
        {
            out.push(Action::Ui(UiAction::ShowFigureNote(!app.view.show_figure_note)));
        }
    });
}

/// The preset's caption, last in the panel so that its coming and going (a live
/// edit leaves the preset) never moves the controls under the pointer.
fn caption(app: &SleighApp, ui: &mut egui::Ui) {
    if let Some(p) = app.lab.preset().and_then(presets::find) {
        ui.separator();
        ui.add(egui::Label::new(egui::RichText::new(p.description).small()).wrap());
    }
}

fn playback(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let lab = &app.lab;
    ui.horizontal(|ui| {
        let label = if lab.playing { "Pause" } else { "Play" };
        let play = ui.button(label).on_hover_text("Space");
        test_hook::track(lessons::PLAY, play.rect);
        lessons::drawn(Control::Play, play.rect);
        if play.clicked() {
            out.push(Action::Lab(LabCommand::TogglePlay));
        }
        if ui.button("Step").on_hover_text(". : advance by one sample (0.02 s of simulated time)").clicked() {
            out.push(Action::Lab(LabCommand::Step));
        }
        if ui.button("Reset").on_hover_text("R: back to the initial conditions").clicked() {
            out.push(Action::Lab(LabCommand::Reset));
        }
    });
    speed_slider(app, ui, out);
    let mut fade = app.view.trail_fade;
    if add(ui, "trail length", slider(&mut fade, TRAIL_FADE_RANGE, "trail length").logarithmic(true).suffix(" s"))
        .on_hover_text(
            "Trail length in simulated seconds: older parts of the contact-point trail fade out over this time",
        )
        .changed()
    {
        out.push(Action::Ui(UiAction::SetTrailFade(fade)));
    }
    let mut rtol = lab.tol().rtol;
    if ui
        .add(
            slider(&mut rtol, Range::new(1e-13, 1e-4), "tolerance")
                .logarithmic(true)
                .custom_formatter(|v, _| format!("{v:.0e}")),
        )
        .on_hover_text("Relative error tolerance of the DOP853 integrator (absolute: 1% of it)")
        .changed()
    {
        out.push(Action::Lab(LabCommand::SetTolerance(rtol)));
    }
    ui.horizontal_wrapped(|ui| {
        let mut follow = app.view.camera.follow;
        if ui.checkbox(&mut follow, "Follow").on_hover_text("F: keep the sleigh in the centre").changed() {
            out.push(Action::Ui(UiAction::SetFollow(follow)));
        }
        if ui.button("Fit trail").on_hover_text("Frame the whole trail").clicked() {
            out.push(Action::Ui(UiAction::FitTrail));
        }
        if ui.button("Clear trail").on_hover_text("C").clicked() {
            out.push(Action::Lab(LabCommand::ClearTrail));
        }
        let mut plots = app.plots_shown();
        if ui.checkbox(&mut plots, "Plots").changed() {
            out.push(Action::Ui(UiAction::ShowPlots(plots)));
        }
    });
}

fn body_mass_fluid(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    body(app, ui, out);
    mass(app, ui, out);
    fluid(app, ui, out);
}

/// The body: its shape, its size (the ellipse's A, B), the contact point and the
/// blade (a, b, alpha) and the plate's mass M, in the table's order.
pub fn body(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("Body").strong());
    let ellipse_only = |t: Target| matches!(t, Target::Param(p) if p.ellipse_only());
    if crate::app::panel::shape::picker(app, ui, out) {
        number_sliders(app, ui, Group::Body, ellipse_only, out);
    }
    number_sliders(app, ui, Group::Body, |t| !ellipse_only(t), out);
}

/// The internal mass: m, the spring k, where it is, free or driven, and where a
/// held mass takes the sleigh.
pub fn mass(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("Internal mass").strong());
    number_sliders(app, ui, Group::Mass, |t| !matches!(t, Target::Extra(_)), out);
    beyond::track(app, ui, out);
    mass_position(app, ui, out);
    mode_choice(app, ui, out);
    beyond::gait(app, ui, out);
    heading_line(app, ui);
    beyond::rotor(app, ui, out);
}

/// The fluid (eps) and the drag.
pub fn fluid(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("Fluid").strong());
    number_sliders(app, ui, Group::Fluid, |t| !matches!(t, Target::Extra(_)), out);
    beyond::drag(app, ui, out);
}

/// The phone drawer's Play tab: the preset, playback, the initial conditions and
/// the readouts.
pub fn play_tab(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    heading(app, ui, out);
    preset_menu(app, ui, out);
    playback(app, ui, out);
    ui.separator();
    initial_conditions(app, ui, out);
    ui.separator();
    readouts(app, ui);
    caption(app, ui);
}

fn mass_position(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let driven = app.lab.driven().is_some();
    let mut r = app.lab.sim().r_target().unwrap_or(app.lab.observe().r);
    let label = if driven { "r (target)" } else { "r" };
    let tip = if driven {
        "Target position of the mass along the blade; the actuator follows it at rate wn (← / →)"
    } else {
        "Position of the mass along the blade: dragging grabs and holds it, release hands it back to the spring"
    };
    let resp = add(ui, label, slider(&mut r, R_SLIDER, label)).on_hover_text(tip);
    test_hook::track(lessons::MASS_R, resp.rect);
    lessons::drawn(Control::MassR, resp.rect);
    if resp.changed() {
        out.push(Action::Lab(LabCommand::MoveMass { r, hold: resp.dragged() }));
        if !resp.dragged() {
            out.push(Action::Lab(LabCommand::ReleaseMass));
        }
    }
    if resp.drag_stopped() {
        out.push(Action::Lab(LabCommand::ReleaseMass));
    }
}

fn mode_choice(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let driven = app.lab.driven().cloned();
    ui.horizontal(|ui| {
        let free =
            ui.radio(driven.is_none(), "free spring").on_hover_text("The spring moves the mass; energy is conserved");
        if free.clicked() && driven.is_some() {
            out.push(Action::Lab(LabCommand::SetMode(Mode::Free)));
        }
        let actuated = ui.radio(driven.is_some(), "driven").on_hover_text(WN.doc);
        if actuated.clicked() && driven.is_none() {
            let r = app.lab.scenario().initial.r;
            out.push(Action::Lab(LabCommand::SetMode(Mode::Driven(Driven::scheduled(
                presets::PRESET_WN,
                Schedule::constant(r),
            )))));
        }
    });
    if let Some(d) = driven
        && let Some(wn) = number_slider(ui, Target::Wn, (WN.get)(&d))
    {
        out.push(Action::Lab(LabCommand::SetWn(wn)));
    }
}

fn initial_conditions(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("Initial conditions (reset)").strong());
    let has_rotor = app.lab.sim().model().params.rotor.J > 0.0;
    number_sliders(app, ui, Group::Initial, |t| has_rotor || !matches!(t, Target::Extra(_)), out);
}

fn readouts(app: &SleighApp, ui: &mut egui::Ui) {
    let lab = &app.lab;
    let o = lab.observe();
    egui::Grid::new("readouts").num_columns(2).striped(true).show(ui, |ui| {
        let mut row = |name: &str, value: String| {
            ui.label(name);
            ui.monospace(value);
            ui.end_row();
        };
        row("t", format!("{:.3}", lab.t()));
        row("E", format!("{:.10}", o.energy));
        row("E drift since change", format!("{:.2e}", lab.energy_drift()));
        row("p1", format!("{:+.6}", o.p1));
        row("p2", format!("{:+.6}", o.p2));
        row("omega", format!("{:+.6}", o.omega));
        row("u", format!("{:+.6}", o.u));
        row("r", format!("{:+.6}", o.r));
        if let Some(rt) = lab.sim().r_target() {
            row("r target", format!("{rt:+.6}"));
        }
        if lab.sim().model().params.rotor.J > 0.0 {
            row("psi", format!("{:+.6}", o.psi));
            row("psi'", format!("{:+.6}", o.psi_dot));
        }
        if o.work != 0.0 {
            row("work", format!("{:+.6}", o.work));
        }
        if o.dissipated != 0.0 {
            row("dissipated", format!("{:.6}", o.dissipated));
        }
        if let Some(swim) = lab.hints().swim() {
            match swim {
                Ok(c) => {
                    row("swim: mean u (cycle)", format!("{:+.6}", c.mean_u));
                    row("swim: turning radius", c.radius.map_or("straight".to_string(), |r| format!("{r:+.4}")));
                    if let Some(u) = beyond::last_period_mean_u(lab, c.period) {
                        row("mean u, last period", format!("{u:+.6}"));
                    }
                }
                Err(e) => row("swim", format!("no cycle found: {e}")),
            }
        }
        row("constraint", format!("{:.1e}", o.constraint));
        row("backend", app.gpu.backend().to_string());
    });
}

/// One line, always there (so nothing below moves): where a held mass takes the
/// sleigh, from MODEL.md's closed form, as drawn in the scene.
pub fn heading_line(app: &SleighApp, ui: &mut egui::Ui) {
    use crate::sim::model::held_mass::{Heading, heading};
    let lab = &app.lab;
    if let Some(why) = lab.held_mass_hidden() {
        ui.label(egui::RichText::new(format!("The held-mass circle is hidden: {why}.")).small().color(HEADING_COLOUR));
        return;
    }
    let drawn = if lab.hints().heading().is_some() { "dashed green" } else { "none found within 600 s ahead" };
    let text = match lab.held_r() {
        Some(r) => match heading(lab.sim().model(), r) {
            Heading::Circle { radius } => {
                format!("Held at r = {r:.2}: heading for a circle of radius {:.2} ({drawn})", radius.abs())
            }
            Heading::Line => format!("Held at r = {r:.2}: heading for a straight line ({drawn})"),
        },
        None => "Hold the mass still (drag it) to see where the sleigh heads.".to_string(),
    };
    ui.label(egui::RichText::new(text).small().color(HEADING_COLOUR)).on_hover_text(
        "With the mass held, the sleigh ends on a circle of radius R = −I13/I23 or, when I23 = 0 (no fluid, or \
         the blade along a principal axis), on a straight line; where it lies is found by running ahead.",
    );
}

/// A button the browser tests find through the hook.
pub(super) fn tracked(ui: &mut egui::Ui, name: &'static str, tip: impl Into<egui::WidgetText>) -> bool {
    let r = ui.button(name).on_hover_text(tip);
    test_hook::track(name.trim_end_matches('…'), r.rect);
    r.clicked()
}
