//! The simulation core against closed forms, invariants, the dissertation's own
//! equations and an independent derivation. Every tolerance is named.

mod common;

use chaplygin_sleigh::sim::model::dynamics::{N, Vector, slot};
use chaplygin_sleigh::sim::model::held_mass::{Heading, HeldMotion, heading};
use chaplygin_sleigh::sim::motion::simulation::Direction;
use chaplygin_sleigh::sim::motion::trajectory::{RunOptions, Sampling, run_with};
use chaplygin_sleigh::sim::scenario::{Driven, Grid, Samples};
use chaplygin_sleigh::sim::{
    Drive, Initial, Mode, Model, Params, Scenario, Schedule, Simulation, Tolerance, run, scenario::presets,
};

/// Free mode conserves energy: relative drift over t in [0, 2000] at rtol 1e-12.
const ENERGY_DRIFT_FREE: f64 = 1e-10;
/// Agreement with closed forms at rtol 1e-12.
const CLOSED_FORM: f64 = 1e-9;
/// Two formulations of the same equations, one differentiated by finite differences.
const FORMULATIONS: f64 = 1e-6;
/// Term-by-term agreement with (2.2.4): rounding only.
const TERM_BY_TERM: f64 = 1e-12;
/// Driven mode: E(t) - E(0) = W(t), relative to the energy scale.
const WORK_BALANCE: f64 = 1e-9;
/// Global error of samples over [0, 200] at rtol 1e-9 (the error grows with time).
const SAMPLE_ACCURACY: f64 = 1e-6;
/// Interpolation error of the dense output in units of the step's error scale:
/// measured up to ~8.5, which is why whole runs stop at samples.
const DENSE_LOCAL: f64 = 20.0;
/// The step ends' true local error in the same units: the controller keeps its
/// 5th-order *estimate* below 1, the true error lands near it (measured up to 1.23).
const STEP_END_LOCAL: f64 = 2.0;
/// Velocity across the blade, from finite differences of the trajectory.
const BLADE: f64 = 1e-6;

const TIGHT: Tolerance = Tolerance::new(1e-12, 1e-14);

fn grid(from: f64, to: f64, every: f64) -> Option<Samples> {
    Some(Samples::Grid(Grid { from, to, every }))
}

fn scenario(
    params: Params,
    initial: Initial,
    mode: Mode,
    t_start: f64,
    t_end: f64,
    samples: Option<Samples>,
) -> Scenario {
    let s = Scenario { params, initial, mode, rotor_drive: Default::default(), t_start, t_end, samples };
    s.validate().expect("test scenario is valid");
    s
}

fn initial(p1: f64, p2: f64, r: f64) -> Initial {
    Initial { p1, p2, r, ..Initial::REST }
}

use common::Rng;

#[test]
fn free_mode_conserves_energy_over_2000() {
    for name in ["fig-3.4.6", "fig-3.4.7", "fig-3.4.11", "fig-3.4.15", "fig-3.4.18"] {
        let mut s = presets::find(name).unwrap().scenario;
        s.t_start = 0.0;
        s.t_end = 2000.0;
        s.samples = grid(0.0, 2000.0, 5.0);
        let traj = run(&s, TIGHT).unwrap();
        let e0 = traj.samples[0].obs.energy;
        let drift = traj.samples.iter().map(|x| ((x.obs.energy - e0) / e0).abs()).fold(0.0, f64::max);
        println!("{name}: relative energy drift {drift:.2e} over [0, 2000], {} evaluations", traj.stats.evaluations);
        assert!(drift <= ENERGY_DRIFT_FREE, "{name}: drift {drift:e}");
        for x in &traj.samples {
            assert!(x.obs.constraint.abs() < 1e-15 * (1.0 + x.obs.u.abs()));
        }
    }
}

