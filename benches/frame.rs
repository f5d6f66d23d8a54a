//! Frame benchmark: CPU time per frame of the app — simulation, UI, and GPU upload —
//! at 1x, 100x and 1000x with 10^3, 10^5 and 10^6 trail points. Prints figures,
//! asserts nothing about time. The GPU is Mesa's lavapipe here (set
//! VK_ICD_FILENAMES), so "upload" is the CPU cost of preparing and submitting the
//! new trail points and shapes, not GPU time. Also prints the web bundle's size
//! when `dist/` has been built.
//!
//! Run: `make bench` (or `cargo bench --bench frame`).

use std::io::Read;
use std::time::Instant;

use chaplygin_sleigh::app::{SleighApp, scene::viewport};
use chaplygin_sleigh::render::SceneRenderer;
use chaplygin_sleigh::sim::explore::ensemble::EnsembleSpec;
use chaplygin_sleigh::sim::scenario::whatif::Change;
use eframe::egui;
use egui_kittest::Harness;
use glam::{DVec2, Vec2};
use web_time::Duration;

const FRAMES: usize = 120;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    println!("frame time (median of {FRAMES} frames, ms): simulation | UI | GPU upload | total");
    for trail_points in [1_000usize, 100_000, 1_000_000] {
        for speed in [1.0, 100.0, 1000.0] {
            let (sim, ui, upload) = measure(trail_points, speed, false, 0);
            println!(
                "trail {trail_points:>9} points, speed {speed:>6}x: {sim:7.3} | {ui:7.3} | {upload:7.3} | {:7.3}",
                sim + ui + upload
            );
        }
    }
    // A "what if" twin doubles the integration and draws a second trail and sleigh.
    for speed in [1.0, 100.0] {
        let (sim, ui, upload) = measure(1_000, speed, true, 0);
        println!(
            "with a what-if twin, trail 1000, speed {speed:>6}x: {sim:7.3} | {ui:7.3} | {upload:7.3} | {:7.3}",
            sim + ui + upload
        );
    }
    // Ensembles: every member advanced in lockstep and drawn as a dot; from
    // 1,000 members on the app's worker threads (the frame places their rounds).
    for members in [100, 1_000, 10_000] {
        for speed in [1.0, 10.0] {
            let (sim, ui, upload) = measure(1_000, speed, false, members);
            println!(
                "ensemble of {members:>5}, speed {speed:>4}x: {sim:7.3} | {ui:7.3} | {upload:7.3} | {:7.3}{}",
                sim + ui + upload,
                if members == 10_000 && speed == 1.0 { " (target: 10,000 within 8 ms natively)" } else { "" }
            );
        }
    }
    steering_plans();
    bundle_size();
}

/// Click-to-go's re-plans per frame (60 frames a second for 20 s) on a
/// straight blade (fig-4.2.1, a goal 20 away) and a rotated one (fig-4.4.1: a
/// near goal, not pumped for, so its re-plans try the two-switch plans; and
/// its farthest seeded goal, pumped for, whose pump's next window is searched
/// for strokes while the first plays): planning time in each frame when a
/// whole re-plan (or window search) runs in the frame it falls due (before),
/// and when the scheduler spreads it over frames at 4 ms a frame (now).
fn steering_plans() {
    use chaplygin_sleigh::lab::steering::PLAN_BUDGET;
    use chaplygin_sleigh::lab::{FRAME_BUDGET, Lab};
    for (preset, goal) in [
        ("fig-4.2.1", DVec2::new(12.0, 16.0)),
        ("fig-4.4.1", DVec2::new(3.375, -3.866)),
        ("fig-4.4.1", DVec2::new(-20.921, -4.623)),
    ] {
        println!(
            "steering re-plans ({preset}, goal ({}, {}), 1200 frames at 60/s), planning ms per frame: median | 99th pct | max (its longest step); frames per re-plan: max",
            goal.x, goal.y
        );
        for (label, budget) in [
            ("whole re-plan in one frame (before)", Duration::from_secs(1)),
            ("spread, 4 ms a frame (now)", PLAN_BUDGET),
        ] {
            for speed in [1.0, 10.0, 100.0] {
                let mut lab = Lab::from_preset(preset);
                lab.set_plan_budget(budget);
                lab.set_speed(speed);
                lab.steer_to(goal).expect("steerable");
                let mut ms: Vec<f64> =
                    (0..1200).map(|_| lab.frame(1.0 / 60.0, FRAME_BUDGET).planning.as_secs_f64() * 1e3).collect();
                ms.sort_by(f64::total_cmp);
                let ctl = lab.steering().controller.as_ref();
                let frames = ctl.map_or(0, |c| c.plan_frames.iter().copied().max().unwrap_or(0));
                let strokes = ctl
                    .filter(|c| c.stroke_windows > 0)
                    .map(|c| format!("; {} pump windows of strokes, {:.1} ms searching", c.stroke_windows, c.stroke_ms))
                    .unwrap_or_default();
                println!(
                    "  {label:<36} speed {speed:>4}x: {:6.3} | {:6.3} | {:6.3} ({:5.3}); {frames}{strokes}",
                    ms[ms.len() / 2],
                    ms[ms.len() * 99 / 100],
                    ms[ms.len() - 1],
                    lab.plan_record().frame_max_step.as_secs_f64() * 1e3
                );
            }
        }
    }
}

