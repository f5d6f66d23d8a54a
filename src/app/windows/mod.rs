//! The windows over the scene: help with the shortcuts, "About the model", the
//! preset's teaching note and the notice. They read the app and return the
//! actions their buttons (and close boxes) ask for.

pub mod info;
pub mod lessons;
pub mod map;
pub mod orbit;
pub mod section;

use eframe::egui;

use crate::app::SleighApp;
use crate::app::actions::{Action, UiAction};

pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let mut out = Vec::new();
    if app.ui.show_help && !help(ctx) {
        out.push(Action::Ui(UiAction::ToggleHelp));
    }
    if app.ui.show_info {
        let mut open = true;
        fitted_text(egui::Window::new("About the model").id(id("About the model")), ctx)
            .open(&mut open)
            .default_width(460.0)
            .vscroll(true)
            .default_height(520.0)
            .show(ctx, |ui| info::show(ui, &app.lab.sim().model().params));
        if !open {
            out.push(Action::Ui(UiAction::ToggleInfo));
        }
    }
    if app.view.show_figure_note
        && let Some(name) = app.lab.preset()
        && let Some(text) = crate::sim::scenario::explanations::for_preset(name)
    {
        out.extend(figure_note(app, ctx, name, text));
    }
    if let Some(msg) = &app.ui.notice {
        fitted_text(egui::Window::new("Notice").id(id("Notice")), ctx).collapsible(false).show(ctx, |ui| {
            ui.label(msg.as_str());
            if ui.button("OK").clicked() {
                out.push(Action::Ui(UiAction::DismissNotice));
            }
        });
    }
    out
}

/// The preset's teaching note: a small card at the scene's upper right that
/// folds to its title line (the first click on the scene folds it, so it does
/// not take clicks meant for steering) and closes with its Close button or Esc.
fn figure_note(app: &SleighApp, ctx: &egui::Context, name: &str, text: &str) -> Vec<Action> {
    let mut out = Vec::new();
    let open = app.ui.figure_note_open;
    let rect = app.ui.scene_rect;
    egui::Area::new(id(FIGURE_NOTE))
        .order(egui::Order::Middle)
        .pivot(egui::Align2::RIGHT_TOP)
        .fixed_pos(rect.right_top() + egui::vec2(-10.0, 10.0))
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_max_width(if open { 320.0_f32.min(rect.width() - 40.0) } else { 220.0 });
                ui.horizontal(|ui| {
                    let arrow = if open { "−" } else { "+" };
                    let tip = if open { "Fold the note to its title" } else { "Show what the figure shows" };
                    if ui.button(format!("{arrow} About {name}")).on_hover_text(tip).clicked() {
                        out.push(Action::Ui(UiAction::FoldFigureNote(open)));
                    }
                    if ui.small_button("Close").on_hover_text("Esc").clicked() {
                        out.push(Action::Ui(UiAction::ShowFigureNote(false)));
                    }
                });
                if open {
                    // On a small screen the note scrolls rather than cover the scene.
                    egui::ScrollArea::vertical().max_height(rect.height() * 0.4).show(ui, |ui| ui.label(text));
                }
            });
        });
    out
}

/// A window that fits the screen, however small: never wider or taller than
/// the viewport (less a margin) and kept inside it. Text windows also scroll
/// ([`fitted_text`]); the tool windows hold fixed-size pictures and forms.
pub fn fitted<'a>(w: egui::Window<'a>, ctx: &egui::Context) -> egui::Window<'a> {
    let screen = ctx.content_rect().shrink(8.0);
    w.constrain(true).max_width(screen.width()).max_height(screen.height())
}

/// A tool window (the parameter map, the orbit diagram, the Poincaré section):
/// placed over the scene in its slot, fitted to the screen, closed by its ×.
pub struct ToolWindow {
    pub title: &'static str,
    /// Which of the places [`over_scene`] offers.
    pub slot: usize,
    pub width: f32,
    pub resizable: bool,
}

