//! The app as a user sees it, through egui_kittest: widgets found by label through
//! AccessKit, driven, and frames rendered with wgpu on the CPU (lavapipe).

use chaplygin_sleigh::app::{Action, SleighApp, actions::UiAction};
use chaplygin_sleigh::lab::command::LabCommand;
use eframe::egui;
use eframe::egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

/// Carries out an action as the app's own views would.
fn act(h: &mut Harness<'static, SleighApp>, a: Action) {
    let ctx = h.ctx.clone();
    h.state_mut().apply(a, &ctx);
}

fn harness() -> Harness<'static, SleighApp> {
    harness_of_height(800.0)
}

/// A taller window shows the whole side panel without scrolling.
fn harness_of_height(height: f32) -> Harness<'static, SleighApp> {
    harness_of_size(1280.0, height)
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
    h.state_mut().lab.set_speed(20.0);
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
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/scene.png")).unwrap();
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
        let v = app.view.camera.to_view(g.mass);
        let c = app.ui.scene_rect.center();
        let start = egui::pos2(c.x + v.x as f32, c.y + v.y as f32);
        // One world unit further along the blade (e1), on screen (y points down).
        let z = app.view.camera.zoom as f32;
        (start, egui::vec2(g.e1.x as f32 * z, -g.e1.y as f32 * z))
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
    use chaplygin_sleigh::app::Prefs;
    let mut s = Prefs::default();
    s.lab.speed = f64::NAN;
    s.lab.preset = Some("no-such-figure".into());
    s.view.trail_fade = -3.0;
    s.view.camera.zoom = f64::INFINITY;
    let app = SleighApp::with_prefs(s);
    assert_eq!(app.lab.speed(), 1.0);
    assert_eq!(app.view.trail_fade, 1.0);
    assert!(app.view.camera.zoom.is_finite());
    assert_eq!(app.lab.preset(), Some(chaplygin_sleigh::sim::scenario::presets::DEFAULT_PRESET));
}

/// A click on the scene is a goal: the sleigh (free mode here) gets an actuator,
/// the controller plans and its predicted path exists; Escape cancels.
#[test]
fn clicking_the_scene_steers_there_and_escape_cancels() {
    let mut h = harness();
    h.run_steps(2);
    let (pos, world) = {
        let app = h.state();
        let c = app.ui.scene_rect.center();
        let p = c + egui::vec2(-160.0, -80.0);
        (p, app.view.camera.to_world(glam::DVec2::new((p.x - c.x) as f64, (p.y - c.y) as f64)))
    };
    h.drag_at(pos);
    h.drop_at(pos);
    h.run_steps(1);
    // Budgets generous enough for a debug build under load (a whole re-plan in
    // this frame), as the frame's own budget here is.
    h.state_mut().lab.set_plan_budget(web_time::Duration::from_secs(5));
    h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    h.run_steps(1);
    let app = h.state();
    let ctl = app.lab.steering().controller.as_ref().expect("the click set a goal");
    assert!(ctl.goal.distance(world) < 1e-6);
    assert!(app.lab.driven().is_some(), "the mass got an actuator");
    assert!(ctl.prediction.as_ref().is_some_and(|p| p.points.len() > 10), "a predicted path to draw");
    assert!(h.query_by_label_contains("Steering to").is_some(), "the panel says where it steers");
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    assert!(h.state().lab.steering().controller.is_none(), "Escape cancels");
}

/// A click on a swimmer's scene steers it by its gait's mean: rotor-sleigh
/// keeps its drive (no actuator for its absent mass), the panel says what
/// click-to-go moves, and the rotor's mean moves off its start.
#[test]
fn clicking_a_swimmers_scene_steers_it_by_its_gaits_mean() {
    let mut h = harness();
    h.state_mut().lab.load_preset("rotor-sleigh");
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("This sleigh swims: click-to-go moves its gait's mean, rotor_drive.rate.mean")
            .is_some()
    );
    let pos = h.state().ui.scene_rect.center() + egui::vec2(-160.0, -80.0);
    h.drag_at(pos);
    h.drop_at(pos);
    h.run_steps(1);
    h.state_mut().lab.set_plan_budget(web_time::Duration::from_secs(5));
    let mut moved = 0.0f64;
    for _ in 0..100 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
        moved = moved.max(h.state().lab.sim().command().unwrap().abs());
    }
    h.run_steps(1);
    let app = h.state();
    assert!(app.lab.steering().controller.is_some(), "the click set a goal");
    assert!(app.lab.driven().is_none(), "no actuator for a mass it does not have");
    assert!(moved > 100.0, "the rotor's mean moved: at most {moved} rad/s off 0");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/steer-swimmer.png")).unwrap();
    assert!(h.query_by_label_contains("Steering to").is_some() || h.query_by_label_contains("Reached").is_some());
}

/// A far goal on the rotated blade: the controller pumps energy in first and the
/// panel says so; unticking "Pump energy in first" steers at once.
#[test]
fn a_far_goal_on_a_rotated_blade_pumps_first_and_the_panel_says_so() {
    use chaplygin_sleigh::sim::steer::Planner;
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-4.4.1".into())));
    h.state_mut().lab.set_plan_budget(web_time::Duration::from_secs(5));
    let far = glam::DVec2::new(-20.9, -4.6);
    act(&mut h, Action::Lab(LabCommand::SteerTo(far)));
    h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    h.run_steps(2);
    let until = h.state().lab.steering().controller.as_ref().and_then(|c| c.pump_until);
    assert!(until.is_some_and(|t| t > 20.0), "it pumps first: {until:?}");
    assert!(h.query_by_label_contains("Pumping energy in").is_some(), "the panel says it pumps");
    h.get_by_label("Pump energy in first").click();
    h.run_steps(2);
    assert_eq!(h.state().lab.steering().config.planner, Planner::Steer);
    act(&mut h, Action::Lab(LabCommand::SteerTo(far)));
    h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    h.run_steps(2);
    let ctl = h.state().lab.steering().controller.as_ref().expect("steering");
    assert!(ctl.pump_until.is_none() && ctl.prediction.is_some(), "off, it steers at once");
    assert!(h.query_by_label_contains("Pumping energy in").is_none());
}

/// The challenge: a ring on the sleigh's way is reached, the time is kept and
/// shown; a click-to-go run would not count.
#[test]
fn a_reached_challenge_keeps_its_best_time() {
    let mut h = harness_of_height(1400.0);
    h.run_steps(1);
    let ahead = {
        let mut lab = chaplygin_sleigh::lab::Lab::from_preset(chaplygin_sleigh::sim::scenario::presets::DEFAULT_PRESET);
        for _ in 0..30 {
            lab.frame(0.1, web_time::Duration::from_secs(5));
        }
        lab.observe().position()
    };
    h.get_by_label("Challenge").click();
    h.run_steps(1);
    assert!(h.state().lab.steering().challenge.is_some());
    h.state_mut().lab.set_challenge(ahead);
    h.state_mut().lab.playing = true;
    for _ in 0..40 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let app = h.state();
    let took = app.lab.steering().challenge.and_then(|c| c.done).expect("the ring was reached");
    assert!(took > 0.0 && took <= 3.0, "{took}");
    assert_eq!(app.lab.steering().best_times, vec![took]);
    assert!(h.query_by_label_contains("Best times (s)").is_some());
}

