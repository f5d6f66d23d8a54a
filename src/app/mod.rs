//! The interactive sleigh: an eframe app with the wgpu scene in the centre, grouped
//! controls on the left and live plots at the bottom.
//!
//! One way through: every view (panel, scene, plots, windows) reads the app and
//! returns [`Action`]s, and so do the shortcuts, dropped files and links;
//! [`SleighApp::apply`] (in `actions`) carries them out after layout. The lab
//! ([`Lab`]) is the simulation the app owns; the renderer only reads the frame it
//! is handed.

pub mod actions;
pub mod panel;
pub mod platform;
pub mod plots;
pub mod prefs;
pub mod scene;
mod shortcuts;
pub mod windows;

use std::sync::{Arc, Mutex};

use eframe::egui;
use web_time::Duration;

pub use actions::{Action, UiAction};
pub use prefs::{Prefs, ViewPrefs};

use crate::lab::{self, Lab, live_section, trail};
use crate::render::SceneRenderer;
use panel::{layout, presenter};
use platform::test_hook;
use platform::{files, fonts, narrate, page_controls, share};
use scene::viewport;
use windows::lessons;

/// What the app shows besides the lab and the stored view: windows, the last
/// link and file message, the notice, where the scene is.
#[derive(Clone, Debug)]
pub struct UiState {
    pub show_help: bool,
    /// The "About the model" panel.
    pub show_info: bool,
    /// The last link made by "Copy link", shown for copying by hand too.
    pub link: String,
    /// What the last save or open did, in words.
    pub file_status: Option<String>,
    /// Natively: a scenario file path typed in the Open field.
    pub open_path: String,
    /// A message for the user (bad input, failure), shown until dismissed. Only
    /// [`SleighApp::apply`] sets it.
    pub notice: Option<String>,
    /// Where the scene is, in points (for "fit trail", the PNG and tests).
    pub scene_rect: egui::Rect,
    /// The parameter map window, and its choices before Compute.
    pub show_map: bool,
    pub map_form: crate::sim::explore::map::MapSpec,
    /// The maps before each dragged box, for Zoom out.
    pub map_history: Vec<crate::sim::explore::map::MapSpec>,
    /// The orbit diagram window, and its choices before Compute.
    pub show_orbit: bool,
    pub orbit_form: crate::sim::explore::orbit::OrbitSpec,
    /// The Poincaré section window, and its choices before Record.
    pub show_section: bool,
    pub section_form: live_section::SectionSpec,
    /// The ensemble's choices before Start.
    pub ensemble_form: crate::sim::explore::ensemble::EnsembleSpec,
    /// The scene edits the polygon body's outline (drag, add, remove vertices).
    pub edit_outline: bool,
    /// The figure note shows its text (else only its title line).
    pub figure_note_open: bool,
    /// Presenter and embed mode (`present=1`, `embed=1`, P).
    pub page_mode: crate::sim::link::PageMode,
    /// What the live region said last, and when.
    pub narrator: narrate::Narrator,
    /// The layout the screen's width chose this frame.
    pub layout: layout::Layout,
    /// The phone drawer's open tab (None: collapsed to its row of tabs).
    pub drawer: Option<layout::Tab>,
    /// The tablet's side panel is folded away.
    pub panel_folded: bool,
    /// The screen is touched (a coarse pointer, or a touch seen): larger targets.
    pub touch: bool,
    /// The spacing set last was for touch (Some(true)) or not.
    pub spaced_for_touch: Option<bool>,
    /// On a phone the plots are off until asked for (the stored choice is the desktop's).
    pub narrow_plots: bool,
    /// Taps and clicks on the scene add waypoints to a route (shift-click does too).
    pub route_mode: bool,
    /// The lessons window, and the step it is on.
    pub show_lessons: bool,
    pub lesson: Option<lessons::LessonStep>,
    /// The map workers to start (how many) once the first frame is drawn, so
    /// the page shows before any worker loads (`workers=N` in a link).
    pub workers_pending: Option<usize>,
}

