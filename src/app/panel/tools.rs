//! The side panel's tools: share and export, click-to-go and the challenge,
//! "what if", and the line that names where a held mass takes the sleigh. Like
//! the rest of the panel they read the app and return actions.

use crate::lab::command::LabCommand;
use eframe::egui;

use crate::app::actions::{Action, UiAction};
use crate::app::panel::{add, slider};
use crate::app::scene::overlays::{HEADING_COLOUR, TWIN_COLOUR};
use crate::app::{SleighApp, platform::share as platform, platform::test_hook};
use crate::sim::scenario::whatif::{Change, ParamId};

/// A button the browser tests find through the hook.
fn tracked(ui: &mut egui::Ui, name: &'static str, tip: impl Into<egui::WidgetText>) -> bool {
    let r = ui.button(name).on_hover_text(tip);
    test_hook::track(name.trim_end_matches('…'), r.rect);
    r.clicked()
}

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
            e.members.len(),
            e.colour_label()
        ));
    }
}

/// One line, always there (so nothing below moves): where a held mass takes the
/// sleigh, from MODEL.md's closed form, as drawn in the scene.
pub fn heading_line(app: &SleighApp, ui: &mut egui::Ui) {
    use crate::sim::model::held_mass::{Heading, heading};
    let lab = &app.lab;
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

/// Click-to-go (its bounds, rate and capture radius, its state) and the
/// "steer by hand" challenge with its best times.
pub fn steering(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    use crate::sim::steer::{R_LIMIT, Status};
    ui.label(egui::RichText::new("Steering").strong()).on_hover_text(
        "Click or tap the scene: a controller moves the mass's target (within r min..r max, at most \
         'rate' per second) to bring the contact point to that spot. Esc cancels.",
    );
    let steering = app.lab.steering();
    let before = steering.config;
    let mut c = before;
    let lim = &mut c.limits;
    let r_range = crate::sim::scenario::R_SLIDER;
    add(ui, "r min", slider(&mut lim.r_min, r_range, "r min")).on_hover_text("Lowest target the controller may set");
    add(ui, "r max", slider(&mut lim.r_max, r_range, "r max")).on_hover_text("Highest target the controller may set");
    add(ui, "rate", slider(&mut lim.rate, (0.05, 5.0), "rate").logarithmic(true))
        .on_hover_text("Fastest the controller may move the target, per second");
    add(ui, "capture", slider(&mut c.capture, (0.05, 3.0), "capture").logarithmic(true))
        .on_hover_text("The goal counts as reached within this distance of the contact point");
    let mut pump = c.planner == crate::sim::steer::Planner::Pump;
    if ui
        .checkbox(&mut pump, "Pump energy in first")
        .on_hover_text(concat!(
            "For a far goal on a rotated blade (280 s or more away by the held-mass closed form), first swing ",
            "the mass between r min and the middle of the bounds: ",
            "each swing puts kinetic energy into the sleigh (ten times over in about 150 s on fig-4.4.1), and the ",
            "controller pumps as long as the held-mass closed form says that gets there sooner, then steers, ",
            "also trying that closed form's walk (tight and wide circles in turn) and, on a rotated blade, plans ",
            "that hold one level and then another (switching sooner once pumped); after pumping, and for a goal within the ",
            "widest held circle's diameter, it looks 1.5 times as far ahead. Off: steer at once over held levels, ",
            "as earlier versions did.",
        ))
        .changed()
    {
        c.planner = if pump { crate::sim::steer::Planner::Pump } else { crate::sim::steer::Planner::Steer };
    }
    if c != before {
        // Keep r min below r max whichever one is dragged.
        if c.limits.r_min >= c.limits.r_max {
            if c.limits.r_min != before.limits.r_min {
                c.limits.r_max = (c.limits.r_min + 0.1).min(R_LIMIT);
            } else {
                c.limits.r_min = c.limits.r_max - 0.1;
            }
        }
        out.push(Action::Lab(LabCommand::SetSteerConfig(c)));
    }
    let status = match &steering.controller {
        None => "Click the scene to steer the sleigh there.".to_string(),
        Some(ctl) => match ctl.status {
            Status::Steering => {
                let d = app.lab.observe().position().distance(ctl.goal);
                let plan = ctl.plan_ms.last().copied().unwrap_or(0.0);
                let eta = ctl.prediction.as_ref().map_or(String::new(), |p| format!(", arriving in ~{:.0} s", p.cost));
                let pumping = match ctl.pump_until {
                    Some(until) if app.lab.t() < until => {
                        format!("Pumping energy in (swinging the mass) until t = {until:.0} s, then steering. ")
                    }
                    _ => String::new(),
                };
                format!(
                    "{pumping}Steering to ({:.1}, {:.1}): {d:.1} away{eta}; re-plan {plan:.2} ms",
                    ctl.goal.x, ctl.goal.y
                )
            }
            Status::Reached { t } => format!("Reached ({:.1}, {:.1}) at t = {t:.1}", ctl.goal.x, ctl.goal.y),
        },
    };
    ui.label(status);
    if steering.controller.is_some() {
        let w = steering.work;
        ui.label(format!("Actuator work: net {:.3}, gross {:.3}", w.net, w.gross)).on_hover_text(
            "The work the mass's actuator has done on the sleigh since the goal was set: net, the integral of F r' dt (it \
             raises the energy) and gross, of |F r'| dt (what it spends)",
        );
    }
    let mut route = app.ui.route_mode;
    let r = ui.checkbox(&mut route, "Route mode").on_hover_text(
        "W: taps and clicks add waypoints, visited in order in one run (shift-click does this without the mode)",
    );
    test_hook::track("Route mode", r.rect);
    if r.changed() {
        out.push(Action::Ui(UiAction::SetRouteMode(route)));
    }
    if !steering.route.is_empty() || steering.waypoints_reached > 0 {
        ui.label(format!(
            "Route: {} waypoint(s) reached, {} to come",
            steering.waypoints_reached,
            steering.route.len() + steering.active() as usize
        ));
    }
    ui.horizontal(|ui| {
        if ui.add_enabled(steering.controller.is_some(), egui::Button::new("Cancel")).on_hover_text("Esc").clicked() {
            out.push(Action::Lab(LabCommand::CancelSteering));
        }
        if ui
            .button("Challenge")
            .on_hover_text("A goal ring appears; steer there by hand (← / →, the r slider, dragging the mass)")
            .clicked()
        {
            out.push(Action::Lab(LabCommand::StartChallenge));
        }
    });
    race(app, ui, out);
    if let Some(ch) = steering.challenge {
        let text = match ch.done {
            None => format!("Challenge: reach the ring — {:.1} s", app.lab.t() - ch.started),
            Some(s) if ch.assisted => format!("Reached in {s:.1} s (with click-to-go: not a best time)"),
            Some(s) => format!("Reached in {s:.1} s"),
        };
        ui.label(text);
    }
    if !steering.best_times.is_empty() {
        let list: Vec<String> = steering.best_times.iter().map(|t| format!("{t:.1}")).collect();
        ui.label(format!("Best times (s): {}", list.join(", ")));
    }
}

/// Race mode's button and scoreboard: the clock by hand, then the controller's,
/// then both times side by side.
fn race(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    use crate::lab::race::Phase;
    let race = app.lab.steering().race.as_ref();
    ui.horizontal_wrapped(|ui| {
        let tip = "Race: pass the numbered gates in order by hand (← / →, the r slider, dragging the mass); \
                   then the controller flies the same course from the same start";
        if tracked(ui, "Race", tip) {
            out.push(Action::Lab(LabCommand::StartRace));
        }
        if race.is_some() && ui.button("End race").clicked() {
            out.push(Action::Lab(LabCommand::StopRace));
        }
    });
    let Some(race) = race else { return };
    let clock = race.clock(app.lab.t());
    let n = race.gates.len();
    let text = match race.phase {
        Phase::ByHand => format!("By hand: gate {} of {n}, {clock:.1} s", (race.hand.passed + 1).min(n)),
        Phase::Controller => format!(
            "By hand {:.1} s. The controller: gate {} of {n}, {clock:.1} s",
            race.hand.time.unwrap_or(0.0),
            (race.controller.passed + 1).min(n)
        ),
        Phase::Done => format!(
            "By hand {:.1} s, the controller {:.1} s (orange: yours, blue: the controller's)",
            race.hand.time.unwrap_or(0.0),
            race.controller.time.unwrap_or(0.0)
        ),
    };
    ui.label(text);
}