/// A link opens its scenario and the sliders show its values; a bad one opens
/// the default and a notice names the key and its range.
#[test]
fn a_link_opens_its_scenario_and_a_bad_one_says_why() {
    use chaplygin_sleigh::sim::scenario::presets;
    let mut h = harness();
    act(&mut h, Action::Ui(UiAction::OpenLink("preset=fig-4.2.1&A=3&eps=0&speed=4&zoom=25".into())));
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.lab.sim().model().params.A, 3.0);
    assert_eq!(app.lab.sim().model().params.eps, 0.0);
    assert_eq!((app.lab.speed(), app.view.camera.zoom), (4.0, 25.0));
    assert_eq!(app.lab.preset(), None, "an edited preset");
    let a = h.get_by_role_and_label(Role::Slider, "A");
    assert_eq!(a.accesskit_node().numeric_value(), Some(3.0), "the slider shows the link's A");

    act(&mut h, Action::Ui(UiAction::OpenLink("A=-1&eps=0".into())));
    h.run_steps(2);
    assert_eq!(h.state().lab.preset(), Some(presets::DEFAULT_PRESET));
    let notice = h.state().ui.notice.clone().expect("a notice");
    assert!(notice.contains("A: must be in [1e-6, 1e6], got -1"), "{notice}");
    assert!(h.query_by_label_contains("This link could not be opened").is_some(), "shown");
}

/// A link opens an orbit diagram and records a section, with their windows;
/// the link to what is then on screen carries both back.
#[test]
fn a_link_opens_an_orbit_diagram_and_a_section_and_copies_them_back() {
    let q =
        "preset=fig-3.4.7&view=orbit&orbit_x=k:0.5:2&orbit_count=5&orbit_t=150&section=p1:0:down&section_plane=r:r_dot";
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenLink(q.into())));
    h.run_steps(4);
    let app = h.state();
    assert!(app.ui.notice.is_none(), "{:?}", app.ui.notice);
    let orbit = app.lab.orbit().expect("the orbit diagram").spec;
    assert_eq!((orbit.x.target.key(), orbit.x.from, orbit.x.to, orbit.count, orbit.t_end), ("k", 0.5, 2.0, 5, 150.0));
    let section = app.lab.section().expect("the section").spec;
    assert_eq!((section.surface.column.name(), section.direction.name(), section.x.name()), ("p1", "down", "r"));
    assert!(app.ui.show_orbit && app.ui.show_section, "both windows are open");
    assert!(h.query_by_label_contains("Compute orbit").is_some());
    let link = h.state().current_link();
    assert_eq!((link.views.orbit, link.views.section), (Some(orbit), Some(section)));
    let back = link.to_query();
    assert!(back.contains("view=orbit&orbit_x=k:0.5:2") && back.contains("section=p1:0:down"), "{back}");
}

/// A swimmer's orbit diagram on the stroboscopic section, by link: across the
/// gait's amplitude (by its path), once a gait period; the window says so,
/// its columns fill in, and the link to what is on screen carries it back.
#[test]
fn a_swimmers_orbit_diagram_is_taken_once_a_gait_period() {
    let q = "preset=ellipse-swimmer&view=orbit&orbit_x=mode.driven.gait.amplitude:0.4:1.2&orbit_surface=phase:0\
             &orbit_y=u&orbit_transient=60&orbit_count=3&orbit_t=80";
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenLink(q.into())));
    h.run_steps(4);
    assert!(h.state().ui.notice.is_none(), "{:?}", h.state().ui.notice);
    let spec = h.state().lab.orbit().expect("the orbit diagram").spec;
    assert_eq!((spec.phase, spec.x.target.path().as_str()), (Some(0.0), "mode.driven.gait.amplitude"));
    assert!(h.query_by_label_contains("once a gait period, at phase").is_some());
    for _ in 0..50 {
        h.run_steps(1);
        if h.state().lab.orbit().is_some_and(|o| o.points.len() >= 30) {
            break;
        }
    }
    let orbit = h.state().lab.orbit().unwrap();
    assert!(orbit.points.len() >= 30 && orbit.failed.is_none(), "{} points, {:?}", orbit.points.len(), orbit.failed);
    assert!(orbit.points.iter().all(|p| p[1] > 0.0), "every column swims forward");
    let back = h.state().current_link().to_query();
    assert!(
        back.contains("orbit_surface=phase:0") && back.contains("orbit_x=mode.driven.gait.amplitude:0.4:1.2"),
        "{back}"
    );
}

/// rotor-sleigh's plate (0.25 by 0.1) opens zoomed in, by preset or by a
/// link without a zoom, so it is not a speck; a preset drawn large enough,
/// or a link's own zoom, keeps the zoom.
#[test]
fn a_small_body_opens_zoomed_in() {
    use chaplygin_sleigh::app::scene::MIN_BODY_POINTS;
    let mut h = harness();
    act(&mut h, Action::Ui(UiAction::OpenPreset("rotor-sleigh".into())));
    h.run_steps(3);
    assert_eq!(h.state().view.camera.zoom, MIN_BODY_POINTS / 0.25);
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/rotor-sleigh.png")).unwrap();
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-4.2.1".into())));
    assert_eq!(h.state().view.camera.zoom, MIN_BODY_POINTS / 0.25, "a large body keeps the zoom");
    act(&mut h, Action::Ui(UiAction::OpenLink("preset=elastic-rotor".into())));
    assert_eq!(h.state().view.camera.zoom, MIN_BODY_POINTS / 0.25);
    act(&mut h, Action::Ui(UiAction::OpenLink("preset=rotor-sleigh&zoom=20".into())));
    assert_eq!(h.state().view.camera.zoom, 20.0, "the link's own zoom");
}

/// "Copy link" gives a link that opens the same scenario, speed and view.
#[test]
fn copy_link_makes_a_link_to_what_is_on_screen() {
    use chaplygin_sleigh::sim::link::Link;
    let mut h = harness();
    h.state_mut().lab.load_preset("fig-4.4.1");
    h.state_mut().lab.set_speed(8.0);
    h.run_steps(1);
    h.get_by_label("Copy link").click();
    h.run_steps(2);
    let app = h.state();
    let query = app.ui.link.strip_prefix('?').expect("natively the link is its query");
    assert_eq!(Link::from_query(query).unwrap(), app.current_link());
    assert!(query.starts_with("preset=fig-4.4.1&"), "{query}");
    assert!(h.query_by_label_contains("link copied").is_some());
}

/// A scenario file is checked as the command line checks it: a bad one is
/// refused with the field's message and nothing changes; a good one opens.
#[test]
fn opening_a_scenario_file_validates_it() {
    use chaplygin_sleigh::app::platform::share::OpenedFile;
    use chaplygin_sleigh::sim::scenario::presets;
    let mut h = harness();
    h.run_steps(1);
    let before = h.state().lab.scenario().clone();
    let bad = before.to_json_pretty().replacen("\"A\": ", "\"A\": -", 1);
    act(&mut h, Action::Ui(UiAction::OpenFile(OpenedFile { name: "bad.json".into(), text: Ok(bad) })));
    h.run_steps(2);
    let notice = h.state().ui.notice.clone().expect("a notice");
    assert!(notice.starts_with("bad.json: params.A: must be in"), "{notice}");
    assert_eq!(h.state().lab.scenario(), &before, "nothing changed");
    let good = presets::find("fig-4.2.6").unwrap().scenario.to_json_pretty();
    act(&mut h, Action::Ui(UiAction::DismissNotice));
    act(&mut h, Action::Ui(UiAction::OpenFile(OpenedFile { name: "good.json".into(), text: Ok(good) })));
    h.run_steps(2);
    assert_eq!(h.state().lab.preset(), Some("fig-4.2.6"), "recognised as the preset it is");
    assert!(h.query_by_label_contains("opened good.json").is_some());
}