impl ToolWindow {
    /// The window while `shown`: what its contents ask for, and `close` when
    /// its × is pressed.
    pub fn show(
        &self,
        app: &SleighApp,
        ctx: &egui::Context,
        shown: bool,
        close: UiAction,
        contents: impl FnOnce(&mut egui::Ui, &mut Vec<Action>),
    ) -> Vec<Action> {
        let mut out = Vec::new();
        if !shown {
            return out;
        }
        let mut open = true;
        fitted(egui::Window::new(self.title).id(id(self.title)), ctx)
            .open(&mut open)
            .default_pos(over_scene(app, self.slot))
            .default_width(self.width)
            .resizable(self.resizable)
            .show(ctx, |ui| contents(ui, &mut out));
        if !open {
            out.push(close.into());
        }
        out
    }
}

/// [`fitted`], scrolling what does not fit (help, About the model, lessons, notices).
pub fn fitted_text<'a>(w: egui::Window<'a>, ctx: &egui::Context) -> egui::Window<'a> {
    fitted(w, ctx).vscroll(true)
}

/// A window's (or the figure note's) id from its title: set explicitly, so Esc
/// can find which is on top.
pub fn id(title: &str) -> egui::Id {
    egui::Id::unique(("window", title))
}

/// The figure note's title for [`id`] (it is an `Area`, not a window).
pub const FIGURE_NOTE: &str = "figure note";

/// What Esc closes: the window on top.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topmost {
    Notice,
    Help,
    Info,
    Map,
    Orbit,
    Section,
    Lessons,
    FigureNote,
}

/// The windows open now, by title, with what Esc does to each.
pub fn open(app: &SleighApp) -> Vec<(&'static str, Topmost)> {
    let note = app.view.show_figure_note
        && app.lab.preset().and_then(crate::sim::scenario::explanations::for_preset).is_some();
    let all = [
        (app.ui.notice.is_some(), "Notice", Topmost::Notice),
        (app.ui.show_help, "Help", Topmost::Help),
        (app.ui.show_info, "About the model", Topmost::Info),
        (app.ui.show_map, "Parameter map", Topmost::Map),
        (app.ui.show_orbit, "Orbit diagram", Topmost::Orbit),
        (app.ui.show_section, "Poincaré section", Topmost::Section),
        (app.ui.show_lessons, "Lessons", Topmost::Lessons),
        (note, FIGURE_NOTE, Topmost::FigureNote),
    ];
    all.into_iter().filter(|(on, ..)| *on).map(|(_, name, w)| (name, w)).collect()
}

/// The open window drawn on top of the others (egui's layer order), if any.
pub fn topmost(app: &SleighApp, ctx: &egui::Context) -> Option<Topmost> {
    let order: Vec<egui::Id> = ctx.memory(|m| m.layer_ids().map(|l| l.id).collect());
    let rank = |name: &str| order.iter().position(|l| *l == id(name));
    open(app).into_iter().max_by_key(|(name, _)| rank(name)).map(|(_, w)| w)
}

/// The help window; returns whether it is still open.
fn help(ctx: &egui::Context) -> bool {
    let mut open = true;
    fitted_text(egui::Window::new("Help").id(id("Help")), ctx).open(&mut open).collapsible(false).show(ctx, |ui| {
        egui::Grid::new("keys").show(ui, |ui| {
            for (k, what) in crate::app::shortcuts::KEYS {
                ui.monospace(*k);
                ui.label(*what);
                ui.end_row();
            }
        });
        ui.separator();
        ui.label("Drag empty space to pan, the wheel or a pinch to zoom, the red mass to move it along the blade.");
        ui.label("Drop a scenario JSON file on the window to open it; Copy link shares what is on screen.");
        ui.label(
            "Click-to-go predicts, every quarter second, where each of a few target moves would take the \
             sleigh over the next 40 s and starts the one that gets to the goal soonest; its predicted path \
             is drawn faintly.",
        );
    });
    open
}

/// Where the `k`-th tool window (map, orbit diagram, section) first opens: over
/// the scene's upper left, a little apart from the others, not over the panel.
pub fn over_scene(app: &SleighApp, k: usize) -> egui::Pos2 {
    app.ui.scene_rect.left_top() + egui::vec2(16.0, 16.0) + k as f32 * egui::vec2(28.0, 36.0)
}