fn measure(trail_points: usize, speed: f64, twin: bool, members: usize) -> (f64, f64, f64) {
    let mut h = Harness::builder().with_size(egui::vec2(1280.0, 800.0)).wgpu().build_eframe(|cc| SleighApp::new(cc));
    {
        let app = h.state_mut();
        app.lab.set_speed(speed);
        app.lab.playing = false; // the benchmark advances the simulation itself
        if twin {
            app.lab.start_twin(Change::FluidOff).expect("a valid twin");
        }
        if members > 0 {
            let spec = EnsembleSpec { n: members, ..EnsembleSpec::default() };
            app.lab.start_ensemble(spec).expect("a valid ensemble");
        }
        let mut trail = app.lab.main().trail();
        trail.min_distance = 0.0;
        for k in 0..trail_points {
            let a = k as f64 * 1e-3;
            trail.push((1.0 + a) * DVec2::from_angle(a), -1.0);
        }
    }
    h.run_steps(2);
    let upload_once = |app: &mut SleighApp| -> f64 {
        let Some(rs) = app.gpu.render_state.clone() else { return f64::NAN };
        let frame =
            viewport::scene_frame(&app.lab, &app.view.camera, app.view.trail_fade, Vec2::new(1960.0, 1160.0), 2.0);
        let t0 = Instant::now();
        let mut renderer = rs.renderer.write();
        if let Some(r) = renderer.callback_resources.get_mut::<SceneRenderer>() {
            r.prepare(&rs.device, &rs.queue, &frame);
        }
        rs.queue.submit(std::iter::empty());
        t0.elapsed().as_secs_f64() * 1e3
    };
    upload_once(h.state_mut()); // the pre-filled trail goes up once
    let (mut sim, mut ui, mut upload) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..FRAMES {
        let app = h.state_mut();
        app.lab.playing = true;
        let t0 = Instant::now();
        app.lab.frame(1.0 / 60.0, Duration::from_secs(1));
        sim.push(t0.elapsed().as_secs_f64() * 1e3);
        app.lab.playing = false;
        let t1 = Instant::now();
        h.step();
        ui.push(t1.elapsed().as_secs_f64() * 1e3);
        upload.push(upload_once(h.state_mut()));
    }
    (median(sim), median(ui), median(upload))
}

fn bundle_size() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/dist/chaplygin_sleigh_bg.wasm");
    let Ok(mut f) = std::fs::File::open(path) else {
        println!("bundle: dist/ not built (make web)");
        return;
    };
    let mut bytes = Vec::new();
    if f.read_to_end(&mut bytes).is_err() {
        return;
    }
    let gz = std::process::Command::new("gzip").arg("-9c").arg(path).output().map(|o| o.stdout.len()).unwrap_or(0);
    println!(
        "bundle: wasm {:.2} MB raw, {:.2} MB gzip (target <= 3 MB gzip)",
        bytes.len() as f64 / 1e6,
        gz as f64 / 1e6
    );
}
