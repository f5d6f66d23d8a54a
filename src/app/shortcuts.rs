//! Keyboard shortcuts as actions. None fire while a text or number field has
//! the keyboard. Holding ← / → moves the mass (its target when driven); letting go
//! hands a grabbed mass back to its spring. A mass swimming by a gait takes ← / →
//! as its mean and ↑ / ↓ as its amplitude.

use crate::lab::command::LabCommand;
use eframe::egui::{self, Key};

use super::SleighApp;
use super::actions::{Action, UiAction};

/// The keys and what they do, as the help window lists them.
pub const KEYS: &[(&str, &str)] = &[
    ("Space", "play / pause"),
    ("R", "reset to the initial conditions"),
    ("← / →", "move the mass (its target when driven; a gait's mean, its bias)"),
    ("↑ / ↓", "a gait's amplitude: swimming by hand"),
    ("click / tap", "steer the sleigh there (click-to-go)"),
    ("shift-click", "add a waypoint to the route (visited in order)"),
    ("W", "route mode: taps add waypoints (for touch screens)"),
    (".", "step by one sample"),
    ("L", "lessons"),
    ("[ / ]", "the lesson's step before / after"),
    ("Tab", "the next control (Space or Enter presses it, arrows move a slider)"),
    ("Shift+Tab", "in the page: leave the scene for the page's own controls"),
    ("Esc", "close the window on top, else cancel click-to-go"),
    ("P", "presenter mode: larger, high contrast, expert panels hidden"),
    ("I", "about the model"),
    ("+ / −", "speed ×2 / ÷2"),
    ("F", "follow the sleigh"),
    ("C", "clear the trail"),
    ("?", "this help"),
];

pub fn read(ctx: &egui::Context, app: &SleighApp) -> Vec<Action> {
    let (lab, follow) = (&app.lab, app.view.camera.follow);
    let mut out = Vec::new();
    if ctx.egui_wants_keyboard_input() {
        return out;
    }
    let pressed = |keys: &[Key]| ctx.input(|i| keys.iter().any(|&k| i.key_pressed(k)));
    let (left, right, dt) =
        ctx.input(|i| (i.key_down(Key::ArrowLeft), i.key_down(Key::ArrowRight), (i.stable_dt as f64).min(0.1)));
    for (keys, action) in [
        (&[Key::Space][..], Action::Lab(LabCommand::TogglePlay)),
        (&[Key::R], Action::Lab(LabCommand::Reset)),
        (&[Key::Plus, Key::Equals], Action::Lab(LabCommand::SpeedBy(2.0))),
        (&[Key::Minus], Action::Lab(LabCommand::SpeedBy(0.5))),
        (&[Key::F], Action::Ui(UiAction::SetFollow(!follow))),
        (&[Key::C], Action::Lab(LabCommand::ClearTrail)),
        (&[Key::Questionmark, Key::Slash], Action::Ui(UiAction::ToggleHelp)),
        (&[Key::I], Action::Ui(UiAction::ToggleInfo)),
        (&[Key::P], Action::Ui(UiAction::TogglePresent)),
        (&[Key::Escape], Action::Ui(UiAction::Escape)),
        (&[Key::Period], Action::Lab(LabCommand::Step)),
        (&[Key::L], Action::Ui(UiAction::ToggleLessons)),
        (&[Key::W], Action::Ui(UiAction::SetRouteMode(!app.ui.route_mode))),
    ] {
        if pressed(keys) {
            out.push(action);
        }
    }
    for (key, forward) in [(Key::OpenBracket, false), (Key::CloseBracket, true)] {
        if pressed(&[key])
            && let Some(at) = crate::app::windows::lessons::neighbour(app.ui.lesson, forward)
        {
            out.push(Action::Ui(UiAction::OpenLesson(at)));
        }
    }
    // Whether the arrows held the mass last frame: the keys' own state, in egui's memory.
    let id = egui::Id::unique("arrow keys move the mass");
    let was_moving = ctx.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    let (up, down) = ctx.input(|i| (i.key_down(Key::ArrowUp), i.key_down(Key::ArrowDown)));
    if let Some(g) = lab.sim().gait().copied() {
        // Swimming by hand: the arrows steer the gait, not the mass itself.
        let step = |plus: bool, minus: bool| (plus as i32 - minus as i32) as f64 * dt;
        if left || right || up || down {
            let mean = g.mean + step(right, left);
            let amplitude = (g.amplitude + step(up, down)).max(0.0);
            out.push(Action::Lab(LabCommand::SetGait(Some(crate::sim::model::additions::Gait {
                mean,
                amplitude,
                ..g
            }))));
        }
        return out;
    }
    if left || right {
        let current = lab.sim().r_target().unwrap_or(lab.observe().r);
        let step = if right { 1.0 } else { -1.0 } * dt;
        out.push(Action::Lab(LabCommand::MoveMass { r: current + step, hold: lab.driven().is_none() }));
    } else if was_moving {
        out.push(Action::Lab(LabCommand::ReleaseMass));
    }
    ctx.data_mut(|d| d.insert_temp(id, left || right));
    out
}

/// A visible ring round the control that has the keyboard (Tab moves it), over
/// everything: egui's own focus look is only its pressed style.
pub fn focus_ring(ctx: &egui::Context) {
    let Some(id) = ctx.memory(|m| m.focused()) else { return };
    let Some(r) = ctx.read_response(id) else { return };
    let layer = egui::LayerId::new(egui::Order::Foreground, egui::Id::unique("focus ring"));
    let stroke = egui::Stroke::new(2.0, crate::app::windows::lessons::HIGHLIGHT);
    ctx.layer_painter(layer).rect_stroke(r.rect.expand(2.0), 3.0, stroke, egui::StrokeKind::Outside);
}
