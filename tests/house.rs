//! The layout's rules, checked on the source itself: imports go one way
//! (sim ← lab ← app, render reading sim and lab only), the core's rooms have no
//! cycles, the headless lab has no UI in it, files stay short, code names the
//! parameters by their table's handles, and the front-door docs stay short.

use std::path::{Path, PathBuf};

/// The longest a source file may be, in lines.
const MAX_LINES: usize = 450;
/// The README's and the steering notes' limits, in lines.
const README_LINES: usize = 250;
const STEERING_LINES: usize = 350;

/// `sim`'s rooms, each importing only those before it (and the root's
/// `FieldError`, re-exports and `clock`).
const ROOMS: &[&str] = &["integrate", "model", "scenario", "motion", "explore", "steer", "link"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, with its text.
fn sources(dir: &Path) -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                let text = std::fs::read_to_string(&path).expect("source is UTF-8");
                out.push((path, text));
            }
        }
    }
    out.sort();
    out
}

/// `text` without its comments' lines: what the code itself names.
fn code(text: &str) -> String {
    text.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n")
}

/// Which of `needles` the code of `text` names.
fn mentions<'a>(text: &str, needles: &[&'a str]) -> Vec<&'a str> {
    let code = code(text);
    needles.iter().copied().filter(|n| code.contains(n)).collect()
}

#[test]
fn imports_go_one_way() {
    let src = root().join("src");
    for (path, text) in sources(&src.join("sim")) {
        let found = mentions(&text, &["crate::lab", "crate::app", "crate::render", "egui", "eframe", "wgpu"]);
        assert!(found.is_empty(), "{}: the core imports {found:?}", path.display());
    }
    for (path, text) in sources(&src.join("lab")) {
        let found = mentions(&text, &["crate::app", "crate::render", "egui", "eframe", "wgpu"]);
        assert!(found.is_empty(), "{}: the lab imports {found:?}", path.display());
    }
    for (path, text) in sources(&src.join("render")) {
        let found = mentions(&text, &["crate::app"]);
        assert!(found.is_empty(), "{}: the renderer imports {found:?}", path.display());
    }
}

#[test]
fn the_cores_rooms_import_only_rooms_before_them() {
    let sim = root().join("src/sim");
    for (k, room) in ROOMS.iter().enumerate() {
        let mut files = if sim.join(room).is_dir() { sources(&sim.join(room)) } else { Vec::new() };
        if let Ok(text) = std::fs::read_to_string(sim.join(format!("{room}.rs"))) {
            files.push((sim.join(format!("{room}.rs")), text));
        }
        assert!(!files.is_empty(), "the room {room} is there");
        let later: Vec<String> = ROOMS[k + 1..].iter().map(|r| format!("crate::sim::{r}::")).collect();
        for (path, text) in files {
            let code = code(&text);
            for l in &later {
                assert!(!code.contains(l.as_str()), "{}: {room} imports {l}, a later room", path.display());
            }
        }
    }
}

#[test]
fn every_source_file_is_short() {
    for (path, text) in sources(&root().join("src")) {
        let n = text.lines().count();
        assert!(n <= MAX_LINES, "{}: {n} lines (at most {MAX_LINES})", path.display());
    }
}

/// The app and the lab name parameters by their table's handles (`params::ALPHA`),
/// never by a string a typo could silently break.
#[test]
fn the_app_and_the_lab_name_no_parameter_by_string() {
    let src = root().join("src");
    for dir in ["app", "lab"] {
        for (path, text) in sources(&src.join(dir)) {
            for name in ["alpha", "eps", "wn"] {
                let literal = format!("\"{name}\"");
                assert!(!text.contains(&literal), "{}: the literal {literal}", path.display());
            }
        }
    }
}

#[test]
fn the_command_line_is_split_by_subcommand() {
    let cli = root().join("src/bin/sleigh");
    for sub in ["run", "steer", "sweep", "section", "shape", "presets", "params", "show"] {
        assert!(cli.join(format!("{sub}.rs")).is_file(), "src/bin/sleigh/{sub}.rs");
    }
}

#[test]
fn the_front_door_docs_are_short() {
    for (file, limit) in [("README.md", README_LINES), ("docs/STEERING.md", STEERING_LINES)] {
        let n = std::fs::read_to_string(root().join(file)).expect("the doc is there").lines().count();
        assert!(n <= limit, "{file}: {n} lines (at most {limit})");
    }
}
