//! The side panel: presets, simulation controls, the body, the mass, the fluid,
//! initial conditions and readouts. Every slider has a numeric field and a tooltip
//! in MODEL.md's words; body, mass and fluid changes apply to the running sleigh.

use eframe::egui::{self, Slider};

use super::SleighApp;
use super::lab::SPEED_RANGE;
use crate::sim::scenario::Driven;
use crate::sim::{Mode, Params, Schedule, Tolerance, presets};

fn slider<'a>(value: &'a mut f64, range: std::ops::RangeInclusive<f64>, label: &str) -> Slider<'a> {
    Slider::new(value, range).text(label).clamping(egui::SliderClamping::Always)
}

/// Adds a slider under an id of its own label, so its identity (and a drag in
/// progress) survives controls appearing or disappearing above it.
fn add(ui: &mut egui::Ui, label: &str, s: Slider<'_>) -> egui::Response {
    ui.push_id(label, |ui| ui.add(s)).inner
}

/// Remembers where a control is, for the browser tests' hook.
fn track(rects: &mut Vec<(&'static str, egui::Rect)>, name: &'static str, r: egui::Response) -> egui::Response {
    rects.push((name, r.rect));
    r
}

pub fn panel(app: &mut SleighApp, ui: &mut egui::Ui) {
    app.widget_rects.clear();
    ui.horizontal(|ui| {
        ui.heading("Chaplygin sleigh");
        if ui.button("About the model").on_hover_text("I: the sleigh, the blade, the fluid, the equations").clicked() {
            app.show_info = !app.show_info;
        }
    });
    preset_menu(app, ui);
    ui.separator();
    simulation(app, ui);
    ui.separator();
    share(app, ui);
    ui.separator();
    body_mass_fluid(app, ui);
    ui.separator();
    steering(app, ui);
    ui.separator();
    what_if(app, ui);
    ui.separator();
    initial_conditions(app, ui);
    ui.separator();
    readouts(app, ui);
    caption(app, ui);
}

fn preset_menu(app: &mut SleighApp, ui: &mut egui::Ui) {
    let current = app.lab.preset.clone().unwrap_or_else(|| "(edited)".to_string());
    let mut picked = None;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("Preset").selected_text(&current).show_ui(ui, |ui| {
            for p in presets::all() {
                if ui
                    .selectable_label(app.lab.preset.as_deref() == Some(&p.name), &p.name)
                    .on_hover_text(&p.description)
                    .clicked()
                {
                    picked = Some(p.name.clone());
                }
            }
        });
        let has_note = app.lab.preset.as_deref().and_then(crate::sim::explanations::for_preset).is_some();
        if ui
            .add_enabled(has_note, egui::Button::new("About this figure"))
            .on_hover_text("What the figure shows and what to look for")
            .clicked()
        {
            app.show_figure_note = !app.show_figure_note;
        }
    });
    if let Some(name) = picked {
        app.lab.load_preset(&name);
        app.show_figure_note = true;
    }
}

/// The preset's caption, last in the panel so that its coming and going (a live
/// edit leaves the preset) never moves the controls under the pointer.
fn caption(app: &SleighApp, ui: &mut egui::Ui) {
    if let Some(p) = app.lab.preset.as_deref().and_then(presets::find) {
        ui.separator();
        ui.add(egui::Label::new(egui::RichText::new(p.description).small()).wrap());
    }
}

fn simulation(app: &mut SleighApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let label = if app.lab.playing { "Pause" } else { "Play" };
        if ui.button(label).on_hover_text("Space").clicked() {
            app.lab.playing = !app.lab.playing;
        }
        if ui.button("Step").on_hover_text("Advance by one sample (0.02 s of simulated time)").clicked() {
            app.lab.single_step();
        }
        if ui.button("Reset").on_hover_text("R: back to the initial conditions").clicked() {
            app.lab.reset();
        }
    });
    add(ui, "speed", slider(&mut app.lab.speed, SPEED_RANGE.0..=SPEED_RANGE.1, "speed").logarithmic(true).suffix("×"))
        .on_hover_text("Simulated seconds per real second (+ / − keys)");
    add(ui, "trail length", slider(&mut app.trail_fade, 1.0..=5000.0, "trail length").logarithmic(true).suffix(" s"))
        .on_hover_text(
            "Trail length in simulated seconds: older parts of the contact-point trail fade out over this time",
        );
    let mut rtol = app.lab.tol.rtol;
    if ui
        .add(slider(&mut rtol, 1e-13..=1e-4, "tolerance").logarithmic(true).custom_formatter(|v, _| format!("{v:.0e}")))
        .on_hover_text("Relative error tolerance of the DOP853 integrator (absolute: 1% of it)")
        .changed()
    {
        app.lab.set_tolerance(Tolerance::new(rtol, rtol * 1e-2));
    }
    ui.horizontal(|ui| {
        ui.checkbox(&mut app.camera.follow, "Follow").on_hover_text("F: keep the sleigh in the centre");
        let bounds = app.lab.trail().bounds();
        if ui.button("Fit trail").on_hover_text("Frame the whole trail").clicked()
            && let Some(b) = bounds
        {
            let size = app.scene_rect.size();
            app.camera.fit(b, (size.x as f64, size.y as f64), 1.0);
        }
        if ui.button("Clear trail").on_hover_text("C").clicked() {
            app.lab.trail().clear();
        }
        ui.checkbox(&mut app.show_plots, "Plots");
    });
}

