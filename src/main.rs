//! The sleigh in a native window: the same app as the web page.
//!
//! `chaplygin-sleigh [SCENARIO.json]` opens a scenario file, `chaplygin-sleigh
//! --link 'A=2&eps=0'` a page link's query (what "Copy link" gives natively).

use chaplygin_sleigh::app::{Action, SleighApp, actions::UiAction, platform::share};

enum Start {
    Stored,
    File(std::path::PathBuf),
    Link(String),
}

fn start_from_args() -> Result<Start, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [] => Ok(Start::Stored),
        [flag] if flag == "-h" || flag == "--help" => Err(String::new()),
        [flag, query] if flag == "--link" => {
            // A whole address works too: keep what follows the `?`.
            let q = query.split_once('?').map_or(query.as_str(), |(_, q)| q);
            Ok(Start::Link(q.to_string()))
        }
        [file] if !file.starts_with('-') => Ok(Start::File(file.into())),
        _ => Err(format!("unexpected arguments: {}", args.join(" "))),
    }
}

fn main() -> eframe::Result {
    env_logger::init();
    let start = match start_from_args() {
        Ok(s) => s,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("error: {e}");
            }
            eprintln!("usage: chaplygin-sleigh [SCENARIO.json | --link 'QUERY']");
            std::process::exit(if e.is_empty() { 0 } else { 2 });
        }
    };
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_title("Chaplygin sleigh")
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "chaplygin-sleigh",
        options,
        Box::new(move |cc| {
            let mut app = SleighApp::restored(cc);
            match start {
                Start::Stored => {}
                Start::Link(q) => app.apply(Action::Ui(UiAction::OpenLink(q)), &cc.egui_ctx),
                Start::File(path) => {
                    let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read: {e}"));
                    let file = share::OpenedFile { name: path.display().to_string(), text };
                    app.apply(Action::Ui(UiAction::OpenFile(file)), &cc.egui_ctx);
                }
            }
            Ok(Box::new(app))
        }),
    )
}
