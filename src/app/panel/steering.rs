//! The panel's steering: click-to-go's bounds, rate and capture, the goal's
//! estimate and the actuator's work, routes, the challenge by hand and the race
//! against the controller.

use crate::sim::model::limits::Range;
use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::app::panel::{add, slider, tracked};
use crate::app::platform::test_hook;
use crate::lab::command::LabCommand;

/// Click-to-go (its bounds, rate and capture radius, its state) and the
/// "steer by hand" challenge with its best times.
pub fn steering(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    use crate::sim::steer::{R_LIMIT, Status};
    ui.label(egui::RichText::new("Steering").strong()).on_hover_text(
        "Click or tap the scene: a controller moves the mass's target (within r min..r max, at most \
         'rate' per second) to bring the contact point to that spot. Esc cancels.",
    );
    swimmer(app, ui);
    let steering = app.lab.steering();
    let before = steering.config;
    let mut c = before;
    let lim = &mut c.limits;
    let r_range = crate::sim::scenario::R_SLIDER;
    add(ui, "r min", slider(&mut lim.r_min, r_range, "r min")).on_hover_text("Lowest target the controller may set");
    add(ui, "r max", slider(&mut lim.r_max, r_range, "r max")).on_hover_text("Highest target the controller may set");
    add(ui, "rate", slider(&mut lim.rate, Range::new(0.05, 5.0), "rate").logarithmic(true))
        .on_hover_text("Fastest the controller may move the target, per second");
    add(ui, "capture", slider(&mut c.capture, Range::new(0.05, 3.0), "capture").logarithmic(true))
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
/// What click-to-go moves for a swimmer: its gait's mean, the swing going
/// on (a rotor's within its own limits, not the mass's bounds below).
fn swimmer(app: &SleighApp, ui: &mut egui::Ui) {
    use crate::sim::motion::simulation::Lever;
    let sim = app.lab.sim();
    let Some(lever) = sim.lever().filter(|l| l.swims()) else { return };
    let lim = match lever {
        Lever::RotorMean => crate::sim::steer::Limits::for_lever(sim),
        _ => app.lab.steering().config.limits,
    };
    ui.label(format!(
        "This sleigh swims: click-to-go moves its gait's mean, {}, within [{}, {}] at most {} per second, \
         and the swing goes on.",
        lever.path(sim),
        lim.r_min,
        lim.r_max,
        lim.rate
    ));
}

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
