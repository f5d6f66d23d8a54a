//! Guided lessons (`assets/lessons.json`): each a sequence of steps, a step a
//! scenario (a page link), a short text, the control to try (highlighted) and a
//! question. The window reads the app and returns actions (Back, Next, another
//! lesson); `lesson=N&step=K` links open a step.

use std::sync::OnceLock;

use eframe::egui;
use serde::Deserialize;

use crate::app::actions::{Action, UiAction};
use crate::app::{SleighApp, platform::test_hook, windows};
use crate::sim::scenario::target::Target;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    pub title: String,
    /// The scenario, as a page link's query (`preset=fig-3.4.1&m=0`).
    pub link: String,
    pub text: String,
    /// The control to try: a number's slider by its label in the tables
    /// (`eps`, `r0`), the mass's `r`, `speed`, `play`, or `scene` (tap it to steer).
    #[serde(rename = "try")]
    pub try_control: Control,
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
pub struct LessonStep {
    pub lesson: usize,
    pub step: usize,
}

/// What a step may ask to try. A name in the lessons' file outside these is a
/// parse error, which the shipped file's test catches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(try_from = "String")]
pub enum Control {
    /// A number's slider in the panel (a parameter, an initial condition, wn).
    Number(Target),
    /// The mass's r slider (its target when driven).
    MassR,
    Speed,
    Play,
    /// The scene itself (tap or click it to steer).
    Scene,
}

impl TryFrom<String> for Control {
    type Error = String;

    fn try_from(name: String) -> Result<Self, String> {
        Ok(match name.as_str() {
            MASS_R => Control::MassR,
            SPEED => Control::Speed,
            PLAY => Control::Play,
            "scene" => Control::Scene,
            label => Control::Number(
                Target::all()
                    .find(|t| t.slider().is_some() && t.label() == label)
                    .ok_or_else(|| format!("no control is called {label:?}"))?,
            ),
        })
    }
}

/// The names the panel's own controls go by, in lessons and the test hook.
pub const MASS_R: &str = "r";
pub const SPEED: &str = "speed";
pub const PLAY: &str = "play";

thread_local! {
    /// Where the controls a lesson may name were drawn this frame.
    static DRAWN: std::cell::RefCell<Vec<(Control, egui::Rect)>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Remembers where `control` is this frame, for the highlight.
pub fn drawn(control: Control, rect: egui::Rect) {
    DRAWN.with(|d| d.borrow_mut().push((control, rect)));
}

/// A new frame: the panel draws its controls again.
pub fn begin_frame() {
    DRAWN.with(|d| d.borrow_mut().clear());
}

fn drawn_at(control: Control) -> Option<egui::Rect> {
    DRAWN.with(|d| d.borrow().iter().find(|(c, _)| *c == control).map(|(_, r)| *r))
}

/// The lessons the app ships (parsed once; a test checks the file parses and
/// every step's link opens).
pub fn all() -> &'static [Lesson] {
    static LESSONS: OnceLock<Vec<Lesson>> = OnceLock::new();
    LESSONS.get_or_init(|| parse(include_str!("../../../assets/lessons.json")).unwrap_or_default())
}

fn parse(json: &str) -> Result<Vec<Lesson>, String> {
    serde_json::from_str::<LessonsFile>(json).map(|f| f.lessons).map_err(|e| e.to_string())
}

/// The step at `at`, or the field's message (`lesson: 1 to 4`) when there is none.
pub fn step(at: LessonStep) -> Result<&'static Step, String> {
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
                        out.push(Action::Ui(UiAction::OpenLesson(LessonStep { lesson: i, step: 0 })));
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
            ui.label(egui::RichText::new(format!("Try: {}", control_words(step.try_control))).color(HIGHLIGHT));
            ui.label(egui::RichText::new(&step.question).italics());
            ui.horizontal(|ui| {
                let back = ui.add_enabled(at.step > 0, egui::Button::new("Back")).on_hover_text("[");
                test_hook::track("lesson back", back.rect);
                if back.clicked() {
                    out.push(Action::Ui(UiAction::OpenLesson(LessonStep { step: at.step - 1, ..at })));
                }
                let next = ui.add_enabled(at.step + 1 < n, egui::Button::new("Next")).on_hover_text("]");
                test_hook::track("lesson next", next.rect);
                if next.clicked() {
                    out.push(Action::Ui(UiAction::OpenLesson(LessonStep { step: at.step + 1, ..at })));
                }
            });
        });
    if !open {
        out.push(Action::Ui(UiAction::ToggleLessons));
    }
    out
}

