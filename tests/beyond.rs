//! Beyond the ideal fluid (MODEL.md, last section): drag, a rotor, the mass on any
//! straight track, and the periodic gaits that drive them. Checked against an
//! independent world-frame derivation, the energy balance, the published rotor
//! sleigh, a finite-difference monodromy, the scenario file and the command line.
//! Every tolerance is named.

use std::f64::consts::{PI, TAU};
mod common;

use common::cli::{refuses_naming, sleigh, stderr, write_temp};

use chaplygin_sleigh::sim::explore::cycle::{self, CYCLE_TOL, Cycle};
use chaplygin_sleigh::sim::model::additions::{Drag, Gait, Rotor, RotorDrive, Track};
use chaplygin_sleigh::sim::model::dynamics::{N, Vector, slot};
use chaplygin_sleigh::sim::model::state::Motion;
use chaplygin_sleigh::sim::motion::simulation::Direction;
use chaplygin_sleigh::sim::scenario::{Driven, Grid, Samples, presets};
use chaplygin_sleigh::sim::{Drive, Initial, Mode, Model, Params, Scenario, Simulation, Tolerance, run};
use proptest::prelude::*;

/// Two formulations of the same equations, one differentiated by finite
/// differences (as tests/physics.rs's FORMULATIONS).
const FORMULATIONS: f64 = 1e-6;
/// `|E - E0 - work + dissipated|` relative to the largest of the energy, the work
/// and the dissipated energy, at the default tolerance.
const BALANCE: f64 = 1e-9;
/// The same over random scenarios with every addition: some are stiff (a fast
/// actuator beside a heavy rotor), where the default tolerance's own error
/// reached 1.4e-9 (found at this test's seed, and once in 6,000 random draws at
/// 1.3e-9). The issue's 1e-9 is checked on its scenario over [0, 2000] below.
const BALANCE_RANDOM: f64 = 1e-8;
/// The rotor sleigh's published mean speed and omega amplitude (6 digits).
const REPRODUCE: f64 = 1e-5;
/// `<u> = M a <omega^2> / C_u` on the cycle: exact up to the integration.
const AVERAGED_U: f64 = 1e-9;
/// Floquet multipliers from the variational equations against a
/// finite-difference monodromy of the period map.
const FLOQUET: f64 = 1e-6;
/// Multipliers closer than this to one another (the critically damped actuator's
/// Jordan block, exp(-wn T) twice) are compared through the characteristic
/// polynomial only: a perturbation e of the matrix moves such roots by sqrt(e).
const CLUSTER: f64 = 1e-3;
/// The reconstructed phase-0 state returns to itself after one period.
const FIXED_POINT: f64 = 1e-7;
/// The published values of `sleigh cycle` for the preset, relative.
const CLI_MEAN_U: f64 = 1e-5;

use common::Rng;

/// An ellipse in the fluid with every addition: a track at an angle, a rotor
/// with its spring and damper, linear and quadratic drag, the mass's damper
/// (drawn after the ideal fluid's nine numbers, in that order).
fn every_addition(rng: &mut Rng) -> Params {
    let ideal = rng.params();
    Params {
        c: rng.uniform(0.0, 1.0),
        track: Track { along: rng.uniform(-1.0, 1.0), across: rng.uniform(-1.0, 1.0), angle: rng.uniform(-3.0, 3.0) },
        rotor: Rotor { J: rng.uniform(0.05, 1.5), k: rng.uniform(0.0, 2.0), c: rng.uniform(0.0, 1.0) },
        drag: Drag {
            linear: [rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)],
            quadratic: [rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)],
        },
        ..ideal
    }
}

// ---------------------------------------------------------------------------
// The world-frame derivation, q = (x, y, theta, r, psi), from geometry only.
// ---------------------------------------------------------------------------

const Q: usize = 5;

/// The body axes f1, f2 in the world (the ellipse's A-axis at theta - alpha).
fn body_axes(p: &Params, theta: f64) -> ((f64, f64), (f64, f64)) {
    let phi = theta - p.alpha;
    ((phi.cos(), phi.sin()), (-phi.sin(), phi.cos()))
}

/// The centroid's twist in body axes, `(omega, V1, V2)`, from the world velocities.
fn centroid_twist(p: &Params, q: &[f64; Q], qd: &[f64; Q]) -> [f64; 3] {
    let (f1, f2) = body_axes(p, q[2]);
    let w = qd[2];
    // V_C = P' + omega x (a f1 + b f2), with omega x f1 = f2 and omega x f2 = -f1.
    let vc = (qd[0] + w * (p.a * f2.0 - p.b * f1.0), qd[1] + w * (p.a * f2.1 - p.b * f1.1));
    [w, vc.0 * f1.0 + vc.1 * f1.1, vc.0 * f2.0 + vc.1 * f2.1]
}

/// World-frame kinetic energy: plate, fluid (Kirchhoff), the internal mass at
/// `P + (d1 + r cos beta) e1 + (d2 + r sin beta) e2`, and the rotor
/// `1/2 J_r (theta' + psi')^2`. No inertia tensor of the crate is used.
fn world_kinetic(p: &Params, q: &[f64; Q], qd: &[f64; Q]) -> f64 {
    let (theta, r) = (q[2], q[3]);
    let w = qd[2];
    let xi = centroid_twist(p, q, qd);
    let e1 = (theta.cos(), theta.sin());
    let e2 = (-theta.sin(), theta.cos());
    let (sb, cb) = p.track.angle.sin_cos();
    let (q1, q2) = (p.track.along + r * cb, p.track.across + r * sb);
    // d/dt (q1 e1 + q2 e2) = r' (cos beta e1 + sin beta e2) + omega (q1 e2 - q2 e1).
    let vm = (
        qd[0] + qd[3] * (cb * e1.0 + sb * e2.0) + w * (q1 * e2.0 - q2 * e1.0),
        qd[1] + qd[3] * (cb * e1.1 + sb * e2.1) + w * (q1 * e2.1 - q2 * e1.1),
    );
    let (i_c, f) = common::world::plate_and_fluid(p);
    let fluid: f64 = (0..3).map(|i| (0..3).map(|j| xi[i] * f[i][j] * xi[j]).sum::<f64>()).sum();
    let spin = w + qd[4];
    0.5 * p.M * (xi[1] * xi[1] + xi[2] * xi[2])
        + 0.5 * i_c * w * w
        + 0.5 * fluid
        + 0.5 * p.m * (vm.0 * vm.0 + vm.1 * vm.1)
        + 0.5 * p.rotor.J * spin * spin
}

/// How the world-frame equations treat r and psi.
#[derive(Clone, Copy, Debug)]
struct WorldDrive {
    /// `Some(r'')`: the mass's motion is prescribed (its damper does not act).
    r_ddot: Option<f64>,
    /// `Some(psi'')`: the rotor's rate is prescribed (its damper does not act).
    psi_ddot: Option<f64>,
    /// The motor's torque on a free (0) or torque-driven rotor.
    tau: f64,
}

