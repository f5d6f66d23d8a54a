//! The interactive sleigh: an eframe app with the wgpu scene in the centre, grouped
//! controls on the left and live plots at the bottom. The simulation is a value the
//! app owns ([`Lab`]); the renderer only reads what the app hands it each frame.

pub mod controls;
pub mod hook;
pub mod info;
pub mod lab;
pub mod plots;
pub mod scene;
pub mod share;
pub mod twin;

use eframe::egui;
use serde::{Deserialize, Serialize};
use web_time::Duration;

pub use lab::Lab;
use scene::Camera;

use crate::render::{SceneCallback, SceneRenderer, trail::DEFAULT_CAPACITY};
use crate::sim::link::{Link, View};
use crate::sim::{Mode, Scenario, presets};

/// What persists between visits (eframe storage): the configuration and settings.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    pub scenario: Option<Scenario>,
    pub preset: Option<String>,
    pub speed: f64,
    pub rtol: f64,
    pub camera: Camera,
    pub show_plots: bool,
    /// Simulated seconds over which the trail fades.
    pub trail_fade: f64,
    /// Click-to-go bounds and rate, capture radius.
    pub steer_limits: crate::sim::steer::Limits,
    pub capture: f64,
    /// Best "steer by hand" challenge times.
    pub best_times: Vec<f64>,
    /// The preset's teaching note is shown over the scene.
    pub show_figure_note: bool,
    /// The "what if" change last chosen.
    pub twin_change: twin::Change,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            scenario: None,
            preset: Some(presets::DEFAULT_PRESET.to_string()),
            speed: 1.0,
            rtol: 1e-10,
            camera: Camera::default(),
            show_plots: true,
            trail_fade: 200.0,
            steer_limits: crate::sim::steer::Limits::default(),
            capture: crate::sim::steer::Config::default().capture,
            best_times: Vec::new(),
            show_figure_note: true,
            twin_change: twin::Change::FluidOff,
        }
    }
}

const SETTINGS_KEY: &str = "chaplygin-sleigh";

pub struct SleighApp {
    pub lab: Lab,
    pub camera: Camera,
    pub show_plots: bool,
    pub show_help: bool,
    /// The "About the model" panel.
    pub show_info: bool,
    pub show_figure_note: bool,
    pub twin_change: twin::Change,
    /// The last link made by "Copy link", shown for copying by hand too.
    pub link: String,
    /// What the last save or open did, in words.
    pub file_status: Option<String>,
    /// A PNG of the scene was asked for; the screenshot arrives here a frame later.
    screenshot: std::sync::Arc<std::sync::Mutex<Option<std::sync::Arc<egui::ColorImage>>>>,
    /// Natively: a scenario file path typed in the Open field.
    pub open_path: String,
    pub trail_fade: f64,
    /// Which graphics backend draws the scene, for the readouts.
    pub backend: String,
    /// Whether the GPU scene could be set up (else the scene says so in words).
    gpu: bool,
    /// A message for the user (bad input, failure), shown until dismissed.
    pub notice: Option<String>,
    /// The mass is being dragged on the canvas.
    dragging_mass: bool,
    /// The mass is being moved with the arrow keys.
    key_moving_mass: bool,
    /// Frame budget for the integrator.
    pub budget: Duration,
    /// Where the sliders are this frame (points), for the browser tests' hook.
    pub widget_rects: Vec<(&'static str, egui::Rect)>,
    /// Frames drawn so far.
    pub frames: u64,
    /// Where the scene is, in points (for "fit trail" and tests).
    pub scene_rect: egui::Rect,
    /// The wgpu device and renderer eframe gave us (the frame benchmark uses it).
    pub render_state: Option<eframe::egui_wgpu::RenderState>,
}

impl SleighApp {
    /// The app as the page opens it: the page's link, if it has one, wins over
    /// the stored settings.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let mut app = Self::restored(cc);
        if let Some(query) = share::page_query() {
            app.open_link(&query);
        }
        app
    }