/// "What if": a twin with the fluid off runs in lockstep from the same state,
/// drifts apart, and has its own curves in the plots.
#[test]
fn the_what_if_twin_runs_beside_the_sleigh() {
    let mut h = harness_of_height(1400.0);
    h.run_steps(1);
    h.get_by_label("Start twin").click();
    h.run_steps(1);
    assert!(h.state().lab.twin().is_some(), "started");
    h.state_mut().lab.playing = true;
    for _ in 0..50 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let app = h.state();
    let twin = &app.lab.twin().unwrap().run;
    assert_eq!(twin.sim().t(), app.lab.t(), "in lockstep");
    assert_eq!(twin.sim().model().params.eps, 0.0);
    let (a, b) = (app.lab.observe(), twin.observe());
    assert!((a.x - b.x).hypot(a.y - b.y) > 0.01, "the fluid makes a difference");
    assert!(twin.history.len() > 100 && twin.trail().len() > 5, "plotted and drawn");
    assert!(h.query_by_label_contains("Twin (fluid off)").is_some());
    h.get_by_label("Stop twin").click();
    h.run_steps(1);
    assert!(h.state().lab.twin().is_none());
}

/// Holding the mass shows the circle the sleigh heads for; moving the mass moves it.
#[test]
fn holding_the_mass_shows_where_the_sleigh_heads() {
    use chaplygin_sleigh::sim::motion::limit::Limit;
    let mut h = harness();
    h.state_mut().lab.load_preset("fig-4.4.1");
    h.state_mut().lab.playing = true;
    for _ in 0..20 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    assert!(h.query_by_label_contains("heading for a circle").is_some(), "the panel says so");
    let Some(Limit::Circle { center: c0, .. }) = h.state().lab.hints().heading() else { panic!("a circle") };
    let r = h.state().lab.held_r().unwrap();
    h.get_by_role_and_label(Role::Slider, "r (target)").set_value_accesskit(r + 1.0);
    h.run_steps(1);
    h.state_mut().lab.playing = true;
    for _ in 0..20 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let Some(Limit::Circle { center: c1, .. }) = h.state().lab.hints().heading() else { panic!("a circle") };
    assert!(c0.distance(c1) > 0.05, "moving the mass moved the circle: {c0:?} -> {c1:?}");
}

/// The info panel (I) explains the model; the preset's note explains the figure.
#[test]
fn the_model_and_the_figure_are_explained() {
    let mut h = harness();
    h.run_steps(2);
    let note = chaplygin_sleigh::sim::scenario::explanations::for_preset(
        chaplygin_sleigh::sim::scenario::presets::DEFAULT_PRESET,
    )
    .unwrap();
    assert!(h.query_by_label_contains(&note[..40]).is_some(), "the default preset's note is shown");
    h.get_by_label("About this figure").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains(&note[..40]).is_none(), "and can be hidden");
    h.key_press(egui::Key::I);
    h.run_steps(2);
    assert!(h.state().ui.show_info);
    assert!(h.query_by_label_contains("knife-edge blade").is_some(), "the model is explained");
}

/// The past (t in [t_start, 0]) is computed backward from the initial conditions;
/// setting past to 0 removes it.
#[test]
fn the_past_trail_follows_the_time_span() {
    let mut h = harness();
    h.run_steps(1);
    let app = h.state();
    assert!(app.lab.scenario().t_start < 0.0);
    let past = app.lab.hints().past();
    assert!(past.len() > 100);
    assert_eq!(past[0].p, app.lab.observe().position(), "it starts at the initial pose");
    assert_eq!(past.last().unwrap().t, app.lab.scenario().t_start);
    act(&mut h, Action::Lab(LabCommand::SetSpan { past: 0.0, t_end: 100.0 }));
    h.run_steps(2);
    assert!(h.state().lab.hints().past().is_empty());
}

/// fig-4.2.4 opens with both of its futures: the sleigh keeps r = 1, the orange
/// twin moves the mass to 2; the r (target) slider reaches fig-4.4.3's −3√2.
#[test]
fn two_future_presets_open_with_their_twin_and_the_r_slider_reaches_every_preset() {
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-4.2.4".into())));
    h.run_steps(2);
    let twin = h.state().lab.twin().expect("the other future");
    assert_eq!(twin.run.sim().r_target(), Some(2.0));
    assert!(h.query_by_label_contains("Twin (mass moved by +1)").is_some());
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-4.4.3".into())));
    h.run_steps(2);
    let target = -3.0 * std::f64::consts::SQRT_2;
    h.get_by_role_and_label(Role::Slider, "r (target)").set_value_accesskit(target);
    h.run_steps(1);
    let got = h.state().lab.sim().r_target().unwrap();
    assert!((got - target).abs() < 1e-9, "the slider is not clamped short of {target}: {got}");
}

/// The parameter map: computed coarse to fine over frames, the running sleigh
/// marked; a click on a cell loads that cell's sleigh.
#[test]
fn a_parameter_map_fills_in_and_a_click_loads_its_cell() {
    let mut h = harness_of_height(1400.0);
    h.run_steps(1);
    h.get_by_label("Parameter map…").click();
    // The click, then the new window's sizing pass, then it is shown.
    h.run_steps(4);
    assert!(h.state().ui.show_map, "the window is open");
    h.get_by_label("Compute").click();
    for _ in 0..200 {
        h.run_steps(1);
        if h.state().lab.map().is_some_and(|m| m.complete()) {
            break;
        }
    }
    h.run_steps(2);
    assert!(h.state().lab.map().is_some_and(|m| m.complete()), "the map is done");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/parameter-map.png")).unwrap();
    assert!(h.query_by_label_contains("done (64 × 64)").is_some());
    let rect = chaplygin_sleigh::app::platform::test_hook::rect("map").expect("the map is drawn");
    // Cell (48, 16) of 64: three quarters across, a quarter up.
    let at = egui::pos2(rect.left() + rect.width() * 48.5 / 64.0, rect.bottom() - rect.height() * 16.5 / 64.0);
    h.drag_at(at);
    h.drop_at(at);
    h.run_steps(2);
    let p = h.state().lab.scenario().params;
    let alpha = -std::f64::consts::PI + 48.5 * std::f64::consts::TAU / 64.0;
    let a = -1.0 + 16.5 * 2.0 / 64.0;
    assert!((p.alpha - alpha).abs() < 1e-9 && (p.a - a).abs() < 1e-9, "the cell's sleigh: alpha {} a {}", p.alpha, p.a);
    assert_eq!(h.state().lab.preset(), None, "an edited scenario");

    // A box dragged from a quarter to three quarters across, the lower half up,
    // is recomputed over those ranges; Zoom out goes back.
    let whole = h.state().lab.map().unwrap().spec;
    let at = |fx: f32, fy: f32| egui::pos2(rect.left() + rect.width() * fx, rect.bottom() - rect.height() * fy);
    h.drag_at(at(0.25, 0.5));
    h.run_steps(1);
    h.hover_at(at(0.5, 0.25));
    h.run_steps(1);
    h.drop_at(at(0.75, 0.0));
    h.run_steps(2);
    let zoomed = h.state().lab.map().unwrap().spec;
    let (x, y) = (zoomed.x, zoomed.y);
    let pi = std::f64::consts::PI;
    assert!((x.from + pi / 2.0).abs() < 0.02 && (x.to - pi / 2.0).abs() < 0.02, "alpha {}..{}", x.from, x.to);
    assert!((y.from + 1.0).abs() < 0.01 && y.to.abs() < 0.01, "a {}..{}", y.from, y.to);
    assert_eq!(h.state().ui.map_form, zoomed, "the form shows the box");
    // While it computes, a progress bar says how far; Zoom out shows with the
    // box's first level (waited for: how many cells a frame does is the machine's).
    assert!(h.query_by_label_contains("/5376 cells").is_some(), "the progress bar");
    assert!(h.query_by_label_contains("cells/s").is_some(), "the pace under it");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/map-progress.png")).unwrap();
    for _ in 0..200 {
        if h.state().lab.map().is_some_and(|m| m.shown().is_some()) {
            break;
        }
        h.run_steps(1);
    }
    h.run_steps(1);
    h.get_by_label("Zoom out").click();
    h.run_steps(2);
    assert_eq!(h.state().lab.map().unwrap().spec, whole);
    // Cancel, once the picture is up (the window grows when it comes).
    for _ in 0..200 {
        if h.state().lab.map().is_some_and(|m| m.shown().is_some()) {
            break;
        }
        h.run_steps(1);
    }
    h.run_steps(1);
    if h.state().lab.map().unwrap().busy() {
        h.get_by_label("Cancel map").click();
        h.run_steps(2);
        let m = h.state().lab.map().unwrap();
        assert!(m.stopped(), "Cancel stops it: busy {} complete {} {:?}", m.busy(), m.complete(), m.cells());
        assert!(h.query_by_label_contains("stopped at").is_some());
    }
}