/// The generalized forces of drag by virtual work: the torque f0 on theta and the
/// force `f1 f1_dir + f2 f2_dir` applied at the centroid `C = P + a f1 + b f2`.
fn drag_forces(p: &Params, q: &[f64; Q], qd: &[f64; Q]) -> [f64; Q] {
    let w = centroid_twist(p, q, qd);
    let (l, c2) = (p.drag.linear, p.drag.quadratic);
    let f: [f64; 3] = std::array::from_fn(|k| -(l[k] * w[k] + c2[k] * w[k].abs() * w[k]));
    let (f1, f2) = body_axes(p, q[2]);
    let force = (f[1] * f1.0 + f[2] * f2.0, f[1] * f1.1 + f[2] * f2.1);
    // dC/dtheta = a f2 - b f1.
    let lever = (p.a * f2.0 - p.b * f1.0, p.a * f2.1 - p.b * f1.1);
    [force.0, force.1, f[0] + force.0 * lever.0 + force.1 * lever.1, 0.0, 0.0]
}

/// The Lagrange–d'Alembert equations in world coordinates with a multiplier for
/// the blade, `M q'' + M' q' - dT/dq = -dU/dq + Q + lambda a(q)`, `a . q' = 0`,
/// derived from [`world_kinetic`] by finite differences. Prescribed coordinates
/// take their given q''; returns q'' and the actuators' forces on r and psi
/// (what the prescribed coordinates need; 0 for the free ones).
fn lagrange_dalembert(p: &Params, q: &[f64; Q], qd: &[f64; Q], d: &WorldDrive) -> ([f64; Q], [f64; 2]) {
    let h = 1e-5;
    let shifted = |k: usize, s: f64| {
        let mut v = *q;
        v[k] += s;
        v
    };
    let mm = common::world::mass_matrix(|v| world_kinetic(p, q, v));
    let mut rhs = [0.0; Q];
    for k in 0..Q {
        let (a, b) = (
            common::world::mass_matrix(|v| world_kinetic(p, &shifted(k, h), v)),
            common::world::mass_matrix(|v| world_kinetic(p, &shifted(k, -h), v)),
        );
        let dt_dqk = (world_kinetic(p, &shifted(k, h), qd) - world_kinetic(p, &shifted(k, -h), qd)) / (2.0 * h);
        rhs[k] += dt_dqk;
        for i in 0..Q {
            for j in 0..Q {
                rhs[i] -= (a[i][j] - b[i][j]) / (2.0 * h) * qd[k] * qd[j];
            }
        }
    }
    // Potential: the mass's spring and the rotor's torsion spring.
    rhs[3] -= p.k * q[3];
    rhs[4] -= p.rotor.k * q[4];
    let drag = drag_forces(p, q, qd);
    for i in 0..Q {
        rhs[i] += drag[i];
    }
    // The dampers and the motor act on free coordinates only.
    let mut active = rhs;
    if d.r_ddot.is_none() {
        active[3] -= p.c * qd[3];
    }
    if d.psi_ddot.is_none() {
        active[4] += d.tau - p.rotor.c * qd[4];
    }
    let (s, c) = q[2].sin_cos();
    let a = [-s, c, 0.0, 0.0, 0.0];
    let a_dot_qd = -c * qd[2] * qd[0] - s * qd[2] * qd[1];
    let mut big = [[0.0; Q + 1]; Q + 1];
    let mut b = [0.0; Q + 1];
    for i in 0..Q {
        big[i][..Q].copy_from_slice(&mm[i]);
        big[i][Q] = -a[i];
        big[Q][i] = a[i];
        b[i] = active[i];
    }
    b[Q] = -a_dot_qd;
    for (i, given) in [(3, d.r_ddot), (4, d.psi_ddot)] {
        if let Some(v) = given {
            big[i] = [0.0; Q + 1];
            big[i][i] = 1.0;
            b[i] = v;
        }
    }
    let x = common::world::solve(big, b);
    let qdd: [f64; Q] = std::array::from_fn(|i| x[i]);
    // The actuators' forces: what the prescribed rows need beyond the rest.
    let need = |i: usize| (0..Q).map(|j| mm[i][j] * qdd[j]).sum::<f64>() - rhs[i];
    let forces = [d.r_ddot.map_or(0.0, |_| need(3)), d.psi_ddot.map_or(0.0, |_| need(4))];
    (qdd, forces)
}

/// q'' of the momentum form at `(t, y)`: central differences of the observed
/// velocities along the flow `y' = rhs` (time moving with it, for the gaits),
/// and the state's q' and the observed force and torque.
fn momentum_form(model: &Model, t: f64, y: &Vector, drive: &Drive) -> ([f64; Q], [f64; Q], [f64; 2]) {
    let f = model.rhs(t, y, drive);
    let dt = 1e-5;
    let at = |s: f64| {
        let mut z = *y;
        for i in 0..N {
            z[i] += s * f[i];
        }
        model.observe(t + s, &z, drive)
    };
    let (a, b, o) = (at(dt), at(-dt), model.observe(t, y, drive));
    let rate = |g: fn(&chaplygin_sleigh::sim::Observables) -> f64| (g(&a) - g(&b)) / (2.0 * dt);
    let (wd, ud, rdd, psidd) = (rate(|o| o.omega), rate(|o| o.u), rate(|o| o.r_dot), rate(|o| o.psi_dot));
    let (s, c) = o.theta.sin_cos();
    let (u, w) = (o.u, o.omega);
    let qdd = [ud * c - u * w * s, ud * s + u * w * c, wd, rdd, psidd];
    let qd = [u * c, u * s, w, o.r_dot, o.psi_dot];
    // The momentum form's own rates agree with the observed velocities.
    assert!((f[slot::THETA] - w).abs() < 1e-12 * (1.0 + w.abs()));
    assert!((f[slot::R] - o.r_dot).abs() < 1e-12 * (1.0 + o.r_dot.abs()));
    if model.params.rotor.J > 0.0 {
        assert!((f[slot::PSI] - o.psi_dot).abs() < 1e-12 * (1.0 + o.psi_dot.abs()));
    }
    (qdd, qd, [o.force, o.tau])
}

fn assert_close(what: &str, ours: f64, theirs: f64, tol: f64) {
    assert!(
        (ours - theirs).abs() < tol * (1.0 + theirs.abs()),
        "{what}: {ours} vs {theirs} (diff {:e})",
        ours - theirs
    );
}