/// The integrated path of P never moves across the blade: finite differences of the
/// sampled positions (not the right-hand side) are along e1.
#[test]
fn blade_constraint_holds_along_the_trajectory() {
    let base = presets::find("fig-3.4.18").unwrap().scenario;
    let d = 1e-4;
    let times: Vec<f64> =
        (-10..=10).flat_map(|k| [k as f64 * 15.0 - d, k as f64 * 15.0, k as f64 * 15.0 + d]).collect();
    let s = Scenario { samples: Some(Samples::Times(times)), ..base };
    let traj = run(&s, TIGHT).unwrap();
    for w in traj.samples.chunks(3) {
        let (a, m, b) = (&w[0].obs, &w[1].obs, &w[2].obs);
        let (vx, vy) = ((b.x - a.x) / (2.0 * d), (b.y - a.y) / (2.0 * d));
        let across = -vx * m.theta.sin() + vy * m.theta.cos();
        let along = vx * m.theta.cos() + vy * m.theta.sin();
        assert!(across.abs() < BLADE, "t = {}: velocity across the blade {across:e}", w[1].t);
        assert!((along - m.u).abs() < BLADE, "t = {}: along {along} vs u {}", w[1].t, m.u);
    }
}

/// Bloch's classical sleigh: u = V tanh(kappa (t - t0)), omega = w sech(kappa (t - t0)).
#[test]
fn classical_sleigh_matches_its_closed_form() {
    let p =
        Params { M: 2.0, A: 1.5, B: 1.0, a: 0.3, b: 0.0, alpha: 0.0, m: 0.0, k: 1.0, eps: 0.0, ..Params::default() };
    let (w0, u0) = (0.8, -0.3);
    let model = Model::new(p);
    let i_p = p.M * (p.A * p.A + p.B * p.B) / 4.0 + p.M * p.a * p.a;
    let y0 = model.state_from_velocities(&Drive::Held, (0.0, 0.0, 0.0), 0.0, w0, u0, 0.0, 0.0);
    let e = 0.5 * (i_p * w0 * w0 + p.M * u0 * u0);
    let v = (2.0 * e / p.M).sqrt();
    let kappa = p.a * p.M * v / i_p;
    let t0 = -(u0 / v).atanh() / kappa;
    let w_max = w0.signum() * v * (p.M / i_p).sqrt();
    let s = scenario(p, initial(y0[slot::P1], y0[slot::P2], 0.0), Mode::Free, -40.0, 40.0, grid(-40.0, 40.0, 0.25));
    let traj = run(&s, TIGHT).unwrap();
    for x in &traj.samples {
        let z = kappa * (x.t - t0);
        assert!((x.obs.u - v * z.tanh()).abs() < CLOSED_FORM, "u at t = {}", x.t);
        assert!((x.obs.omega - w_max / z.cosh()).abs() < CLOSED_FORM, "omega at t = {}", x.t);
    }
}

/// No offsets, m = 0, alpha = 0: c = 0, so the sleigh runs uniformly on a circle of
/// radius u / omega from the start (fluid on).
#[test]
fn no_offsets_give_an_exact_circle() {
    let p = Params { a: 0.0, b: 0.0, m: 0.0, ..Params::default() };
    let s = scenario(p, initial(0.7, 1.3, 0.0), Mode::Free, -50.0, 50.0, grid(-50.0, 50.0, 0.5));
    let traj = run(&s, TIGHT).unwrap();
    let o0 = traj.samples.iter().find(|x| x.t == 0.0).unwrap().obs;
    let radius = o0.u / o0.omega;
    let centre = (o0.x - radius * o0.theta.sin(), o0.y + radius * o0.theta.cos());
    for x in &traj.samples {
        assert!((x.obs.omega - o0.omega).abs() < CLOSED_FORM && (x.obs.u - o0.u).abs() < CLOSED_FORM);
        let dist = ((x.obs.x - centre.0).powi(2) + (x.obs.y - centre.1).powi(2)).sqrt();
        assert!((dist - radius.abs()).abs() < CLOSED_FORM, "t = {}: off the circle by {:e}", x.t, dist - radius.abs());
    }
}

