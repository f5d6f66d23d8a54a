//! Bodies of any shape: the panel method against closed forms and tabulated
//! values, the tensor's symmetries and covariance, and sleighs of other shapes
//! conserving energy and keeping the blade's constraint.

use chaplygin_sleigh::sim::model::panel_method::{self, PANELS, tensor_of_panels};
use chaplygin_sleigh::sim::model::shape::{self, Body, Naca4, Shape, TensorBody, intern};
use chaplygin_sleigh::sim::{Params, Scenario, Tolerance, run};
use glam::DVec2;

const PI: f64 = std::f64::consts::PI;
/// The issue's bound for the default resolution on ellipses: of the largest entry.
const ELLIPSE: f64 = 1e-4;
/// The square's tabulated coefficients are given to three or four digits.
const TABULATED: f64 = 1e-3;
/// Couplings a symmetry forbids, relative to the largest entry.
const SYMMETRY: f64 = 1e-9;
/// Rotating or moving the outline, relative to the largest entry (the panels
/// differ, so the discretisation error differs at the default resolution's level).
const COVARIANCE: f64 = 1e-5;

fn max_abs(f: &[[f64; 3]; 3]) -> f64 {
    f.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn unit_tensor(body: &Body) -> ([[f64; 3]; 3], f64) {
    match intern(body).unwrap().shape {
        Shape::Outline { f, area, .. } => (f, area),
        other => panic!("{other:?}"),
    }
}

/// The ellipse's outline of `n` panels, as the shape library samples it.
fn ellipse_polygon(a: f64, b: f64, n: usize) -> Vec<DVec2> {
    Body::Ellipse { A: a, B: b }.outline(n).unwrap()
}

#[test]
fn the_panel_method_gives_the_ellipses_closed_form() {
    for (a, b) in [(1.0, 1.0), (2.0, 1.0), (2.0, 0.5), (5.0, 0.2), (1.0, 0.05)] {
        let exact =
            [[PI * (a * a - b * b) * (a * a - b * b) / 8.0, 0.0, 0.0], [0.0, PI * b * b, 0.0], [0.0, 0.0, PI * a * a]];
        let f = panel_method::added_mass(|n| ellipse_polygon(a, b, n), DVec2::ZERO, PANELS);
        let err = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| (f[i][j] - exact[i][j]).abs())
            .fold(0.0, f64::max);
        assert!(err < ELLIPSE * max_abs(&exact), "{a} x {b}: error {err:e} of {:e}", max_abs(&exact));
    }
}

/// The convergence docs/BENCHMARKS.md's table shows: second order without
/// extrapolation, and far smaller errors with it.
#[test]
fn the_panel_method_converges_at_second_order() {
    let (a, b) = (2.0, 0.5);
    let exact = PI * a * a;
    let err = |n: usize| (tensor_of_panels(&ellipse_polygon(a, b, n), DVec2::ZERO)[2][2] - exact).abs();
    let (e1, e2, e3) = (err(64), err(128), err(256));
    for (coarse, fine) in [(e1, e2), (e2, e3)] {
        let order = (coarse / fine).log2();
        assert!((1.8..2.3).contains(&order), "order {order}: {coarse:e} then {fine:e}");
    }
}

#[test]
fn a_square_has_the_tabulated_added_mass_and_moment() {
    let square = Body::polygon(&[[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]]);
    let (f, area) = unit_tensor(&square);
    assert_eq!(area, 4.0);
    // Half side 1: 1.513 pi a² for translation (tabulated 1.51), 0.2306 pi a⁴ for rotation.
    assert!((f[1][1] / PI - 1.513).abs() < TABULATED * 1.513, "{}", f[1][1] / PI);
    assert!((f[2][2] / PI - 1.513).abs() < TABULATED * 1.513, "{}", f[2][2] / PI);
    assert!((f[0][0] / PI - 0.2306).abs() < 2.0 * TABULATED, "{}", f[0][0] / PI);
    assert!(f[0][1].abs() + f[0][2].abs() + f[1][2].abs() < SYMMETRY * max_abs(&f), "{f:?}");
}