/// An independent derivation of the new physics: the world-frame
/// Lagrange–d'Alembert equations in q = (x, y, theta, r, psi), from the geometry
/// alone (plate, Kirchhoff fluid, the mass on its track, the rotor), the blade by
/// a multiplier, drag at the centroid by virtual work, the dampers and the motor
/// as generalized forces. On 30 random configurations with a free mass on its
/// damped spring: q'' agrees with the momentum form's, for a free rotor (with its
/// spring and damper) and for a torque-driven one (a constant-gait torque).
#[test]
fn world_frame_lagrange_dalembert_with_track_rotor_and_drag() {
    let mut rng = Rng(0xbe70_4d11);
    for case in 0..30 {
        let p = every_addition(&mut rng);
        let pose = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-3.0, 3.0));
        let r = rng.uniform(-1.5, 1.5);
        let (w, u, rd) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        let (psi, psi_dot) = (rng.uniform(-3.0, 3.0), rng.uniform(-2.0, 2.0));
        let tau = rng.uniform(-1.0, 1.0);
        let t = rng.uniform(0.0, 10.0);
        let torque = Gait { mean: tau, amplitude: 0.0, period: rng.uniform(0.5, 5.0), phase: rng.uniform(-3.0, 3.0) };
        for (rotor_drive, tau) in [(RotorDrive::Free, 0.0), (RotorDrive::Torque(torque), tau)] {
            let model = Model::with_rotor(p, rotor_drive);
            let drive = Drive::Spring;
            let y = model.state_of(
                t,
                &drive,
                &Motion { pose, r, omega: w, u, r_dot: rd, psi, psi_dot, ..Motion::default() },
            );
            let (ours, qd, [_, obs_tau]) = momentum_form(&model, t, &y, &drive);
            let q = [pose.0, pose.1, pose.2, r, psi];
            let (theirs, _) = lagrange_dalembert(&p, &q, &qd, &WorldDrive { r_ddot: None, psi_ddot: None, tau });
            for k in 0..Q {
                assert_close(
                    &format!("case {case}, {}, q''[{k}]", rotor_drive.kind()),
                    ours[k],
                    theirs[k],
                    FORMULATIONS,
                );
            }
            assert_eq!(obs_tau, tau, "case {case}: the observed torque is the gait's");
        }
    }
}

/// The same derivation with the mass and the rotor driven: the mass by the
/// actuator (r'' prescribed, its damper off) and the rotor by its rate (psi''
/// prescribed, its damper off). q'' agrees, and so do the actuator's force F and
/// the motor's torque tau the crate reports (the prescribed rows' residuals), on
/// which the work tally rests.
#[test]
fn world_frame_forces_of_a_driven_mass_and_a_rate_driven_rotor() {
    let mut rng = Rng(0xf00d_cafe);
    for case in 0..20 {
        let p = every_addition(&mut rng);
        let pose = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-3.0, 3.0));
        let r = rng.uniform(-1.5, 1.5);
        let (w, u, rd) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        let psi = rng.uniform(-3.0, 3.0);
        let (wn, target) = (rng.uniform(0.5, 8.0), rng.uniform(-1.0, 1.0));
        let rate = Gait {
            mean: rng.uniform(-1.0, 1.0),
            amplitude: rng.uniform(0.0, 2.0),
            period: rng.uniform(0.5, 5.0),
            phase: rng.uniform(-3.0, 3.0),
        };
        let t = rng.uniform(0.0, 10.0);
        let model = Model::with_rotor(p, RotorDrive::Rate(rate));
        let drive = Drive::Actuated { wn, r_target: target };
        let y = model.state_of(t, &drive, &Motion { pose, r, omega: w, u, r_dot: rd, psi, ..Motion::default() });
        let (ours, qd, [force, tau]) = momentum_form(&model, t, &y, &drive);
        assert_close("psi' is the gait's", qd[4], rate.at(t), 1e-14);
        let q = [pose.0, pose.1, pose.2, r, psi];
        let given =
            WorldDrive { r_ddot: Some(wn * wn * (target - r) - 2.0 * wn * rd), psi_ddot: Some(rate.rate(t)), tau: 0.0 };
        let (theirs, [f_world, tau_world]) = lagrange_dalembert(&p, &q, &qd, &given);
        for k in 0..Q {
            assert_close(&format!("case {case}, q''[{k}]"), ours[k], theirs[k], FORMULATIONS);
        }
        assert_close(&format!("case {case}, the actuator's force"), force, f_world, FORMULATIONS);
        assert_close(&format!("case {case}, the motor's torque"), tau, tau_world, FORMULATIONS);
    }
}

// ---------------------------------------------------------------------------
// The energy balance.
// ---------------------------------------------------------------------------

/// The worst `|E - E0 - work + dissipated| / max(|E|, |E0|, |work|, dissipated)`
/// over a run's samples, and the largest work and dissipation seen.
fn worst_balance(s: &Scenario) -> (f64, f64, f64) {
    let traj = run(s, Tolerance::default()).expect("the run succeeds");
    let e0 = traj.samples[0].obs.energy;
    assert_eq!(traj.samples[0].t, 0.0);
    let (mut worst, mut work, mut lost) = (0.0f64, 0.0f64, 0.0f64);
    for x in &traj.samples {
        let o = &x.obs;
        for v in [o.energy, o.work, o.dissipated, o.omega, o.u, o.r, o.psi, o.psi_dot] {
            assert!(v.is_finite(), "t = {}: {o:?}", x.t);
        }
        assert!(o.dissipated >= -1e-12, "t = {}: dissipation is never negative: {}", x.t, o.dissipated);
        let scale = o.energy.abs().max(e0.abs()).max(o.work.abs()).max(o.dissipated.abs()).max(1e-300);
        worst = worst.max((o.energy - e0 - o.work + o.dissipated).abs() / scale);
        work = work.max(o.work.abs());
        lost = lost.max(o.dissipated);
    }
    (worst, work, lost)
}

/// fermi (nothing dissipates): the speed grows without bound, ever more
/// slowly, and the integrator keeps up: the mean u over a gait period keeps
/// rising from t = 400 to 4000, and the energy still balances the work.
#[test]
fn fermis_speed_grows_without_bound_and_the_integrator_keeps_up() {
    let s = presets::find("fermi").unwrap().scenario;
    let mut sim = Simulation::forward(&s, Tolerance::default());
    let e0 = sim.observe().energy;
    // The mean of u over one gait period (2 s) from t, by 200 samples.
    let mean_u = |sim: &mut Simulation, t: f64| {
        let mut sum = 0.0;
        for k in 0..200 {
            sim.advance_to(t + 0.01 * k as f64).unwrap();
            sum += sim.observe().u;
        }
        sum / 200.0
    };
    let speeds: Vec<f64> = [400.0, 1000.0, 2000.0, 4000.0].map(|t| mean_u(&mut sim, t)).to_vec();
    assert!(speeds.windows(2).all(|w| w[1] > w[0] + 1.0), "the speed keeps growing: {speeds:?}");
    let o = sim.observe();
    let balance = (o.energy - e0 - o.work).abs() / o.energy.max(o.work.abs());
    assert!(balance <= BALANCE, "relative balance {balance:e} at t = {}", sim.t());
}