/// The orbit diagram: column by column over frames; a click loads the sleigh
/// of the column under the pointer.
#[test]
fn an_orbit_diagram_fills_in_and_a_click_loads_its_column() {
    use chaplygin_sleigh::sim::explore::orbit::COLUMNS;
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-3.4.7".into())));
    let mut spec = chaplygin_sleigh::sim::explore::orbit::OrbitSpec::default();
    (spec.transient, spec.count, spec.t_end) = (20.0, 5, 60.0);
    act(&mut h, Action::Ui(UiAction::SetOrbitForm(spec)));
    act(&mut h, Action::Ui(UiAction::ShowOrbit(true)));
    h.run_steps(3);
    h.get_by_label("Compute orbit").click();
    for _ in 0..400 {
        h.run_steps(1);
        if h.state().lab.orbit().is_some_and(|o| o.complete()) {
            break;
        }
    }
    h.run_steps(2);
    let orbit = h.state().lab.orbit().expect("an orbit diagram");
    assert!(orbit.complete() && orbit.points.len() >= COLUMNS, "{} points", orbit.points.len());
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/orbit-diagram.png")).unwrap();
    let columns: Vec<f64> = (0..COLUMNS).map(|c| spec.x_of(c)).collect();
    let rect = chaplygin_sleigh::app::platform::test_hook::rect("orbit").expect("the diagram is drawn");
    let at = rect.center();
    h.drag_at(at);
    h.drop_at(at);
    h.run_steps(2);
    let k = h.state().lab.scenario().params.k;
    assert!(columns.iter().any(|&x| (x - k).abs() < 1e-12), "k = {k} is a column's value");
    assert_eq!(h.state().lab.preset(), None);
}

/// The live Poincaré section: the running sleigh's crossings of r = 0 going up,
/// in the p1–p2 plane, where `sleigh section` puts them.
#[test]
fn the_live_section_records_the_crossings_sleigh_section_finds() {
    use chaplygin_sleigh::sim::explore::section::{Crossing, Surface, section};
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-3.4.7".into())));
    h.run_steps(1);
    h.get_by_label("Poincaré section…").click();
    h.run_steps(4);
    h.get_by_label("Record").click();
    h.run_steps(1);
    h.state_mut().lab.playing = true;
    for _ in 0..400 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let app = h.state();
    let s = app.lab.section().expect("recording");
    let t = app.lab.t();
    assert!(s.main.xy.len() >= 5, "{} crossings by t = {t}", s.main.xy.len());
    let scenario = app.lab.scenario();
    let exact =
        section(scenario, Surface::parse("r=0").unwrap(), Crossing::Up, s.main.t.len(), t, app.lab.tol()).unwrap();
    // Dense output against stepped-onto states: equal to the interpolant's accuracy.
    const DENSE: f64 = 1e-7;
    for ((tc, xy), e) in s.main.t.iter().zip(&s.main.xy).zip(&exact.samples) {
        assert!((tc - e.t).abs() < DENSE, "t {tc} vs {}", e.t);
        assert!(
            (xy[0] - e.obs.p1).abs() < DENSE && (xy[1] - e.obs.p2).abs() < DENSE,
            "{xy:?} vs {}, {}",
            e.obs.p1,
            e.obs.p2
        );
    }
    assert!(h.query_by_label_contains("crossings (0 of the twin)").is_some());
}

/// An ensemble from the panel: started with the sleigh, summarised in the panel.
#[test]
fn an_ensemble_starts_from_the_panel_and_runs_with_the_sleigh() {
    let mut h = harness_of_height(1600.0);
    h.run_steps(1);
    h.get_by_label("Start ensemble").click();
    h.run_steps(1);
    h.state_mut().lab.playing = true;
    for _ in 0..30 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let ens = h.state().lab.ensemble().expect("an ensemble");
    assert_eq!(ens.len(), 100, "the default: 100 members");
    assert!(ens.rows().iter().all(|r| r.t == h.state().lab.t()), "in lockstep");
    assert!(h.query_by_label_contains("Ensemble: 100 members").is_some());
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/ensemble.png")).unwrap();
    h.get_by_label("Stop ensemble").click();
    h.run_steps(1);
    assert!(h.state().lab.ensemble().is_none());
}

