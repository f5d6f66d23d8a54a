//! Which layout the screen gets, and the controls as they are laid out on it:
//! a wide screen has the side panel, a tablet a side panel that folds away, a
//! phone the scene on the whole screen with the controls in a bottom drawer of
//! tabs (collapsed until a tab is tapped). On touch, every control is at least
//! [`TOUCH_TARGET`] tall.

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};
use crate::app::windows::lessons::Control;
use crate::app::{panel, platform::test_hook};
use crate::sim::model::params::Group;

/// Below this width (points) the controls move into the bottom drawer.
pub const NARROW_BELOW: f32 = 700.0;
/// Below this width (and at least [`NARROW_BELOW`]) the side panel folds away.
pub const TABLET_BELOW: f32 = 1100.0;
/// The smallest a control is on touch (CSS pixels; WCAG's and Apple's 44).
pub const TOUCH_TARGET: f32 = 44.0;
/// The open drawer's share of the screen's height.
pub const DRAWER_SHARE: f32 = 0.45;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Layout {
    Narrow,
    Tablet,
    #[default]
    Wide,
}

impl Layout {
    pub fn of_width(points: f32) -> Self {
        if points < NARROW_BELOW {
            Self::Narrow
        } else if points < TABLET_BELOW {
            Self::Tablet
        } else {
            Self::Wide
        }
    }
}

/// The drawer's tabs, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tab {
    Play,
    Body,
    Mass,
    Fluid,
    Steer,
    Share,
}

pub const TABS: [Tab; 6] = [Tab::Play, Tab::Body, Tab::Mass, Tab::Fluid, Tab::Steer, Tab::Share];

impl Tab {
    pub fn name(self) -> &'static str {
        match self {
            Tab::Play => "Play",
            Tab::Body => "Body",
            Tab::Mass => "Mass",
            Tab::Fluid => "Fluid",
            Tab::Steer => "Steer",
            Tab::Share => "Share",
        }
    }

    /// The tab that holds a control, so a lesson can open it: a number's by its
    /// table's group.
    pub fn holding(control: Control) -> Option<Tab> {
        Some(match control {
            Control::Number(t) => match t.group() {
                Group::Body => Tab::Body,
                Group::Mass | Group::Drive | Group::Rotor => Tab::Mass,
                Group::Fluid => Tab::Fluid,
                Group::Initial => Tab::Play,
            },
            Control::MassR => Tab::Mass,
            Control::Speed | Control::Play => Tab::Play,
            Control::Scene => return None,
        })
    }
}

/// The spacing for the input the screen has: on touch every control is at least
/// [`TOUCH_TARGET`] tall, with room between them; else egui's own.
pub fn apply_spacing(ctx: &egui::Context, touch: bool) {
    ctx.all_styles_mut(|s| {
        let d = egui::style::Spacing::default();
        if touch {
            s.spacing.interact_size = egui::vec2(d.interact_size.x.max(TOUCH_TARGET), TOUCH_TARGET);
            s.spacing.button_padding = egui::vec2(10.0, 8.0);
            s.spacing.item_spacing = egui::vec2(8.0, 6.0);
            s.spacing.icon_width = 22.0;
            s.spacing.slider_width = 130.0;
        } else {
            s.spacing.interact_size = d.interact_size;
            s.spacing.button_padding = d.button_padding;
            s.spacing.item_spacing = d.item_spacing;
            s.spacing.icon_width = d.icon_width;
            s.spacing.slider_width = d.slider_width;
        }
    });
}

/// One tab's controls (the drawer shows one at a time).
pub fn tab(app: &SleighApp, ui: &mut egui::Ui, tab: Tab) -> Vec<Action> {
    let mut out = Vec::new();
    match tab {
        Tab::Play => panel::play_tab(app, ui, &mut out),
        Tab::Body => panel::body(app, ui, &mut out),
        Tab::Mass => panel::mass(app, ui, &mut out),
        Tab::Fluid => panel::fluid(app, ui, &mut out),
        Tab::Steer => super::steering::steering(app, ui, &mut out),
        Tab::Share => {
            super::share::share(app, ui, &mut out);
            ui.separator();
            super::explore::what_if(app, ui, &mut out);
            ui.separator();
            super::explore::ensemble(app, ui, &mut out);
        }
    }
    out
}