/// The step before or after the current one (the \[ and \] keys), if any.
pub fn neighbour(at: Option<LessonStep>, forward: bool) -> Option<LessonStep> {
    let at = at?;
    let n = all().get(at.lesson)?.steps.len();
    let step = if forward { at.step + 1 } else { at.step.checked_sub(1)? };
    (step < n).then_some(LessonStep { step, ..at })
}

/// How the step names its control, in the words the panel uses.
fn control_words(control: Control) -> String {
    match control {
        Control::Scene => "tap or click the scene to steer there".into(),
        Control::Play => "the Play / Pause button".into(),
        Control::MassR => "the mass's r slider (dragging it holds the mass)".into(),
        Control::Speed => "the speed slider".into(),
        Control::Number(t) => format!("the {} slider", t.label()),
    }
}

/// The lesson's highlight colour (the frame around the control to try).
pub const HIGHLIGHT: egui::Color32 = egui::Color32::from_rgb(255, 190, 40);

/// A frame around the control the step asks to try, over everything.
pub fn highlight(app: &SleighApp, ctx: &egui::Context) {
    let Some(at) = app.ui.lesson.filter(|_| app.ui.show_lessons) else { return };
    let Ok(step) = step(at) else { return };
    let rect = match step.try_control {
        Control::Scene => Some(app.ui.scene_rect.shrink(4.0)),
        control => drawn_at(control).map(|r| r.expand(3.0)),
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

    /// The shipped file parses (so every step names a control the panel has),
    /// has 3 to 5 lessons of steps, and every step's link opens without a problem.
    #[test]
    fn the_shipped_lessons_parse_and_every_step_opens() {
        let lessons = parse(include_str!("../../../assets/lessons.json")).expect("assets/lessons.json parses");
        assert!((3..=5).contains(&lessons.len()), "{} lessons", lessons.len());
        for (i, l) in lessons.iter().enumerate() {
            assert!(!l.steps.is_empty(), "lesson {}", i + 1);
            for (k, s) in l.steps.iter().enumerate() {
                let at = format!("lesson {} step {}", i + 1, k + 1);
                Link::from_query(&s.link).unwrap_or_else(|e| panic!("{at}: {e}"));
                assert!(s.link.starts_with("preset="), "{at}: a step starts from a preset");
                assert!(!s.text.is_empty() && !s.question.is_empty(), "{at}");
            }
        }
    }

    #[test]
    fn steps_out_of_range_are_named() {
        assert!(step(LessonStep { lesson: 99, step: 0 }).unwrap_err().starts_with("lesson: 1 to"));
        assert!(step(LessonStep { lesson: 0, step: 99 }).unwrap_err().starts_with("step: 1 to"));
        assert_eq!(neighbour(Some(LessonStep { lesson: 0, step: 0 }), false), None);
        assert_eq!(neighbour(Some(LessonStep { lesson: 0, step: 0 }), true), Some(LessonStep { lesson: 0, step: 1 }));
        assert!(parse("{\"lessons\": [{\"title\": \"x\"}]}").is_err(), "a lesson without steps is refused");
        let step = |control: &str| {
            format!(
                r#"{{"lessons": [{{"title": "x", "steps": [{{"title": "s", "link": "preset=fig-3.4.1", "text": "t", "try": "{control}", "question": "q"}}]}}]}}"#
            )
        };
        assert!(parse(&step("r0")).is_ok() && parse(&step("scene")).is_ok());
        assert!(
            parse(&step("PARAMS[0]")).unwrap_err().contains("no control is called"),
            "a name outside the table is refused"
        );
    }
}