/// Links and files: copy a link to this run, save or open the scenario, export
/// the run as CSV and the scene as PNG; the time span the past trail and the CSV use.
fn share(app: &mut SleighApp, ui: &mut egui::Ui) {
    ui.label(egui::RichText::new("Share & export").strong());
    let ctx = ui.ctx().clone();
    ui.horizontal_wrapped(|ui| {
        let r = ui
            .button("Copy link")
            .on_hover_text("A link holding the whole scenario, the speed and the view; opening it reproduces this run");
        if track(&mut app.widget_rects, "Copy link", r).clicked() {
            app.copy_link(&ctx);
        }
        let r = ui.button("JSON").on_hover_text("Save the scenario as the JSON file `sleigh run FILE` reads");
        if track(&mut app.widget_rects, "JSON", r).clicked() {
            app.export_json();
        }
        let tip = if super::share::HAS_PICKER {
            "Open a scenario JSON file (or drop one on the page)"
        } else {
            "Open the scenario file named below (or drop one on the window)"
        };
        let r = ui.button("Open…").on_hover_text(tip);
        if track(&mut app.widget_rects, "Open", r).clicked() {
            if super::share::HAS_PICKER {
                super::share::pick(&ctx);
            } else if !app.open_path.trim().is_empty() {
                let path = app.open_path.trim().to_string();
                let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read: {e}"));
                app.open_file(super::share::Opened { name: path, text });
            } else {
                app.notice =
                    Some("Type a scenario file's path in the field below, or drop the file on the window.".into());
            }
        }
        let r = ui.button("CSV").on_hover_text(format!(
            "The scenario's run over [t_start, t_end] in the command line's columns, at the tolerance above: \
             the same numbers as `sleigh run FILE.json --rtol {:e} --atol {:e}`",
            app.lab.tol.rtol, app.lab.tol.atol
        ));
        if track(&mut app.widget_rects, "CSV", r).clicked() {
            app.export_csv();
        }
        let r = ui.button("PNG").on_hover_text("Save the scene as a PNG image");
        if track(&mut app.widget_rects, "PNG", r).clicked() {
            app.export_png(&ctx);
        }
    });
    if !super::share::HAS_PICKER {
        ui.horizontal(|ui| {
            ui.label("file");
            ui.add(egui::TextEdit::singleline(&mut app.open_path).hint_text("scenario.json").desired_width(220.0));
        });
    }
    if !app.link.is_empty() {
        let mut shown = app.link.clone();
        ui.add(egui::TextEdit::singleline(&mut shown).desired_width(f64::INFINITY as f32))
            .on_hover_text("The link (select and copy it if the clipboard is not available)");
    }
    let (mut past, mut t_end) = (-app.lab.scenario.t_start, app.lab.scenario.t_end);
    ui.horizontal(|ui| {
        let a = ui.add(egui::DragValue::new(&mut past).range(0.0..=1e4).speed(1.0).prefix("past ")).on_hover_text(
            "Seconds before t = 0 drawn as the dashed past trail (t_start = −past); also the CSV's start",
        );
        let b = ui
            .add(egui::DragValue::new(&mut t_end).range(0.0..=1e5).speed(1.0).prefix("t_end "))
            .on_hover_text("Where the CSV export's run ends");
        if (a.changed() || b.changed())
            && let Err(e) = app.lab.set_span(past, t_end)
        {
            app.notice = Some(e.to_string());
        }
    });
    ui.label(app.file_status.as_deref().unwrap_or("Drop a scenario file here to open it."));
}

