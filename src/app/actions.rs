//! The one path by which anything changes: controls, shortcuts, the scene's
//! pointer and wheel, links and files each emit an [`Action`]; [`SleighApp::apply`]
//! carries it out on the lab and the view, and is the only place that sets the
//! notice. For any button, its action's arm here says what it does.

use eframe::egui;
use glam::DVec2;

use super::SleighApp;
use super::files;
use super::share::{self, Opened};
use crate::sim::link::Link;
use crate::sim::scenario::Driven;
use crate::sim::scenario::whatif::Change;
use crate::sim::{Initial, Mode, Params, scenario::presets, steer};

#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    TogglePlay,
    /// One sample of simulated time, also while paused.
    Step,
    Reset,
    SetSpeed(f64),
    /// Speed times this factor (the + and − keys).
    SpeedBy(f64),
    /// The integrator's relative tolerance.
    SetTolerance(f64),
    LoadPreset(String),
    /// A page link's query.
    OpenLink(String),
    OpenFile(Opened),
    /// The running sleigh's parameters, changed live.
    SetParams(Params),
    /// Another body (a, b and the rest kept); velocities kept.
    SetBody(crate::sim::model::shape::Body),
    /// The polygon's vertices edited: the rest of the outline stays where it is
    /// in the scene (a, b follow the centroid).
    SetOutline(Vec<[f64; 2]>),
    /// Outline editing in the scene on or off.
    EditOutline(bool),
    /// New initial conditions (the sleigh resets).
    SetInitial(Initial),
    /// Free spring, or the actuator (the sleigh resets).
    SetMode(Mode),
    /// The actuator's rate, the current target kept.
    SetWn(f64),
    /// `past` seconds before 0 and `t_end`: the past trail's and the CSV's span.
    SetSpan {
        past: f64,
        t_end: f64,
    },
    /// The mass to r (its target when driven), held while `hold` in free mode.
    MoveMass {
        r: f64,
        hold: bool,
    },
    ReleaseMass,
    SteerTo(DVec2),
    /// A waypoint after the route's last (shift-click, route mode).
    AddWaypoint(DVec2),
    /// Taps on the scene add waypoints (on), or steer to one goal (off).
    SetRouteMode(bool),
    CancelSteering,
    SetSteerConfig(steer::Config),
    StartChallenge,
    /// Race mode: gates by hand, then the controller over the same course.
    StartRace,
    StopRace,
    /// The "what if" change shown in the panel.
    ChooseTwin(Change),
    StartTwin(Change),
    StopTwin,
    /// Pan by a drag of this many points.
    Pan(DVec2),
    ZoomBy(f64),
    SetFollow(bool),
    FitTrail,
    ClearTrail,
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
    SetMapForm(crate::sim::explore::map::MapSpec),
    /// Compute a parameter map over the current scenario.
    OpenMap(crate::sim::explore::map::MapSpec),
    CloseMap,
    /// Load the sleigh of the map's cell (i across, j up).
    LoadMapCell {
        i: usize,
        j: usize,
    },
    ExportMapCsv,
    ExportMapPng,
    /// Recompute the map over a dragged box (the map before it is kept for Zoom out).
    ZoomMap(crate::sim::explore::map::MapSpec),
    /// Back to the map before the last box.
    MapBack,
    ShowOrbit(bool),
    SetOrbitForm(crate::sim::explore::orbit::OrbitSpec),
    OpenOrbit(crate::sim::explore::orbit::OrbitSpec),
    CloseOrbit,
    /// Load the sleigh of the orbit diagram's column.
    LoadOrbitColumn(usize),
    ShowSection(bool),
    SetSectionForm(crate::lab::live_section::SectionSpec),
    /// Record the running sleigh's crossings of this section from now on.
    RecordSection(crate::lab::live_section::SectionSpec),
    StopSection,
    ClearSection,
    ExportSectionCsv,
    /// Start a sleigh on the section at this point of its plane, at the same energy.
    SeedSection {
        x: f64,
        y: f64,
    },
    SetEnsembleForm(crate::sim::explore::ensemble::EnsembleSpec),
    /// N sleighs from a cloud around the scenario (the lab resets to t = 0).
    StartEnsemble(crate::sim::explore::ensemble::EnsembleSpec),
    StopEnsemble,
    /// The phone drawer shows this tab (None: collapsed).
    OpenDrawer(Option<super::layout::Tab>),
    /// The tablet's side panel folded away (true) or back.
    FoldPanel(bool),
    ToggleLessons,
    /// A lesson's step: its scenario opens and its control is highlighted.
    OpenLesson(super::lessons::LessonStep),
}