/// With the mass held (m = 0 here), the integrator reproduces MODEL.md's closed form
/// xi(t) on random configurations, fluid and offsets and rotated blades included.
#[test]
fn held_mass_matches_the_closed_form() {
    let mut rng = Rng(0x5eed_1234);
    for case in 0..20 {
        let p = Params { m: 0.0, ..rng.params() };
        let (w0, u0) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        let model = Model::new(p);
        let y0 = model.state_from_velocities(&Drive::Held, (0.0, 0.0, 0.0), 0.0, w0, u0, 0.0, 0.0);
        let exact = HeldMotion::new(&model, 0.0, w0, u0);
        let s = scenario(p, initial(y0[slot::P1], y0[slot::P2], 0.0), Mode::Free, -20.0, 20.0, grid(-20.0, 20.0, 0.5));
        for x in &run(&s, TIGHT).unwrap().samples {
            let [w, u] = exact.at(x.t).to_array();
            assert!((x.obs.omega - w).abs() < CLOSED_FORM, "case {case}, t = {}: omega {} vs {w}", x.t, x.obs.omega);
            assert!((x.obs.u - u).abs() < CLOSED_FORM, "case {case}, t = {}: u {} vs {u}", x.t, x.obs.u);
        }
    }
}

/// Relative equilibria: with the mass locked the motion tends (t -> +inf) to p3 = 0,
/// a uniform circle of radius -I13/I23, or a straight line when I23 = 0. Checked for
/// m = 0 and for the actuator holding a constant target long after it settled.
#[test]
fn locked_mass_approaches_the_relative_equilibrium() {
    // Driven, constant target, rotated blade in the fluid: a circle (fig 4.4.1).
    let mut s = presets::find("fig-4.4.1").unwrap().scenario;
    s.t_start = 0.0;
    s.t_end = 600.0;
    s.samples = Some(Samples::Times(vec![600.0]));
    let end = run(&s, TIGHT).unwrap().samples[0].obs;
    let model = Model::new(s.params);
    let Heading::Circle { radius } = heading(&model, 1.0) else {
        panic!("a rotated blade in a fluid heads for a circle")
    };
    assert!(end.p3.abs() < 1e-8, "p3 = {:e}", end.p3);
    assert!((end.u / end.omega - radius).abs() < 1e-6 * radius.abs(), "radius {} vs {radius}", end.u / end.omega);
    let i = model.inertia.locked(1.0);
    assert_eq!(end.u.signum(), i.I13.signum(), "travelled with u of the sign of I13");

    // Driven after a switch, blade along the body axis: I23 = 0, a straight line (fig 4.2.5).
    let mut s = presets::find("fig-4.2.5").unwrap().scenario;
    s.t_end = 400.0;
    s.samples = Some(Samples::Times(vec![400.0]));
    let end = run(&s, TIGHT).unwrap().samples[0].obs;
    assert_eq!(heading(&Model::new(s.params), 2.0), Heading::Line);
    assert!(end.omega.abs() < 1e-8 * end.u.abs(), "curvature {:e}", end.omega / end.u);

    // m = 0 on random rotated blades in the fluid.
    let mut rng = Rng(77);
    for case in 0..5 {
        let p = Params { m: 0.0, ..rng.params() };
        let model = Model::new(p);
        let Heading::Circle { radius } = heading(&model, 0.0) else { continue };
        let s = scenario(p, initial(0.5, 0.8, 0.0), Mode::Free, 0.0, 400.0, Some(Samples::Times(vec![400.0])));
        let end = run(&s, TIGHT).unwrap().samples[0].obs;
        let h = HeldMotion::new(&model, 0.0, end.omega, end.u);
        if h.kappa * 400.0 > 40.0 {
            assert!((end.u / end.omega - radius).abs() < 1e-6 * radius.abs().max(1.0), "case {case}");
        }
    }
}

