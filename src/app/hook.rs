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
    });
    STATE.with(|s| *s.borrow_mut() = json.to_string());
}

/// The last published state (JSON).
pub fn state() -> String {
    STATE.with(|s| s.borrow().clone())
}