/// A steering plan moves a gait's mean under its swing (the controller's
/// lever for a swimmer): a rate-driven rotor's mean ramped at 200 rad/s^2
/// (its slope adds to psi''), a torque-driven rotor's, and a mass gait's. The
/// energy still balances to [`BALANCE`] over the ramps and holds, the swing
/// goes on, and the lever reports the mean it plays.
#[test]
fn a_steered_gait_mean_keeps_the_energy_balance() {
    use chaplygin_sleigh::sim::model::actuator::TargetPath;
    use chaplygin_sleigh::sim::motion::simulation::Lever;
    let elastic = presets::find("elastic-rotor").unwrap().scenario;
    for (name, lever, levels, rate) in [
        ("rotor-sleigh", Lever::RotorMean, [400.0, -300.0], 200.0),
        ("elastic-rotor", Lever::RotorMean, [0.02, -0.01], 0.01),
        ("ellipse-rudder", Lever::MassMean, [2.0, -1.5], 1.0),
    ] {
        let s = presets::find(name).unwrap().scenario;
        let mut sim = Simulation::forward(&s, Tolerance::default());
        assert_eq!(sim.lever(), Some(lever), "{name}");
        let e0 = sim.observe().energy;
        sim.advance_to(5.0).unwrap();
        let now = sim.command().unwrap();
        sim.set_command_path(TargetPath::rate_limited(5.0, now, &[[5.0, levels[0]], [12.0, levels[1]]], rate));
        let mut worst = 0.0f64;
        for k in 1..=300 {
            sim.advance_to(5.0 + 0.1 * k as f64).unwrap();
            let o = sim.observe();
            let scale = o.energy.abs().max(e0.abs()).max(o.work.abs()).max(o.dissipated);
            worst = worst.max((o.energy - e0 - o.work + o.dissipated).abs() / scale);
        }
        assert!(worst <= BALANCE, "{name}: relative balance {worst:e}");
        // Ramped to the first level, then on towards the second at the rate.
        let expect =
            levels[0] + (levels[1] - levels[0]).signum() * (rate * (35.0 - 12.0)).min((levels[1] - levels[0]).abs());
        assert!((sim.command().unwrap() - expect).abs() <= 1e-9 * expect.abs().max(1.0), "{name}: {:?}", sim.command());
        if lever == Lever::MassMean {
            let swing = sim.gait().unwrap().wave(35.0);
            assert!(swing.abs() > 0.1, "{name}: the swing goes on about the mean ({swing})");
            assert_eq!(sim.r_target(), Some(expect + swing), "{name}: the target is the mean and the swing");
        }
    }
    assert_eq!(elastic.rotor_drive.kind(), "torque");
}

fn gait() -> impl Strategy<Value = Gait> {
    (-0.5f64..0.5, 0.0f64..1.0, 1.0f64..5.0, -3.2f64..3.2).prop_map(|(mean, amplitude, period, phase)| Gait {
        mean,
        amplitude,
        period,
        phase,
    })
}

#[allow(non_snake_case)] // MODEL.md's M, A, B, J_r.
fn beyond_params() -> impl Strategy<Value = Params> {
    let body = (
        0.5f64..3.0,
        0.4f64..2.0,
        0.4f64..2.0,
        -0.8f64..0.8,
        -0.8f64..0.8,
        -3.2f64..3.2,
        0.1f64..2.0,
        0.0f64..3.0,
        0.0f64..2.0,
    );
    let extra = (0.0f64..1.0, (-0.5f64..0.5, -0.5f64..0.5, -3.2f64..3.2), (0.05f64..1.0, 0.0f64..2.0, 0.0f64..0.5));
    let drag = ([0.0f64..0.5, 0.0f64..0.5, 0.0f64..0.5], [0.0f64..0.5, 0.0f64..0.5, 0.0f64..0.5]);
    (body, extra, drag).prop_map(
        |((M, A, B, a, b, alpha, m, k, eps), (c, (along, across, angle), (J, rk, rc)), (linear, quadratic))| Params {
            M,
            A,
            B,
            a,
            b,
            alpha,
            m,
            k,
            eps,
            c,
            track: Track { along, across, angle },
            rotor: Rotor { J, k: rk, c: rc },
            drag: Drag { linear, quadratic },
            ..Params::default()
        },
    )
}

fn rotor_drive() -> impl Strategy<Value = RotorDrive> {
    prop_oneof![Just(RotorDrive::Free), gait().prop_map(RotorDrive::Torque), gait().prop_map(RotorDrive::Rate)]
}

fn mass_mode() -> impl Strategy<Value = Mode> {
    prop_oneof![
        Just(Mode::Free),
        (1.0f64..8.0, gait()).prop_map(|(wn, g)| Mode::Driven(Driven {
            wn,
            schedule: Default::default(),
            gait: Some(g)
        }))
    ]
}

proptest! {
    // A fixed seed: the bound is the integrator's, and the test must not depend
    // on which twelve scenarios a run draws.
    #![proptest_config(ProptestConfig {
        cases: 12,
        rng_seed: proptest::test_runner::RngSeed::Fixed(26),
        ..ProptestConfig::default()
    })]

    /// With every addition on (linear and quadratic drag, the mass's damper, a
    /// track at an angle, a rotor with spring and damper, free or driven by a
    /// torque or a rate gait, the mass free or driven by a gait), the energy
    /// changes by the work done on it less what drag and the dampers took, at every
    /// sample of a run at the default tolerance.
    #[test]
    fn energy_balance_holds_with_every_addition(
        params in beyond_params(),
        rotor_drive in rotor_drive(),
        mode in mass_mode(),
        (p1, p2, r, r_dot, psi, psi_dot) in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -3.0f64..3.0, -1.0f64..1.0),
    ) {
        let r_dot = if matches!(mode, Mode::Free) { r_dot } else { 0.0 };
        let s = Scenario {
            params,
            initial: Initial { p1, p2, r, r_dot, psi, psi_dot, ..Initial::REST },
            mode,
            rotor_drive,
            t_start: 0.0,
            t_end: 30.0,
            samples: Some(Samples::Grid(Grid { from: 0.0, to: 30.0, every: 0.5 })),
        };
        s.validate().expect("a valid scenario");
        let (worst, _, lost) = worst_balance(&s);
        prop_assert!(worst <= BALANCE_RANDOM, "relative balance {worst:e}");
        prop_assert!(lost > 0.0, "something dissipates");
    }
}

