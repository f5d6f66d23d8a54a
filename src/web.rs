//! The web entry: starts the app on the page's canvas; a failure to start (no
//! WebGPU and no WebGL2, say) is shown on the page in words.

use std::cell::RefCell;

use eframe::wasm_bindgen::{self, JsCast, prelude::*};

use crate::app::SleighApp;
use crate::app::platform::{page_controls, test_hook};

thread_local! {
    /// The running app's runner, so the page's reads see the app between frames.
    static RUNNER: RefCell<Option<eframe::WebRunner>> = const { RefCell::new(None) };
}

/// `f` of the app as it stands between frames; `None` before it has started,
/// after a panic, or while a frame holds it.
fn with_app<R>(f: impl FnOnce(Option<&SleighApp>) -> R) -> R {
    let runner = RUNNER.with(|r| r.borrow().clone());
    let app = runner.as_ref().and_then(|r| r.app_mut::<SleighApp>());
    f(app.as_deref())
}

/// Shows a panic's text on the page instead of leaving a frozen canvas.
fn show_panics_on_the_page() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
        if let Some(status) = document.get_element_by_id("status") {
            let text = info.to_string().replace('&', "&amp;").replace('<', "&lt;");
            status.set_inner_html(&format!("<p>The sleigh crashed (a bug, please report it):</p><pre>{text}</pre>"));
            let _ = status.set_attribute("style", "display: flex");
            let _ = status.set_attribute("data-panicked", "true");
        }
    }));
}

#[wasm_bindgen(start)]
pub fn start() {
    eframe::WebLogger::init(log::LevelFilter::Warn).ok();
    show_panics_on_the_page();
    wasm_bindgen_futures::spawn_local(async {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
        let Some(canvas) =
            document.get_element_by_id("sleigh_canvas").and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            return;
        };
        let options = eframe::WebOptions::default();
        let runner = eframe::WebRunner::new();
        RUNNER.with(|r| *r.borrow_mut() = Some(runner.clone()));
        let result = runner.start(canvas, options, Box::new(|cc| Ok(Box::new(SleighApp::new(cc))))).await;
        let status = document.get_element_by_id("status");
        match result {
            Ok(()) => {
                if let Some(s) = status {
                    s.remove();
                }
            }
            Err(e) => {
                if let Some(s) = status {
                    s.set_inner_html(&format!(
                        "<p>The sleigh could not start: {}</p><p>It needs WebGPU or WebGL2 in this browser.</p>",
                        e.as_string().unwrap_or_else(|| format!("{e:?}"))
                    ));
                }
            }
        }
    });
}

/// The app's state as JSON, for the browser tests (see `app::platform::test_hook`),
/// built now: the app spends nothing on it in its frames.
#[wasm_bindgen]
pub fn test_state() -> String {
    with_app(test_hook::state)
}

/// A command from the page's HTML controls (index.html): `play`, `reset`,
/// `preset NAME`, `speed V`, `r V`, `goal X,Y` (and the page tests' `plan_budget
/// MS` in a test-hook build). Returns "" when queued, else the
/// message naming the field and its range (the page shows it by the control).
#[wasm_bindgen]
pub fn page_command(name: &str, value: &str) -> String {
    crate::app::platform::page_controls::push(name, value).err().unwrap_or_default()
}

/// What the page's HTML controls show (JSON; see `app::page_controls::state`;
/// "" before the app has started).
#[wasm_bindgen]
pub fn page_controls_state() -> String {
    with_app(|app| app.map(page_controls::state).unwrap_or_default())
}
