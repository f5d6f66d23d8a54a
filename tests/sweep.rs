//! `sleigh sweep` as a user runs it: rows equal `sleigh run`'s row at T for the
//! same cell, shards concatenate to the whole, thread counts give the same bytes,
//! and bad flags exit 2 naming the flag.

use std::io::Write;
use std::process::{Command, Output};

use chaplygin_sleigh::sim::Tolerance;
use chaplygin_sleigh::sim::explore::sweep::{DEFAULT_OBSERVE, Observable, Sweep, Vary};
use chaplygin_sleigh::sim::scenario::presets;

fn sleigh(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sleigh")).args(args).output().expect("sleigh runs")
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

const GRID: [&str; 6] = ["--vary", "alpha=-0.5:1.5:4", "--vary", "r=-1:1:3", "--t-end", "30"];

/// Any cell's row holds, bit for bit, `sleigh run`'s row at T of that cell's scenario.
#[test]
fn rows_are_sleigh_runs_last_row() {
    let out = stdout(&sleigh(&[
        "sweep",
        "--preset",
        "fig-4.2.6",
        "--vary",
        "alpha=-0.5:1.5:4",
        "--vary",
        "wn=1:9:3",
        "--t-end",
        "30",
    ]));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], format!("params.alpha,mode.driven.wn,{DEFAULT_OBSERVE},error"));
    assert_eq!(lines.len(), 1 + 12);
    let sweep = Sweep {
        base: presets::find("fig-4.2.6").unwrap().scenario,
        vary: vec![Vary::parse("alpha=-0.5:1.5:4").unwrap(), Vary::parse("wn=1:9:3").unwrap()],
        observe: Observable::parse_list(DEFAULT_OBSERVE).unwrap(),
        t_end: 30.0,
        tol: Tolerance::new(1e-10, 1e-12),
    };
    let dir = std::env::temp_dir().join(format!("sleigh-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for index in [0, 5, 11] {
        let path = dir.join(format!("cell-{index}.json"));
        let cell = sweep.scenario(&sweep.values(index));
        std::fs::File::create(&path).unwrap().write_all(cell.to_json_pretty().as_bytes()).unwrap();
        let run = stdout(&sleigh(&["run", path.to_str().unwrap()]));
        let last: Vec<&str> = run.lines().last().unwrap().split(',').collect();
        assert_eq!(last[0], "30");
        let row: Vec<&str> = lines[1 + index].split(',').collect();
        assert_eq!(&row[2..12], &last[1..11], "cell {index}: x … energy as sleigh run writes them");
        assert_eq!(row[12], "", "no error");
    }
}

#[test]
fn shards_concatenate_to_the_whole_and_threads_do_not_change_the_bytes() {
    let whole = stdout(&sleigh(&[&["sweep", "--threads", "2"][..], &GRID].concat()));
    let mut joined = String::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let part = stdout(&sleigh(&[&["sweep", "--shard", &shard, "--threads", "1"][..], &GRID].concat()));
        let skip = if k == 1 { 0 } else { part.find('\n').unwrap() + 1 };
        joined.push_str(&part[skip..]);
    }
    assert_eq!(joined, whole);
    for t in ["1", "3"] {
        assert_eq!(stdout(&sleigh(&[&["sweep", "--threads", t][..], &GRID].concat())), whole, "--threads {t}");
    }
    let rows = whole.lines().count() - 1;
    assert_eq!(rows, 12);
    // More shards than rows: some are empty, the whole is still the whole.
    let empty = stdout(&sleigh(&[&["sweep", "--shard", "1/20"][..], &GRID].concat()));
    assert_eq!(empty.lines().count(), 1, "only the header");
}

/// A failed cell says why and the sweep goes on (here m = 5e-7 between two
/// valid ends: a mass lighter than 1e-6 is refused).
#[test]
fn a_failing_cell_keeps_its_row_and_says_why() {
    let out =
        stdout(&sleigh(&["sweep", "--preset", "fig-3.4.7", "--vary", "m=0:2e-6:5", "--t-end", "5", "--observe", "x"]));
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), 5);
    assert!(rows[0].starts_with("0,") && rows[0].ends_with(','), "m = 0 runs: {}", rows[0]);
    let bad: Vec<&str> = rows[1].split(',').collect();
    assert_eq!(bad[0], "0.0000005");
    assert_eq!(bad[1], "", "no x for the failed cell");
    assert!(bad[2].contains("params.m: must be 0 or in [1e-6; 1e6]"), "{}", rows[1]);
    assert!(rows[2..].iter().all(|r| r.ends_with(',')), "the sweep goes on: {rows:?}");
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    for (args, flag) in [
        (vec!["sweep", "--vary", "Q=0:1:2"], "--vary"),
        (vec!["sweep", "--vary", "alpha=0:1:0"], "--vary"),
        (vec!["sweep", "--vary", "A=-1:1:2"], "--vary"),
        (vec!["sweep", "--vary", "wn=1:2:2"], "--vary"),
        (vec!["sweep", "--vary", "alpha=0:1:2", "--shard", "0/2"], "--shard"),
        (vec!["sweep", "--vary", "alpha=0:1:2", "--observe", "speed"], "--observe"),
        (vec!["sweep", "--vary", "alpha=0:1:2", "--threads", "0"], "--threads"),
        (vec!["sweep", "--vary", "alpha=0:1:2", "--t-end", "-1"], "--t-end"),
        (vec!["sweep", "--vary", "alpha=0:1:2", "--rtol", "1"], "--rtol"),
    ] {
        let o = sleigh(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}