impl SleighApp {
    /// Carries out one action. Bad values are refused with the field's message in
    /// the notice; the lab stays on its last valid state.
    pub fn apply(&mut self, action: Action, ctx: &egui::Context) {
        // Esc closes what is on top, found before the lab is borrowed.
        let top = if matches!(action, Action::Escape) { super::windows::topmost(self, ctx) } else { None };
        let lab = &mut self.lab;
        let problem: Result<(), String> = match action {
            Action::TogglePlay => {
                lab.playing = !lab.playing;
                Ok(())
            }
            Action::Step => lab.single_step().failure.map_or(Ok(()), Err),
            Action::Reset => {
                lab.reset();
                Ok(())
            }
            Action::SetSpeed(s) => {
                lab.set_speed(s);
                Ok(())
            }
            Action::SpeedBy(f) => {
                lab.set_speed(lab.speed() * f);
                Ok(())
            }
            Action::SetTolerance(rtol) => {
                lab.set_tolerance(rtol);
                Ok(())
            }
            Action::LoadPreset(name) => {
                lab.load_preset(&name);
                self.view.show_figure_note = true;
                Ok(())
            }
            Action::OpenLink(query) => {
                self.open_link(&query, ctx);
                Ok(())
            }
            Action::OpenFile(file) => files::open(lab, file).map(|msg| self.ui.file_status = Some(msg)),
            Action::SetParams(p) => lab.set_params(p).map_err(|e| e.to_string()),
            Action::SetBody(b) => lab.set_body(&b, false).map_err(|e| format!("params.{e}")),
            Action::SetOutline(v) => {
                lab.set_body(&crate::sim::model::shape::Body::Polygon(v), true).map_err(|e| format!("params.{e}"))
            }
            Action::EditOutline(on) => {
                self.ui.edit_outline = on;
                Ok(())
            }
            Action::SetInitial(i) => lab.set_initial(i).map_err(|e| e.to_string()),
            Action::SetMode(m) => lab.set_mode(m).map_err(|e| e.to_string()),
            Action::SetWn(wn) => match lab.driven().cloned() {
                Some(d) => {
                    let target = lab.sim().r_target();
                    let r = lab.set_mode(Mode::Driven(Driven { wn, ..d })).map_err(|e| e.to_string());
                    if let (Ok(()), Some(t)) = (&r, target) {
                        lab.move_mass(t, false);
                    }
                    r
                }
                None => Err("wn: only in driven mode".to_string()),
            },
            Action::SetSpan { past, t_end } => lab.set_span(past, t_end).map_err(|e| e.to_string()),
            Action::MoveMass { r, hold } => {
                lab.move_mass(r, hold);
                Ok(())
            }
            Action::ReleaseMass => {
                lab.release_mass();
                Ok(())
            }
            Action::SteerTo(goal) if self.ui.route_mode => lab.add_waypoint(goal).map_err(|e| e.to_string()),
            Action::SteerTo(goal) => lab.steer_to(goal).map_err(|e| e.to_string()),
            Action::AddWaypoint(goal) => lab.add_waypoint(goal).map_err(|e| e.to_string()),
            Action::SetRouteMode(on) => {
                self.ui.route_mode = on;
                Ok(())
            }
            Action::CancelSteering => {
                lab.cancel_steering();
                Ok(())
            }
            Action::SetSteerConfig(c) => lab.set_steer_config(c).map_err(|e| e.to_string()),
            Action::StartChallenge => {
                lab.start_challenge();
                Ok(())
            }
            Action::StartRace => lab.start_race().map_err(|e| e.to_string()),
            Action::StopRace => {
                lab.stop_race();
                Ok(())
            }
            Action::ChooseTwin(c) => {
                self.view.twin_change = c;
                Ok(())
            }
            Action::StartTwin(c) => lab.start_twin(c).map_err(|e| format!("what if ({}): {e}", c.describe())),
            Action::StopTwin => {
                lab.stop_twin();
                Ok(())
            }
            Action::Pan(d) => {
                self.view.camera.pan(d);
                Ok(())
            }
            Action::ZoomBy(f) => {
                self.view.camera.zoom_by(f);
                Ok(())
            }
            Action::SetFollow(on) => {
                self.view.camera.follow = on;
                Ok(())
            }
            Action::FitTrail => {
                let bounds = lab.main().trail().bounds();
                let size = self.ui.scene_rect.size();
                if let Some(b) = bounds {
                    self.view.camera.fit(b, DVec2::new(size.x as f64, size.y as f64), 1.0);
                }
                Ok(())
            }
            Action::ClearTrail => {
                lab.clear_trail();
                Ok(())
            }
            Action::SetTrailFade(s) => {
                let (lo, hi) = super::prefs::TRAIL_FADE_RANGE;
                if s.is_finite() {
                    self.view.trail_fade = s.clamp(lo, hi);
                }
                Ok(())
            }
            Action::ShowPlots(on) => {
                if self.ui.layout == super::layout::Layout::Narrow {
                    self.ui.narrow_plots = on;
                } else {
                    self.view.show_plots = on;
                }
                Ok(())
            }
            Action::ToggleHelp => {
                self.ui.show_help = !self.ui.show_help;
                Ok(())
            }
            Action::ToggleInfo => {
                self.ui.show_info = !self.ui.show_info;
                Ok(())
            }
            Action::ShowFigureNote(on) => {
                self.view.show_figure_note = on;
                Ok(())
            }
            Action::TogglePresent => {
                self.ui.show.present = !self.ui.show.present;
                super::presenter::apply_style(ctx, self.ui.show.present);
                self.ui.figure_note_open &= !self.ui.show.present;
                Ok(())
            }
            Action::Fullscreen => share::fullscreen(ctx),
            Action::FoldFigureNote(fold) => {
                self.ui.figure_note_open = !fold;
                Ok(())
            }
            Action::Escape => {
                use super::windows::Topmost;
                match top {
                    Some(Topmost::Notice) => self.ui.notice = None,
                    Some(Topmost::Help) => self.ui.show_help = false,
                    Some(Topmost::Info) => self.ui.show_info = false,
                    Some(Topmost::Map) => self.ui.show_map = false,
                    Some(Topmost::Orbit) => self.ui.show_orbit = false,
                    Some(Topmost::Section) => self.ui.show_section = false,
                    Some(Topmost::Lessons) => self.ui.show_lessons = false,
                    Some(Topmost::FigureNote) => self.view.show_figure_note = false,
                    None => lab.cancel_steering(),
                }
                Ok(())
            }
            Action::DismissNotice => {
                self.ui.notice = None;
                Ok(())
            }
            Action::CopyLink => {
                self.ui.link = share::page_link(&self.current_link().to_query());
                ctx.copy_text(self.ui.link.clone());
                self.ui.file_status = Some("link copied".to_string());
                Ok(())
            }
            Action::ExportJson => files::save_json(lab).map(|msg| self.ui.file_status = Some(msg)),
            Action::ExportCsv => files::save_csv(lab).map(|msg| self.ui.file_status = Some(msg)),
            Action::ExportPng => {
                self.gpu.request_png(ctx);
                Ok(())
            }
            Action::Open => {
                if share::HAS_PICKER {
                    share::pick(ctx);
                    Ok(())
                } else {
                    files::open_path(&self.ui.open_path)
                        .and_then(|file| files::open(lab, file))
                        .map(|msg| self.ui.file_status = Some(msg))
                }
            }
            Action::SetOpenPath(p) => {
                self.ui.open_path = p;
                Ok(())
            }
            Action::Saved(r) => r.map(|msg| self.ui.file_status = Some(msg)),
            Action::Notify(msg) => Err(msg),
            Action::ShowMap(on) => {
                self.ui.show_map = on;
                Ok(())
            }
            Action::SetMapForm(f) => {
                self.ui.map_form = f;
                Ok(())
            }
            Action::OpenMap(spec) => lab.open_map(spec).map_err(|e| e.to_string()),
            Action::CloseMap => {
                lab.close_map();
                Ok(())
            }
            Action::LoadMapCell { i, j } => lab.load_map_cell(i, j).map_err(|e| e.to_string()),
            Action::ExportMapCsv => files::save_map_csv(lab).map(|msg| self.ui.file_status = Some(msg)),
            Action::ExportMapPng => files::save_map_png(lab).map(|msg| self.ui.file_status = Some(msg)),
            Action::ZoomMap(spec) => {
                let before = lab.map().map(|m| m.spec);
                lab.open_map(spec).map_err(|e| e.to_string()).map(|()| {
                    self.ui.map_history.extend(before);
                    self.ui.map_form = spec;
                })
            }
            Action::MapBack => match self.ui.map_history.pop() {
                Some(spec) => {
                    self.ui.map_form = spec;
                    lab.open_map(spec).map_err(|e| e.to_string())
                }
                None => Ok(()),
            },
            Action::ShowOrbit(on) => {
                self.ui.show_orbit = on;
                Ok(())
            }
            Action::SetOrbitForm(f) => {
                self.ui.orbit_form = f;
                Ok(())
            }
            Action::OpenOrbit(spec) => lab.open_orbit(spec).map_err(|e| e.to_string()),
            Action::CloseOrbit => {
                lab.close_orbit();
                Ok(())
            }
            Action::LoadOrbitColumn(c) => lab.load_orbit_column(c).map_err(|e| e.to_string()),
            Action::ShowSection(on) => {
                self.ui.show_section = on;
                Ok(())
            }
            Action::SetSectionForm(f) => {
                self.ui.section_form = f;
                Ok(())
            }
            Action::RecordSection(spec) => {
                lab.record_section(spec);
                Ok(())
            }
            Action::StopSection => {
                lab.stop_section();
                Ok(())
            }
            Action::ClearSection => {
                lab.clear_section();
                Ok(())
            }
            Action::ExportSectionCsv => files::save_section_csv(lab).map(|msg| self.ui.file_status = Some(msg)),
            Action::SeedSection { x, y } => lab.seed_section(x, y).map_err(|e| format!("section: {e}")),
            Action::SetEnsembleForm(f) => {
                self.ui.ensemble_form = f;
                Ok(())
            }
            Action::StartEnsemble(spec) => lab.start_ensemble(spec).map_err(|e| e.to_string()),
            Action::StopEnsemble => {
                lab.stop_ensemble();
                Ok(())
            }
            Action::OpenDrawer(tab) => {
                self.ui.drawer = tab;
                Ok(())
            }
            Action::FoldPanel(folded) => {
                self.ui.panel_folded = folded;
                Ok(())
            }
            Action::ToggleLessons => {
                self.ui.show_lessons = !self.ui.show_lessons;
                Ok(())
            }
            Action::OpenLesson(at) => self.open_lesson(at, ctx),
        };
        if let Err(msg) = problem {
            self.ui.notice = Some(msg);
        }
    }

