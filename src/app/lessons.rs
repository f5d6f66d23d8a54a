//! Guided lessons (`assets/lessons.json`): each a sequence of steps, a step a
//! scenario (a page link), a short text, the control to try (highlighted) and a
//! question. The window reads the app and returns actions (Back, Next, another
//! lesson); `lesson=N&step=K` links open a step.

use std::sync::OnceLock;

use eframe::egui;
use serde::Deserialize;

use super::actions::Action;
use super::{SleighApp, hook, windows};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    pub title: String,
    /// The scenario, as a page link's query (`preset=fig-3.4.1&m=0`).
    pub link: String,
    pub text: String,
    /// The control to try, by the name the panel tracks it under (`eps`, `r`,
    /// `speed`, `play`) or `scene` (tap it to steer).
    #[serde(rename = "try")]
    pub try_control: String,
    pub question: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    pub title: String,
    pub steps: Vec<Step>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LessonsFile {
    lessons: Vec<Lesson>,
}

/// Where a lesson is: lesson and step, from 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct At {
    pub lesson: usize,
    pub step: usize,
}

/// What a step may ask to try: the panel's tracked controls, or the scene.
pub const CONTROLS: &[&str] = &[
    "A", "B", "a", "b", "alpha", "M", "m", "k", "eps", "p1", "p2", "r0", "r_dot0", "wn", "speed", "r", "play", "scene",
];

/// The lessons the app ships (parsed once; a test checks the file parses and
/// every step's link opens).
pub fn all() -> &'static [Lesson] {
    static LESSONS: OnceLock<Vec<Lesson>> = OnceLock::new();
    LESSONS.get_or_init(|| parse(include_str!("../../assets/lessons.json")).unwrap_or_default())
}

fn parse(json: &str) -> Result<Vec<Lesson>, String> {
    serde_json::from_str::<LessonsFile>(json).map(|f| f.lessons).map_err(|e| e.to_string())
}

/// The step at `at`, or the field's message (`lesson: 1 to 4`) when there is none.
pub fn step(at: At) -> Result<&'static Step, String> {
    let lessons = all();
    let lesson =
        lessons.get(at.lesson).ok_or_else(|| format!("lesson: 1 to {}, got {}", lessons.len(), at.lesson + 1))?;
    lesson
        .steps
        .get(at.step)
        .ok_or_else(|| format!("step: 1 to {} in this lesson, got {}", lesson.steps.len(), at.step + 1))
}

/// The lesson window: the lesson's title, the step's text, the control to try,
/// the question, and Back / Next; a menu for another lesson.
pub fn show(app: &SleighApp, ctx: &egui::Context) -> Vec<Action> {
    let mut out = Vec::new();
    if !app.ui.show_lessons {
        return out;
    }
    let mut open = true;
    windows::fitted_text(egui::Window::new("Lessons").id(windows::id("Lessons")), ctx)
        .open(&mut open)
        .resizable(false)
        .default_width(360.0)
        .default_pos(windows::over_scene(app, 0))
        .show(ctx, |ui| {
            let at = app.ui.lesson;
            ui.horizontal_wrapped(|ui| {
                for (i, lesson) in all().iter().enumerate() {
                    let chosen = at.is_some_and(|a| a.lesson == i);
                    if ui.selectable_label(chosen, format!("{}. {}", i + 1, lesson.title)).clicked() {
                        out.push(Action::OpenLesson(At { lesson: i, step: 0 }));
                    }
                }
            });
            let Some(at) = at else {
                ui.label("Choose a lesson: each step opens a scenario and asks a question.");
                return;
            };
            let Ok(step) = step(at) else { return };
            let n = all()[at.lesson].steps.len();
            ui.separator();
            ui.label(egui::RichText::new(format!("Step {} of {n}: {}", at.step + 1, step.title)).strong());
            ui.label(&step.text);
            ui.label(egui::RichText::new(format!("Try: {}", control_words(&step.try_control))).color(HIGHLIGHT));
            ui.label(egui::RichText::new(&step.question).italics());
            ui.horizontal(|ui| {
                let back = ui.add_enabled(at.step > 0, egui::Button::new("Back")).on_hover_text("[");
                hook::track("lesson back", back.rect);
                if back.clicked() {
                    out.push(Action::OpenLesson(At { step: at.step - 1, ..at }));
                }
                let next = ui.add_enabled(at.step + 1 < n, egui::Button::new("Next")).on_hover_text("]");
                hook::track("lesson next", next.rect);
                if next.clicked() {
                    out.push(Action::OpenLesson(At { step: at.step + 1, ..at }));
                }
            });
        });
    if !open {
        out.push(Action::ToggleLessons);
    }
    out
}