impl Default for UiState {
    fn default() -> Self {
        Self {
            show_help: false,
            show_info: false,
            link: String::new(),
            file_status: None,
            open_path: String::new(),
            notice: None,
            scene_rect: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0)),
            show_map: false,
            map_form: crate::sim::explore::map::MapSpec::default(),
            map_history: Vec::new(),
            show_orbit: false,
            orbit_form: crate::sim::explore::orbit::OrbitSpec::default(),
            show_section: false,
            section_form: live_section::SectionSpec::default(),
            ensemble_form: crate::sim::explore::ensemble::EnsembleSpec::default(),
            edit_outline: false,
            figure_note_open: true,
            page_mode: Default::default(),
            narrator: Default::default(),
            layout: layout::Layout::default(),
            drawer: None,
            panel_folded: false,
            touch: false,
            spaced_for_touch: None,
            narrow_plots: false,
            route_mode: false,
            show_lessons: false,
            lesson: None,
            workers_pending: None,
        }
    }
}

/// The graphics eframe gave the app, and a PNG of the scene on its way.
#[derive(Default)]
pub struct Gpu {
    /// The wgpu device and renderer (the frame benchmark uses it too).
    pub render_state: Option<eframe::egui_wgpu::RenderState>,
    backend: String,
    /// A screenshot asked for; it arrives here a frame later.
    screenshot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    /// The app's CPU time in the last frame drawn, from the start of its
    /// logic to the end of the scene's upload.
    pub clock: crate::render::FrameClock,
    /// Whether eframe clears each frame to the panels' colour (it has asked
    /// [`eframe::App::clear_color`]): the panels then fill nothing. A software
    /// renderer (SwiftShader, a machine without a GPU driver) spends its frame
    /// filling pixels, the panels' among the most; a clear costs it next to
    /// nothing. A test harness that clears to nothing never asks.
    pub cleared: std::cell::Cell<bool>,
}

impl Gpu {
    fn new(render_state: Option<eframe::egui_wgpu::RenderState>) -> Self {
        let backend = match &render_state {
            Some(rs) => {
                SceneRenderer::install(rs, trail::DEFAULT_CAPACITY);
                let info = rs.adapter.get_info();
                format!("{:?} ({})", info.backend, info.name)
            }
            None => "none".to_string(),
        };
        Self {
            render_state,
            backend,
            screenshot: Arc::default(),
            clock: Default::default(),
            cleared: Default::default(),
        }
    }

    /// The app's CPU time in the last frame drawn.
    pub fn frame_cpu(&self) -> web_time::Duration {
        web_time::Duration::from_nanos(self.clock.spent.load(std::sync::atomic::Ordering::Relaxed))
    }

    /// Whether the scene can be drawn (else it says so in words).
    pub fn available(&self) -> bool {
        self.render_state.is_some()
    }

    /// Which graphics backend draws the scene, for the readouts.
    pub fn backend(&self) -> &str {
        &self.backend
    }

    fn request_png(&self, ctx: &egui::Context) {
        let slot = self.screenshot.clone();
        let repaint = ctx.clone();
        ctx.request_screenshot(move |image| {
            *crate::sim::locked(&slot) = Some(image);
            repaint.request_repaint();
        });
    }

    fn take_screenshot(&self) -> Option<Arc<egui::ColorImage>> {
        crate::sim::locked(&self.screenshot).take()
    }
}

/// The workers: the page's Web Workers, natively threads (as many as rayon's pool has).
mod pool {
    use crate::lab::pool::Pool;

    /// `n` workers (none for 0).
    pub fn start(n: usize) -> Result<Option<Box<dyn Pool>>, String> {
        if n == 0 {
            return Ok(None);
        }
        #[cfg(target_arch = "wasm32")]
        let p: Box<dyn Pool> = Box::new(crate::app::platform::pool::WebPool::new(n)?);
        #[cfg(not(target_arch = "wasm32"))]
        let p: Box<dyn Pool> = Box::new(crate::lab::pool::Threads::new(n)?);
        Ok(Some(p))
    }

    /// The count without a link's: `navigator.hardwareConcurrency - 1` (at
    /// least 1) in the page, rayon's pool's size (one a core) natively.
    pub fn default_workers() -> usize {
        #[cfg(target_arch = "wasm32")]
        return crate::app::platform::pool::default_workers();
        #[cfg(not(target_arch = "wasm32"))]
        rayon::current_num_threads()
    }
}