    /// The link to what is on screen now: the scenario, its twin, the speed and the view.
    pub fn current_link(&self) -> Link {
        let c = &self.view.camera;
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
            view: crate::sim::link::View { speed: self.lab.speed(), center: c.center, zoom: c.zoom, follow: c.follow },
            show: crate::sim::link::Show {
                lesson: self.ui.lesson.filter(|_| self.ui.show_lessons).map(|a| [a.lesson + 1, a.step + 1]),
                ..self.ui.show
            },
        }
    }

    /// A lesson's step: its scenario (the page's presenter or embed mode kept),
    /// the lessons window on it, the drawer on the tab holding its control.
    fn open_lesson(&mut self, at: super::lessons::LessonStep, ctx: &egui::Context) -> Result<(), String> {
        let step = super::lessons::step(at)?;
        let show = self.ui.show;
        self.open_link(&step.link, ctx);
        if self.ui.show != show {
            self.ui.show = show;
            super::presenter::apply_style(ctx, show.present);
        }
        self.ui.lesson = Some(at);
        self.ui.show_lessons = true;
        // The step's text takes the figure note's place.
        self.view.show_figure_note = false;
        if self.ui.layout == super::layout::Layout::Narrow {
            self.ui.drawer = super::layout::Tab::holding(step.try_control);
        }
        Ok(())
    }

    /// Opens a link's query string. A malformed or out-of-range link opens the
    /// default scenario and says which key was wrong and what it allows.
    fn open_link(&mut self, query: &str, ctx: &egui::Context) {
        let (link, problem) = Link::open(query);
        self.lab.load_scenario(link.scenario, link.preset, link.twin);
        self.lab.set_speed(link.view.speed);
        self.view.camera =
            super::scene::Camera { center: link.view.center, zoom: link.view.zoom, follow: link.view.follow };
        if let Some(spec) = link.ensemble {
            self.ui.ensemble_form = spec;
            // Valid by the link's checks; a scenario no member can start from is said so.
            if let Err(e) = self.lab.start_ensemble(spec) {
                self.ui.notice = Some(format!("ensemble: {e}"));
            }
        }
        self.ui.show = link.show;
        // An embedded or presented scene's figure note starts folded: the class
        // watches the scene, and the note opens with one click.
        self.ui.figure_note_open = !(link.show.embed || link.show.present);
        super::presenter::apply_style(ctx, link.show.present);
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
        if let Some([lesson, step]) = link.show.lesson
            && problem.is_none()
        {
            let at = super::lessons::LessonStep { lesson: lesson - 1, step: step - 1 };
            if let Err(e) = self.open_lesson(at, ctx) {
                self.ui.notice = Some(format!("This link's lesson could not be opened — {e}."));
            }
            return;
        }
        if let Some(e) = problem {
            self.ui.notice = Some(format!(
                "This link could not be opened — {e}. The default scenario ({}) is shown instead.",
                presets::DEFAULT_PRESET
            ));
        }
    }
}