/// "What if": a twin sleigh from the same state with one change, in orange.
fn what_if(app: &mut SleighApp, ui: &mut egui::Ui) {
    use super::twin::{Change, Nudged};
    ui.label(egui::RichText::new("What if").strong()).on_hover_text(
        "Duplicate the running sleigh with one thing changed and run both from the same state; the twin is orange \
         in the scene and in the plots. Reset starts both again from the initial conditions.",
    );
    let mut change = app.twin_change;
    ui.horizontal(|ui| {
        let kinds = [("fluid off", 0), ("mass moved", 1), ("parameter nudged", 2)];
        let current = match change {
            Change::FluidOff => 0,
            Change::MassMoved(_) => 1,
            Change::Nudge(..) => 2,
        };
        egui::ComboBox::new("what if kind", "change").selected_text(kinds[current].0).show_ui(ui, |ui| {
            for (label, k) in kinds {
                if ui.selectable_label(current == k, label).clicked() && current != k {
                    change = match k {
                        0 => Change::FluidOff,
                        1 => Change::MassMoved(0.5),
                        _ => Change::Nudge(Nudged::alpha, 0.1),
                    };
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
                    for n in Nudged::ALL {
                        ui.selectable_value(which, n, n.name());
                    }
                });
                ui.add(egui::DragValue::new(by).speed(0.01));
            }
        }
    });
    app.twin_change = change;
    ui.horizontal(|ui| {
        let label = if app.lab.twin.is_some() { "Restart twin" } else { "Start twin" };
        if ui.button(label).on_hover_text("From the running sleigh's state now").clicked()
            && let Err(e) = app.lab.start_twin(change)
        {
            app.notice = Some(format!("what if ({}): {e}", change.describe()));
        }
        if ui.add_enabled(app.lab.twin.is_some(), egui::Button::new("Stop twin")).clicked() {
            app.lab.stop_twin();
        }
    });
    if let Some(t) = &app.lab.twin {
        let (a, b) = (app.lab.observe(), t.sim.observe());
        let text = match &t.error {
            Some(e) => e.clone(),
            None => {
                format!("Twin ({}): {:.2} apart, E {:.6}", t.change.describe(), (a.x - b.x).hypot(a.y - b.y), b.energy)
            }
        };
        ui.label(egui::RichText::new(text).color(super::TWIN_COLOUR));
    }
}

fn body_mass_fluid(app: &mut SleighApp, ui: &mut egui::Ui) {
    let mut p: Params = app.lab.sim().model().params;
    let before = p;

    ui.label(egui::RichText::new("Body").strong());
    track(&mut app.widget_rects, "A", add(ui, "A", slider(&mut p.A, 0.1..=5.0, "A")))
        .on_hover_text("Semi-axis of the elliptic plate along its body axis f1");
    track(&mut app.widget_rects, "B", add(ui, "B", slider(&mut p.B, 0.1..=5.0, "B")))
        .on_hover_text("Semi-axis of the plate along f2");
    track(&mut app.widget_rects, "a", add(ui, "a", slider(&mut p.a, -3.0..=3.0, "a")))
        .on_hover_text("Offset of the ellipse centre from the blade contact point along f1 (body's principal axes)");
    track(&mut app.widget_rects, "b", add(ui, "b", slider(&mut p.b, -3.0..=3.0, "b")))
        .on_hover_text("Offset of the ellipse centre from the contact point along f2");
    track(
        &mut app.widget_rects,
        "alpha",
        add(ui, "alpha", slider(&mut p.alpha, -std::f64::consts::PI..=std::f64::consts::PI, "alpha")),
    )
    .on_hover_text("Angle of the blade from the body axis f1 (radians)");
    track(&mut app.widget_rects, "M", add(ui, "M", slider(&mut p.M, 0.1..=10.0, "M")))
        .on_hover_text("Mass of the elliptic plate");

    ui.label(egui::RichText::new("Internal mass").strong());
    track(&mut app.widget_rects, "m", add(ui, "m", slider(&mut p.m, 0.0..=5.0, "m")))
        .on_hover_text("The point mass sliding along the blade line, at P + r e1");
    track(&mut app.widget_rects, "k", add(ui, "k", slider(&mut p.k, 0.0..=20.0, "k")))
        .on_hover_text("Spring constant: U(r) = k r² / 2, equilibrium above the contact point");
    mass_position(app, ui);
    mode_choice(app, ui);
    heading_line(app, ui);

    ui.label(egui::RichText::new("Fluid").strong());
    track(&mut app.widget_rects, "eps", add(ui, "eps", slider(&mut p.eps, 0.0..=3.0, "eps")))
        .on_hover_text("Fluid density as a multiple of the plate's: 0 = vacuum, 1 = the dissertation's ideal fluid");
    if p != before
        && let Err(e) = app.lab.set_params(p)
    {
        app.notice = Some(e.to_string());
    }
}