/// Fluid off, no offsets, alpha = 0: our right-hand side is the dissertation's (2.2.4)
/// and (2.2.7), term by term (I there is the plate's moment about P = I_C here).
#[test]
fn vacuum_equations_are_the_dissertations_2_2_4() {
    let mut rng = Rng(2024);
    for _ in 0..50 {
        let p = Params { a: 0.0, b: 0.0, alpha: 0.0, eps: 0.0, ..rng.params() };
        let model = Model::new(p);
        let y: Vector = [
            rng.uniform(-5.0, 5.0),
            rng.uniform(-5.0, 5.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        let d = model.rhs(0.0, &y, &Drive::Spring);
        let o = model.observe(0.0, &y, &Drive::Spring);
        let (big_m, m, r, p1, p2) = (p.M, p.m, y[slot::R], y[slot::P1], y[slot::P2]);
        let i = p.M * (p.A * p.A + p.B * p.B) / 4.0;
        let j = i + m * r * r;
        let dudr = p.k * r;
        let r_ddot = (big_m * m * r / ((big_m + m) * j * j) * p1 * p1 - dudr) * (big_m + m) / (big_m * m);
        let p1_dot = -m * r * p1 * p2 / ((big_m + m) * j) + m * m * r * p1 * o.r_dot / ((big_m + m) * j);
        let p2_dot = m * r * p1 * p1 / (j * j);
        let omega2 = p2 / (big_m + m);
        let close = |a: f64, b: f64| (a - b).abs() <= TERM_BY_TERM * (1.0 + a.abs().max(b.abs()));
        assert!(close(d[slot::P1], p1_dot), "p1' {} vs {p1_dot}", d[slot::P1]);
        assert!(close(d[slot::P2], p2_dot), "p2' {} vs {p2_dot}", d[slot::P2]);
        // r'' from our momentum form: r' = p_r/m - u with u = (p2 - p_r)/M here.
        let ours_r_ddot = d[slot::Z] / m - (d[slot::P2] - d[slot::Z]) / big_m;
        assert!(close(ours_r_ddot, r_ddot), "r'' {ours_r_ddot} vs {r_ddot}");
        assert!(close(d[slot::THETA], p1 / j));
        let xi2 = omega2 - m / (big_m + m) * o.r_dot;
        assert!(close(d[slot::X], y[slot::THETA].cos() * xi2));
        assert!(close(d[slot::Y], y[slot::THETA].sin() * xi2));
    }
}

/// World-frame kinetic energy, written from MODEL.md's geometry with no use of the
/// inertia tensor: plate, fluid (Kirchhoff) and internal mass. q = (x, y, theta, r).
fn world_kinetic(p: &Params, q: &[f64; 4], qd: &[f64; 4]) -> f64 {
    let (theta, r) = (q[2], q[3]);
    let phi = theta - p.alpha;
    let f1 = (phi.cos(), phi.sin());
    let f2 = (-phi.sin(), phi.cos());
    let w = qd[2];
    // V_C = P' + omega x (a f1 + b f2), with omega x f1 = f2 and omega x f2 = -f1.
    let vc = (qd[0] + w * (p.a * f2.0 - p.b * f1.0), qd[1] + w * (p.a * f2.1 - p.b * f1.1));
    let v1 = vc.0 * f1.0 + vc.1 * f1.1;
    let v2 = vc.0 * f2.0 + vc.1 * f2.1;
    let e1 = (theta.cos(), theta.sin());
    let e2 = (-theta.sin(), theta.cos());
    let vm = (qd[0] + qd[3] * e1.0 + r * w * e2.0, qd[1] + qd[3] * e1.1 + r * w * e2.1);
    let (i_c, f) = common::world::plate_and_fluid(p);
    let xi = [w, v1, v2];
    let fluid: f64 = (0..3).map(|i| (0..3).map(|j| xi[i] * f[i][j] * xi[j]).sum::<f64>()).sum();
    0.5 * p.M * (vc.0 * vc.0 + vc.1 * vc.1) + 0.5 * i_c * w * w + 0.5 * fluid + 0.5 * p.m * (vm.0 * vm.0 + vm.1 * vm.1)
}

/// The Lagrange–d'Alembert equations in world coordinates with a multiplier for the
/// blade, M(q) q'' + M'(q) q' - dT/dq = -dU/dq + lambda a(q), a(q) . q' = 0, derived
/// from [`world_kinetic`] by finite differences; returns q''.
fn lagrange_dalembert(p: &Params, q: &[f64; 4], qd: &[f64; 4]) -> [f64; 4] {
    let h = 1e-5;
    let shifted = |k: usize, s: f64| {
        let mut v = *q;
        v[k] += s;
        v
    };
    let mm = common::world::mass_matrix(|v| world_kinetic(p, q, v));
    let mut rhs = [0.0; 4];
    for k in 0..4 {
        let dm = {
            let (a, b) = (
                common::world::mass_matrix(|v| world_kinetic(p, &shifted(k, h), v)),
                common::world::mass_matrix(|v| world_kinetic(p, &shifted(k, -h), v)),
            );
            let mut d = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    d[i][j] = (a[i][j] - b[i][j]) / (2.0 * h);
                }
            }
            d
        };
        let dt_dqk = (world_kinetic(p, &shifted(k, h), qd) - world_kinetic(p, &shifted(k, -h), qd)) / (2.0 * h);
        rhs[k] += dt_dqk;
        for i in 0..4 {
            for j in 0..4 {
                rhs[i] -= dm[i][j] * qd[k] * qd[j];
            }
        }
    }
    rhs[3] -= p.k * q[3];
    let (s, c) = q[2].sin_cos();
    let a = [-s, c, 0.0, 0.0];
    let a_dot_qd = -c * qd[2] * qd[0] - s * qd[2] * qd[1];
    let mut big = [[0.0; 5]; 5];
    let mut b = [0.0; 5];
    for i in 0..4 {
        big[i][..4].copy_from_slice(&mm[i]);
        big[i][4] = -a[i];
        big[4][i] = a[i];
        b[i] = rhs[i];
    }
    b[4] = -a_dot_qd;
    let x = common::world::solve(big, b);
    [x[0], x[1], x[2], x[3]]
}

