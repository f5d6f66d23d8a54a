//! The one path by which anything changes: controls, shortcuts, the scene's
//! pointer and wheel, links and files each emit an [`Action`], either a
//! [`LabCommand`] (carried out by `Lab::apply`, in `lab::command`) or a
//! [`UiAction`] (carried out here). [`SleighApp::apply`] is the only place that
//! sets the notice, from either's `Result`. For any button, its action's arm in
//! one of those two matches says what it does.

use eframe::egui;
use glam::DVec2;

use super::SleighApp;
use crate::app::panel::layout::{Layout, Tab};
use crate::app::platform::files;
use crate::app::platform::share::{self, OpenedFile};
use crate::app::windows::lessons::LessonStep;
use crate::lab::command::LabCommand;
use crate::lab::live_section::SectionSpec;
use crate::sim::explore::ensemble::EnsembleSpec;
use crate::sim::explore::map::MapSpec;
use crate::sim::explore::orbit::OrbitSpec;
use crate::sim::link::Link;
use crate::sim::scenario::presets;
use crate::sim::scenario::whatif::Change;

/// Anything a view, a key, a link or a file asks for: a command for the lab, or
/// a change to what the app shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Lab(LabCommand),
    Ui(UiAction),
}

impl From<LabCommand> for Action {
    fn from(c: LabCommand) -> Self {
        Action::Lab(c)
    }
}

impl From<UiAction> for Action {
    fn from(a: UiAction) -> Self {
        Action::Ui(a)
    }
}

/// What changes the app's view of the lab (windows, camera, forms, files), or
/// what mixes such a change with lab commands.
#[derive(Clone, Debug, PartialEq)]
pub enum UiAction {
    /// A preset picked: the lab loads it and its figure note shows.
    OpenPreset(String),
    /// A page link's query.
    OpenLink(String),
    OpenFile(OpenedFile),
    /// Outline editing in the scene on or off.
    EditOutline(bool),
    /// Taps on the scene add waypoints (on), or steer to one goal (off).
    SetRouteMode(bool),
    /// The "what if" change shown in the panel.
    ChooseTwin(Change),
    /// Pan by a drag of this many points.
    Pan(DVec2),
    ZoomBy(f64),
    SetFollow(bool),
    FitTrail,
    SetTrailFade(f64),
    ShowPlots(bool),
    ToggleHelp,
    ToggleInfo,
    ShowFigureNote(bool),
    /// Esc: closes the topmost window, else cancels steering.
    Escape,
    /// Fold the figure note to its title line (true) or open it (false).
    FoldFigureNote(bool),
    /// Presenter mode on or off (P, `present=1`).
    TogglePresent,
    /// The page (or window) fills the screen.
    Fullscreen,
    DismissNotice,
    CopyLink,
    ExportJson,
    ExportCsv,
    ExportPng,
    /// The web's file picker, or (natively) the path typed in the panel.
    Open,
    SetOpenPath(String),
    /// A save finished: what it did, or why it failed.
    Saved(Result<String, String>),
    /// Something the user must read (a failed integration, say).
    Notify(String),
    ShowMap(bool),
    /// The map window's choices, before Compute.
    SetMapForm(MapSpec),
    ExportMapCsv,
    ExportMapPng,
    /// Recompute the map over a dragged box (the map before it is kept for Zoom out).
    ZoomMap(MapSpec),
    /// Back to the map before the last box.
    MapBack,
    /// The map again over the form's numbers, as Compute does: the page's
    /// `map` control (`page_command("map", "compute")`, which the soak test
    /// sends every 30 s).
    ComputeMap,
    ShowOrbit(bool),
    SetOrbitForm(OrbitSpec),
    ShowSection(bool),
    SetSectionForm(SectionSpec),
    ExportSectionCsv,
    SetEnsembleForm(EnsembleSpec),
    /// The phone drawer shows this tab (None: collapsed).
    OpenDrawer(Option<Tab>),
    /// The tablet's side panel folded away (true) or back.
    FoldPanel(bool),
    ToggleLessons,
    /// A lesson's step: its scenario opens and its control is highlighted.
    OpenLesson(LessonStep),
}

impl SleighApp {
    /// Carries out one action. A refused one (a bad value, a failed file or
    /// integration) says why in the notice, the one place it is set; the lab
    /// stays on its last valid state.
    pub fn apply(&mut self, action: impl Into<Action>, ctx: &egui::Context) {
        let result = match action.into() {
            // In route mode a tap on the scene adds a waypoint instead.
            Action::Lab(LabCommand::SteerTo(goal)) if self.ui.route_mode => self.command(LabCommand::AddWaypoint(goal)),
            Action::Lab(cmd) => self.command(cmd),
            Action::Ui(a) => self.apply_ui(a, ctx),
        };
        if let Err(msg) = result {
            self.ui.notice = Some(msg);
        }
    }

    /// A lab command, its refusal in words for the notice.
    fn command(&mut self, cmd: LabCommand) -> Result<(), String> {
        self.lab.apply(cmd).map_err(|e| e.to_string())
    }