/// From 1,000 members the ensemble runs on the app's worker threads, and the
/// panel says so; the members follow the sleigh, a round behind at most.
#[test]
fn a_large_ensemble_runs_on_the_workers_and_the_panel_says_so() {
    use chaplygin_sleigh::sim::explore::ensemble::EnsembleSpec;
    let mut h = harness_of_height(1600.0);
    h.run_steps(2);
    let spec = EnsembleSpec { n: 1000, spread: EnsembleSpec::spread_from_link("p1:0.1").unwrap() };
    h.state_mut().lab.start_ensemble(spec).unwrap();
    assert!(h.state().lab.ensemble().unwrap().away().is_some(), "on the workers");
    // Waits on the rounds, not on a count of frames (a minute at most).
    h.state_mut().lab.playing = true;
    for _ in 0..60_000 {
        if h.state().lab.ensemble().unwrap().away().is_some_and(|(_, rounds)| rounds >= 3) {
            break;
        }
        h.state_mut().lab.frame(0.02, web_time::Duration::from_millis(5));
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let ens = h.state().lab.ensemble().unwrap();
    assert!(ens.away().unwrap().1 >= 3, "rounds came back");
    assert!(ens.t() > 0.0 && ens.t() <= h.state().lab.t());
    assert_eq!(ens.rows().len(), 1000);
    assert!(h.query_by_label_contains("Members run in").is_some(), "the panel says where");
}

/// The shape picker: a foil from the panel, its sliders change it live, the
/// sleigh keeps running; "Edit as polygon" and a vertex dragged in the scene
/// moves that vertex alone; a click on an edge adds one.
#[test]
fn a_foil_is_picked_and_an_outline_is_edited_in_the_scene() {
    use chaplygin_sleigh::app::scene::Geometry;
    use chaplygin_sleigh::sim::model::shape::Body;
    let mut h = harness_of_height(1600.0);
    h.run_steps(1);
    h.get_by_label("shape").click();
    h.run_steps(2);
    h.get_by_label("foil (NACA)").click();
    h.run_steps(3);
    let params = h.state().lab.sim().model().params;
    assert!(matches!(params.body.body(), Some(Body::Naca4(_))), "a foil");
    assert!(h.query_by_label("A").is_none(), "the ellipse's A slider is gone");
    h.get_by_role_and_label(Role::Slider, "thickness").set_value_accesskit(0.2);
    h.run_steps(2);
    let Some(Body::Naca4(n)) = h.state().lab.sim().model().params.body.body() else { panic!("a foil") };
    assert_eq!(n.thickness, Some(0.2));
    h.state_mut().lab.playing = true;
    for _ in 0..20 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    assert!(h.state().lab.sim().t() > 1.0 && h.state().lab.main().error.is_none(), "it runs");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/foil.png")).unwrap();

    h.get_by_label("Edit as polygon").click();
    h.run_steps(3);
    assert!(h.state().ui.edit_outline);
    let screen = |h: &Harness<'static, SleighApp>, k: usize| {
        let app = h.state();
        let p = app.lab.sim().model().params;
        let s = p.body.shaped().unwrap();
        let Body::Polygon(v) = &s.body else { panic!("a polygon") };
        let c = s.centroid.unwrap();
        let g = Geometry::new(&p, &app.lab.observe());
        let f1 = glam::DVec2::from_angle(g.body_angle);
        let d = glam::DVec2::new(v[k][0] - c[0], v[k][1] - c[1]);
        let w = g.centre + d.x * f1 + d.y * f1.perp();
        let at = app.view.camera.to_view(w);
        (app.ui.scene_rect.center() + egui::vec2(at.x as f32, at.y as f32), v.clone())
    };
    let (from, before) = screen(&h, 0);
    let (other_before, _) = screen(&h, 5);
    let to = from + egui::vec2(30.0, -20.0);
    h.drag_at(from);
    h.run_steps(1);
    h.hover_at(from + egui::vec2(15.0, -10.0));
    h.run_steps(1);
    h.drop_at(to);
    h.run_steps(2);
    let (moved, after) = screen(&h, 0);
    assert_eq!(after.len(), before.len());
    assert!(moved.distance(to) < 1.5, "the vertex follows the pointer: {moved:?} vs {to:?}");
    let (other, _) = screen(&h, 5);
    assert!(other.distance(other_before) < 0.05, "vertex 5 stays: {other:?} vs {other_before:?}");
    // A click on the middle of the longest edge adds a vertex there.
    let n = after.len();
    let k = (0..n).max_by(|&i, &j| {
        let len = |k: usize| screen(&h, k).0.distance(screen(&h, (k + 1) % n).0);
        len(i).total_cmp(&len(j))
    });
    let (a, _) = screen(&h, k.unwrap());
    let (b, _) = screen(&h, (k.unwrap() + 1) % n);
    assert!(a.distance(b) > 25.0, "an edge long enough to click its middle: {}", a.distance(b));
    h.drag_at(a + 0.5 * (b - a));
    h.drop_at(a + 0.5 * (b - a));
    h.run_steps(2);
    let (_, added) = screen(&h, 0);
    assert_eq!(added.len(), before.len() + 1, "a vertex was added");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/outline-edit.png")).unwrap();
}

/// Esc closes the window on top first, then the next, then the figure note, and
/// only then cancels steering; a click on the scene folds the note to its title.
#[test]
fn escape_closes_the_topmost_window_first_and_a_scene_click_folds_the_note() {
    let mut h = harness_of_height(1000.0);
    h.run_steps(2);
    assert!(h.state().ui.figure_note_open);
    act(&mut h, Action::Ui(UiAction::ToggleHelp));
    h.run_steps(2);
    act(&mut h, Action::Ui(UiAction::ShowMap(true)));
    h.run_steps(4);
    assert!(h.state().ui.show_help && h.state().ui.show_map);
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    let (help, map, note) = (h.state().ui.show_help, h.state().ui.show_map, h.state().view.show_figure_note);
    assert!(help && !map, "the map, opened last, is on top: help {help}, map {map}, note {note}");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(!h.state().ui.show_help);
    assert!(h.state().view.show_figure_note);
    // A drag on the scene (it pans): the note folds out of the way.
    let rect = h.state().ui.scene_rect;
    h.drag_at(rect.center() + egui::vec2(-100.0, 80.0));
    h.run_steps(1);
    h.hover_at(rect.center() + egui::vec2(-60.0, 60.0));
    h.run_steps(1);
    h.drop_at(rect.center() + egui::vec2(-40.0, 50.0));
    h.run_steps(2);
    assert!(!h.state().ui.figure_note_open, "folded");
    assert!(h.state().view.show_figure_note, "folded, not closed");
    assert!(h.query_by_label_contains("+ About fig-").is_some(), "its title stays");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(!h.state().view.show_figure_note, "Esc closes the note");
}

/// `embed=1`: the scene under one bar (play/pause, reset, preset, speed), no
/// panel, no plots. Presenter mode (P): everything 1.5× larger, the expert
/// panels hidden, a fullscreen button; P again leaves it.
#[test]
fn embed_and_presenter_modes_show_what_they_promise() {
    let mut h = harness();
    act(&mut h, Action::Ui(UiAction::OpenLink("preset=fig-4.2.1&embed=1".into())));
    h.run_steps(3);
    assert!(h.query_by_label("Copy link").is_none() && h.query_by_label("Start twin").is_none(), "no panel");
    assert!(h.query_by_label("Pause").or(h.query_by_label("Play")).is_some() && h.query_by_label("Reset").is_some());
    assert!(h.query_by_label_contains("Fullscreen").is_some(), "the bar's fullscreen button");
    let scene = h.state().ui.scene_rect;
    assert!(scene.width() >= 1279.0 && scene.height() > 700.0, "the scene fills the page: {scene:?}");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/embed.png")).unwrap();

    let mut h = harness_of_height(1000.0);
    h.run_steps(2);
    assert!(h.query_by_label("Copy link").is_some());
    h.key_press(egui::Key::P);
    h.run_steps(3);
    assert!(h.state().ui.page_mode.present);
    assert_eq!(h.ctx.zoom_factor(), 1.5);
    assert!(
        h.query_by_label("Copy link").is_none() && h.query_by_label("Start twin").is_none(),
        "expert panels hidden"
    );
    assert!(h.query_by_label_contains("Fullscreen").is_some() && h.query_by_label("Leave presenter mode").is_some());
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/presenter.png")).unwrap();
    assert!(h.state().current_link().to_query().contains("present=1"));
    h.key_press(egui::Key::P);
    h.run_steps(3);
    assert_eq!(h.ctx.zoom_factor(), 1.0);
    assert!(h.query_by_label("Copy link").is_some());
}

/// A window of any size (a phone's, a tablet's), paused.
fn harness_of_size(w: f32, h: f32) -> Harness<'static, SleighApp> {
    Harness::builder().with_size(egui::vec2(w, h)).wgpu().build_eframe(|cc| {
        let mut app = SleighApp::new(cc);
        app.lab.playing = false;
        app
    })
}

