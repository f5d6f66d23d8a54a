//! The app as a user sees it, through egui_kittest: widgets found by label through
//! AccessKit, driven, and frames rendered with wgpu on the CPU (lavapipe).

use chaplygin_sleigh::app::SleighApp;
use eframe::egui;
use eframe::egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn harness() -> Harness<'static, SleighApp> {
    Harness::builder().with_size(egui::vec2(1280.0, 800.0)).wgpu().build_eframe(|cc| {
        let mut app = SleighApp::new(cc);
        app.lab.playing = false;
        app
    })
}

#[test]
fn the_a_slider_changes_the_model_and_the_picture() {
    let mut h = harness();
    h.run_steps(3);
    let before = h.render().expect("renders on the CPU");
    let a0 = h.state().lab.sim().model().params.A;
    h.get_by_role_and_label(Role::Slider, "A").set_value_accesskit(a0 + 1.5);
    h.run_steps(3);
    let a1 = h.state().lab.sim().model().params.A;
    assert!((a1 - (a0 + 1.5)).abs() < 1e-9, "A went from {a0} to {a1}");
    let after = h.render().expect("renders");
    let changed = before.pixels().zip(after.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 2000, "the ellipse grew on screen: {changed} pixels changed");
}

#[test]
fn play_pause_button_runs_and_stops_the_clock() {
    let mut h = harness();
    h.run_steps(2);
    assert_eq!(h.state().lab.t(), 0.0, "paused: the clock stands");
    h.get_by_label("Play").click();
    h.run_steps(10);
    let t = h.state().lab.t();
    assert!(t > 0.0, "playing: the clock runs");
    h.get_by_label("Pause").click();
    h.run_steps(5);
    let t2 = h.state().lab.t();
    h.run_steps(5);
    assert_eq!(h.state().lab.t(), t2, "paused again");
}

#[test]
fn keyboard_space_toggles_play() {
    let mut h = harness();
    h.run_steps(1);
    h.key_press(egui::Key::Space);
    h.run_steps(2);
    assert!(h.state().lab.playing);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(!h.state().lab.playing);
}