    /// A file operation's outcome: what it did goes to the file status.
    fn filed(&mut self, r: Result<String, String>) -> Result<(), String> {
        r.map(|msg| self.ui.file_status = Some(msg))
    }

    fn apply_ui(&mut self, action: UiAction, ctx: &egui::Context) -> Result<(), String> {
        use UiAction as U;
        match action {
            U::OpenPreset(name) => {
                self.view.show_figure_note = true;
                let done = self.command(LabCommand::LoadPreset(name));
                self.view.camera.show_body(super::scene::body_extent(&self.lab.scenario().params));
                return done;
            }
            U::OpenLink(query) => return self.open_link(&query, ctx),
            U::OpenFile(file) => return files::open(&mut self.lab, file).and_then(|m| self.filed(Ok(m))),
            U::EditOutline(on) => self.ui.edit_outline = on,
            U::SetRouteMode(on) => self.ui.route_mode = on,
            U::ChooseTwin(c) => self.view.twin_change = c,
            U::Pan(d) => self.view.camera.pan(d),
            U::ZoomBy(f) => self.view.camera.zoom_by(f),
            U::SetFollow(on) => self.view.camera.follow = on,
            U::FitTrail => {
                if let Some(b) = self.lab.main().trail().bounds() {
                    self.view.camera.fit(b, super::scene::to_dvec2(self.ui.scene_rect.size()), 1.0);
                }
            }
            U::SetTrailFade(s) => {
                if s.is_finite() {
                    self.view.trail_fade = super::prefs::TRAIL_FADE_RANGE.clamp(s);
                }
            }
            U::ShowPlots(on) => {
                if self.ui.layout == Layout::Narrow {
                    self.ui.narrow_plots = on;
                } else {
                    self.view.show_plots = on;
                }
            }
            U::ToggleHelp => self.ui.show_help = !self.ui.show_help,
            U::ToggleInfo => self.ui.show_info = !self.ui.show_info,
            U::ShowFigureNote(on) => self.view.show_figure_note = on,
            U::TogglePresent => {
                self.ui.page_mode.present = !self.ui.page_mode.present;
                crate::app::panel::presenter::apply_style(ctx, self.ui.page_mode.present);
                self.ui.figure_note_open &= !self.ui.page_mode.present;
            }
            U::Fullscreen => return share::fullscreen(ctx),
            U::FoldFigureNote(fold) => self.ui.figure_note_open = !fold,
            U::Escape => {
                use super::windows::Topmost;
                match super::windows::topmost(self, ctx) {
                    Some(Topmost::Notice) => self.ui.notice = None,
                    Some(Topmost::Help) => self.ui.show_help = false,
                    Some(Topmost::Info) => self.ui.show_info = false,
                    Some(Topmost::Map) => self.ui.show_map = false,
                    Some(Topmost::Orbit) => self.ui.show_orbit = false,
                    Some(Topmost::Section) => self.ui.show_section = false,
                    Some(Topmost::Lessons) => self.ui.show_lessons = false,
                    Some(Topmost::FigureNote) => self.view.show_figure_note = false,
                    None => return self.command(LabCommand::CancelSteering),
                }
            }
            U::DismissNotice => self.ui.notice = None,
            U::CopyLink => {
                self.ui.link = share::page_link(&self.current_link().to_query());
                ctx.copy_text(self.ui.link.clone());
                self.ui.file_status = Some("link copied".to_string());
            }
            U::ExportJson => return self.filed(files::save_json(&self.lab)),
            U::ExportCsv => return self.filed(files::save_csv(&self.lab)),
            U::ExportPng => self.gpu.request_png(ctx),
            U::Open if share::HAS_PICKER => share::pick(ctx),
            U::Open => {
                let opened = files::open_path(&self.ui.open_path).and_then(|file| files::open(&mut self.lab, file));
                return self.filed(opened);
            }
            U::SetOpenPath(p) => self.ui.open_path = p,
            U::Saved(r) => return self.filed(r),
            U::Notify(msg) => return Err(msg),
            U::ShowMap(on) => self.ui.show_map = on,
            U::SetMapForm(f) => self.ui.map_form = f,
            U::ExportMapCsv => return self.filed(files::save_map_csv(&self.lab)),
            U::ExportMapPng => return self.filed(files::save_map_png(&self.lab)),
            U::ZoomMap(spec) => {
                let before = self.lab.map().map(|m| m.spec);
                self.command(LabCommand::OpenMap(spec))?;
                self.ui.map_history.extend(before);
                self.ui.map_form = spec;
            }
            U::ComputeMap => {
                let spec = self.ui.map_form;
                self.ui.show_map = true;
                return self.command(LabCommand::OpenMap(spec));
            }
            U::MapBack => {
                if let Some(spec) = self.ui.map_history.pop() {
                    self.ui.map_form = spec;
                    return self.command(LabCommand::OpenMap(spec));
                }
            }
            U::ShowOrbit(on) => self.ui.show_orbit = on,
            U::SetOrbitForm(f) => self.ui.orbit_form = f,
            U::ShowSection(on) => self.ui.show_section = on,
            U::SetSectionForm(f) => self.ui.section_form = f,
            U::ExportSectionCsv => return self.filed(files::save_section_csv(&self.lab)),
            U::SetEnsembleForm(f) => self.ui.ensemble_form = f,
            U::OpenDrawer(tab) => self.ui.drawer = tab,
            U::FoldPanel(folded) => self.ui.panel_folded = folded,
            U::ToggleLessons => self.ui.show_lessons = !self.ui.show_lessons,
            U::OpenLesson(at) => return self.open_lesson(at, ctx),
        }
        Ok(())
    }