/// A phone (390×844): the scene fills the screen above a drawer of tabs,
/// collapsed until a tab is tapped; a tab's slider works; on touch every tab is
/// at least 44 points tall; a window fits the screen.
#[test]
fn a_phone_has_the_scene_and_a_drawer_of_tabs() {
    use chaplygin_sleigh::app::panel::layout::{Layout, TOUCH_TARGET, Tab};
    let mut h = harness_of_size(390.0, 844.0);
    h.state_mut().ui.touch = true;
    h.run_steps(3);
    assert_eq!(h.state().ui.layout, Layout::Narrow);
    let scene = h.state().ui.scene_rect;
    let share = scene.area() / (390.0 * 844.0);
    assert!(share > 0.85, "collapsed, the scene covers {:.0}% of the screen", share * 100.0);
    assert!(h.query_by_label("A").is_none() && h.query_by_label("Copy link").is_none(), "the drawer is collapsed");
    for t in ["Play", "Body", "Mass", "Fluid", "Steer", "Share"] {
        let r =
            chaplygin_sleigh::app::platform::test_hook::rect(&format!("tab {t}")).unwrap_or_else(|| panic!("tab {t}"));
        assert!(r.height() >= TOUCH_TARGET, "tab {t} is {} tall", r.height());
    }
    h.get_by_label("Body").click();
    h.run_steps(3);
    assert_eq!(h.state().ui.drawer, Some(Tab::Body));
    let a0 = h.state().lab.sim().model().params.A;
    h.get_by_role_and_label(Role::Slider, "A").set_value_accesskit(a0 + 1.0);
    h.run_steps(3);
    assert!((h.state().lab.sim().model().params.A - (a0 + 1.0)).abs() < 1e-9, "the drawer's A slider works");
    let open = h.state().ui.scene_rect;
    assert!(open.area() / (390.0 * 844.0) > 0.5, "open, the drawer takes less than half: {open:?}");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/phone-drawer.png")).unwrap();
    // The tab, not the tab's own "Body" heading.
    h.query_all_by_label("Body").next().unwrap().click();
    h.run_steps(2);
    assert_eq!(h.state().ui.drawer, None, "tapping the open tab folds it");
    // Raw presses and releases on a tab, as a touch screen sends them.
    let tab =
        |name: &str| chaplygin_sleigh::app::platform::test_hook::rect(&format!("tab {name}")).expect("tab").center();
    let press = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    // A slow phone's tap: the press in one frame, the release a second later
    // (past egui's 0.8 s for a click). The tab acts on the press, once.
    let at = tab("Mass");
    h.event(egui::Event::PointerMoved(at));
    h.event(press(at, true));
    h.run_steps(70);
    assert_eq!(h.state().ui.drawer, Some(Tab::Mass), "a press held past a click's time opens the tab");
    h.event(press(at, false));
    h.run_steps(2);
    assert_eq!(h.state().ui.drawer, Some(Tab::Mass), "its late release does not fold it again");
    // A press on the open tab folds it, once. eframe's web runner sends a
    // touch's press twice, in two frames (its `pointerdown`, then its
    // `touchstart`): the second is the same tap and must not open it again.
    let at = tab("Mass");
    h.event(egui::Event::PointerMoved(at));
    h.event(press(at, true));
    h.run_steps(1);
    h.event(press(at, true));
    h.run_steps(2);
    h.event(press(at, false));
    h.run_steps(2);
    assert_eq!(h.state().ui.drawer, None, "a press on the open tab folds the drawer");
    // A lesson on the phone: its window fits, the drawer opens on the control to try.
    act(&mut h, Action::Ui(UiAction::OpenLink("lesson=2&step=1".into())));
    h.run_steps(4);
    let lesson = h.ctx.memory(|m| m.area_rect(chaplygin_sleigh::app::windows::id("Lessons"))).expect("shown");
    assert!(lesson.width() <= 390.0 && lesson.max.y <= 844.0, "the lesson fits: {lesson:?}");
    assert_eq!(h.state().ui.drawer, Some(Tab::Fluid), "the drawer shows eps, the control to try");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/phone-lesson.png")).unwrap();
    act(&mut h, Action::Ui(UiAction::ToggleLessons));
    // About the model fits the phone.
    act(&mut h, Action::Ui(UiAction::ToggleInfo));
    h.run_steps(4);
    let about = h.ctx.memory(|m| m.area_rect(chaplygin_sleigh::app::windows::id("About the model"))).expect("shown");
    assert!(about.width() <= 390.0 && about.min.x >= 0.0 && about.max.y <= 844.0, "the window fits: {about:?}");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/phone-about.png")).unwrap();
}

/// A tablet (768×1024): the side panel folds away and comes back.
#[test]
fn a_tablets_side_panel_folds_away_and_back() {
    let mut h = harness_of_size(768.0, 1024.0);
    h.run_steps(3);
    assert_eq!(h.state().ui.layout, chaplygin_sleigh::app::panel::layout::Layout::Tablet);
    let with_panel = h.state().ui.scene_rect.width();
    h.get_by_label("Hide").click();
    h.run_steps(3);
    let folded = h.state().ui.scene_rect.width();
    assert!(folded >= 767.0 && with_panel < 500.0, "folded: the scene is {folded} wide, was {with_panel}");
    h.get_by_label("Controls").click();
    h.run_steps(3);
    assert_eq!(h.state().ui.scene_rect.width(), with_panel, "back");
}

/// A lesson link opens its step (its scenario, the window, the control to try
/// highlighted); Next moves on and the link follows.
#[test]
fn lessons_open_from_a_link_and_step_on() {
    use chaplygin_sleigh::app::windows::lessons;
    let mut h = harness_of_height(1000.0);
    act(&mut h, Action::Ui(UiAction::OpenLink("lesson=2&step=1".into())));
    h.run_steps(3);
    assert_eq!(h.state().ui.notice, None);
    let step = lessons::step(lessons::LessonStep { lesson: 1, step: 0 }).unwrap();
    let expected = chaplygin_sleigh::sim::link::Link::from_query(&step.link).unwrap();
    assert_eq!(h.state().lab.scenario(), &expected.scenario, "the step's scenario");
    assert!(h.query_by_label_contains("Step 1 of").is_some(), "the lesson window");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/lesson.png")).unwrap();
    h.get_by_label("Next").click();
    h.run_steps(3);
    assert_eq!(h.state().ui.lesson, Some(lessons::LessonStep { lesson: 1, step: 1 }));
    assert!(h.state().current_link().to_query().ends_with("lesson=2&step=2"));
    h.key_press(egui::Key::OpenBracket);
    h.run_steps(2);
    assert_eq!(h.state().ui.lesson, Some(lessons::LessonStep { lesson: 1, step: 0 }), "[ goes back");
    act(&mut h, Action::Ui(UiAction::OpenLink("lesson=9".into())));
    h.run_steps(2);
    let notice = h.state().ui.notice.clone().unwrap_or_default();
    assert!(notice.contains("lesson: 1 to"), "a lesson that is not there is named: {notice}");
}

/// The Race button lays a course of numbered gates and starts the clock by hand.
#[test]
fn the_race_button_lays_a_course_and_starts_the_clock() {
    let mut h = harness_of_height(1400.0);
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-4.2.1".into())));
    h.run_steps(2);
    h.get_by_label("Race").click();
    h.run_steps(3);
    let race = h.state().lab.steering().race.clone().expect("a race");
    assert_eq!(race.gates.len(), chaplygin_sleigh::lab::race::GATES);
    assert!(h.state().lab.playing, "the clock runs");
    assert!(h.query_by_label_contains("By hand: gate 1 of 3").is_some());
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/race.png")).unwrap();
    h.get_by_label("End race").click();
    h.run_steps(2);
    assert!(h.state().lab.steering().race.is_none());
}

