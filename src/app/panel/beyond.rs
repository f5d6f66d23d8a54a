//! The panel's sections beyond the ideal fluid (MODEL.md's last section): the
//! mass's track and damper, the rotor and its drive, the drag. Each is folded
//! unless the loaded scenario uses it, so the dissertation's sleighs keep a
//! short panel.

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::Action;
use crate::app::panel::number_sliders;
use crate::sim::model::params::Group;
use crate::sim::scenario::target::Target;

/// The mass's track and the spring's damper.
pub fn track(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    // Folded or open by the scenario loaded, not the live value, so a slider
    // moved to 0 keeps its section open.
    let p = app.lab.scenario().params;
    beyond(ui, "Track and damper", !p.track.is_zero() || p.c > 0.0, |ui| {
        ui.label(
            egui::RichText::new(
                "The mass slides on a straight track from (d1, d2) in the blade's frame, at the angle β to the \
                 blade; the damper c slows a free mass on its spring.",
            )
            .small(),
        );
        number_sliders(app, ui, Group::Mass, |t| matches!(t, Target::Extra(_)), out);
    });
}

/// The internal rotor: its inertia, spring and damper (the rest only once it
/// has an inertia), and how its motor drives it.
pub fn rotor(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let has_rotor = app.lab.sim().model().params.rotor.J > 0.0;
    let open = app.lab.scenario().params.rotor.J > 0.0;
    beyond(ui, "Rotor", open, |ui| rotor_controls(app, ui, has_rotor, out));
}

fn rotor_controls(app: &SleighApp, ui: &mut egui::Ui, has_rotor: bool, out: &mut Vec<Action>) {
    use crate::sim::model::additions::RotorDrive;
    number_sliders(app, ui, Group::Rotor, |t| has_rotor || t.path() == "params.rotor.J", out);
    let drive = match app.lab.sim().model().rotor_drive {
        _ if !has_rotor => {
            "no rotor (J = 0): a flywheel inside the body, turned by a motor, swims the sleigh".to_string()
        }
        RotorDrive::Free => "free: it spins on its own (on its spring, if any)".to_string(),
        RotorDrive::Torque(g) => format!("a motor torque {}", gait_text(&g)),
        RotorDrive::Rate(g) => format!("driven at the rate {}", gait_text(&g)),
    };
    ui.label(egui::RichText::new(format!("Rotor drive: {drive}")).small());
}

/// `mean + amplitude sin(2π t / period + phase)` in four significant digits.
fn gait_text(g: &crate::sim::model::additions::Gait) -> String {
    let n = |v: f64| {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    let phase = if g.phase < 0.0 { format!(" − {}", n(-g.phase)) } else { format!(" + {}", n(g.phase)) };
    format!("{} + {} sin(2π t / {}{phase})", n(g.mean), n(g.amplitude), n(g.period))
}

/// A section beyond the ideal fluid, folded unless the sleigh uses it (`open`),
/// so the dissertation's sleighs keep a short panel.
fn beyond(ui: &mut egui::Ui, title: &str, open: bool, body: impl FnOnce(&mut egui::Ui)) {
    // One id for each of used and unused (by the scenario loaded): loading a
    // sleigh that uses it opens it.
    egui::CollapsingHeader::new(egui::RichText::new(title).strong())
        .id_salt((title, open))
        .default_open(open)
        .show(ui, body);
}

/// The gait's numbers' sliders: label, range, whether logarithmic.
const GAIT_SLIDERS: [(&str, f64, f64, bool); 4] = [
    ("gait mean", -3.0, 3.0, false),
    ("gait amplitude", 0.0, 3.0, false),
    ("gait period", 0.2, 20.0, true),
    ("gait phase", -std::f64::consts::PI, std::f64::consts::PI, false),
];

/// Swimming by a gait (driven mode): the mass's target `mean + amplitude
/// sin(2π t / period + phase)`, in place of the schedule, changed live (the
/// keys ← / → move its mean, ↑ / ↓ its amplitude).
pub fn gait(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    use crate::lab::command::LabCommand;
    use crate::sim::model::additions::Gait;
    if app.lab.driven().is_none() {
        return;
    }
    let current = app.lab.sim().gait().copied();
    let mut on = current.is_some();
    // A gait runs forward from t = 0: a scenario with a past cannot take one.
    let from_zero = app.lab.scenario().t_start == 0.0;
    let r = ui.add_enabled(from_zero, egui::Checkbox::new(&mut on, "swim by a gait")).on_hover_text(
        "The mass's target swings as mean + amplitude sin(2π t / period + phase): ← / → move the mean (its bias), \
         ↑ / ↓ the amplitude",
    );
    crate::app::platform::test_hook::track("swim by a gait", r.rect);
    if !from_zero {
        ui.label(egui::RichText::new("A gait runs from t = 0: set the past to 0 to swim by one.").small());
    }
    if r.changed() {
        let r0 = app.lab.sim().r_target().unwrap_or(app.lab.observe().r);
        let start = Gait { mean: r0, amplitude: 1.0, period: 3.0, phase: 0.0 };
        out.push(Action::Lab(LabCommand::SetGait(on.then_some(start))));
    }
    let Some(g) = current else { return };
    let mut v = [g.mean, g.amplitude, g.period, g.phase];
    for (k, &(label, lo, hi, log)) in GAIT_SLIDERS.iter().enumerate() {
        let range = crate::sim::model::limits::Range::new(lo, hi);
        let r = crate::app::panel::add(ui, label, crate::app::panel::slider(&mut v[k], range, label).logarithmic(log));
        crate::app::platform::test_hook::track(label, r.rect);
        if r.changed() {
            let [mean, amplitude, period, phase] = v;
            out.push(Action::Lab(LabCommand::SetGait(Some(Gait { mean, amplitude, period, phase }))));
        }
    }
}

/// The mean of u over the last gait period of the running sleigh (from its
/// plot history), once a whole period has run: what settles onto the cycle's.
pub fn last_period_mean_u(lab: &crate::lab::Lab, period: f64) -> Option<f64> {
    let h = &lab.main().history;
    let t = h.back()?.t;
    if h.front()?.t > t - period || t < period {
        return None;
    }
    // The trapezoid rule over the samples in the period (they need not be even).
    let w: Vec<_> = h.iter().filter(|p| p.t >= t - period).collect();
    let area: f64 = w.windows(2).map(|s| 0.5 * (s[0].u + s[1].u) * (s[1].t - s[0].t)).sum();
    let span = w.last()?.t - w.first()?.t;
    (span > 0.5 * period).then(|| area / span)
}

/// The drag.
pub fn drag(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    let drag = !app.lab.scenario().params.drag.is_zero();
    beyond(ui, "Drag", drag, |ui| drag_controls(app, ui, out));
}

/// Linear and quadratic drag, each with a line saying what it means.
fn drag_controls(app: &SleighApp, ui: &mut egui::Ui, out: &mut Vec<Action>) {
    ui.label(egui::RichText::new("At the centroid, on the turning rate ω and along the body's axes f1, f2.").small());
    ui.label(
        egui::RichText::new(
            "Linear drag resists in proportion to the speed: slow swimming in a thick fluid. It makes the sleigh settle.",
        )
        .small(),
    );
    number_sliders(app, ui, Group::Fluid, |t| t.path().starts_with("params.drag.linear"), out);
    ui.label(
        egui::RichText::new("Quadratic drag grows with the speed squared: the wake of a fast swimmer in water.")
            .small(),
    );
    number_sliders(app, ui, Group::Fluid, |t| t.path().starts_with("params.drag.quadratic"), out);
}