#[test]
fn momentum_form_agrees_with_world_frame_lagrange_dalembert() {
    agrees_with_lagrange_dalembert(|rng| rng.params());
}

/// The same with a full fluid tensor (every rotation–translation coupling, as an
/// asymmetric outline has): a tensor body with a random symmetric positive
/// definite F.
#[test]
fn a_full_fluid_tensor_agrees_with_world_frame_lagrange_dalembert() {
    use chaplygin_sleigh::sim::model::shape::{Body, TensorBody, intern};
    agrees_with_lagrange_dalembert(|rng| {
        let mut p = rng.params();
        let l: Vec<f64> = (0..6).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let lower = [[l[0].abs() + 0.3, 0.0, 0.0], [l[1], l[2].abs() + 0.3, 0.0], [l[3], l[4], l[5].abs() + 0.3]];
        let mut f = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                f[i][j] = (0..3).map(|k| lower[i][k] * lower[j][k]).sum();
            }
        }
        assert!(f[0][1].abs() > 1e-3 && f[0][2].abs() > 1e-3 && f[1][2].abs() > 1e-3, "couplings present");
        let body = Body::Tensor(TensorBody { I_C: rng.uniform(0.2, 3.0), F: f, A: None, B: None });
        p.body = intern(&body).expect("a valid tensor");
        p
    });
}