/// How often a page that waits only on its map workers draws.
const POOL_POLL: std::time::Duration = std::time::Duration::from_millis(50);

/// Trail points closer than this many screen points are not kept.
const TRAIL_SPACING_PX: f64 = 0.75;

pub struct SleighApp {
    pub lab: Lab,
    /// What persists of the view: camera, plots, trail length, the figure note, the twin's change.
    pub view: ViewPrefs,
    pub ui: UiState,
    pub gpu: Gpu,
    /// Frame budget for the integrator.
    pub budget: Duration,
}

impl SleighApp {
    /// The app as the page opens it: the page's link, if it has one, wins over
    /// the stored settings.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let mut app = Self::restored(cc);
        app.ui.workers_pending = Some(pool::default_workers());
        if let Some(query) = share::page_query() {
            app.apply(Action::Ui(UiAction::OpenLink(query)), &cc.egui_ctx);
        }
        app
    }

    /// The app from the stored settings, without looking at a link.
    pub fn restored(cc: &eframe::CreationContext<'_>) -> Self {
        // The scene is dark; so is the rest, whatever the system prefers.
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        fonts::install(&cc.egui_ctx);
        let prefs: Prefs = cc.storage.and_then(|s| eframe::get_value(s, prefs::KEY)).unwrap_or_default();
        let mut app = Self::with_prefs(prefs);
        app.gpu = Gpu::new(cc.wgpu_render_state.clone());
        app
    }

    /// The app from stored preferences, without a window (tests and benchmarks).
    pub fn with_prefs(prefs: Prefs) -> Self {
        let prefs = prefs.sanitized();
        let mut lab = Lab::from_prefs(&prefs.lab);
        lab.set_trail_spacing(TRAIL_SPACING_PX / prefs.view.camera.zoom);
        Self { lab, view: prefs.view, ui: UiState::default(), gpu: Gpu::default(), budget: lab::FRAME_BUDGET }
    }

    pub fn prefs(&self) -> Prefs {
        Prefs { lab: self.lab.prefs(), view: self.view }
    }

    /// Whether the plots are shown on this layout.
    pub fn plots_shown(&self) -> bool {
        if self.ui.layout == layout::Layout::Narrow { self.ui.narrow_plots } else { self.view.show_plots }
    }

    /// What the frame writes of its own, besides the actions, in one step after
    /// the lab's frame: the layout for the screen and the spacing for its input,
    /// chosen afresh every frame (a phone turns, a window is resized, a finger
    /// touches); the camera following the sleigh; and the trail's spacing at this
    /// zoom, for the samples to come. (Where the scene landed is measured by the
    /// layout itself, in `ui`.)
    fn frame_writes(&mut self, ctx: &egui::Context) {
        if self.view.camera.follow {
            self.view.camera.center = self.lab.observe().position();
        }
        self.lab.set_trail_spacing(TRAIL_SPACING_PX / self.view.camera.zoom);
        self.ui.layout = layout::Layout::of_width(ctx.content_rect().width());
        if !self.ui.touch {
            self.ui.touch = ctx.input(|i| i.any_touches()) || share::coarse_pointer();
        }
        if self.ui.spaced_for_touch != Some(self.ui.touch) {
            self.ui.spaced_for_touch = Some(self.ui.touch);
            layout::apply_spacing(ctx, self.ui.touch);
        }
    }

    fn apply_all(&mut self, actions: Vec<Action>, ctx: &egui::Context) {
        for a in actions {
            self.apply(a, ctx);
        }
    }
}

