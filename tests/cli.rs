//! The `sleigh` command line as a user runs it: exit codes, messages, output.

mod common;

use common::cli::{refuses_naming, sleigh, stderr, write_temp};

const GOOD: &str = r#"{ "params":  {"M": 2, "A": 2, "B": 1, "a": 0.2, "b": 0, "alpha": 0, "m": 1, "k": 1, "eps": 1},
  "initial": {"p1": 1, "p2": 1, "r": 1, "r_dot": 0, "x": 0, "y": 0, "theta": 0},
  "mode": "free",
  "t_start": -200, "t_end": 200,
  "samples": [-200, -199.5, 0, 0.5] }"#;

#[test]
fn runs_the_issue_example() {
    let path = write_temp("cli", "good.json", GOOD);
    let o = sleigh(&["run", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "t,x,y,theta,r,r_dot,omega,u,p1,p2,energy");
    assert_eq!(lines.len(), 5);
    let t: Vec<f64> = lines[1..].iter().map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
    assert_eq!(t, vec![-200.0, -199.5, 0.0, 0.5]);
    let row0: Vec<f64> = lines[3].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!((row0[8], row0[9]), (1.0, 1.0), "p1, p2 at t = 0 are the initial momenta");
}

#[test]
fn driven_output_has_the_actuator_columns_and_writes_files() {
    let out = std::env::temp_dir().join(format!("sleigh-cli-{}-driven.csv", std::process::id()));
    let o = sleigh(&["run", "--preset", "fig-4.2.6", "-o", out.to_str().unwrap(), "--rtol", "1e-9"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("t,x,y,theta,r,r_dot,omega,u,p1,p2,energy,r_target,F,work\n"));
    assert_eq!(text.lines().count(), 1 + 601);
}

#[test]
fn presets_are_listed_shown_and_run_identically_from_their_json() {
    let o = sleigh(&["presets"]);
    assert!(o.status.success());
    let list = String::from_utf8(o.stdout).unwrap();
    for name in ["fig-3.4.1", "fig-3.4.7", "fig-3.4.14", "fig-3.4.19", "fig-4.2.1", "fig-4.2.7", "fig-4.4.3"] {
        assert!(list.lines().any(|l| l == name), "{name} listed");
    }
    let shown = sleigh(&["show", "--preset", "fig-3.4.13"]);
    assert!(shown.status.success());
    let path = write_temp("cli", "shown.json", &String::from_utf8(shown.stdout).unwrap());
    let a = sleigh(&["run", path.to_str().unwrap()]);
    let b = sleigh(&["run", "--preset", "fig-3.4.13"]);
    assert!(a.status.success() && b.status.success());
    assert_eq!(a.stdout, b.stdout, "a preset's JSON runs to the same numbers");
}

/// Each invalid field: exit 2 and a one-line message that names it.
#[test]
fn bad_files_exit_2_naming_the_field() {
    let cases: &[(&str, &str, &str)] = &[
        (r#""A": 2"#, r#""A": 0"#, "params.A"),
        (r#""B": 1"#, r#""B": -1"#, "params.B"),
        (r#""M": 2"#, r#""M": "heavy""#, "params.M"),
        (r#""m": 1"#, r#""m": -0.1"#, "params.m"),
        (r#""k": 1"#, r#""k": -1"#, "params.k"),
        (r#""eps": 1"#, r#""eps": -1"#, "params.eps"),
        (r#""a": 0.2"#, r#""a": 1e300"#, "params.a"),
        (r#""eps": 1"#, r#""eps": 1, "rho": 2"#, "params.rho"),
        (r#""p1": 1"#, r#""p1": null"#, "initial.p1"),
        (r#""r_dot": 0"#, r#""r_dot": 0, "z": 1"#, "initial.z"),
        (r#""free""#, r#""spring""#, "mode"),
        (r#""free""#, r#"{"driven": {"wn": -1, "schedule": [[0, 1]]}}"#, "mode.driven.wn"),
        (r#""free""#, r#"{"driven": {"wn": 5, "schedule": []}}"#, "mode.driven.schedule"),
        (r#""free""#, r#"{"driven": {"wn": 5, "schedule": [[-5, 2]]}}"#, "mode.driven.schedule[0][1]"),
        (r#""free""#, r#"{"driven": {"wn": 5, "schedule": [[0, 1], [-1, 2]]}}"#, "mode.driven.schedule[1][0]"),
        (r#""free""#, r#"{"driven": {"wn": 5, "shedule": [[0, 1]]}}"#, "mode.driven.shedule"),
        (r#""t_start": -200"#, r#""t_start": 10"#, "t_start"),
        (r#""t_end": 200"#, r#""t_end": -1"#, "t_end"),
        (r#"0.5]"#, r#"201]"#, "samples[3]"),
        (r#"[-200, -199.5, 0, 0.5]"#, r#"{"from": 0, "to": 10, "every": 0}"#, "samples.every"),
        (r#""mode": "free","#, r#""mode": "free", "speed": 2,"#, "speed"),
    ];
    for (from, to, field) in cases {
        assert!(GOOD.contains(from), "{from}");
        let path = write_temp("cli", "bad.json", &GOOD.replacen(from, to, 1));
        refuses_naming(&path, field);
    }
}

#[test]
fn other_bad_input_exits_2() {
    let garbage = write_temp("cli", "garbage.json", "\u{0}\u{1}not json at all");
    for args in [
        vec!["run", garbage.to_str().unwrap()],
        vec!["run", "/nonexistent/scenario.json"],
        vec!["run", "--preset", "fig-9.9.9"],
        vec!["show", "--preset", "nope"],
        vec!["run", "--preset", "fig-3.4.1", "--rtol", "0"],
        vec!["run", "--preset", "fig-3.4.1", "--atol", "NaN"],
        vec!["run", "--preset", "fig-3.4.1", "--rtol", "abc"],
        vec!["run"],
    ] {
        let o = sleigh(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
    let o = sleigh(&["run", "--preset", "fig-3.4.1", "--rtol", "0"]);
    assert!(stderr(&o).contains("--rtol"), "{}", stderr(&o));
}

#[test]
fn help_explains_the_commands() {
    let o = sleigh(&["--help"]);
    let text = String::from_utf8(o.stdout).unwrap();
    for word in ["run", "presets", "show"] {
        assert!(text.contains(word));
    }
    let o = sleigh(&["run", "--help"]);
    let text = String::from_utf8(o.stdout).unwrap();
    for word in ["--preset", "--rtol", "--atol", "-o", "r_target,F,work"] {
        assert!(text.contains(word), "run --help mentions {word}");
    }
}

#[test]
fn steer_prints_one_line_per_goal_and_the_summary_last() {
    let goals = write_temp("cli", "goals.json", "[[1.017, -5.142], [3.375, -3.866]]");
    let o = sleigh(&["steer", "--preset", "fig-4.2.1", "--eps", "0", "--goals", goals.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert!(lines[0].starts_with("goal 1: (1.017, -5.142)") && lines[1].starts_with("goal 2: "), "{out}");
    // steer: success=K/N median_time=T plan_ms=P
    let last = lines[2].strip_prefix("steer: ").expect("summary line");
    let fields: Vec<(&str, &str)> = last.split(' ').map(|f| f.split_once('=').unwrap()).collect();
    let names: Vec<&str> = fields.iter().map(|f| f.0).collect();
    assert_eq!(names, ["success", "median_time", "plan_ms"]);
    let (k, n) = fields[0].1.split_once('/').unwrap();
    assert_eq!((k.parse::<usize>().unwrap(), n.parse::<usize>().unwrap()), (2, 2));
    assert!(fields[1].1.parse::<f64>().unwrap() > 0.0);
    assert!(fields[2].1.parse::<f64>().unwrap() > 0.0);
    // Each goal's line ends with the actuator's work, gross at least |net|.
    for line in &lines[..2] {
        let work = |key: &str| -> f64 {
            let tail = line.split(&format!(" {key}=")).nth(1).unwrap_or_else(|| panic!("{key} in {line}"));
            tail.split(' ').next().unwrap().parse().unwrap()
        };
        assert!(work("work_gross") >= work("work_net").abs() && work("work_gross") > 0.0, "{line}");
    }
}

/// --route visits its waypoints in one run (each line a waypoint, times
/// increasing); --max-work holds the mass once the gross work reaches it.
#[test]
fn steer_follows_a_route_and_keeps_a_work_budget() {
    let route = write_temp("cli", "route.json", "[[4, 2], [6, -2], [2, -5]]");
    let o = sleigh(&["steer", "--preset", "fig-4.2.1", "--route", route.to_str().unwrap(), "--t-max", "900"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let times: Vec<f64> = out
        .lines()
        .filter(|l| l.starts_with("waypoint "))
        .map(|l| l.split(" reached t=").nth(1).expect("reached").split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 3, "{out}");
    assert!(times.windows(2).all(|w| w[0] < w[1]), "in order: {times:?}");
    assert!(out.lines().last().unwrap().starts_with("steer: success=3/3 "), "{out}");
    let o = sleigh(&["steer", "--preset", "fig-4.2.1", "--random", "1", "--max-work", "0.05", "--t-max", "100"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains("budget_spent_at="), "{out}");
    let o = sleigh(&["steer", "--preset", "fig-4.2.1", "--random", "1", "--max-work", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--max-work"), "{}", stderr(&o));
}

#[test]
fn steer_refuses_bad_bounds_and_goal_files_by_name() {
    let o = sleigh(&["steer", "--preset", "fig-4.2.1", "--r-min", "2", "--r-max", "1", "--random", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--r-max"), "{}", stderr(&o));
    let goals = write_temp("cli", "bad-goals.json", "[[1, 2], [3]]");
    let o = sleigh(&["steer", "--goals", goals.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--goals") && stderr(&o).contains("[[x, y], ...]"), "{}", stderr(&o));
    let o = sleigh(&["steer", "--capture", "0", "--random", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--capture"), "{}", stderr(&o));
}

/// A swimmer is steered by its gait's mean: rotor-sleigh (no mass, m = 0) by
/// its rotor's, within the rotor's own limits, which the line reports as
/// target=[lo, hi]; a sleigh with neither a mass nor a driven rotor is
/// refused, naming params.m.
#[test]
fn steer_steers_a_swimmer_by_its_gaits_mean() {
    let goals = write_temp("cli", "swim-goals.json", "[[1.017, -5.142]]");
    let o = sleigh(&["steer", "--preset", "rotor-sleigh", "--goals", goals.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.lines().last().unwrap().starts_with("steer: success=1/1 "), "{out}");
    let range = out.split(" target=[").nth(1).unwrap().split(']').next().unwrap();
    let (lo, hi) = range.split_once(", ").unwrap();
    let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
    assert!(lo >= -1000.0 && hi <= 1000.0 && hi - lo > 100.0, "the rotor's mean moved within its limits: {out}");
    let path = write_temp(
        "cli",
        "no-lever.json",
        &sleigh_json("rotor-sleigh", |v| v["rotor_drive"] = serde_json::json!("free")),
    );
    let o = sleigh(&["steer", path.to_str().unwrap(), "--random", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("params.m"), "{}", stderr(&o));
}

/// A preset's scenario as `sleigh show` prints it, edited.
fn sleigh_json(preset: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let o = sleigh(&["show", "--preset", preset]);
    let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    edit(&mut v);
    v.to_string()
}

/// The app's CSV export is `sleigh run` on the scenario it saves as JSON, byte
/// for byte natively (the page is compared in the browser test).
#[test]
fn the_apps_csv_export_equals_sleigh_run() {
    let mut lab = chaplygin_sleigh::lab::Lab::from_preset("fig-4.2.6");
    lab.set_span(20.0, 60.0).unwrap();
    let path = write_temp("cli", "exported.json", &lab.scenario().to_json_pretty());
    let out = sleigh(&["run", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let app = lab.run_csv().unwrap();
    assert_eq!(String::from_utf8(app).unwrap(), String::from_utf8(out.stdout).unwrap());
}

/// `sleigh presets --explain` adds each figure's teaching text.
#[test]
fn presets_can_explain_themselves() {
    let plain = String::from_utf8(sleigh(&["presets"]).stdout).unwrap();
    let out = sleigh(&["presets", "--explain"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let n = chaplygin_sleigh::sim::scenario::presets::all().len();
    assert_eq!(text.matches("\n    About: ").count(), n);
    assert!(!plain.contains("About: "));
}

/// `sleigh params` prints the parameter table the app, links and checks are
/// built from; docs/CLI.md shows the same table.
#[test]
fn params_lists_the_table_and_the_cli_doc_shows_it() {
    let out = sleigh(&["params"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for f in chaplygin_sleigh::sim::model::params::PARAMS {
        assert!(text.contains(&format!("| `params.{}` |", f.name)), "{} missing:\n{text}", f.name);
    }
    assert!(text.contains("| `params.A` | in [1e-6, 1e6] |"), "{text}");
    assert!(text.contains("| `mode.driven.wn` |"), "{text}");
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/CLI.md")).unwrap();
    assert!(doc.contains(&text), "docs/CLI.md shows `sleigh params` as it prints it now");
}

/// The review's corrections, as the command line shows them.
#[test]
fn show_gives_the_corrected_windows() {
    let out = sleigh(&["show", "--preset", "fig-3.4.13"]);
    let json = String::from_utf8(out.stdout).unwrap();
    assert!(json.contains("\"t_start\": -200"), "{json}");
}

/// `sleigh shape` prints a body's numbers; `run` and `sweep` take any body; a bad
/// body exits 2 naming it.
#[test]
fn shape_prints_a_foils_numbers_and_run_takes_any_body() {
    let foil = r#"{"params": {"M": 2, "a": 0.3, "m": 1, "k": 1, "eps": 1, "body": {"naca4": {"code": "0012", "chord": 4}}},
        "initial": {"p1": 0.2, "p2": 1.0, "r": 0.5}, "t_end": 20}"#;
    let path = write_temp("cli", "foil.json", foil);
    let o = sleigh(&["shape", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["body"], "naca4");
    let f = |i: usize, j: usize| v["F"][i][j].as_f64().unwrap();
    let rho = v["rho_F"].as_f64().unwrap();
    // A thin symmetric foil across the flow is nearly a flat plate: pi rho (c/2)².
    assert!((f(2, 2) / (rho * std::f64::consts::PI * 4.0) - 1.0).abs() < 0.15, "{}", f(2, 2));
    assert!(f(0, 1).abs() < 1e-9 && f(1, 2).abs() < 1e-9, "symmetric about f1");
    assert_eq!(v["contact_inside"], true);
    let ellipse = sleigh(&["shape", "--preset", "fig-3.4.15"]);
    let e: serde_json::Value = serde_json::from_slice(&ellipse.stdout).unwrap();
    assert_eq!((e["body"].as_str(), e["F"][2][2].as_f64()), (Some("ellipse"), Some(4.0)));
    let run = sleigh(&["run", path.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(String::from_utf8_lossy(&run.stdout).lines().count() > 10);
    let sweep = sleigh(&["sweep", path.to_str().unwrap(), "--vary", "alpha=0:1:2", "--observe", "net"]);
    assert!(sweep.status.success(), "{}", stderr(&sweep));
    let bad = write_temp("cli", "bad.json", &foil.replace(r#""code": "0012""#, r#""code": "12""#));
    let o = sleigh(&["shape", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("body.naca4.code"), "{}", stderr(&o));
}