/// The phone's drawer: a row of tabs, always there; under it the chosen tab's
/// controls, scrolling, in [`DRAWER_SHARE`] of the screen. Tapping the open
/// tab again (or Hide) collapses it.
pub fn drawer(app: &SleighApp, ui: &mut egui::Ui) -> Vec<Action> {
    let mut out = Vec::new();
    let open = app.ui.drawer;
    ui.horizontal_wrapped(|ui| {
        for t in TABS {
            let r = ui.selectable_label(open == Some(t), t.name());
            test_hook::track(tab_track_name(t), r.rect);
            if pressed_on(ui, r.id, r.rect) || (r.clicked() && !r.clicked_by(egui::PointerButton::Primary)) {
                out.push(Action::Ui(UiAction::OpenDrawer(if open == Some(t) { None } else { Some(t) })));
            }
        }
        if open.is_some() && ui.button("Hide").on_hover_text("Fold the controls away").clicked() {
            out.push(Action::Ui(UiAction::OpenDrawer(None)));
        }
    });
    if let Some(t) = open {
        ui.separator();
        egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
            out.extend(tab(app, ui, t));
        });
    }
    out
}

/// Whether a primary press that starts a gesture landed in `rect` this frame.
/// The drawer's tabs act on the press, not on egui's click: egui times a press
/// by the frames that see it, so on a phone drawing a frame a second a quick
/// tap whose release lands a frame later is held "too long" and is no click
/// (nor, released, a long press), and the tab would ignore it. Keyboard and
/// screen-reader clicks still count (the caller's `clicked`).
///
/// One tap is often two presses: eframe's web runner turns the `pointerdown`
/// into a press and runs a frame at once, and the `touchstart` after it into
/// another for the next frame. So a press while the pointer is already down is
/// the same gesture, and a second pass of one frame sees its events again:
/// `id`'s memory keeps whether the pointer is down and which frame was read.
fn pressed_on(ui: &egui::Ui, id: egui::Id, rect: egui::Rect) -> bool {
    let frame = ui.ctx().cumulative_frame_nr();
    let key = id.with("press gesture");
    let (read, was_down) = ui.data(|d| d.get_temp::<(u64, bool)>(key)).unwrap_or((u64::MAX, false));
    if read == frame {
        return false;
    }
    let (mut down, mut hit) = (was_down, false);
    ui.input(|i| {
        for e in &i.events {
            if let egui::Event::PointerButton { pos, button: egui::PointerButton::Primary, pressed, .. } = e {
                hit |= *pressed && !down && rect.contains(*pos);
                down = *pressed;
            }
        }
    });
    ui.data_mut(|d| d.insert_temp(key, (frame, down)));
    hit
}

/// The name a tab button is tracked under (the browser tests tap it).
pub fn tab_track_name(t: Tab) -> &'static str {
    match t {
        Tab::Play => "tab Play",
        Tab::Body => "tab Body",
        Tab::Mass => "tab Mass",
        Tab::Fluid => "tab Fluid",
        Tab::Steer => "tab Steer",
        Tab::Share => "tab Share",
    }
}

/// The tablet's folded panel: one button over the scene's upper left opens it.
pub fn unfold_button(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let mut out = Vec::new();
    egui::Area::new(crate::app::windows::id("unfold controls"))
        .order(egui::Order::Middle)
        .fixed_pos(app.ui.scene_rect.left_top() + egui::vec2(8.0, 8.0))
        .show(ctx, |ui| {
            let r = ui.button("Controls").on_hover_text("Show the controls panel");
            test_hook::track("Controls", r.rect);
            if r.clicked() {
                out.push(Action::Ui(UiAction::FoldPanel(false)));
            }
        });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::target::Target;

    #[test]
    fn widths_choose_the_layout() {
        assert_eq!(Layout::of_width(390.0), Layout::Narrow);
        assert_eq!(Layout::of_width(768.0), Layout::Tablet);
        assert_eq!(Layout::of_width(1280.0), Layout::Wide);
    }

    #[test]
    fn every_lesson_control_but_the_scene_is_in_a_tab() {
        let numbers = Target::all().filter(|t| t.slider().is_some()).map(Control::Number);
        for c in numbers.chain([Control::MassR, Control::Speed, Control::Play]) {
            assert!(Tab::holding(c).is_some(), "{c:?}");
        }
        for step in crate::app::windows::lessons::all().iter().flat_map(|l| &l.steps) {
            assert_eq!(
                Tab::holding(step.try_control).is_none(),
                step.try_control == Control::Scene,
                "{:?}",
                step.title
            );
        }
    }
}