impl eframe::App for SleighApp {
    /// The panels' colour, so the frame's clear paints their background.
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        self.gpu.cleared.set(true);
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    /// Input that is not a widget's (keys, files, the screenshot), then the frame's
    /// simulation.
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.gpu.clock.started = web_time::Instant::now();
        let mut actions = shortcuts::read(ctx, self);
        actions.extend(page_controls::take(ctx));
        actions
            .extend(share::dropped(ctx).into_iter().chain(share::picked()).map(|f| Action::Ui(UiAction::OpenFile(f))));
        if let Some(image) = self.gpu.take_screenshot() {
            let saved = files::save_png(&self.lab, &image, self.ui.scene_rect, ctx.pixels_per_point());
            actions.push(Action::Ui(UiAction::Saved(saved)));
        }
        self.apply_all(actions, ctx);
        if ctx.cumulative_frame_nr() > 0
            && let Some(n) = self.ui.workers_pending.take()
        {
            // After the first frame: the page is on screen before workers load.
            match pool::start(n) {
                Ok(p) => self.lab.set_pool(p),
                Err(e) => self
                    .apply(Action::Ui(UiAction::Notify(format!("workers: {e}; maps are computed in the frame"))), ctx),
            }
        }
        let dt = ctx.input(|i| i.stable_dt as f64);
        if let Some(e) = self.lab.frame(dt, self.budget).failure {
            self.apply(Action::Ui(UiAction::Notify(e)), ctx);
        }
        if let Some(e) = self.lab.take_pool_failure() {
            self.apply(Action::Ui(UiAction::Notify(e)), ctx);
        }
        self.frame_writes(ctx);
        let now = ctx.input(|i| i.time);
        if let Some(sentence) = self.ui.narrator.next(|| narrate::describe(&self.lab), now) {
            share::announce(&sentence);
            test_hook::spoken(&sentence);
        }
        if self.lab.playing || self.lab.background_work() {
            ctx.request_repaint();
        } else if self.lab.waiting_on_pool() {
            // Only the workers compute: a frame now and then places their
            // answers and hands out more, and leaves them the cores.
            ctx.request_repaint_after(POOL_POLL);
        }
    }

    /// Layout: every view reads the app and returns actions, applied after.
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        test_hook::begin_frame();
        lessons::begin_frame();
        let mut actions = Vec::new();
        use layout::Layout;
        // The panels' usual frame, unfilled where the frame's clear paints them.
        let mut panel_frame = egui::Frame::side_top_panel(ui.style());
        if self.gpu.cleared.get() {
            panel_frame = panel_frame.fill(egui::Color32::TRANSPARENT);
        }
        if self.ui.page_mode.embed {
            egui::Panel::top("embed bar")
                .frame(panel_frame)
                .show(ui, |ui| actions.extend(presenter::embed_bar(self, ui)));
        } else {
            match self.ui.layout {
                Layout::Narrow => {
                    let mut drawer = egui::Panel::bottom("drawer").frame(panel_frame).resizable(false);
                    if self.ui.drawer.is_some() {
                        drawer = drawer.exact_size(ctx.content_rect().height() * layout::DRAWER_SHARE);
                    }
                    drawer.show(ui, |ui| actions.extend(layout::drawer(self, ui)));
                }
                Layout::Tablet if self.ui.panel_folded => {}
                Layout::Tablet | Layout::Wide => {
                    let width = if self.ui.layout == Layout::Wide { 300.0 } else { 280.0 };
                    egui::Panel::left("controls").frame(panel_frame).resizable(false).exact_size(width).show(
                        ui,
                        |ui| {
                            egui::ScrollArea::vertical().show(ui, |ui| actions.extend(panel::panel(self, ui)));
                        },
                    );
                }
            }
        }
        if self.plots_shown() && !self.ui.page_mode.embed {
            let height = if self.ui.layout == Layout::Narrow { 150.0 } else { 220.0 };
            egui::Panel::bottom("plots")
                .frame(panel_frame)
                .resizable(true)
                .default_size(height)
                .show(ui, |ui| plots::panel(&self.lab, ui));
        }
        let scene = egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            let rect = ui.available_rect_before_wrap();
            (rect, viewport::show(self, ui, rect))
        });
        let (rect, scene_actions) = scene.inner;
        self.ui.scene_rect = rect;
        actions.extend(scene_actions);
        actions.extend(windows::show(self, &ctx));
        actions.extend(windows::map::show(self, &ctx));
        actions.extend(windows::orbit::show(self, &ctx));
        actions.extend(windows::section::show(self, &ctx));
        actions.extend(lessons::show(self, &ctx));
        if self.ui.layout == Layout::Tablet && self.ui.panel_folded && !self.ui.page_mode.embed {
            actions.extend(layout::unfold_button(self, &ctx));
        }
        lessons::highlight(self, &ctx);
        shortcuts::focus_ring(&ctx);
        self.apply_all(actions, &ctx);
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, prefs::KEY, &self.prefs());
    }
}