fn agrees_with_lagrange_dalembert(mut make: impl FnMut(&mut Rng) -> Params) {
    let mut rng = Rng(31337);
    for case in 0..40 {
        let p = make(&mut rng);
        let model = Model::new(p);
        let theta = rng.uniform(-3.0, 3.0);
        let r = rng.uniform(-1.5, 1.5);
        let (w, u, rd) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        let y = model.state_from_velocities(&Drive::Spring, (0.3, -0.2, theta), r, w, u, rd, 0.0);
        // q'' of the momentum form: the flow's derivative of (omega, u, r'),
        // by central differences along y' = f(y).
        let f = model.rhs(0.0, &y, &Drive::Spring);
        let dt = 1e-5;
        let at = |s: f64| {
            let mut z = y;
            for i in 0..N {
                z[i] += s * f[i];
            }
            model.observe(0.0, &z, &Drive::Spring)
        };
        let (a, b) = (at(dt), at(-dt));
        let (wd, ud, rdd) =
            ((a.omega - b.omega) / (2.0 * dt), (a.u - b.u) / (2.0 * dt), (a.r_dot - b.r_dot) / (2.0 * dt));
        let (s, c) = theta.sin_cos();
        let ours = [ud * c - u * w * s, ud * s + u * w * c, wd, rdd];
        let q = [0.3, -0.2, theta, r];
        let qd = [u * c, u * s, w, rd];
        let theirs = lagrange_dalembert(&p, &q, &qd);
        for k in 0..4 {
            let scale = 1.0 + theirs[k].abs();
            assert!(
                (ours[k] - theirs[k]).abs() < FORMULATIONS * scale,
                "case {case}, q''[{k}]: {} vs {}",
                ours[k],
                theirs[k]
            );
        }
    }
}

#[test]
fn driven_energy_changes_by_the_actuator_work() {
    for name in ["fig-4.2.6", "fig-4.2.5", "fig-4.4.3"] {
        let s = presets::find(name).unwrap().scenario;
        let traj = run(&s, TIGHT).unwrap();
        let e0 = traj.samples.iter().find(|x| x.t == 0.0).unwrap().obs.energy;
        let scale = traj.samples.iter().map(|x| x.obs.energy.abs()).fold(0.0, f64::max);
        let worst = traj.samples.iter().map(|x| (x.obs.energy - e0 - x.obs.work).abs() / scale).fold(0.0, f64::max);
        println!("{name}: |E - E0 - W| / max|E| = {worst:.2e}");
        assert!(worst < WORK_BALANCE, "{name}: {worst:e}");
        let moved = traj.samples.iter().map(|x| x.obs.work.abs()).fold(0.0, f64::max);
        assert!(moved > 0.1, "{name}: the actuator did work");
    }
}

/// The app moves the target live: the stepper accepts it at any time, r follows, and
/// the work balance still holds.
#[test]
fn a_live_target_is_followed() {
    let p = Params { alpha: 0.5, ..Params::default() };
    let mode = Mode::Driven(Driven::scheduled(3.0, Schedule::constant(1.0)));
    let init = initial(1.0, 1.0, 1.0);
    let mut sim = Simulation::new(p, &init, &mode, Direction::Forward, f64::INFINITY, TIGHT);
    let e0 = sim.observe().energy;
    for k in 1..=100 {
        sim.advance_to(k as f64 / 60.0).unwrap();
    }
    sim.set_target(-0.5);
    for k in 101..=3000 {
        sim.advance_to(k as f64 / 60.0).unwrap();
    }
    let o = sim.observe();
    assert!((o.r + 0.5).abs() < 1e-6, "r = {}", o.r);
    assert!((o.energy - e0 - o.work).abs() < WORK_BALANCE * e0.abs().max(o.energy.abs()));
    assert!(sim.stats().accepted < 3000, "the step size is kept across frames: {:?}", sim.stats());
}

/// Changing parameters keeps the velocities and recomputes the momenta.
#[test]
fn set_params_keeps_velocities() {
    let p = presets::find("fig-3.4.15").unwrap().scenario;
    let mut sim = Simulation::forward(&p, TIGHT);
    sim.advance_to(3.0).unwrap();
    let before = sim.observe();
    sim.set_params(Params { A: 3.0, ..p.params });
    let after = sim.observe();
    for (a, b) in [(before.omega, after.omega), (before.u, after.u), (before.r_dot, after.r_dot), (before.x, after.x)] {
        assert!((a - b).abs() < 1e-12);
    }
    assert!((before.p1 - after.p1).abs() > 1e-3, "the momenta change with the inertia");
    sim.advance_to(5.0).unwrap();
    assert_eq!(sim.model().params.A, 3.0);
}