fn mass_position(app: &mut SleighApp, ui: &mut egui::Ui) {
    let driven = app.lab.driven().is_some();
    let mut r = app.lab.sim().r_target().unwrap_or(app.lab.observe().r);
    let label = if driven { "r (target)" } else { "r" };
    let tip = if driven {
        "Target position of the mass along the blade; the actuator follows it at rate wn (← / →)"
    } else {
        "Position of the mass along the blade: dragging grabs and holds it, release hands it back to the spring"
    };
    let resp = add(ui, label, slider(&mut r, -4.0..=4.0, label)).on_hover_text(tip);
    if resp.changed() {
        app.lab.move_mass(r, resp.dragged());
        if !resp.dragged() {
            app.lab.release_mass();
        }
    }
    if resp.drag_stopped() {
        app.lab.release_mass();
    }
}

/// One line, always there (so nothing below moves): where a held mass takes the
/// sleigh, from MODEL.md's closed form, as drawn in the scene.
fn heading_line(app: &mut SleighApp, ui: &mut egui::Ui) {
    use crate::sim::held::{Heading, heading};
    let drawn = if app.lab.heading().is_some() { "dashed green" } else { "none found within 600 s ahead" };
    let text = match app.lab.held_r() {
        Some(r) => match heading(app.lab.sim().model(), r) {
            Heading::Circle { radius } => {
                format!("Held at r = {r:.2}: heading for a circle of radius {:.2} ({drawn})", radius.abs())
            }
            Heading::Line => format!("Held at r = {r:.2}: heading for a straight line ({drawn})"),
        },
        None => "Hold the mass still (drag it) to see where the sleigh heads.".to_string(),
    };
    ui.label(egui::RichText::new(text).small().color(super::HEADING_COLOUR)).on_hover_text(
        "With the mass held, the sleigh ends on a circle of radius R = −I13/I23 or, when I23 = 0 (no fluid, or \
         the blade along a principal axis), on a straight line; where it lies is found by running ahead.",
    );
}

fn mode_choice(app: &mut SleighApp, ui: &mut egui::Ui) {
    let driven = app.lab.driven().cloned();
    ui.horizontal(|ui| {
        if ui
            .radio(driven.is_none(), "free spring")
            .on_hover_text("The spring moves the mass; energy is conserved")
            .clicked()
            && driven.is_some()
        {
            app.lab.set_mode(Mode::Free);
        }
        if ui
            .radio(driven.is_some(), "driven")
            .on_hover_text("An actuator moves the mass: r'' = wn² (r_target − r) − 2 wn r'")
            .clicked()
            && driven.is_none()
        {
            let r = app.lab.scenario.initial.r;
            app.lab.set_mode(Mode::Driven(Driven { wn: 5.0, schedule: Schedule::constant(r) }));
        }
    });
    if let Some(mut d) = driven
        && add(ui, "wn", slider(&mut d.wn, 0.1..=50.0, "wn").logarithmic(true))
            .on_hover_text("Actuator response rate")
            .changed()
    {
        let target = app.lab.sim().r_target();
        app.lab.set_mode(Mode::Driven(d));
        if let Some(r) = target {
            app.lab.move_mass(r, false);
        }
    }
}