/// The issue's target: the balance holds over [0, 2000] on one scenario with
/// every addition, once with the mass free on its damped spring and the rotor's
/// motor driven by a torque gait (every damper acting), once with the mass driven
/// by a gait and the rotor by its rate (the actuators working).
#[test]
fn energy_balance_holds_over_2000() {
    let params = Params {
        c: 0.3,
        track: Track { along: 0.2, across: -0.3, angle: 0.6 },
        rotor: Rotor { J: 0.4, k: 0.5, c: 0.1 },
        drag: Drag { linear: [0.1, 0.2, 0.3], quadratic: [0.05, 0.1, 0.1] },
        alpha: 0.4,
        b: 0.1,
        ..Params::default()
    };
    let every = Some(Samples::Grid(Grid { from: 0.0, to: 2000.0, every: 1.0 }));
    let free = Scenario {
        params,
        initial: Initial { p1: 0.5, p2: 1.0, r: 0.5, r_dot: 0.2, psi: 0.3, psi_dot: 0.5, ..Initial::REST },
        mode: Mode::Free,
        rotor_drive: RotorDrive::Torque(Gait { mean: 0.05, amplitude: 0.5, period: 3.0, phase: 0.2 }),
        t_start: 0.0,
        t_end: 2000.0,
        samples: every.clone(),
    };
    let gait = Gait { mean: 0.1, amplitude: 0.6, period: 2.5, phase: 0.0 };
    let driven = Scenario {
        mode: Mode::Driven(Driven { wn: 4.0, schedule: Default::default(), gait: Some(gait) }),
        rotor_drive: RotorDrive::Rate(Gait { mean: 0.2, amplitude: 1.0, period: 5.0, phase: 1.0 }),
        initial: Initial { r_dot: 0.0, ..free.initial },
        ..free.clone()
    };
    for (name, s) in [("free mass, torque rotor", free), ("driven mass, rate rotor", driven)] {
        s.validate().unwrap();
        let (worst, work, lost) = worst_balance(&s);
        println!("{name}: relative balance {worst:.2e} over [0, 2000], work up to {work:.3}, dissipated {lost:.3}");
        assert!(worst <= BALANCE, "{name}: {worst:e}");
        assert!(work > 1.0 && lost > 1.0, "{name}: the drives work and the losses take");
    }
}

// ---------------------------------------------------------------------------
// The rotor sleigh (Fedonyuk & Tallapragada 2018).
// ---------------------------------------------------------------------------

/// The published limit cycles: (A, W, mean speed, omega amplitude).
const PUBLISHED: [(f64, f64, f64, f64); 3] =
    [(1.0, 5.0, 0.347555, 1.62342), (1.0, 20.0, 0.127739, 0.98249), (10.0, 5.0, 4.97234, 6.16510)];

/// The preset with the rotor's rate driven so that its reaction is `-A sin(W t)`,
/// from rest (`p1 = J_r psi'(0) = -A / W`).
fn rotor_sleigh(a: f64, w: f64) -> Scenario {
    let mut s = presets::find("rotor-sleigh").expect("the preset").scenario;
    let jr = s.params.rotor.J;
    s.rotor_drive = RotorDrive::Rate(Gait { mean: 0.0, amplitude: a / (jr * w), period: TAU / w, phase: -PI / 2.0 });
    s.initial.p1 = -a / w;
    s.initial.p2 = 0.0;
    s.validate().unwrap();
    s
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The largest of a periodic sequence, refined by a parabola through it and its
/// neighbours.
fn peak(v: &[f64]) -> f64 {
    let n = v.len();
    let i = (0..n).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
    let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
    let den = a - 2.0 * b + c;
    if den == 0.0 { b } else { b - 0.125 * (c - a) * (c - a) / den }
}

/// Fedonyuk & Tallapragada's rotor sleigh settles on the limit cycles MODEL.md
/// quotes: mean speed and omega amplitude for three drives, to 1e-5, both from
/// the shooting (`cycle::find`) and from a plain long run (200 periods, then the
/// trapezoid mean of u over one whole period and the largest |omega| there).
#[test]
fn rotor_sleigh_reproduces_the_published_numbers() {
    for (a, w, mean_u, omega_amp) in PUBLISHED {
        let s = rotor_sleigh(a, w);
        let c = cycle::find(&s, None, CYCLE_TOL).expect("a cycle");
        let amp = c.omega_range[0].abs().max(c.omega_range[1].abs());
        println!("A = {a}, W = {w}: cycle mean_u {} omega {:?}, floquet {:?}", c.mean_u, c.omega_range, c.floquet);
        assert!(rel(c.mean_u, mean_u) < REPRODUCE, "A = {a}, W = {w}: cycle mean_u {}", c.mean_u);
        assert!(rel(amp, omega_amp) < REPRODUCE, "A = {a}, W = {w}: cycle omega amplitude {amp}");
        assert!(rel(-c.omega_range[0], c.omega_range[1]) < REPRODUCE, "omega swings symmetrically");
        assert!(c.stable);

        // The long run, independent of the shooting.
        let period = TAU / w;
        let n = 4096;
        let t0 = 200.0 * period;
        let mut sim = Simulation::of(&s, Direction::Forward, f64::INFINITY, CYCLE_TOL);
        sim.advance_to(t0).unwrap();
        let (mut us, mut ws) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            sim.advance_to(t0 + period * k as f64 / n as f64).unwrap();
            let o = sim.observe();
            us.push(o.u);
            ws.push(o.omega);
        }
        // The trapezoid rule on a periodic function: the plain mean of the samples.
        let run_u = us.iter().sum::<f64>() / n as f64;
        let run_amp = peak(&ws).max(peak(&ws.iter().map(|x| -x).collect::<Vec<_>>()));
        println!("A = {a}, W = {w}: run mean_u {run_u}, omega amplitude {run_amp}");
        assert!(rel(run_u, mean_u) < REPRODUCE, "A = {a}, W = {w}: run mean_u {run_u}");
        assert!(rel(run_amp, omega_amp) < REPRODUCE, "A = {a}, W = {w}: run omega amplitude {run_amp}");
    }
}

/// On any periodic steady state of the rotor sleigh `M u' = M a omega^2 - C_u u`
/// averages to `<u> = M a <omega^2> / C_u` (the mean of u' over a period is 0): a
/// check of the cycle's averages and of the drag entering p2' as MODEL.md says.
#[test]
fn the_cycle_satisfies_the_averaged_u_equation() {
    let (big_m, a, c_u) = (1.5, 0.15, 0.85);
    for (amp, w, _, _) in PUBLISHED {
        let s = rotor_sleigh(amp, w);
        assert_eq!((s.params.M, s.params.a, s.params.drag.linear[1]), (big_m, a, c_u));
        let c = cycle::find(&s, None, CYCLE_TOL).unwrap();
        let predicted = big_m * a * c.mean_omega_sq / c_u;
        println!("A = {amp}, W = {w}: <u> {} vs M a <omega^2> / C_u {predicted}", c.mean_u);
        assert!(rel(c.mean_u, predicted) < AVERAGED_U, "A = {amp}, W = {w}: {} vs {predicted}", c.mean_u);
        assert!(c.mean_omega.abs() < 1e-9 * c.omega_range[1], "no mean turning: {}", c.mean_omega);
    }
}

// ---------------------------------------------------------------------------
// Floquet multipliers.
// ---------------------------------------------------------------------------