/// Free mode is reversible: from the state reached at t = -T, integrating forward
/// returns to the initial state.
#[test]
fn free_mode_is_reversible() {
    let s = presets::find("fig-3.4.11").unwrap().scenario;
    let mut back = Simulation::of(&s, Direction::Backward, -100.0, TIGHT);
    back.advance_to(-100.0).unwrap();
    let o = back.observe();
    let model = back.model();
    let y = model.state_from_velocities(back.drive(), (o.x, o.y, o.theta), o.r, o.omega, o.u, o.r_dot, 0.0);
    let init = Initial {
        p1: y[slot::P1],
        p2: y[slot::P2],
        r: o.r,
        r_dot: o.r_dot,
        x: o.x,
        y: o.y,
        theta: o.theta,
        ..Initial::REST
    };
    let mut fwd = Simulation::new(s.params, &init, &s.mode, Direction::Forward, 100.0, TIGHT);
    fwd.advance_to(100.0).unwrap();
    let end = fwd.observe();
    let start = Model::new(s.params).observe(
        0.0,
        &Simulation::of(&s, Direction::Forward, 1.0, TIGHT).state().clone(),
        &Drive::Spring,
    );
    for (a, b) in [(end.x, start.x), (end.y, start.y), (end.p1, start.p1), (end.p2, start.p2), (end.r, start.r)] {
        assert!((a - b).abs() < 1e-7, "{a} vs {b}");
    }
}

/// Whole runs stop at each sample; the app interpolates. Measured here on the
/// sleigh: the global error of both against a tight reference, at one tolerance.
#[test]
fn dense_samples_are_accurate() {
    let mut s = presets::find("fig-3.4.11").unwrap().scenario;
    s.t_start = 0.0;
    s.samples = grid(0.0, 200.0, 0.5);
    let tol = Tolerance::new(1e-9, 1e-12);
    let with =
        |tol: Tolerance, sampling: Sampling| run_with(&s, &RunOptions { sampling, ..RunOptions::new(tol) }).unwrap();
    let reference = with(Tolerance::new(1e-13, 1e-15), Sampling::StopAtSamples);
    let dense = with(tol, Sampling::Dense);
    let stop = with(tol, Sampling::StopAtSamples);
    let err = |t: &chaplygin_sleigh::sim::Trajectory| {
        t.samples
            .iter()
            .zip(&reference.samples)
            .map(|(a, b)| {
                let (a, b) = (&a.obs, &b.obs);
                [a.x - b.x, a.y - b.y, a.theta - b.theta, a.r - b.r, a.p1 - b.p1, a.p2 - b.p2]
                    .iter()
                    .fold(0.0f64, |m, d| m.max(d.abs()))
            })
            .fold(0.0, f64::max)
    };
    let (e_dense, e_stop) = (err(&dense), err(&stop));
    println!(
        "rtol 1e-9 over [0, 200], 401 samples: dense error {e_dense:.2e} ({} evaluations), stop-at-samples error {e_stop:.2e} ({} evaluations)",
        dense.stats.evaluations, stop.stats.evaluations
    );
    assert!(e_stop < SAMPLE_ACCURACY, "stop {e_stop:e}");
    assert!(e_dense < 10.0 * SAMPLE_ACCURACY, "dense {e_dense:e}");
    assert!(dense.stats.evaluations < stop.stats.evaluations);
}