#[test]
fn the_scene_matches_its_snapshot() {
    let mut h = harness();
    h.state_mut().lab.speed = 20.0;
    h.state_mut().lab.playing = true;
    // Fixed steps of simulated time, independent of the test machine's speed.
    for _ in 0..60 {
        h.state_mut().lab.frame(1.0 / 60.0, web_time::Duration::from_secs(5));
        h.state_mut().lab.playing = false;
        h.run_steps(1);
        h.state_mut().lab.playing = true;
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    h.snapshot("scene_fig_3_4_15");
}

/// While a number field is being edited, keys go to it: no shortcut fires.
#[test]
fn typing_in_a_number_field_triggers_no_shortcut() {
    let mut h = harness();
    h.run_steps(1);
    let fields: Vec<_> = h.get_all_by_role(Role::SpinButton).collect();
    assert!(!fields.is_empty(), "sliders have number fields");
    fields[0].click();
    h.run_steps(2);
    assert!(h.ctx.egui_wants_keyboard_input(), "the number field is being edited");
    h.key_press(egui::Key::Space);
    h.key_press(egui::Key::C);
    h.run_steps(2);
    assert!(!h.state().lab.playing, "Space typed into the field did not start the sleigh");
}

/// The mass can be dragged along the blade on the canvas: held while dragged,
/// handed back to the spring on release.
#[test]
fn dragging_the_mass_on_the_canvas_moves_it_along_the_blade() {
    use chaplygin_sleigh::app::scene::Geometry;
    let mut h = harness();
    h.run_steps(2);
    let (start, along) = {
        let app = h.state();
        let o = app.lab.observe();
        let g = Geometry::new(&app.lab.sim().model().params, &o);
        let v = app.camera.to_view(g.mass);
        let c = app.scene_rect.center();
        let start = egui::pos2(c.x + v.0 as f32, c.y + v.1 as f32);
        // One world unit further along the blade (e1), on screen (y points down).
        let z = app.camera.zoom as f32;
        (start, egui::vec2(g.e1.0 as f32 * z, -g.e1.1 as f32 * z))
    };
    let r0 = h.state().lab.observe().r;
    h.drag_at(start);
    h.run_steps(1);
    for k in 1..=5 {
        h.hover_at(start + along * (k as f32 / 5.0));
        h.run_steps(1);
    }
    let held = h.state().lab.observe().r;
    assert!((held - (r0 + 1.0)).abs() < 0.05, "r followed the pointer: {r0} -> {held}");
    assert_eq!(*h.state().lab.sim().drive(), chaplygin_sleigh::sim::Drive::Held, "held while dragged");
    h.drop_at(start + along);
    h.run_steps(1);
    assert_eq!(*h.state().lab.sim().drive(), chaplygin_sleigh::sim::Drive::Spring, "back on the spring");
}

/// Damaged stored settings fall back to defaults field by field; nothing panics.
#[test]
fn damaged_settings_fall_back_to_defaults() {
    use chaplygin_sleigh::app::Settings;
    let mut s =
        Settings { speed: f64::NAN, trail_fade: -3.0, preset: Some("no-such-figure".into()), ..Settings::default() };
    s.camera.zoom = f64::INFINITY;
    let app = SleighApp::with_settings(s, false, "none".into());
    assert_eq!(app.lab.speed, 1.0);
    assert_eq!(app.trail_fade, 1.0);
    assert!(app.camera.zoom.is_finite());
    assert_eq!(app.lab.preset.as_deref(), Some(chaplygin_sleigh::sim::presets::DEFAULT_PRESET));
}

/// A click on the scene is a goal: the sleigh (free mode here) gets an actuator,
/// the controller plans and its predicted path exists; Escape cancels.
#[test]
fn clicking_the_scene_steers_there_and_escape_cancels() {
    let mut h = harness();
    h.run_steps(2);
    let (pos, world) = {
        let app = h.state();
        let c = app.scene_rect.center();
        let p = c + egui::vec2(160.0, -80.0);
        (p, app.camera.to_world(((p.x - c.x) as f64, (p.y - c.y) as f64)))
    };
    h.drag_at(pos);
    h.drop_at(pos);
    h.run_steps(1);
    h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    h.run_steps(1);
    let app = h.state();
    let ctl = app.lab.steer.as_ref().expect("the click set a goal");
    assert!((ctl.goal[0] - world.0).abs() < 1e-6 && (ctl.goal[1] - world.1).abs() < 1e-6);
    assert!(app.lab.driven().is_some(), "the mass got an actuator");
    assert!(ctl.prediction.as_ref().is_some_and(|p| p.points.len() > 10), "a predicted path to draw");
    assert!(h.query_by_label_contains("Steering to").is_some(), "the panel says where it steers");
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    assert!(h.state().lab.steer.is_none(), "Escape cancels");
}

/// The challenge: a ring on the sleigh's way is reached, the time is kept and
/// shown; a click-to-go run would not count.
#[test]
fn a_reached_challenge_keeps_its_best_time() {
    let mut h = harness();
    h.run_steps(1);
    let ahead = {
        let mut lab = chaplygin_sleigh::app::Lab::from_preset(chaplygin_sleigh::sim::presets::DEFAULT_PRESET);
        for _ in 0..30 {
            lab.frame(0.1, web_time::Duration::from_secs(5));
        }
        let o = lab.observe();
        [o.x, o.y]
    };
    h.get_by_label("Challenge").click();
    h.run_steps(1);
    assert!(h.state().lab.challenge.is_some());
    h.state_mut().lab.set_challenge(ahead);
    h.state_mut().lab.playing = true;
    for _ in 0..40 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let app = h.state();
    let took = app.lab.challenge.and_then(|c| c.done).expect("the ring was reached");
    assert!(took > 0.0 && took <= 3.0, "{took}");
    assert_eq!(app.lab.best_times, vec![took]);
    assert!(h.query_by_label_contains("Best times (s)").is_some());
}