/// Click-to-go (its bounds, rate and capture radius, its state) and the
/// "steer by hand" challenge with its best times.
fn steering(app: &mut SleighApp, ui: &mut egui::Ui) {
    use crate::sim::steer::{R_LIMIT, Status};
    ui.label(egui::RichText::new("Steering").strong()).on_hover_text(
        "Click or tap the scene: a controller moves the mass's target (within r min..r max, at most \
         'rate' per second) to bring the contact point to that spot. Esc cancels.",
    );
    let mut c = app.lab.steer_config;
    let before = c;
    let lim = &mut c.limits;
    add(ui, "r min", slider(&mut lim.r_min, -6.0..=6.0, "r min")).on_hover_text("Lowest target the controller may set");
    add(ui, "r max", slider(&mut lim.r_max, -6.0..=6.0, "r max"))
        .on_hover_text("Highest target the controller may set");
    add(ui, "rate", slider(&mut lim.rate, 0.05..=5.0, "rate").logarithmic(true))
        .on_hover_text("Fastest the controller may move the target, per second");
    add(ui, "capture", slider(&mut c.capture, 0.05..=3.0, "capture").logarithmic(true))
        .on_hover_text("The goal counts as reached within this distance of the contact point");
    if c != before {
        // Keep r min below r max whichever one is dragged.
        if c.limits.r_min >= c.limits.r_max {
            if c.limits.r_min != before.limits.r_min {
                c.limits.r_max = (c.limits.r_min + 0.1).min(R_LIMIT);
            } else {
                c.limits.r_min = c.limits.r_max - 0.1;
            }
        }
        match c.validate() {
            Ok(()) => {
                app.lab.steer_config = c;
                if let Some(ctl) = &mut app.lab.steer {
                    ctl.config = c;
                }
            }
            Err(e) => app.notice = Some(e.to_string()),
        }
    }
    let status = match &app.lab.steer {
        None => "Click the scene to steer the sleigh there.".to_string(),
        Some(ctl) => match ctl.status {
            Status::Steering => {
                let o = app.lab.observe();
                let d = (o.x - ctl.goal[0]).hypot(o.y - ctl.goal[1]);
                let plan = ctl.plan_ms.last().copied().unwrap_or(0.0);
                format!("Steering to ({:.1}, {:.1}): {d:.1} away; re-plan {plan:.2} ms", ctl.goal[0], ctl.goal[1])
            }
            Status::Reached { t } => format!("Reached ({:.1}, {:.1}) at t = {t:.1}", ctl.goal[0], ctl.goal[1]),
        },
    };
    ui.label(status);
    ui.horizontal(|ui| {
        if ui.add_enabled(app.lab.steer.is_some(), egui::Button::new("Cancel")).on_hover_text("Esc").clicked() {
            app.lab.cancel_steering();
        }
        if ui
            .button("Challenge")
            .on_hover_text("A goal ring appears; steer there by hand (← / →, the r slider, dragging the mass)")
            .clicked()
        {
            app.lab.start_challenge();
        }
    });
    if let Some(ch) = app.lab.challenge {
        let text = match ch.done {
            None => format!("Challenge: reach the ring — {:.1} s", app.lab.t() - ch.started),
            Some(s) if ch.assisted => format!("Reached in {s:.1} s (with click-to-go: not a best time)"),
            Some(s) => format!("Reached in {s:.1} s"),
        };
        ui.label(text);
    }
    if !app.lab.best_times.is_empty() {
        let list: Vec<String> = app.lab.best_times.iter().map(|t| format!("{t:.1}")).collect();
        ui.label(format!("Best times (s): {}", list.join(", ")));
    }
}

fn initial_conditions(app: &mut SleighApp, ui: &mut egui::Ui) {
    ui.label(egui::RichText::new("Initial conditions (reset)").strong());
    let mut i = app.lab.scenario.initial;
    let before = i;
    add(ui, "p1", slider(&mut i.p1, -5.0..=5.0, "p1")).on_hover_text("Angular momentum p1 = ∂T/∂ω at t = 0");
    add(ui, "p2", slider(&mut i.p2, -5.0..=5.0, "p2")).on_hover_text("Momentum along the blade p2 = ∂T/∂u at t = 0");
    add(ui, "r0", slider(&mut i.r, -4.0..=4.0, "r0")).on_hover_text("Mass position at t = 0");
    add(ui, "r_dot0", slider(&mut i.r_dot, -5.0..=5.0, "r_dot0"))
        .on_hover_text("Mass velocity along the blade at t = 0");
    if i != before {
        app.lab.scenario.initial = i;
        if let Mode::Driven(d) = &mut app.lab.scenario.mode {
            d.schedule = Schedule::constant(i.r);
        }
        app.lab.preset = None;
        app.lab.reset();
    }
}

fn readouts(app: &SleighApp, ui: &mut egui::Ui) {
    let o = app.lab.observe();
    egui::Grid::new("readouts").num_columns(2).striped(true).show(ui, |ui| {
        let mut row = |name: &str, value: String| {
            ui.label(name);
            ui.monospace(value);
            ui.end_row();
        };
        row("t", format!("{:.3}", app.lab.t()));
        row("E", format!("{:.10}", o.energy));
        row("E drift since change", format!("{:.2e}", app.lab.energy_drift()));
        row("p1", format!("{:+.6}", o.p1));
        row("p2", format!("{:+.6}", o.p2));
        row("omega", format!("{:+.6}", o.omega));
        row("u", format!("{:+.6}", o.u));
        row("r", format!("{:+.6}", o.r));
        if let Some(rt) = app.lab.sim().r_target() {
            row("r target", format!("{rt:+.6}"));
        }
        row("constraint", format!("{:.1e}", o.constraint));
        row("backend", app.backend.clone());
    });
}