/// Tab moves the keyboard through the panel's controls, with a ring round the
/// one that has it; arrows move a focused slider.
#[test]
fn tab_walks_the_controls_with_a_visible_ring() {
    let mut h = harness();
    h.run_steps(2);
    let mut seen = std::collections::HashSet::new();
    for _ in 0..8 {
        h.key_press(egui::Key::Tab);
        h.run_steps(1);
        seen.insert(h.ctx.memory(|m| m.focused()).expect("a control has the keyboard"));
    }
    assert!(seen.len() >= 6, "Tab moves on: {} controls", seen.len());
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/focus.png")).unwrap();
}

/// Route mode (W): taps on the scene become waypoints of one route; off, a tap
/// is a new single goal again.
#[test]
fn route_mode_turns_taps_into_waypoints() {
    let mut h = harness();
    act(&mut h, Action::Ui(UiAction::OpenPreset("fig-4.2.1".into())));
    h.run_steps(1);
    h.key_press(egui::Key::W);
    h.run_steps(1);
    assert!(h.state().ui.route_mode);
    for goal in [glam::DVec2::new(4.0, 2.0), glam::DVec2::new(6.0, -2.0), glam::DVec2::new(2.0, -5.0)] {
        act(&mut h, Action::Lab(LabCommand::SteerTo(goal)));
    }
    assert_eq!(h.state().lab.steering().route.len(), 2, "one goal steered to, two waiting");
    h.key_press(egui::Key::W);
    h.run_steps(1);
    act(&mut h, Action::Lab(LabCommand::SteerTo(glam::DVec2::new(1.0, 1.0))));
    assert!(h.state().lab.steering().route.is_empty(), "a single goal ends the route");
}

/// Issue 27's controls: every number beyond the ideal fluid has a slider in its
/// group, and moving it changes the running sleigh's parameters (or, for the
/// rotor's initial state, the scenario).
#[test]
fn the_controls_beyond_the_ideal_fluid_change_the_scenario() {
    let mut h = harness_of_height(2400.0);
    h.state_mut().lab.load_preset("rotor-sleigh");
    h.run_steps(3);
    assert!(h.query_by_label_contains("Linear drag resists").is_some(), "the drag says what it means");
    assert!(h.query_by_label_contains("Quadratic drag grows").is_some());
    for (label, value) in [("drag ω", 0.7), ("drag² f1", 0.3), ("rotor k", 0.25), ("rotor c", 0.05)] {
        h.get_by_role_and_label(Role::Slider, label).set_value_accesskit(value);
        h.run_steps(2);
    }
    let p = h.state().lab.sim().model().params;
    assert_eq!((p.drag.linear[0], p.drag.quadratic[1], p.rotor.k, p.rotor.c), (0.7, 0.3, 0.25, 0.05));
    h.get_by_role_and_label(Role::Slider, "ψ'0").set_value_accesskit(2.0);
    h.run_steps(2);
    assert_eq!(h.state().lab.scenario().initial.psi_dot, 2.0, "the rotor's initial rate is an initial condition");
    // The track is the mass's: on a sleigh with a mass it moves where the mass sits.
    h.state_mut().lab.load_preset("fig-3.4.15");
    h.run_steps(3);
    assert!(h.query_by_label("ψ0").is_none(), "no rotor, no rotor state to set");
    assert!(h.query_by_label("track β").is_none(), "the track's section is folded on the blade line");
    h.get_by_label("Track and damper").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "track β").set_value_accesskit(1.0);
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "damper c").set_value_accesskit(0.4);
    h.run_steps(2);
    let p = h.state().lab.sim().model().params;
    assert_eq!((p.track.angle, p.c), (1.0, 0.4));
}

/// The rotor's wheel: its spoke turns with psi, and the track is drawn.
#[test]
fn the_rotors_spoke_turns_and_the_track_is_a_rail() {
    use chaplygin_sleigh::app::scene::{DARK, sleigh_shapes};
    let s = chaplygin_sleigh::sim::scenario::presets::find("rotor-sleigh").unwrap().scenario;
    let mut h = harness();
    h.state_mut().lab.load_preset("rotor-sleigh");
    let o0 = h.state().lab.observe();
    let pal = DARK;
    let shapes = |o| sleigh_shapes(&s.params, &o, false, glam::DVec2::ZERO, 100.0, &pal);
    let turned = chaplygin_sleigh::sim::Observables { psi: o0.psi + 1.0, ..o0 };
    let (a, b) = (shapes(o0), shapes(turned));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).filter(|(x, y)| x != y).count() == 1, "only the spoke moves with psi");
    // Played, the rotor turns in the page too: psi moves.
    h.state_mut().lab.playing = true;
    for _ in 0..5 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    assert!((h.state().lab.observe().psi - o0.psi).abs() > 0.1, "the rotor turned");
    h.run_steps(2);
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/rotor.png")).unwrap();
    let mut p = s.params;
    p.m = 0.5;
    let plain = sleigh_shapes(&p, &o0, false, glam::DVec2::ZERO, 100.0, &pal).len();
    p.track.angle = 1.0;
    assert_eq!(sleigh_shapes(&p, &o0, false, glam::DVec2::ZERO, 100.0, &pal).len(), plain + 1, "a rail");
}

/// The held-mass circle is MODEL.md's closed form for the ideal fluid: with
/// drag or a rotor the panel says why it is hidden, and none is predicted.
#[test]
fn the_held_mass_circle_is_hidden_where_it_does_not_apply() {
    let mut h = harness();
    h.state_mut().lab.load_preset("ellipse-swimmer");
    h.run_steps(2);
    assert!(h.query_by_label_contains("The held-mass circle is hidden: with drag").is_some());
    h.state_mut().lab.load_preset("fig-4.4.1");
    let mut p = h.state().lab.sim().model().params;
    p.rotor.J = 0.1;
    act(&mut h, Action::Lab(LabCommand::SetParams(p)));
    h.run_steps(2);
    assert!(h.query_by_label_contains("The held-mass circle is hidden: a rotor").is_some());
    h.state_mut().lab.load_preset("elastic-rotor");
    h.state_mut().lab.playing = true;
    for _ in 0..5 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    assert!(h.state().lab.hints().heading().is_none());
    let last = h.state().lab.main().history.back().copied().unwrap();
    assert!(last.work != 0.0 && last.dissipated > 0.0, "the energy plot has work and dissipated to draw");
}