    /// The app from the stored settings, without looking at a link.
    pub fn restored(cc: &eframe::CreationContext<'_>) -> Self {
        // The scene is dark; so is the rest, whatever the system prefers.
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let settings: Settings = cc.storage.and_then(|s| eframe::get_value(s, SETTINGS_KEY)).unwrap_or_default();
        let (gpu, backend) = match cc.wgpu_render_state.as_ref() {
            Some(rs) => {
                SceneRenderer::install(rs, DEFAULT_CAPACITY);
                let info = rs.adapter.get_info();
                (true, format!("{:?} ({})", info.backend, info.name))
            }
            None => (false, "none".to_string()),
        };
        let mut app = Self::with_settings(settings, gpu, backend);
        app.render_state = cc.wgpu_render_state.clone();
        app
    }

    /// The app from settings, without a window (tests and benchmarks).
    pub fn with_settings(settings: Settings, gpu: bool, backend: String) -> Self {
        let mut lab = match (&settings.scenario, &settings.preset) {
            (_, Some(name)) if presets::find(name).is_some() => Lab::from_preset(name),
            (Some(s), _) if s.validate().is_ok() => Lab::new(s.clone(), None),
            _ => Lab::from_preset(presets::DEFAULT_PRESET),
        };
        // Stored settings may come from an older version or be damaged: keep what is
        // in range, take defaults for the rest.
        let within = |v: f64, (lo, hi): (f64, f64), default: f64| if v.is_finite() { v.clamp(lo, hi) } else { default };
        lab.speed = within(settings.speed, lab::SPEED_RANGE, 1.0);
        lab.set_tolerance(crate::sim::Tolerance::new(settings.rtol, settings.rtol * 1e-2));
        let steer = crate::sim::steer::Config {
            limits: settings.steer_limits,
            capture: settings.capture,
            ..crate::sim::steer::Config::default()
        };
        if steer.validate().is_ok() {
            lab.steer_config = steer;
        }
        lab.best_times = settings.best_times.iter().copied().filter(|t| t.is_finite() && *t >= 0.0).collect();
        lab.best_times.sort_by(f64::total_cmp);
        lab.best_times.truncate(lab::BEST_TIMES);
        let mut camera = settings.camera;
        camera.zoom = within(camera.zoom, scene::ZOOM_RANGE, Camera::default().zoom);
        if !(camera.center.0.is_finite() && camera.center.1.is_finite()) {
            camera.center = (0.0, 0.0);
        }
        Self {
            lab,
            camera,
            show_plots: settings.show_plots,
            show_help: false,
            show_info: false,
            show_figure_note: settings.show_figure_note,
            twin_change: settings.twin_change,
            link: String::new(),
            file_status: None,
            screenshot: Default::default(),
            open_path: String::new(),
            trail_fade: within(settings.trail_fade, (1.0, 5000.0), Settings::default().trail_fade),
            backend,
            gpu,
            notice: None,
            dragging_mass: false,
            key_moving_mass: false,
            budget: lab::FRAME_BUDGET,
            widget_rects: Vec::new(),
            frames: 0,
            scene_rect: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0)),
            render_state: None,
        }
    }

    pub fn settings(&self) -> Settings {
        Settings {
            scenario: Some(self.lab.scenario.clone()),
            preset: self.lab.preset.clone(),
            speed: self.lab.speed,
            rtol: self.lab.tol.rtol,
            camera: self.camera,
            show_plots: self.show_plots,
            trail_fade: self.trail_fade,
            steer_limits: self.lab.steer_config.limits,
            capture: self.lab.steer_config.capture,
            best_times: self.lab.best_times.clone(),
            show_figure_note: self.show_figure_note,
            twin_change: self.twin_change,
        }
    }

    /// The link to what is on screen now: the scenario, the speed and the view.
    pub fn current_link(&self) -> Link {
        Link {
            scenario: self.lab.scenario.clone(),
            preset: self.lab.preset.clone(),
            view: View {
                speed: self.lab.speed,
                center: [self.camera.center.0, self.camera.center.1],
                zoom: self.camera.zoom,
                follow: self.camera.follow,
            },
        }
    }

    /// Opens a link's query string. A malformed or out-of-range link opens the
    /// default scenario and says which key was wrong and what it allows.
    pub fn open_link(&mut self, query: &str) {
        let (link, problem) = Link::open(query);
        self.lab.load_scenario(link.scenario, link.preset);
        self.lab.speed = link.view.speed;
        self.camera = Camera {
            center: (link.view.center[0], link.view.center[1]),
            zoom: link.view.zoom,
            follow: link.view.follow,
        };
        if let Some(e) = problem {
            self.notice = Some(format!(
                "This link could not be opened — {e}. The default scenario ({}) is shown instead.",
                presets::DEFAULT_PRESET
            ));
        }
    }

    /// Makes the link, puts it on the clipboard (and, on the web, in the address bar).
    pub fn copy_link(&mut self, ctx: &egui::Context) {
        self.link = share::page_link(&self.current_link().to_query());
        ctx.copy_text(self.link.clone());
        self.file_status = Some("link copied".to_string());
    }

    /// A scenario file (picked, dropped or named): checked as the command line
    /// checks it; a bad one is refused with the same message and nothing changes.
    pub fn open_file(&mut self, file: share::Opened) {
        let parsed =
            file.text.map_err(|e| e.to_string()).and_then(|t| Scenario::from_json(&t).map_err(|e| e.to_string()));
        match parsed {
            Ok(s) => {
                let preset = presets::all().iter().find(|p| p.scenario == s).map(|p| p.name.clone());
                self.lab.load_scenario(s, preset);
                self.file_status = Some(format!("opened {}", file.name));
            }
            Err(e) => self.notice = Some(format!("{}: {e}", file.name)),
        }
    }

    /// File names start with the preset's name, when there is one.
    fn file_stem(&self) -> String {
        format!("sleigh-{}", self.lab.preset.as_deref().unwrap_or("scenario"))
    }

    fn saved(&mut self, result: Result<String, String>) {
        match result {
            Ok(msg) => self.file_status = Some(msg),
            Err(e) => self.notice = Some(format!("could not save: {e}")),
        }
    }

    /// The scenario as the JSON file `sleigh run` reads.
    pub fn export_json(&mut self) {
        let text = self.lab.scenario.to_json_pretty();
        let r = share::save(&format!("{}.json", self.file_stem()), "application/json", text.as_bytes());
        self.saved(r);
    }

    /// The scenario's whole run over [t_start, t_end] at its sample times, in the
    /// command line's CSV columns (the same numbers as `sleigh run`).
    pub fn export_csv(&mut self) {
        match self.lab.run_csv() {
            Ok(bytes) => {
                let r = share::save(&format!("{}.csv", self.file_stem()), "text/csv", &bytes);
                self.saved(r);
            }
            Err(e) => self.notice = Some(format!("CSV export: {e}")),
        }
    }

    /// Asks for a screenshot; [`Self::receive_screenshot`] saves the scene's part.
    pub fn export_png(&mut self, ctx: &egui::Context) {
        let slot = self.screenshot.clone();
        let repaint = ctx.clone();
        ctx.request_screenshot(move |image| {
            *slot.lock().unwrap_or_else(|e| e.into_inner()) = Some(image);
            repaint.request_repaint();
        });
    }

    fn receive_screenshot(&mut self, ctx: &egui::Context) {
        let image = self.screenshot.lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(image) = image {
            let r = share::png(&image, self.scene_rect, ctx.pixels_per_point())
                .and_then(|bytes| share::save(&format!("{}.png", self.file_stem()), "image/png", &bytes));
            self.saved(r);
        }
    }

    /// Keyboard shortcuts; none fire while a text field has focus.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, r, left, right, plus, minus, f, c, help, esc, info) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::R),
                i.key_down(egui::Key::ArrowLeft),
                i.key_down(egui::Key::ArrowRight),
                i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals),
                i.key_pressed(egui::Key::Minus),
                i.key_pressed(egui::Key::F),
                i.key_pressed(egui::Key::C),
                i.key_pressed(egui::Key::Questionmark) || i.key_pressed(egui::Key::Slash),
                i.key_pressed(egui::Key::Escape),
                i.key_pressed(egui::Key::I),
            )
        });
        if space {
            self.lab.playing = !self.lab.playing;
        }
        if r {
            self.lab.reset();
        }
        if left || right {
            let dt = ctx.input(|i| i.stable_dt as f64).min(0.1);
            let current = self.lab.sim().r_target().unwrap_or(self.lab.observe().r);
            let step = if right { 1.0 } else { -1.0 } * dt;
            self.lab.move_mass(current + step, self.lab.driven().is_none());
            self.key_moving_mass = true;
        } else if self.key_moving_mass {
            // Keys released: a grabbed mass goes back to its spring.
            self.key_moving_mass = false;
            self.lab.release_mass();
        }
        if plus {
            self.lab.speed = (self.lab.speed * 2.0).min(lab::SPEED_RANGE.1);
        }
        if minus {
            self.lab.speed = (self.lab.speed / 2.0).max(lab::SPEED_RANGE.0);
        }
        if f {
            self.camera.follow = !self.camera.follow;
        }
        if c {
            self.lab.trail().clear();
        }
        if help {
            self.show_help = !self.show_help;
        }
        if info {
            self.show_info = !self.show_info;
        }
        if esc {
            if self.show_help || self.show_info {
                self.show_help = false;
                self.show_info = false;
            } else {
                self.lab.cancel_steering();
            }
        }
    }

    fn scene(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        self.scene_rect = rect;
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let o = self.lab.observe();
        let params = self.lab.sim().model().params;
        if self.camera.follow {
            self.camera.center = (o.x, o.y);
        }

        // Input: drag the mass along the blade, drag empty space to pan, zoom.
        let g = scene::Geometry::new(&params, &o);
        let to_world = |cam: &Camera, p: egui::Pos2| {
            cam.to_world(((p.x - rect.center().x) as f64, (p.y - rect.center().y) as f64))
        };
        if response.drag_started()
            && let Some(pos) = response.interact_pointer_pos()
        {
            let w = to_world(&self.camera, pos);
            let near = (w.0 - g.mass.0).hypot(w.1 - g.mass.1) * self.camera.zoom < 14.0;
            self.dragging_mass = near && params.m > 0.0;
        }
        if response.dragged() {
            if self.dragging_mass {
                if let Some(pos) = response.interact_pointer_pos() {
                    let w = to_world(&self.camera, pos);
                    let r = (w.0 - g.p.0) * g.e1.0 + (w.1 - g.p.1) * g.e1.1;
                    self.lab.move_mass(r, true);
                }
            } else {
                let d = response.drag_delta();
                self.camera.pan(d.x as f64, d.y as f64);
            }
        }
        if response.drag_stopped() && self.dragging_mass {
            self.dragging_mass = false;
            self.lab.release_mass();
        }
        // A click or tap (not a drag) is a goal for click-to-go.
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            let w = to_world(&self.camera, pos);
            if let Err(e) = self.lab.steer_to([w.0, w.1]) {
                self.notice = Some(e.to_string());
            }
        }
        if response.hovered() {
            let (zoom, scroll) = ctx_zoom(ui.ctx());
            let factor = zoom * (scroll * 0.0015).exp();
            if factor != 1.0 {
                self.camera.zoom_by(factor);
            }
        }

        let ppp = ui.ctx().pixels_per_point();
        let size_px = (rect.width() * ppp, rect.height() * ppp);
        let free = matches!(self.lab.scenario.mode, Mode::Free) && self.lab.sim().r_target().is_none();
        let origin = {
            let mut trail = self.lab.trail();
            trail.min_distance = 0.75 / self.camera.zoom;
            trail.origin
        };
        // The twin first, so the sleigh itself is drawn over it.
        let mut shapes = match &self.lab.twin {
            Some(t) => {
                let twin_free = t.sim.r_target().is_none() && matches!(t.sim.drive(), crate::sim::Drive::Spring);
                scene::sleigh_shapes(
                    &t.sim.model().params,
                    &t.sim.observe(),
                    twin_free,
                    origin,
                    self.camera.zoom,
                    &scene::TWIN,
                )
            }
            None => Vec::new(),
        };
        shapes.extend(scene::sleigh_shapes(&params, &o, free, origin, self.camera.zoom, &scene::DARK));
        let heading = self.lab.heading();
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, egui::Color32::from_rgb(14, 17, 24));
        if self.gpu {
            let frame = self.scene_frame(shapes, origin, size_px, ppp);
            painter.add(eframe::egui_wgpu::Callback::new_paint_callback(rect, SceneCallback(frame)));
        } else {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "No GPU graphics (WebGPU or WebGL2) are available, so the scene cannot be drawn.",
                egui::FontId::proportional(16.0),
                egui::Color32::LIGHT_RED,
            );
        }
        self.overlays(&painter, rect, heading);
        self.scale_bar(&painter, rect);
        if self.lab.lagging {
            painter.text(
                rect.right_top() + egui::vec2(-10.0, 10.0),
                egui::Align2::RIGHT_TOP,
                "can't keep up: running slower than the set speed",
                egui::FontId::proportional(14.0),
                egui::Color32::from_rgb(255, 180, 60),
            );
        }
    }

    /// What the GPU draws this frame.
    pub fn scene_frame(
        &self,
        shapes: Vec<crate::render::ShapeInstance>,
        origin: (f64, f64),
        size_px: (f32, f32),
        pixels_per_point: f32,
    ) -> crate::render::SceneFrame {
        let handle = self.lab.trail_handle();
        scene::frame(&self.camera, origin, size_px, pixels_per_point, self.lab.t(), self.trail_fade, shapes, handle)
    }

    /// Drawn over the GPU scene: the past (t < 0) dashed, the twin's trail, the
    /// circle or line a held mass heads for, the steering goal and the path the
    /// controller predicts, the challenge's ring, and the schedule's switch points.
    fn overlays(&self, painter: &egui::Painter, rect: egui::Rect, heading: Option<crate::sim::held::Limit>) {
        let at = |w: [f64; 2]| {
            let v = self.camera.to_view((w[0], w[1]));
            rect.center() + egui::vec2(v.0 as f32, v.1 as f32)
        };
        let px = |d: f64| (d * self.camera.zoom) as f32;
        if self.lab.past.len() > 1 {
            let pts = thin(self.lab.past.iter().map(|p| at([p[0], p[1]])));
            painter.extend(egui::Shape::dashed_line(&pts, egui::Stroke::new(1.5, PAST_COLOUR), 6.0, 5.0));
        }
        if let Some(t) = &self.lab.twin {
            let mut pts = thin(t.trail.iter().map(|&p| at(p)));
            let o = t.sim.observe();
            pts.push(at([o.x, o.y]));
            painter.add(egui::Shape::line(pts, egui::Stroke::new(2.0, TWIN_COLOUR)));
        }
        if let Some(limit) = heading {
            let stroke = egui::Stroke::new(1.5, HEADING_COLOUR);
            let font = egui::FontId::proportional(12.0);
            match limit {
                crate::sim::held::Limit::Circle { center, radius } => {
                    let pts: Vec<egui::Pos2> = (0..=180)
                        .map(|k| {
                            let a = std::f64::consts::TAU * k as f64 / 180.0;
                            at([center[0] + radius.abs() * a.cos(), center[1] + radius.abs() * a.sin()])
                        })
                        .collect();
                    painter.extend(egui::Shape::dashed_line(&pts, stroke, 8.0, 6.0));
                    let c = at(center);
                    painter.circle_filled(c, 2.5, HEADING_COLOUR);
                    let label = at([center[0], center[1] + radius.abs()]) - egui::vec2(0.0, 4.0);
                    painter.text(
                        label,
                        egui::Align2::CENTER_BOTTOM,
                        format!("heading: circle R = {:.2}", radius.abs()),
                        font,
                        HEADING_COLOUR,
                    );
                }
                crate::sim::held::Limit::Line { point, direction } => {
                    let reach = 4.0 * (rect.width() + rect.height()) as f64 / self.camera.zoom;
                    let a = at([point[0] - direction[0] * reach, point[1] - direction[1] * reach]);
                    let b = at([point[0] + direction[0] * reach, point[1] + direction[1] * reach]);
                    painter.extend(egui::Shape::dashed_line(&[a, b], stroke, 8.0, 6.0));
                    let ahead = at([point[0] + direction[0] * 3.0, point[1] + direction[1] * 3.0]);
                    painter.text(ahead, egui::Align2::LEFT_BOTTOM, "heading: straight line", font, HEADING_COLOUR);
                }
            }
        }
        let capture = self.lab.steer_config.capture;
        for m in &self.lab.switch_marks {
            let c = at([m[0], m[1]]);
            painter.circle_stroke(c, 5.0, egui::Stroke::new(1.5, egui::Color32::from_rgb(240, 200, 80)));
            painter.text(
                c + egui::vec2(7.0, -7.0),
                egui::Align2::LEFT_BOTTOM,
                format!("t={:.0}", m[2]),
                egui::FontId::proportional(11.0),
                egui::Color32::from_rgb(240, 200, 80),
            );
        }
        if let Some(ch) = &self.lab.challenge {
            let colour = if ch.done.is_some() {
                egui::Color32::from_rgb(120, 220, 120)
            } else {
                egui::Color32::from_rgb(255, 120, 200)
            };
            painter.circle_stroke(at(ch.goal), px(capture).max(4.0), egui::Stroke::new(2.5, colour));
        }
        if let Some(ctl) = &self.lab.steer {
            if let Some(p) = &ctl.prediction {
                let pts: Vec<egui::Pos2> = p.points.iter().map(|&w| at(w)).collect();
                painter.add(egui::Shape::line(
                    pts,
                    egui::Stroke::new(1.5, egui::Color32::from_rgba_unmultiplied(120, 200, 255, 90)),
                ));
            }
            let g = at(ctl.goal);
            let stroke = egui::Stroke::new(2.0, egui::Color32::from_rgb(120, 200, 255));
            painter.circle_stroke(g, px(capture).max(4.0), stroke);
            painter.line_segment([g - egui::vec2(6.0, 0.0), g + egui::vec2(6.0, 0.0)], stroke);
            painter.line_segment([g - egui::vec2(0.0, 6.0), g + egui::vec2(0.0, 6.0)], stroke);
        }
    }

    fn scale_bar(&self, painter: &egui::Painter, rect: egui::Rect) {
        let len = scene::grid_spacing(self.camera.zoom, 80.0);
        let px = (len * self.camera.zoom) as f32;
        let y = rect.bottom() - 18.0;
        let x0 = rect.left() + 16.0;
        let stroke = egui::Stroke::new(2.0, egui::Color32::from_gray(220));
        painter.line_segment([egui::pos2(x0, y), egui::pos2(x0 + px, y)], stroke);
        for x in [x0, x0 + px] {
            painter.line_segment([egui::pos2(x, y - 5.0), egui::pos2(x, y + 5.0)], stroke);
        }
        painter.text(
            egui::pos2(x0 + px / 2.0, y - 6.0),
            egui::Align2::CENTER_BOTTOM,
            format!("{len}"),
            egui::FontId::proportional(13.0),
            egui::Color32::from_gray(220),
        );
    }

    fn help_window(&mut self, ctx: &egui::Context) {
        let mut open = self.show_help;
        egui::Window::new("Help").open(&mut open).collapsible(false).show(ctx, |ui| {
            egui::Grid::new("keys").show(ui, |ui| {
                for (k, what) in [
                    ("Space", "play / pause"),
                    ("R", "reset to the initial conditions"),
                    ("← / →", "move the mass (its target when driven)"),
                    ("click / tap", "steer the sleigh there (click-to-go)"),
                    ("Esc", "cancel click-to-go (or close this help)"),
                    ("I", "about the model"),
                    ("+ / −", "speed ×2 / ÷2"),
                    ("F", "follow the sleigh"),
                    ("C", "clear the trail"),
                    ("?", "this help"),
                ] {
                    ui.monospace(k);
                    ui.label(what);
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
        self.show_help = open;
    }
}

impl SleighApp {
    fn info_window(&mut self, ctx: &egui::Context) {
        let mut open = self.show_info;
        egui::Window::new("About the model")
            .open(&mut open)
            .default_width(460.0)
            .vscroll(true)
            .default_height(520.0)
            .show(ctx, info::show);
        self.show_info = open;
    }

    /// The preset's teaching note, over the scene's top right corner.
    fn figure_note(&mut self, ctx: &egui::Context) {
        let Some(name) = self.lab.preset.clone() else { return };
        let Some(text) = crate::sim::explanations::for_preset(&name) else { return };
        if !self.show_figure_note {
            return;
        }
        let mut open = true;
        egui::Window::new(format!("About {name}"))
            .id(egui::Id::unique("figure note"))
            .open(&mut open)
            .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-10.0, 34.0))
            .default_width(320.0)
            .collapsible(true)
            .resizable(false)
            .show(ctx, |ui| {
                ui.label(text);
            });
        if !open {
            self.show_figure_note = false;
        }
    }
}

/// Screen points closer than this to the last one kept are dropped from overlay
/// lines: the picture is the same, the tessellation much cheaper when zoomed out.
const OVERLAY_STEP_PX: f32 = 1.5;

fn thin(points: impl Iterator<Item = egui::Pos2>) -> Vec<egui::Pos2> {
    let mut out: Vec<egui::Pos2> = Vec::new();
    for p in points {
        if out.last().is_none_or(|l| l.distance(p) >= OVERLAY_STEP_PX) {
            out.push(p);
        }
    }
    out
}

/// The past trail (t < 0), dashed as in the dissertation's figures.
pub const PAST_COLOUR: egui::Color32 = egui::Color32::from_rgb(170, 175, 200);
/// The "what if" twin, in the scene and the plots.
pub const TWIN_COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 150, 60);
/// The circle or line a held mass heads for.
pub const HEADING_COLOUR: egui::Color32 = egui::Color32::from_rgb(130, 235, 160);

/// Zoom factor from pinch and scroll in points from the wheel.
fn ctx_zoom(ctx: &egui::Context) -> (f64, f64) {
    ctx.input(|i| (i.zoom_delta() as f64, i.smooth_scroll_delta().y as f64))
}

impl eframe::App for SleighApp {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.shortcuts(ctx);
        for file in share::dropped(ctx).into_iter().chain(share::picked()) {
            self.open_file(file);
        }
        self.receive_screenshot(ctx);
        let dt = ctx.input(|i| i.stable_dt as f64);
        self.lab.frame(dt, self.budget);
        if let Some(e) = self.lab.error.take() {
            self.notice = Some(e);
        }
        if self.lab.playing {
            ctx.request_repaint();
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        egui::Panel::left("controls").resizable(false).exact_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| controls::panel(self, ui));
        });
        if self.show_plots {
            egui::Panel::bottom("plots").resizable(true).default_size(220.0).show(ui, |ui| plots::panel(&self.lab, ui));
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.scene(ui));
        self.help_window(&ctx);
        self.info_window(&ctx);
        self.figure_note(&ctx);
        self.frames += 1;
        #[cfg(target_arch = "wasm32")]
        hook::publish(self, &ctx);
        if let Some(msg) = self.notice.clone() {
            egui::Window::new("Notice").collapsible(false).show(&ctx, |ui| {
                ui.label(msg);
                if ui.button("OK").clicked() {
                    self.notice = None;
                }
            });
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, SETTINGS_KEY, &self.settings());
    }
}
