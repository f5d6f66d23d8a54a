//! A small window into the app for the browser tests: eframe builds no
//! accessibility tree on the web, so the page cannot find widgets in the DOM.
//! Each frame the app publishes its state and its sliders' rectangles (CSS
//! pixels) as JSON, which the page reads through `test_state()`.

use std::cell::RefCell;

use eframe::egui;

use super::SleighApp;

thread_local! {
    static STATE: RefCell<String> = const { RefCell::new(String::new()) };
}

pub fn publish(app: &SleighApp, ctx: &egui::Context) {
    let p = app.lab.sim().model().params;
    let o = app.lab.observe();
    let ppp = ctx.pixels_per_point();
    let rects: serde_json::Map<String, serde_json::Value> = app
        .widget_rects
        .iter()
        .map(|(name, r)| {
            let v = serde_json::json!([r.min.x, r.min.y, r.max.x, r.max.y]);
            (name.to_string(), v)
        })
        .collect();
    let json = serde_json::json!({
        "frames": app.frames,
        "t": app.lab.t(),
        "playing": app.lab.playing,
        "params": p,
        "x": o.x, "y": o.y, "theta": o.theta, "r": o.r,
        "energy": o.energy,
        "trail_len": app.lab.trail().len(),
        "backend": app.backend,
        "preset": app.lab.preset,
        "pixels_per_point": ppp,
        "rects": rects,
        "notice": app.notice,
        "steering": app.lab.steer.as_ref().map(|c| serde_json::json!({
            "goal": c.goal,
            "reached": matches!(c.status, crate::sim::steer::Status::Reached { .. }),
            "replans": c.plan_ms.len(),
            "plan_ms_median": crate::sim::steer::median(&c.plan_ms),
            "predicted_points": c.prediction.as_ref().map_or(0, |p| p.points.len()),
        })),
        "r_target": app.lab.sim().r_target(),
        "initial": app.lab.scenario.initial,
        "mode": app.lab.scenario.mode,
        "t_start": app.lab.scenario.t_start,
        "t_end": app.lab.scenario.t_end,
        "speed": app.lab.speed,
        "camera": { "center": app.camera.center, "zoom": app.camera.zoom, "follow": app.camera.follow },
        "link": app.current_link().to_query(),
        "copied_link": app.link,
        "file_status": app.file_status,
        "past_points": app.lab.past.len(),
        "twin": app.lab.twin.as_ref().map(|t| {
            let o = t.sim.observe();
            serde_json::json!({ "change": t.change.describe(), "t": t.sim.t(), "x": o.x, "y": o.y, "eps": t.sim.model().params.eps, "history": t.history.len() })
        }),
        "held_r": app.lab.held_r(),
        "figure_note": app.show_figure_note && app.lab.preset.as_deref().and_then(crate::sim::explanations::for_preset).is_some(),
        "info_open": app.show_info,
    });
    STATE.with(|s| *s.borrow_mut() = json.to_string());
}

/// The last published state (JSON).
pub fn state() -> String {
    STATE.with(|s| s.borrow().clone())
}