/// The interpolant's own error on the sleigh, in units of the stepper's error scale:
/// each step's dense output against a tight local solution from the step's start.
#[test]
fn dense_interpolation_error_on_the_sleigh() {
    use chaplygin_sleigh::sim::Dop853;
    for name in ["fig-3.4.11", "fig-3.4.18", "fig-3.4.6"] {
        let s = presets::find(name).unwrap().scenario;
        let model = Model::new(s.params);
        let sim = Simulation::of(&s, Direction::Forward, 100.0, TIGHT);
        let drive = *sim.drive();
        let mut f = |t: f64, y: &Vector| model.rhs(t, y, &drive);
        let tol = Tolerance::new(1e-8, 1e-10);
        let mut st = Dop853::new(0.0, *sim.state(), tol);
        let (mut worst, mut worst_end) = (0.0f64, 0.0f64);
        while st.t() < 100.0 {
            let (t_old, y_old) = (st.t(), *st.y());
            st.step(&mut f, 100.0).unwrap();
            let t_new = st.t();
            let y_new = *st.y();
            for k in 1..=10 {
                let t = t_old + (t_new - t_old) * k as f64 / 10.0;
                let mut exact = Dop853::new(t_old, y_old, Tolerance::new(1e-14, 1e-16));
                while exact.t() < t {
                    exact.step(&mut f, t).unwrap();
                }
                let y = if k == 10 { y_new } else { st.dense(&mut f, t).unwrap() };
                for i in 0..N {
                    let scale = tol.atol + tol.rtol * y_old[i].abs().max(y_new[i].abs());
                    let e = (y[i] - exact.y()[i]).abs() / scale;
                    if k == 10 { worst_end = worst_end.max(e) } else { worst = worst.max(e) }
                }
            }
        }
        println!("{name}: dense output error {worst:.3} tolerances, step-end error {worst_end:.3}");
        assert!(worst_end < STEP_END_LOCAL, "{name}: the step ends meet the tolerance");
        assert!(worst < DENSE_LOCAL, "{name}: interpolation error {worst} tolerances");
    }
}

/// A state asked for just before a target switch comes from the step that ends
/// there, with the target before the switch (closed on the left), not from the
/// state at the switch.
#[test]
fn dense_output_just_before_a_switch_is_the_state_there() {
    let s = presets::find("fig-4.2.6").unwrap().scenario;
    let tol = Tolerance::default();
    let make = || Simulation::forward(&s, tol);
    let (mut dense, mut exact) = (make(), make());
    for t in [9.99, 29.9, 30.0, 31.0] {
        let a = *dense.advance_to(t).unwrap();
        let b = *exact.advance_to_exactly(t).unwrap();
        for j in 0..N {
            assert!(
                (a[j] - b[j]).abs() < SAMPLE_ACCURACY * (1.0 + b[j].abs()),
                "t = {t}, slot {j}: {} vs {}",
                a[j],
                b[j]
            );
        }
        assert_eq!(dense.r_target(), exact.r_target());
    }
    assert_eq!(dense.r_target(), Some(2.0));
}

/// A rate-limited target ramps the actuator's target exactly, and the critically
/// damped mass follows it no faster than the ramp.
#[test]
fn a_ramped_target_is_followed_no_faster_than_its_rate() {
    use chaplygin_sleigh::sim::model::actuator::TargetPath;
    let s = presets::find("fig-4.2.1").unwrap().scenario;
    let mut sim = Simulation::forward(&s, TIGHT);
    sim.set_target_path(TargetPath::rate_limited(0.0, 1.0, &[[0.0, 3.0], [1.0, -1.0]], 0.5));
    let mut fastest: f64 = 0.0;
    for i in 1..=400 {
        let t = i as f64 * 0.05;
        sim.advance_to(t).unwrap();
        let want = if t <= 1.0 { 1.0 + 0.5 * t } else { (1.5 - 0.5 * (t - 1.0)).max(-1.0) };
        assert!((sim.r_target().unwrap() - want).abs() < 1e-12, "target at {t}");
        fastest = fastest.max(sim.observe().r_dot.abs());
    }
    assert!(fastest <= 0.5 + 1e-9 && fastest > 0.4, "r' up to {fastest}");
    assert!((sim.observe().r + 1.0).abs() < 1e-3, "settles on the last command");
}