/// The reduced state at phase 0 by the cycle's names: the full state at `t0`
/// with the named coordinates replaced (the momenta p1, p2, the mass's r and r',
/// the rotor's psi and psi'), the rest (pose, tallies) as the run left them.
fn state_at(sim: &Simulation, t0: f64, named: &[(&'static str, f64)]) -> Vector {
    let o = sim.observe();
    let get = |name: &str, or: f64| named.iter().find(|(n, _)| *n == name).map_or(or, |(_, v)| *v);
    let mut y = sim.model().state_from_momenta(
        t0,
        sim.drive(),
        (o.x, o.y, o.theta),
        (get("r", o.r), get("r_dot", o.r_dot)),
        (get("p1", o.p1), get("p2", o.p2)),
        (get("psi", o.psi), get("psi_dot", o.psi_dot)),
    );
    y[slot::WORK] = o.work;
    y[slot::DISSIPATED] = o.dissipated;
    y
}

/// The named coordinates of a state.
fn named_of(sim: &Simulation, names: &[&'static str]) -> Vec<f64> {
    let o = sim.observe();
    names
        .iter()
        .map(|&n| match n {
            "p1" => o.p1,
            "p2" => o.p2,
            "r" => o.r,
            "r_dot" => o.r_dot,
            "psi" => o.psi,
            "psi_dot" => o.psi_dot,
            other => panic!("unknown coordinate {other}"),
        })
        .collect()
}

/// One period of the flow from the named coordinates `z` at phase 0.
fn period_map(base: &Simulation, c: &Cycle, z: &[f64]) -> Vec<f64> {
    let names: Vec<&'static str> = c.state.iter().map(|(n, _)| *n).collect();
    let named: Vec<(&'static str, f64)> = names.iter().copied().zip(z.iter().copied()).collect();
    let mut sim = base.clone();
    sim.set_state(state_at(base, c.t0, &named));
    sim.advance_to_exactly(c.t0 + c.period).unwrap();
    named_of(&sim, &names)
}

/// The monodromy of the period map at `z` by central differences in the cycle's
/// named coordinates, each with its own step: 1e-4 relative balances the
/// truncation (h^2) against the integration's noise (~1e-12 / h); 1e-6 measured
/// errors of 2e-6 in the multipliers, 1e-4 below 1e-7.
fn monodromy_at(base: &Simulation, c: &Cycle, z: &[f64]) -> nalgebra::DMatrix<f64> {
    let n = z.len();
    let mut m = nalgebra::DMatrix::zeros(n, n);
    for k in 0..n {
        let h = 1e-4 * (1.0 + z[k].abs());
        let (mut plus, mut minus) = (z.to_vec(), z.to_vec());
        plus[k] += h;
        minus[k] -= h;
        let (a, b) = (period_map(base, c, &plus), period_map(base, c, &minus));
        for i in 0..n {
            m[(i, k)] = (a[i] - b[i]) / (2.0 * h);
        }
    }
    m
}

/// The simulation at the cycle's phase 0 (the transient run to `t0`).
fn at_phase_0(s: &Scenario, c: &Cycle) -> Simulation {
    let mut base = Simulation::of(s, Direction::Forward, f64::INFINITY, CYCLE_TOL);
    base.advance_to_exactly(c.t0).unwrap();
    base
}

/// The period map's fixed point near the cycle's reported state, by Newton's
/// method on this file's own finite-difference monodromy (independent of the
/// crate's shooting), and the largest relative residual `|P(z) - z|` there.
fn fixed_point(base: &Simulation, c: &Cycle) -> (Vec<f64>, f64) {
    let mut z: Vec<f64> = c.state.iter().map(|(_, v)| *v).collect();
    let n = z.len();
    let residual = |z: &[f64]| {
        let p = period_map(base, c, z);
        let r: Vec<f64> = p.iter().zip(z).map(|(a, b)| a - b).collect();
        let size = z.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs())) / size;
        (r, worst)
    };
    for _ in 0..6 {
        let (r, worst) = residual(&z);
        if worst <= 1e-12 {
            break;
        }
        let a = monodromy_at(base, c, &z) - nalgebra::DMatrix::identity(n, n);
        let dz = a.lu().solve(&nalgebra::DVector::from_fn(n, |i, _| -r[i])).expect("M - 1 is invertible");
        for i in 0..n {
            z[i] += dz[i];
        }
    }
    let worst = residual(&z).1;
    (z, worst)
}

/// The monodromy at the fixed point and its eigenvalues.
fn finite_difference_floquet(s: &Scenario, c: &Cycle) -> (nalgebra::DMatrix<f64>, Vec<[f64; 2]>) {
    let base = at_phase_0(s, c);
    let (z, worst) = fixed_point(&base, c);
    assert!(worst < 1e-11, "the fixed point found: residual {worst:e}");
    let m = monodromy_at(&base, c, &z);
    let eig = m.complex_eigenvalues().iter().map(|z| [z.re, z.im]).collect();
    (m, eig)
}

/// The coefficients of the characteristic polynomial `prod (lambda - z_i)`,
/// well conditioned even where single roots are not (a Jordan block).
fn char_poly(z: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut c = vec![[1.0, 0.0]];
    for &[re, im] in z {
        let mut next = vec![[0.0, 0.0]; c.len() + 1];
        for (k, &[a, b]) in c.iter().enumerate() {
            next[k][0] += a;
            next[k][1] += b;
            next[k + 1][0] -= a * re - b * im;
            next[k + 1][1] -= a * im + b * re;
        }
        c = next;
    }
    c
}

/// Whether a multiplier lies within `gap` of another of the same list.
fn clustered(z: &[f64; 2], all: &[[f64; 2]], gap: f64) -> bool {
    all.iter().filter(|w| (z[0] - w[0]).hypot(z[1] - w[1]) < gap).count() > 1
}

/// Matches each multiplier of `ours` (apart from near-degenerate clusters) to
/// the nearest of `theirs`; the largest distance.
fn match_multipliers(ours: &[[f64; 2]], theirs: &[[f64; 2]]) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    let mut left: Vec<[f64; 2]> = theirs.to_vec();
    let mut worst = 0.0f64;
    for z in ours.iter().filter(|z| !clustered(z, ours, CLUSTER)) {
        let dist = |w: &[f64; 2]| (z[0] - w[0]).hypot(z[1] - w[1]);
        let i = (0..left.len()).min_by(|&a, &b| dist(&left[a]).total_cmp(&dist(&left[b]))).unwrap();
        worst = worst.max(dist(&left[i]));
        left.remove(i);
    }
    worst
}

/// The cycle's Floquet multipliers (from the variational equations) are the
/// eigenvalues of the period map's monodromy built here by finite differences:
/// each named coordinate of the phase-0 state perturbed by its own step, one
/// period integrated at the cycle's tolerance. Three cycles: the rotor sleigh
/// (p1, p2), an ellipse in the fluid with drag whose mass follows a gait (p1, p2,
/// r, r'), and a free mass on its damped spring with a torque-driven rotor on a
/// track (p1, p2, r, r', psi' — here the crate's slots hold p_r and p_psi, so
/// only the eigenvalues, not the matrices, can agree).
/// The three cycles of the Floquet checks, and whether the crate's slots are the
/// named coordinates (p1, p2, r, r'), so that the matrices can agree too.
fn floquet_cases() -> Vec<(&'static str, Scenario, bool)> {
    let rotor = rotor_sleigh(1.0, 5.0);
    let gaited = Scenario {
        params: Params {
            alpha: 0.4,
            b: 0.1,
            drag: Drag { linear: [0.3, 0.5, 0.5], quadratic: [0.0, 0.1, 0.0] },
            ..Params::default()
        },
        initial: Initial { p1: 0.2, p2: 0.5, r: 0.0, ..Initial::REST },
        mode: Mode::Driven(Driven {
            wn: 5.0,
            schedule: Default::default(),
            gait: Some(Gait { mean: 0.0, amplitude: 0.5, period: 2.0, phase: 0.0 }),
        }),
        rotor_drive: RotorDrive::Free,
        t_start: 0.0,
        t_end: 10.0,
        samples: None,
    };
    let spring = Scenario {
        params: Params {
            c: 0.4,
            track: Track { along: 0.1, across: 0.2, angle: 0.3 },
            rotor: Rotor { J: 0.3, k: 0.0, c: 0.2 },
            drag: Drag { linear: [0.3, 0.5, 0.5], quadratic: [0.0, 0.0, 0.0] },
            ..Params::default()
        },
        initial: Initial { p1: 0.2, p2: 0.5, ..Initial::REST },
        mode: Mode::Free,
        rotor_drive: RotorDrive::Torque(Gait { mean: 0.0, amplitude: 0.5, period: 3.0, phase: 0.0 }),
        t_start: 0.0,
        t_end: 10.0,
        samples: None,
    };
    vec![("rotor sleigh", rotor, true), ("mass gait", gaited, true), ("spring and torque", spring, false)]
}

#[test]
fn floquet_multipliers_match_a_finite_difference_monodromy() {
    for (name, s, same_coordinates) in floquet_cases() {
        s.validate().unwrap();
        let c = cycle::find(&s, None, CYCLE_TOL).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (m, ours) = finite_difference_floquet(&s, &c);
        let names: Vec<&str> = c.state.iter().map(|(n, _)| *n).collect();
        println!("{name}: coordinates {names:?}, cycle {:?}, finite differences {ours:?}", c.floquet);
        assert!(c.trivial.is_empty(), "{name}: no neutral coordinate");
        let worst = match_multipliers(&ours, &c.floquet);
        assert!(worst < FLOQUET, "{name}: multipliers differ by {worst:e}: {ours:?} vs {:?}", c.floquet);
        for (k, (a, b)) in char_poly(&ours).iter().zip(char_poly(&c.floquet)).enumerate() {
            let d = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!(d < FLOQUET, "{name}: characteristic polynomial's coefficient {k}: {a:?} vs {b:?}");
        }
        if same_coordinates {
            for i in 0..m.nrows() {
                for j in 0..m.ncols() {
                    let (a, b) = (m[(i, j)], c.monodromy[i][j]);
                    assert!((a - b).abs() < FLOQUET * (1.0 + b.abs()), "{name}: monodromy[{i}][{j}] {a} vs {b}");
                }
            }
        }
    }
}

/// The cycle's reported state (`Cycle.state`, what `sleigh cycle` prints) is
/// the state at phase 0 (`t0`): the period map's fixed point, which this file
/// finds by its own Newton iteration on a finite-difference monodromy. r' and
/// psi' are reported too, not only the momenta.
#[test]
fn the_cycle_state_is_its_phase_0_state() {
    let mut wrong = Vec::new();
    for (name, s, _) in floquet_cases() {
        let c = cycle::find(&s, None, CYCLE_TOL).unwrap();
        let base = at_phase_0(&s, &c);
        let (z, worst) = fixed_point(&base, &c);
        assert!(worst < 1e-11, "{name}: the fixed point found: residual {worst:e}");
        for ((coordinate, reported), fixed) in c.state.iter().zip(&z) {
            println!("{name}: {coordinate} reported {reported}, fixed point {fixed}");
            if (reported - fixed).abs() >= FIXED_POINT * (1.0 + fixed.abs()) {
                wrong
                    .push(format!("{name}: the cycle reports {coordinate} = {reported}, its phase-0 value is {fixed}"));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

// ---------------------------------------------------------------------------
// The scenario file.
// ---------------------------------------------------------------------------

const EVERY_KEY: &str = r#"{
  "params": {"M": 2, "A": 2, "B": 1, "a": 0.2, "b": 0.1, "alpha": 0.3, "m": 1, "k": 1, "eps": 1,
    "c": 0.2, "track": {"along": 0.1, "across": -0.2, "angle": 0.5},
    "rotor": {"J": 0.3, "k": 0.4, "c": 0.05},
    "drag": {"linear": [0.1, 0.2, 0.3], "quadratic": [0.01, 0.02, 0.03]}},
  "initial": {"p1": 0.5, "p2": 0.2, "r": 0.1, "r_dot": 0, "x": 0, "y": 0, "theta": 0, "psi": 0.3, "psi_dot": 0.7},
  "mode": {"driven": {"wn": 5, "gait": {"mean": 0.1, "amplitude": 0.5, "period": 2, "phase": 0.4}}},
  "rotor_drive": {"torque": {"mean": 0.1, "amplitude": 0.2, "period": 4, "phase": 1}},
  "t_start": 0, "t_end": 10 }"#;

const OLD_FILE: &str = r#"{ "params":  {"M": 2, "A": 2, "B": 1, "a": 0.2, "b": 0, "alpha": 0, "m": 1, "k": 1, "eps": 1},
  "initial": {"p1": 1, "p2": 1, "r": 1, "r_dot": 0, "x": 0, "y": 0, "theta": 0},
  "mode": {"driven": {"wn": 5, "schedule": [[0, 1], [10, 0.4]]}},
  "t_start": -200, "t_end": 200,
  "samples": [-200, -199.5, 0, 0.5] }"#;

fn keys(v: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("an object").keys().cloned().collect();
    k.sort();
    k
}

fn sorted(v: &[&str]) -> Vec<String> {
    let mut k: Vec<String> = v.iter().map(|s| s.to_string()).collect();
    k.sort();
    k
}

/// A scenario with every new key (the damper, track, rotor, drag, the rotor's
/// initial state, the mass's gait, the rotor's drive) parses and validates to
/// those values, serializes with every key, and parses back equal (a rate drive
/// too); a scenario without them serializes with none of them, so old files and
/// presets are written as they always were.
#[test]
fn scenarios_with_the_new_keys_round_trip() {
    let s = Scenario::from_json(EVERY_KEY).expect("every new key parses and validates");
    assert_eq!(s.params.c, 0.2);
    assert_eq!(s.params.track, Track { along: 0.1, across: -0.2, angle: 0.5 });
    assert_eq!(s.params.rotor, Rotor { J: 0.3, k: 0.4, c: 0.05 });
    assert_eq!(s.params.drag, Drag { linear: [0.1, 0.2, 0.3], quadratic: [0.01, 0.02, 0.03] });
    assert_eq!((s.initial.psi, s.initial.psi_dot), (0.3, 0.7));
    assert_eq!(s.rotor_drive, RotorDrive::Torque(Gait { mean: 0.1, amplitude: 0.2, period: 4.0, phase: 1.0 }));
    let Mode::Driven(d) = &s.mode else { panic!("driven") };
    assert_eq!(d.gait, Some(Gait { mean: 0.1, amplitude: 0.5, period: 2.0, phase: 0.4 }));
    let text = s.to_json_pretty();
    assert_eq!(Scenario::from_json(&text).expect("its own output parses"), s);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in ["c", "track", "rotor", "drag"] {
        assert!(v["params"].get(key).is_some(), "params.{key} written");
    }
    for key in ["psi", "psi_dot"] {
        assert!(v["initial"].get(key).is_some(), "initial.{key} written");
    }
    assert!(v["mode"]["driven"].get("gait").is_some() && v["mode"]["driven"].get("schedule").is_none());
    assert!(v["rotor_drive"].get("torque").is_some());

    let rate = EVERY_KEY.replace(r#""torque""#, r#""rate""#);
    let s = Scenario::from_json(&rate).unwrap();
    assert!(matches!(s.rotor_drive, RotorDrive::Rate(_)));
    assert_eq!(Scenario::from_json(&s.to_json_pretty()).unwrap(), s);

    // Without them: exactly the old keys.
    let old = Scenario::from_json(OLD_FILE).unwrap();
    let v: serde_json::Value = serde_json::from_str(&old.to_json_pretty()).unwrap();
    assert_eq!(keys(&v), sorted(&["params", "initial", "mode", "t_start", "t_end", "samples"]));
    assert_eq!(keys(&v["params"]), sorted(&["M", "A", "B", "a", "b", "alpha", "m", "k", "eps"]));
    assert_eq!(keys(&v["initial"]), sorted(&["p1", "p2", "r", "r_dot", "x", "y", "theta"]));
    assert_eq!(keys(&v["mode"]["driven"]), sorted(&["wn", "schedule"]));
    assert_eq!(Scenario::from_json(&old.to_json_pretty()).unwrap(), old);
    let free = Scenario::from_json(
        &OLD_FILE.replace(r#"{"driven": {"wn": 5, "schedule": [[0, 1], [10, 0.4]]}}"#, r#""free""#),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&free.to_json_pretty()).unwrap();
    assert_eq!(v["mode"], serde_json::json!("free"));
    assert!(v.get("rotor_drive").is_none());

    // Every preset without the additions is written without their keys.
    for p in presets::all() {
        let s = &p.scenario;
        let plain = s.params.c == 0.0
            && s.params.track == Track::default()
            && s.params.rotor == Rotor::default()
            && s.params.drag == Drag::default();
        let v: serde_json::Value = serde_json::from_str(&s.to_json_pretty()).unwrap();
        if plain {
            for key in ["c", "track", "rotor", "drag"] {
                assert!(v["params"].get(key).is_none(), "{}: params.{key} written", p.name);
            }
        }
        if s.rotor_drive.is_free() {
            assert!(v.get("rotor_drive").is_none(), "{}", p.name);
        }
        if s.initial.psi == 0.0 && s.initial.psi_dot == 0.0 {
            assert!(v["initial"].get("psi").is_none() && v["initial"].get("psi_dot").is_none(), "{}", p.name);
        }
    }
}

// ---------------------------------------------------------------------------
// The command line.
// ---------------------------------------------------------------------------

/// `sleigh cycle` finds the rotor sleigh's cycle (exit 0, JSON with the published
/// mean speed) and refuses a scenario with no periodic drive (exit 2, naming
/// `mode`).
#[test]
fn cli_cycle_finds_the_rotor_sleigh_and_refuses_an_undriven_one() {
    let o = sleigh(&["cycle", "--preset", "rotor-sleigh"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let mean_u = v["mean_u"].as_f64().expect("mean_u");
    assert!(rel(mean_u, 0.347555) < CLI_MEAN_U, "mean_u {mean_u}");
    assert_eq!(v["stable"], serde_json::json!(true));

    let o = sleigh(&["cycle", "--preset", "fig-3.4.15"]);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{msg}");
    assert!(msg.contains("mode:"), "names the mode: {msg}");
    assert!(!msg.contains("panicked"));
}

/// Bad values of the new keys: exit 2 and a one-line message naming the field.
#[test]
fn cli_bad_new_values_exit_2_naming_the_field() {
    let base: serde_json::Value =
        serde_json::from_str(&presets::find("rotor-sleigh").unwrap().scenario.to_json_pretty()).unwrap();
    let gait = |period: f64| serde_json::json!({"mean": 0, "amplitude": 0.5, "period": period});
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("params.drag.linear[1]", Box::new(|v| v["params"]["drag"]["linear"][1] = serde_json::json!(-0.85))),
        ("params.rotor.J", Box::new(|v| v["params"]["rotor"]["J"] = serde_json::json!(-0.002))),
        ("params.c", Box::new(|v| v["params"]["c"] = serde_json::json!(-1))),
        ("params.rotor.k", Box::new(|v| v["params"]["rotor"]["k"] = serde_json::json!(-1))),
        (
            "mode.driven.gait.period",
            Box::new(move |v| v["mode"] = serde_json::json!({"driven": {"wn": 5, "gait": gait(0.0)}})),
        ),
        (
            "mode.driven.gait",
            Box::new(move |v| {
                v["mode"] = serde_json::json!({"driven": {"wn": 5, "schedule": [[0, 1]], "gait": gait(1.0)}})
            }),
        ),
        ("rotor_drive", Box::new(|v| v["params"]["rotor"]["J"] = serde_json::json!(0))),
    ];
    for (k, (field, edit)) in cases.iter().enumerate() {
        let mut v = base.clone();
        edit(&mut v);
        let path = write_temp("beyond", &format!("bad-{k}.json"), &v.to_string());
        refuses_naming(&path, field);
    }
}

/// `sleigh run` on the rotor sleigh writes the rotor's, the work's and the
/// dissipation's columns after the first eleven.
#[test]
fn cli_run_writes_the_rotor_columns() {
    let o = sleigh(&["run", "--preset", "rotor-sleigh"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("t,x,y,theta,r,r_dot,omega,u,p1,p2,energy,psi,psi_dot,tau,work,dissipated"));
    let row: Vec<f64> = lines.next().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(row.len(), 16);
    assert_eq!(row[8], -0.2, "p1 at t = 0");
}

/// `sleigh sweep` varies the rotor's gait by its path and reports the mean speed
/// and turning over the last whole period: three rows, no errors.
#[test]
fn cli_sweep_varies_the_rotor_gait() {
    let o = sleigh(&[
        "sweep",
        "--preset",
        "rotor-sleigh",
        "--vary",
        "rotor_drive.rate.period=1:2:3",
        "--observe",
        "mean_u,mean_omega",
        "--t-end",
        "60",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "a header and 3 rows: {out}");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(&header[..3], &["rotor_drive.rate.period", "mean_u", "mean_omega"], "{}", lines[0]);
    for (row, period) in lines[1..].iter().zip([1.0, 1.5, 2.0]) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells[0].parse::<f64>().unwrap(), period, "{row}");
        let (u, w): (f64, f64) = (cells[1].parse().unwrap(), cells[2].parse().unwrap());
        assert!(u > 0.0 && u.is_finite() && w.abs() < 1e-6, "{row}");
        assert!(cells[3..].iter().all(|c| c.is_empty()), "no error: {row}");
    }
}