/// A foil symmetric about f1 has F_w1 = F_12 = 0; a cambered one does not. An
/// outline with no symmetry couples everything.
#[test]
fn couplings_vanish_by_the_outlines_symmetries() {
    let foil = |code: &str| {
        Body::Naca4(Naca4 { code: Some(code.into()), thickness: None, camber: None, camber_at: None, chord: 2.0 })
    };
    let (sym, _) = unit_tensor(&foil("0012"));
    let s = SYMMETRY * max_abs(&sym);
    assert!(sym[0][1].abs() < s && sym[1][2].abs() < s, "{sym:?}");
    assert!(sym[0][2].abs() > 1e-4 * max_abs(&sym), "no fore–aft symmetry: F_w2 {sym:?}");
    let (cambered, _) = unit_tensor(&foil("4412"));
    assert!(cambered[0][1].abs() > 1e-4 * max_abs(&cambered), "camber couples: {cambered:?}");
    let lopsided = Body::polygon(&[[0.0, 0.0], [3.0, 0.4], [2.0, 1.5], [0.3, 1.0]]);
    let (f, _) = unit_tensor(&lopsided);
    assert!(f[0][1].abs() > 1e-3 && f[0][2].abs() > 1e-3 && f[1][2].abs() > 1e-3, "{f:?}");
}

/// Rotating the outline by beta rotates the translational block and the
/// couplings as vectors; F_ww is unchanged. Moving the outline changes nothing
/// (F is about the centroid). The rigid-body rule moves F to another point.
#[test]
fn the_tensor_rotates_and_moves_as_a_rigid_body_tensor() {
    let base: Vec<DVec2> = [[0.0, 0.0], [3.0, 0.4], [2.0, 1.5], [0.3, 1.0]].map(DVec2::from).to_vec();
    let (f, _) = unit_tensor(&Body::Polygon(base.clone()));
    let tol = COVARIANCE * max_abs(&f);
    let beta: f64 = 0.7;
    let (s, c) = beta.sin_cos();
    let turned: Vec<DVec2> = base.iter().map(|p| DVec2::new(c * p[0] - s * p[1], s * p[0] + c * p[1])).collect();
    let (g, _) = unit_tensor(&Body::Polygon(turned));
    // R maps (w, V) in the old axes to the new: w unchanged, V rotated.
    let r = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
    for i in 0..3 {
        for j in 0..3 {
            let want: f64 = (0..3).map(|k| (0..3).map(|l| r[i][k] * f[k][l] * r[j][l]).sum::<f64>()).sum();
            assert!((g[i][j] - want).abs() < tol, "[{i}][{j}]: {} vs {want}", g[i][j]);
        }
    }
    let shifted: Vec<DVec2> = base.iter().map(|p| DVec2::new(p[0] + 5.0, p[1] - 2.0)).collect();
    let (h, _) = unit_tensor(&Body::Polygon(shifted));
    for i in 0..3 {
        for j in 0..3 {
            assert!((h[i][j] - f[i][j]).abs() < tol, "moved: [{i}][{j}]");
        }
    }
    // The panel method about another point Q, moved back to the centroid.
    let body = Body::Polygon(base.clone());
    let outline = body.outline(PANELS).unwrap();
    let (_, centroid, _) = shape::mass_properties(&outline);
    let q = DVec2::new(centroid[0] - 0.8, centroid[1] + 0.3);
    let at_q = tensor_of_panels(&outline, q);
    let back = shape::moved_to_centroid(at_q, [centroid[0] - q[0], centroid[1] - q[1]]);
    let at_c = tensor_of_panels(&outline, centroid);
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (back[i][j] - at_c[i][j]).abs() < 1e-9 * max_abs(&at_c),
                "[{i}][{j}]: {} vs {}",
                back[i][j],
                at_c[i][j]
            );
        }
    }
}

#[test]
fn every_shape_gives_a_positive_definite_tensor() {
    let bodies = [
        Body::Naca4(Naca4 { code: None, thickness: Some(0.15), camber: Some(0.04), camber_at: Some(0.3), chord: 3.0 }),
        Body::Joukowski { a: 0.5, thickness: 0.1, camber: 0.08 },
        Body::Stadium { length: 2.0, radius: 0.5 },
        Body::RoundedRectangle { width: 3.0, height: 1.0, radius: 0.2 },
        Body::Fish { length: 3.0, thickness: 0.25 },
        Body::polygon(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 0.4], [0.0, 1.0]]),
    ];
    for b in bodies {
        let (f, area) = unit_tensor(&b);
        assert!(area > 0.0, "{b:?}");
        let m1 = f[0][0];
        let m2 = f[0][0] * f[1][1] - f[0][1] * f[1][0];
        let det = f[0][0] * (f[1][1] * f[2][2] - f[1][2] * f[2][1]) - f[0][1] * (f[1][0] * f[2][2] - f[1][2] * f[2][0])
            + f[0][2] * (f[1][0] * f[2][1] - f[1][1] * f[2][0]);
        assert!(m1 > 0.0 && m2 > 0.0 && det > 0.0, "{}: {f:?}", b.kind());
    }
}

