//! The page's own HTML controls (index.html's `#sleigh-controls`): visually
//! hidden until focused, reachable by Tab and read by screen readers, since
//! eframe builds no accessibility tree on the web. They send commands here
//! (`page_command` in `web.rs`), which become the same actions the panel emits;
//! [`state`] is what they show, read back each half second, so the two stay in
//! step both ways.

use crate::sim::model::limits::Range;
use std::cell::RefCell;

use eframe::egui;
use glam::DVec2;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::lab::command::LabCommand;
use crate::sim::link::SPEED_RANGE;
use crate::sim::scenario::R_SLIDER;
use crate::sim::scenario::presets;

thread_local! {
    static QUEUE: RefCell<Vec<Action>> = const { RefCell::new(Vec::new()) };
    /// The page's context, to wake a paused page that draws no frames (and
    /// for the test hook, to read the windows' places between frames).
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// A command from the page's controls as actions, or the field's message.
pub fn command(name: &str, value: &str) -> Result<Vec<Action>, String> {
    let number = |field: &str, Range { lo, hi }: Range| match value.trim().parse::<f64>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!("{field}: a number from {lo} to {hi}, got {value:?}")),
    };
    Ok(match name {
        "play" => vec![Action::Lab(LabCommand::TogglePlay)],
        "reset" => vec![Action::Lab(LabCommand::Reset)],
        "step" => vec![Action::Lab(LabCommand::Step)],
        "preset" => match presets::find(value) {
            Some(p) => vec![Action::Ui(UiAction::OpenPreset(p.name))],
            None => return Err(format!("preset: one of the {} presets' names, got {value:?}", presets::all().len())),
        },
        "speed" => vec![Action::Lab(LabCommand::SetSpeed(number("speed", SPEED_RANGE)?))],
        "r" => vec![
            Action::Lab(LabCommand::MoveMass { r: number("r", R_SLIDER)?, hold: false }),
            Action::Lab(LabCommand::ReleaseMass),
        ],
        "goal" => {
            let xy: Vec<Result<f64, _>> = value.split(',').map(|v| v.trim().parse::<f64>()).collect();
            match xy[..] {
                [Ok(x), Ok(y)] if x.is_finite() && y.is_finite() && x.abs() < 1e6 && y.abs() < 1e6 => {
                    vec![Action::Lab(LabCommand::SteerTo(DVec2::new(x, y)))]
                }
                _ => return Err(format!("goal: two numbers x, y within ±1e6, got {value:?}")),
            }
        }
        // The page tests' own: plans made whole within their sample (as the
        // native UI tests make them), so a route's outcome is the machine's
        // speed's no more.
        #[cfg(feature = "test-hook")]
        "plan_budget" => vec![Action::Lab(LabCommand::SetPlanBudget(web_time::Duration::from_secs_f64(
            number("plan_budget", Range::new(0.0, 60_000.0))? / 1e3,
        )))],
        "map" if value == "compute" => vec![Action::Ui(UiAction::ComputeMap)],
        "map" => return Err(format!("map: \"compute\", got {value:?}")),
        _ => return Err(format!("unknown page control {name:?}")),
    })
}

/// Queues a command's actions for the next frame (the page's event handlers run
/// between frames); the message if it is malformed.
pub fn push(name: &str, value: &str) -> Result<(), String> {
    let actions = command(name, value)?;
    QUEUE.with(|q| q.borrow_mut().extend(actions));
    // A paused page draws no frame until something asks: a frame takes these.
    CONTEXT.with(|c| c.borrow().as_ref().map(egui::Context::request_repaint));
    Ok(())
}

/// The actions the page's controls asked for since the last frame.
pub fn take(ctx: &egui::Context) -> Vec<Action> {
    CONTEXT.with(|c| *c.borrow_mut() = Some(ctx.clone()));
    QUEUE.with(|q| std::mem::take(&mut *q.borrow_mut()))
}

/// The context the frames run in, once a frame has run.
pub fn context() -> Option<egui::Context> {
    CONTEXT.with(|c| c.borrow().clone())
}

/// What the page's controls show: the presets, the one loaded, playing, the
/// speed, the mass's position (its target when driven), steering's goal (JSON).
pub fn state(app: &SleighApp) -> String {
    let lab = &app.lab;
    let names: Vec<String> = presets::all().iter().map(|p| p.name.clone()).collect();
    serde_json::json!({
        "presets": names,
        "preset": lab.preset(),
        "playing": lab.playing,
        "speed": lab.speed(),
        "r": lab.sim().r_target().unwrap_or(lab.observe().r),
        "goal": lab.steering().controller.as_ref().map(|c| c.goal.to_array()),
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_become_the_panels_actions_and_bad_values_are_named() {
        assert_eq!(command("speed", "2").unwrap(), vec![Action::Lab(LabCommand::SetSpeed(2.0))]);
        assert_eq!(command("goal", "3, -4").unwrap(), vec![Action::Lab(LabCommand::SteerTo(DVec2::new(3.0, -4.0)))]);
        assert_eq!(command("preset", "fig-4.2.1").unwrap(), vec![Action::Ui(UiAction::OpenPreset("fig-4.2.1".into()))]);
        assert!(matches!(command("r", "1.5").unwrap()[0], Action::Lab(LabCommand::MoveMass { r: 1.5, hold: false })));
        assert!(command("speed", "1e9").unwrap_err().starts_with("speed: a number from 0.1 to 1000"));
        assert!(command("r", "NaN").unwrap_err().starts_with("r:"));
        assert!(command("goal", "3").unwrap_err().starts_with("goal:"));
        assert!(command("goal", "inf,0").unwrap_err().starts_with("goal:"));
        assert!(command("preset", "fig-9").unwrap_err().starts_with("preset:"));
        assert!(command("jump", "").is_err());
        assert_eq!(command("step", "").unwrap(), vec![Action::Lab(LabCommand::Step)]);
        #[cfg(feature = "test-hook")]
        {
            let whole = Action::Lab(LabCommand::SetPlanBudget(web_time::Duration::from_secs(5)));
            assert_eq!(command("plan_budget", "5000").unwrap(), vec![whole]);
            assert!(command("plan_budget", "-1").unwrap_err().starts_with("plan_budget: a number from 0 to 60000"));
        }
        let ctx = egui::Context::default();
        assert!(take(&ctx).is_empty());
        push("play", "").unwrap();
        assert!(ctx.has_requested_repaint(), "a paused page wakes for the command");
        assert!(push("speed", "x").is_err(), "a bad value queues nothing");
        assert_eq!(take(&ctx), vec![Action::Lab(LabCommand::TogglePlay)]);
        assert!(take(&ctx).is_empty());
    }
}
