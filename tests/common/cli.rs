//! Running the `sleigh` binary as a user does.

use std::io::Write;
use std::process::{Command, Output};

pub fn sleigh(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sleigh")).args(args).output().expect("sleigh runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `sleigh run FILE` refuses the file as bad input: exit 2, one line that names
/// `field`, no panic.
pub fn refuses_naming(path: &std::path::Path, field: &str) {
    let o = sleigh(&["run", path.to_str().unwrap()]);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{field}: {msg}");
    assert!(msg.contains(&format!("{field}:")), "message names {field}: {msg}");
    assert_eq!(msg.trim_end().lines().count(), 1, "one line: {msg}");
    assert!(!msg.contains("panicked"));
}

/// Writes `text` to a file `name` in a directory of this test process's own
/// (`tag` tells the test files apart).
pub fn write_temp(tag: &str, name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sleigh-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::File::create(&path).unwrap().write_all(text.as_bytes()).unwrap();
    path
}