#[test]
fn bad_bodies_are_named() {
    let field = |b: Body| intern(&b).unwrap_err();
    let e = field(Body::polygon(&[[0.0, 0.0], [1.0, 0.0]]));
    assert_eq!(e.field, "body.polygon");
    assert!(e.message.contains("at least 3"), "{}", e.message);
    let bowtie = field(Body::polygon(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]));
    assert!(bowtie.message.contains("crosses itself"), "{}", bowtie.message);
    let flat = field(Body::polygon(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]));
    assert!(flat.message.contains("zero area"), "{}", flat.message);
    let nan = field(Body::polygon(&[[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]]));
    assert_eq!(nan.field, "body.polygon[1]");
    let code = field(Body::Naca4(Naca4 {
        code: Some("24x2".into()),
        thickness: None,
        camber: None,
        camber_at: None,
        chord: 1.0,
    }));
    assert_eq!(code.field, "body.naca4.code");
    let t = |f: [[f64; 3]; 3]| field(Body::Tensor(TensorBody { I_C: 1.0, F: f, A: None, B: None }));
    let asym = t([[1.0, 0.2, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert!(asym.field == "body.tensor.F" && asym.message.contains("symmetric"), "{asym:?}");
    let indefinite = t([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert!(indefinite.message.contains("positive semidefinite"), "{indefinite:?}");
    // In a scenario file the message keeps its key.
    let text = scenario_json(r#"{"polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}"#);
    let err = Scenario::from_json(&text).unwrap_err().to_string();
    assert!(err.contains("params") && err.contains("body.polygon") && err.contains("crosses itself"), "{err}");
}

fn scenario_json(body: &str) -> String {
    format!(
        r#"{{"params": {{"M": 2, "a": 0.1, "m": 1, "k": 1, "eps": 1, "body": {body}}},
            "initial": {{"p1": 0.2, "p2": 1.0, "r": 0.5}}, "t_end": 200, "samples": {{"from": 0, "to": 200, "every": 1}}}}"#
    )
}

/// Sleighs of other shapes (one with every coupling) conserve energy and keep
/// the blade's constraint, and a file round-trips the body.
#[test]
fn sleighs_of_any_shape_conserve_energy_and_files_keep_their_body() {
    const DRIFT: f64 = 1e-9;
    for body in [
        r#"{"polygon": [[0, 0], [3, 0.4], [2, 1.5], [0.3, 1.0]]}"#,
        r#"{"naca4": {"code": "2412", "chord": 3}}"#,
        r#"{"fish": {"length": 3, "thickness": 0.25}}"#,
        r#"{"tensor": {"I_C": 1.2, "F": [[0.5, 0.1, -0.2], [0.1, 1.5, 0.3], [-0.2, 0.3, 2.0]]}}"#,
    ] {
        let s = Scenario::from_json(&scenario_json(body)).unwrap_or_else(|e| panic!("{body}: {e}"));
        assert!(!s.params.body.is_ellipse());
        let back = Scenario::from_json(&s.to_json_pretty()).unwrap();
        assert_eq!(back, s, "round trip of {body}");
        let traj = run(&s, Tolerance::new(1e-12, 1e-14)).unwrap();
        let e0 = traj.samples[0].obs.energy;
        let worst = traj.samples.iter().map(|x| (x.obs.energy - e0).abs() / e0.abs()).fold(0.0, f64::max);
        assert!(worst < DRIFT, "{body}: energy drift {worst:e}");
        let moved = traj.samples.last().unwrap().obs.position().length();
        assert!(moved > 1.0, "{body}: the sleigh moves ({moved})");
    }
}

/// The ellipse's runs do not change: `params.body: {"ellipse": …}` is the
/// top-level A, B, with its closed form.
#[test]
fn an_ellipse_body_is_the_ellipse_of_a_and_b() {
    let s = Scenario::from_json(&scenario_json(r#"{"ellipse": {"A": 2, "B": 1}}"#)).unwrap();
    assert!(s.params.body.is_ellipse());
    assert_eq!((s.params.A, s.params.B), (2.0, 1.0));
    let p = Params { A: 2.0, B: 1.0, ..s.params };
    assert_eq!(p, s.params);
}

/// Threads interning the same new body at once get the same reference.
#[test]
fn a_body_met_on_several_threads_at_once_is_one_body() {
    let body = Body::Fish { length: 2.345, thickness: 0.2 };
    let refs: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4).map(|_| s.spawn(|| intern(&body).unwrap())).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(refs.windows(2).all(|w| w[0] == w[1]), "{refs:?}");
}