/// Swimming by hand: with the mass on a gait, holding → raises its mean (the
/// bias) and ↑ its amplitude, live; the panel's gait sliders set it too.
#[test]
fn swimming_by_hand_moves_the_gaits_bias_and_amplitude() {
    let mut h = harness_of_height(1400.0);
    h.state_mut().lab.load_preset("ellipse-swimmer");
    h.run_steps(2);
    let g0 = *h.state().lab.sim().gait().expect("the swimmer follows a gait");
    for key in [egui::Key::ArrowRight, egui::Key::ArrowUp] {
        h.key_down(key);
        h.run_steps(10);
        h.key_up(key);
        h.run_steps(1);
    }
    let g1 = *h.state().lab.sim().gait().expect("still a gait");
    assert!(g1.mean > g0.mean + 0.05, "→ raised the bias: {} -> {}", g0.mean, g1.mean);
    assert!(g1.amplitude > g0.amplitude + 0.05, "↑ raised the amplitude: {} -> {}", g0.amplitude, g1.amplitude);
    assert_eq!((g1.period, g1.phase), (g0.period, g0.phase));
    let Some(saved) = chaplygin_sleigh::sim::scenario::extra::mass_gait(h.state().lab.scenario()).copied() else {
        panic!("the scenario keeps the gait")
    };
    assert_eq!(saved, g1, "a link or a reset keeps what the hand set");
    h.get_by_role_and_label(Role::Slider, "gait period").set_value_accesskit(5.0);
    h.run_steps(2);
    assert_eq!(h.state().lab.sim().gait().unwrap().period, 5.0);
    // A scheduled sleigh starts a gait from the checkbox.
    h.state_mut().lab.load_preset("fig-4.2.1");
    h.run_steps(2);
    assert!(h.query_by_label_contains("A gait runs from t = 0").is_some(), "a sleigh with a past says why not");
    h.state_mut().lab.load_preset("fig-4.2.6");
    h.run_steps(2);
    assert!(h.state().lab.sim().gait().is_none());
    assert!(h.query_by_role_and_label(Role::Slider, "gait mean").is_none());
    h.get_by_label("swim by a gait").click();
    h.run_steps(2);
    assert!(h.state().lab.sim().gait().is_some());
    assert!(h.query_by_role_and_label(Role::Slider, "gait mean").is_some());
    h.get_by_label("swim by a gait").click();
    h.run_steps(2);
    assert!(h.state().lab.sim().gait().is_none(), "and stops it");
}

/// The phone drawer's Mass tab has the gait's controls.
#[test]
fn the_phone_drawer_shows_the_gait_controls() {
    let mut h = harness_of_size(390.0, 844.0);
    h.state_mut().ui.touch = true;
    h.state_mut().lab.load_preset("ellipse-swimmer");
    h.run_steps(3);
    h.get_by_label("Mass").click();
    h.run_steps(3);
    for label in ["gait mean", "gait amplitude", "gait period", "gait phase"] {
        assert!(h.query_by_role_and_label(Role::Slider, label).is_some(), "{label} in the drawer");
    }
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/phone-gait.png")).unwrap();
}

/// The swim readout: a dissipative swimmer's limit cycle, as `sleigh cycle`
/// finds it, and the running sleigh's mean speed over its last gait period,
/// which settles onto it.
#[test]
fn the_swim_readout_settles_on_the_cycles_mean_speed() {
    let mut h = harness_of_height(1400.0);
    h.state_mut().lab.load_preset("ellipse-swimmer");
    act(&mut h, Action::Lab(LabCommand::SetSpeed(50.0)));
    h.state_mut().lab.playing = true;
    // 0.1 s of real time at 50x is 5 s of the sleigh's: 300 s in all.
    for _ in 0..60 {
        h.state_mut().lab.frame(0.1, web_time::Duration::from_secs(5));
    }
    h.state_mut().lab.playing = false;
    h.run_steps(2);
    let Some(Ok(swim)) = h.state().lab.hints().swim().cloned() else { panic!("a cycle for the swimmer") };
    // sleigh cycle --preset ellipse-swimmer (rtol 1e-12): mean_u 0.5064255777643863.
    assert!((swim.mean_u - 0.5064255777643863).abs() < 1e-6, "{}", swim.mean_u);
    assert_eq!(swim.radius, None, "it swims straight");
    let live = chaplygin_sleigh::app::panel::beyond::last_period_mean_u(&h.state().lab, swim.period).unwrap();
    assert!((live - swim.mean_u).abs() < 0.01 * swim.mean_u, "the running mean {live} settles on {}", swim.mean_u);
    assert!(h.query_by_label("swim: mean u (cycle)").is_some() && h.query_by_label("mean u, last period").is_some());
    assert!(swim.orbit.len() > 10, "the cycle's loop for the (u, ω) plot");
    h.render().unwrap().save(concat!(env!("CARGO_TARGET_TMPDIR"), "/swimmer.png")).unwrap();
    // A sleigh that does not dissipate has no readout (nothing attracts).
    h.state_mut().lab.load_preset("fermi");
    h.run_steps(2);
    assert!(h.state().lab.hints().swim().is_none());
}

/// A map over the swimmer's gait: its mean speed over the gait's amplitude
/// and period, the gait's numbers named by path in the window.
#[test]
fn a_map_of_the_mean_speed_over_the_gaits_amplitude_and_period() {
    use chaplygin_sleigh::sim::explore::map::{Axis, MapSpec};
    use chaplygin_sleigh::sim::explore::sweep::{Observable, Target};
    use chaplygin_sleigh::sim::scenario::extra::{GAIT, GaitId};
    let mut h = harness_of_height(1400.0);
    h.state_mut().lab.load_preset("ellipse-swimmer");
    h.run_steps(1);
    let gait = |name| Target::MassGait(GaitId::named(GAIT, name));
    let spec = MapSpec {
        x: Axis { target: gait("amplitude"), from: 0.2, to: 1.2 },
        y: Axis { target: gait("period"), from: 1.5, to: 5.0 },
        observe: Observable::parse_list("mean_u").unwrap()[0],
        t_end: 60.0,
    };
    act(&mut h, Action::Lab(LabCommand::OpenMap(spec)));
    act(&mut h, Action::Ui(UiAction::ShowMap(true)));
    for _ in 0..400 {
        h.run_steps(1);
        if h.state().lab.map().and_then(|m| m.shown()).is_some_and(|g| g.n >= 16) {
            break;
        }
    }
    let g = h.state().lab.map().and_then(|m| m.shown()).expect("a level is shown").clone();
    let finite: Vec<f64> = g.values.iter().copied().filter(|v| v.is_finite()).collect();
    assert_eq!(finite.len(), g.values.len(), "every cell swims");
    let (lo, hi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(lo > 0.0 && hi > 2.0 * lo, "the mean speed grows with the stroke: {lo} .. {hi}");
    assert!(h.query_by_label_contains("mean_u over mode.driven.gait.amplitude × mode.driven.gait.period").is_some());
}

/// Where eframe clears each frame to the panels' colour (it asks the app for
/// its clear colour), the panels fill nothing and the clear shows through;
/// where nothing asks (this harness clears to nothing), they fill as always.
/// The scene paints its own background either way.
#[test]
fn the_panels_leave_their_fill_to_the_frames_clear() {
    use eframe::App;
    let mut h = harness();
    h.run_steps(2);
    // The side panel's margin beside the scroll area, and the scene.
    let (panel, scene) = ((296, 420), (1100, 420));
    let filled = h.render().expect("renders");
    let fill = h.ctx.global_style().visuals.panel_fill;
    assert_eq!(filled.get_pixel(panel.0, panel.1).0, fill.to_array(), "the panel fills itself");
    assert_eq!(filled.get_pixel(scene.0, scene.1).0, [14, 17, 24, 255], "the scene's background");
    let clear = h.state().clear_color(&h.ctx.global_style().visuals);
    assert_eq!(clear, fill.to_normalized_gamma_f32(), "eframe clears to the panels' colour");
    h.run_steps(2);
    let cleared = h.render().expect("renders");
    assert_eq!(cleared.get_pixel(panel.0, panel.1).0, [0; 4], "the panel leaves it to the clear");
    assert_eq!(cleared.get_pixel(scene.0, scene.1).0, [14, 17, 24, 255], "the scene still paints its background");
}
