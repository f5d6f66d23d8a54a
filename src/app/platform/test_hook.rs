//! A small window into the app for the browser tests and the page benchmark:
//! eframe builds no accessibility tree on the web, so the page cannot find
//! widgets in the DOM. The page reads the app's state as JSON through
//! `test_state()` (the map's progress, the run, the steering), built when it
//! asks, between frames: the frames spend nothing on it. With the `test-hook`
//! feature (the page `make test` and `make serve` build, and the UI tests) it
//! also says where the panel's tracked controls are ([`track`]), what the
//! narration said and what the frames' planning took; without it (`make dist`,
//! native release) that is compiled out.

use std::cell::RefCell;

use eframe::egui;

use crate::app::SleighApp;
use crate::sim::model::params::EPS;

#[derive(Default)]
struct Probe {
    #[cfg(feature = "test-hook")]
    rects: Vec<(&'static str, egui::Rect)>,
    /// The sentence the narration said last.
    #[cfg(feature = "test-hook")]
    spoken: String,
    frames: u64,
    /// The state last built, for a read the app cannot answer (no frame yet).
    json: String,
}

thread_local! {
    static PROBE: RefCell<Probe> = RefCell::new(Probe::default());
}

/// Remembers where a control is this frame.
#[cfg(feature = "test-hook")]
pub fn track(name: &'static str, rect: egui::Rect) {
    PROBE.with(|p| p.borrow_mut().rects.push((name, rect)));
}

#[cfg(not(feature = "test-hook"))]
#[inline(always)]
pub fn track(_name: &'static str, _rect: egui::Rect) {}

/// Where a tracked control was last drawn (the native UI tests click the map).
#[cfg(feature = "test-hook")]
pub fn rect(name: &str) -> Option<egui::Rect> {
    PROBE.with(|p| p.borrow().rects.iter().find(|(n, _)| *n == name).map(|(_, r)| *r))
}

/// A new frame: counted, and the panel reports its controls again.
pub fn begin_frame() {
    PROBE.with(|p| {
        let mut p = p.borrow_mut();
        p.frames += 1;
        #[cfg(feature = "test-hook")]
        p.rects.clear();
    });
}

/// What the narration said, for the page test.
pub fn spoken(_sentence: &str) {
    #[cfg(feature = "test-hook")]
    PROBE.with(|p| p.borrow_mut().spoken = _sentence.to_string());
}

/// A rectangle as the page reads it: [x0, y0, x1, y1] in points.
fn corners(r: egui::Rect) -> [f32; 4] {
    [r.min.x, r.min.y, r.max.x, r.max.y]
}

/// The app's state as JSON, as it stands after the last frame; without the
/// app (no frame has run yet, or one holds it) the state last built.
pub fn state(app: Option<&SleighApp>) -> String {
    let ctx = crate::app::platform::page_controls::context();
    let (Some(app), Some(ctx)) = (app, ctx) else { return PROBE.with(|p| p.borrow().json.clone()) };
    let json = build(app, &ctx);
    PROBE.with(|p| p.borrow_mut().json.clone_from(&json));
    json
}

fn build(app: &SleighApp, ctx: &egui::Context) -> String {
    let lab = &app.lab;
    let pool = lab.pool_stats();
    let p = lab.sim().model().params;
    let o = lab.observe();
    let ppp = ctx.pixels_per_point();
    let frames = PROBE.with(|probe| probe.borrow().frames);
    let s = lab.scenario();
    let camera = &app.view.camera;
    let mut json = serde_json::json!({
        "frames": frames,
        "t": lab.t(),
        "playing": lab.playing,
        "params": p,
        "x": o.x, "y": o.y, "theta": o.theta, "r": o.r,
        "energy": o.energy,
        "trail_len": lab.main().trail().len(),
        "backend": app.gpu.backend(),
        "preset": lab.preset(),
        "pixels_per_point": ppp,
        "notice": app.ui.notice,
        "steering": lab.steering().controller.as_ref().map(|c| serde_json::json!({
            "goal": c.goal.to_array(),
            "reached": matches!(c.status, crate::sim::steer::Status::Reached { .. }),
            "replans": c.plan_ms.len(),
            "plan_ms_median": crate::sim::steer::median(&c.plan_ms),
            "plan_frames_max": c.plan_frames.iter().max(),
            "plan_step_ms": lab.steering().step_estimate().as_secs_f64() * 1e3,
            "predicted_points": c.prediction.as_ref().map_or(0, |p| p.points.len()),
            "pump_until": c.pump_until,
            "stroke_windows": c.stroke_windows,
            // What the plan moves and its level now (a swimmer's gait mean).
            "lever": lab.sim().lever().map(|l| l.path(lab.sim())),
            "command": lab.sim().command(),
        })),
        "r_target": lab.sim().r_target(),
        "initial": s.initial,
        "mode": s.mode,
        "t_start": s.t_start,
        "t_end": s.t_end,
        "speed": lab.speed(),
        "camera": { "center": camera.center.to_array(), "zoom": camera.zoom, "follow": camera.follow },
        "link": app.current_link().to_query(),
        "copied_link": app.ui.link,
        "file_status": app.ui.file_status,
        "past_points": lab.hints().past().len(),
        "twin": lab.twin().map(|t| {
            let o = t.run.observe();
            let mut twin = serde_json::json!({ "change": t.change.describe(), "t": t.run.sim().t(), "x": o.x, "y": o.y, "history": t.run.history.len() });
            twin[EPS.name()] = (EPS.field().get)(&t.run.sim().model().params).into();
            twin
        }),
        "held_r": lab.held_r(),
        "figure_note": app.view.show_figure_note && lab.preset().and_then(crate::sim::scenario::explanations::for_preset).is_some(),
        "info_open": app.ui.show_info,
    });
    // The newer keys apart: one json! call this long exceeds the macro's recursion limit.
    let extra = serde_json::json!({
        "advance_ms": lab.spent().as_secs_f64() * 1e3,
        "frame_cpu_ms": lab.frame_cpu().as_secs_f64() * 1e3,
        // The app's whole frame on the CPU: logic, UI, tessellation, upload.
        "app_cpu_ms": app.gpu.frame_cpu().as_secs_f64() * 1e3,
        "psi": o.psi,
        "gait": lab.sim().gait().map(|g| [g.mean, g.amplitude, g.period, g.phase]),
        "swim": lab.hints().swim().map(|s| match s {
            Ok(c) => serde_json::json!({
                "mean_u": c.mean_u,
                "radius": c.radius,
                "period": c.period,
                "live_mean_u": crate::app::panel::beyond::last_period_mean_u(lab, c.period),
            }),
            Err(e) => serde_json::json!({ "error": e }),
        }),
        "lagging": lab.lagging(),
        // The wasm memory's size, for the soak test (0 natively).
        "wasm_bytes": wasm_bytes(),
        "ensemble": lab.ensemble().map_or(0, |e| e.len()),
        "members": lab.ensemble().map(|e| serde_json::json!({
            // The time the members are shown at, the workers they run in (0:
            // the frame), the rounds of theirs shown, and the rows hashed.
            "t": e.t(),
            "workers": e.away().map_or(0, |a| a.0),
            "rounds": e.away().map_or(0, |a| a.1),
            "digest": format!("{:016x}", e.digest()),
        })),
        // The workers' wasm memory, all together (the soak test), and their
        // time inside jobs (the map test's busy share).
        "workers_bytes": pool.memory,
        "workers_busy_ms": pool.busy_ms,
        "workers_ready": lab.workers_ready(),
        "present": app.ui.page_mode.present,
        "embed": app.ui.page_mode.embed,
        "body": p.body.shaped().map_or("ellipse", |s| s.body.kind()),
        "body_ms": p.body.shaped().map(|s| s.compute_ms),
        "route": { "left": lab.steering().route.len(), "reached": lab.steering().waypoints_reached, "mode": app.ui.route_mode },
        "lesson": app.ui.lesson.filter(|_| app.ui.show_lessons).map(|a| [a.lesson + 1, a.step + 1]),
        "map": lab.map().map(|m| serde_json::json!({
            "complete": m.complete(),
            "progress": m.progress(),
            // The finest level shown, hashed (hex: a u64 is too wide for JSON's numbers).
            "digest": m.digest().map(|d| format!("{d:016x}")),
            "workers": lab.map_workers(),
            "stopped": m.stopped(),
            "shown": m.shown().map_or(0, |g| g.n),
            "x": m.spec.x.target.path(), "y": m.spec.y.target.path(), "observe": m.spec.observe.name(),
            "x_range": [m.spec.x.from, m.spec.x.to], "y_range": [m.spec.y.from, m.spec.y.to],
        })),
    });
    let windows: Vec<serde_json::Value> = crate::app::windows::open(app)
        .into_iter()
        .filter_map(|(name, _)| {
            let r = ctx.memory(|m| m.area_rect(crate::app::windows::id(name)))?;
            Some(serde_json::json!({ "title": name, "rect": corners(r) }))
        })
        .collect();
    let layout = serde_json::json!({
        "layout": format!("{:?}", app.ui.layout),
        "drawer": app.ui.drawer.map(|t| t.name()),
        "touch": app.ui.touch,
        "windows": windows,
        "scene": corners(app.ui.scene_rect),
    });
    for more in [extra, layout, test_only(app)] {
        if let (Some(all), serde_json::Value::Object(more)) = (json.as_object_mut(), more) {
            all.extend(more);
        }
    }
    json.to_string()
}

/// The state only the tests read: the tracked controls' rectangles, the last
/// sentence narrated, the frames' planning.
#[cfg(feature = "test-hook")]
fn test_only(app: &SleighApp) -> serde_json::Value {
    let (rects, spoken) = PROBE.with(|probe| {
        let probe = probe.borrow();
        let rects: serde_json::Map<String, serde_json::Value> =
            probe.rects.iter().map(|(name, r)| (name.to_string(), serde_json::json!(corners(*r)))).collect();
        (rects, probe.spoken.clone())
    });
    let plans = app.lab.plan_record();
    serde_json::json!({
        "rects": rects,
        "spoken": spoken,
        "planning": {
            "frame_ms_max": plans.frame_max.as_secs_f64() * 1e3,
            "frame_max_steps": plans.frame_max_steps,
            "frame_step_ms_max": plans.frame_max_step.as_secs_f64() * 1e3,
            "frames": plans.frames,
            "frames_over": plans.frames_over,
        },
    })
}

#[cfg(not(feature = "test-hook"))]
fn test_only(_app: &SleighApp) -> serde_json::Value {
    serde_json::json!({})
}

/// The wasm memory's size in bytes (0 natively).
fn wasm_bytes() -> usize {
    #[cfg(target_arch = "wasm32")]
    return core::arch::wasm32::memory_size(0) * 65536;
    #[cfg(not(target_arch = "wasm32"))]
    0
}