    /// The link to what is on screen now: the scenario, its twin, the speed and the view.
    pub fn current_link(&self) -> Link {
        let c = self.view.camera;
        Link {
            scenario: self.lab.scenario().clone(),
            preset: self.lab.preset().map(str::to_string),
            twin: self.lab.twin().map(|t| t.change),
            views: crate::sim::link::window_keys::Views {
                map: self.lab.map().map(|m| m.spec),
                orbit: self.lab.orbit().map(|o| o.spec),
                section: self.lab.section().map(|s| s.spec),
            },
            ensemble: self.lab.ensemble().map(|e| e.spec),
            view: c.view(self.lab.speed()),
            page_mode: crate::sim::link::PageMode {
                lesson: self.ui.lesson.filter(|_| self.ui.show_lessons).map(|a| [a.lesson + 1, a.step + 1]),
                ..self.ui.page_mode
            },
        }
    }

    /// A lesson's step: its scenario (the page's presenter or embed mode kept),
    /// the lessons window on it, the drawer on the tab holding its control.
    fn open_lesson(&mut self, at: LessonStep, ctx: &egui::Context) -> Result<(), String> {
        let step = crate::app::windows::lessons::step(at)?;
        let show = self.ui.page_mode;
        let opened = self.open_link(&step.link, ctx);
        if self.ui.page_mode != show {
            self.ui.page_mode = show;
            crate::app::panel::presenter::apply_style(ctx, show.present);
        }
        self.ui.lesson = Some(at);
        self.ui.show_lessons = true;
        // The step's text takes the figure note's place.
        self.view.show_figure_note = false;
        if self.ui.layout == Layout::Narrow {
            self.ui.drawer = Tab::holding(step.try_control);
        }
        opened
    }

    /// Opens a link's query string. A malformed or out-of-range link opens the
    /// default scenario and says which key was wrong and what it allows.
    fn open_link(&mut self, query: &str, ctx: &egui::Context) -> Result<(), String> {
        let (link, problem) = Link::open(query);
        let workers = match crate::sim::link::workers(query) {
            Ok(n) => n,
            Err(e) => {
                let n = super::pool::default_workers();
                self.ui.notice = Some(format!("{e}; using {n}"));
                Some(n)
            }
        };
        if workers.is_some() {
            self.ui.workers_pending = workers;
        }
        self.lab.load_scenario(link.scenario, link.preset, link.twin);
        self.lab.set_speed(link.view.speed);
        let extent = super::scene::body_extent(&self.lab.scenario().params);
        self.view.camera = super::scene::Camera::of_view(link.view, extent);
        let mut result = Ok(());
        if let Some(spec) = link.ensemble {
            self.ui.ensemble_form = spec;
            // Valid by the link's checks; a scenario no member can start from is said so.
            if let Err(e) = self.lab.start_ensemble(spec) {
                result = Err(format!("ensemble: {e}"));
            }
        }
        self.ui.page_mode = link.page_mode;
        // An embedded or presented scene's figure note starts folded: the class
        // watches the scene, and the note opens with one click.
        self.ui.figure_note_open = !(link.page_mode.embed || link.page_mode.present);
        crate::app::panel::presenter::apply_style(ctx, link.page_mode.present);
        let views = link.views;
        if let Some(spec) = views.map {
            self.ui.map_form = spec;
            self.ui.show_map = self.lab.open_map(spec).is_ok();
        }
        if let Some(spec) = views.orbit {
            self.ui.orbit_form = spec;
            self.ui.show_orbit = self.lab.open_orbit(spec).is_ok();
        }
        if let Some(spec) = views.section {
            self.ui.section_form = spec;
            self.lab.record_section(spec);
            self.ui.show_section = true;
        }
        if let Some([lesson, step]) = link.page_mode.lesson
            && problem.is_none()
        {
            let at = LessonStep { lesson: lesson - 1, step: step - 1 };
            return self
                .open_lesson(at, ctx)
                .map_err(|e| format!("This link's lesson could not be opened — {e}."))
                .and(result);
        }
        match problem {
            Some(e) => Err(format!(
                "This link could not be opened — {e}. The default scenario ({}) is shown instead.",
                presets::DEFAULT_PRESET
            )),
            None => result,
        }
    }
}