/// The step before or after the current one (the \[ and \] keys), if any.
pub fn neighbour(at: Option<At>, forward: bool) -> Option<At> {
    let at = at?;
    let n = all().get(at.lesson)?.steps.len();
    let step = if forward { at.step + 1 } else { at.step.checked_sub(1)? };
    (step < n).then_some(At { step, ..at })
}

/// How the step names its control, in the words the panel uses.
fn control_words(name: &str) -> String {
    match name {
        "scene" => "tap or click the scene to steer there".into(),
        "play" => "the Play / Pause button".into(),
        "r" => "the mass's r slider (dragging it holds the mass)".into(),
        other => format!("the {other} slider"),
    }
}

/// The lesson's highlight colour (the frame around the control to try).
pub const HIGHLIGHT: egui::Color32 = egui::Color32::from_rgb(255, 190, 40);

/// A frame around the control the step asks to try, over everything.
pub fn highlight(app: &SleighApp, ctx: &egui::Context) {
    let Some(at) = app.ui.lesson.filter(|_| app.ui.show_lessons) else { return };
    let Ok(step) = step(at) else { return };
    let rect = match step.try_control.as_str() {
        "scene" => Some(app.ui.scene_rect.shrink(4.0)),
        name => hook::rect(name).map(|r| r.expand(3.0)),
    };
    if let Some(rect) = rect {
        let layer = egui::LayerId::new(egui::Order::Foreground, egui::Id::unique("lesson highlight"));
        ctx.layer_painter(layer).rect_stroke(rect, 4.0, egui::Stroke::new(3.0, HIGHLIGHT), egui::StrokeKind::Outside);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::link::Link;

    /// The shipped file parses, has 3 to 5 lessons of steps, and every step's
    /// link opens without a problem and names a control the panel tracks.
    #[test]
    fn the_shipped_lessons_parse_and_every_step_opens() {
        let lessons = parse(include_str!("../../assets/lessons.json")).expect("assets/lessons.json parses");
        assert!((3..=5).contains(&lessons.len()), "{} lessons", lessons.len());
        for (i, l) in lessons.iter().enumerate() {
            assert!(!l.steps.is_empty(), "lesson {}", i + 1);
            for (k, s) in l.steps.iter().enumerate() {
                let at = format!("lesson {} step {}", i + 1, k + 1);
                Link::from_query(&s.link).unwrap_or_else(|e| panic!("{at}: {e}"));
                assert!(s.link.starts_with("preset="), "{at}: a step starts from a preset");
                assert!(CONTROLS.contains(&s.try_control.as_str()), "{at}: try {:?}", s.try_control);
                assert!(!s.text.is_empty() && !s.question.is_empty(), "{at}");
            }
        }
    }

    #[test]
    fn steps_out_of_range_are_named() {
        assert!(step(At { lesson: 99, step: 0 }).unwrap_err().starts_with("lesson: 1 to"));
        assert!(step(At { lesson: 0, step: 99 }).unwrap_err().starts_with("step: 1 to"));
        assert_eq!(neighbour(Some(At { lesson: 0, step: 0 }), false), None);
        assert_eq!(neighbour(Some(At { lesson: 0, step: 0 }), true), Some(At { lesson: 0, step: 1 }));
        assert!(parse("{\"lessons\": [{\"title\": \"x\"}]}").is_err(), "a lesson without steps is refused");
    }
}
