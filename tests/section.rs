//! `sleigh section` as a user runs it: crossings on the surface in the direction
//! asked, `sleigh run`'s columns, the count and the end time respected, bad flags
//! named.

use std::process::{Command, Output};

fn sleigh(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sleigh")).args(args).output().expect("sleigh runs")
}

fn rows(o: &Output) -> (String, Vec<Vec<f64>>) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout.clone()).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

#[test]
fn crossings_lie_on_the_surface_in_the_direction_asked() {
    let (header, up) = rows(&sleigh(&["section", "--preset", "fig-3.4.7", "--count", "20"]));
    assert_eq!(header, "t,x,y,theta,r,r_dot,omega,u,p1,p2,energy", "sleigh run's columns");
    assert_eq!(up.len(), 20, "--count");
    for w in up.windows(2) {
        assert!(w[0][0] < w[1][0], "in time order");
    }
    for row in &up {
        assert!(row[4].abs() <= 1e-9 && row[5] > 0.0, "r = 0 going up: {row:?}");
    }
    // p1 = 0 both ways, until t = 100.
    let (_, both) = rows(&sleigh(&[
        "section",
        "--preset",
        "fig-3.4.15",
        "--surface",
        "p1=0",
        "--direction",
        "both",
        "--t-end",
        "100",
    ]));
    assert!(!both.is_empty() && both.iter().all(|r| r[0] <= 100.0 && r[8].abs() <= 1e-9), "{both:?}");
    // A driven scenario has the actuator's columns too.
    let (driven, _) = rows(&sleigh(&["section", "--preset", "fig-4.2.6", "--surface", "theta=1", "--count", "1"]));
    assert!(driven.ends_with(",r_target,F,work"), "{driven}");
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    for (args, flag) in [
        (vec!["section", "--surface", "t=0"], "--surface"),
        (vec!["section", "--surface", "r"], "--surface"),
        (vec!["section", "--direction", "left"], "--direction"),
        (vec!["section", "--count", "0"], "--count"),
        (vec!["section", "--t-end", "-5"], "--t-end"),
        (vec!["section", "--preset", "fig-9"], "--preset"),
    ] {
        let o = sleigh(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}
