//! The web entry: starts the app on the page's canvas; a failure to start (no
//! WebGPU and no WebGL2, say) is shown on the page in words.

use eframe::wasm_bindgen::{self, JsCast, prelude::*};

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
        let result = eframe::WebRunner::new()
            .start(canvas, options, Box::new(|cc| Ok(Box::new(crate::app::SleighApp::new(cc)))))
            .await;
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

/// The app's state as JSON, for the browser tests (see `app::platform::test_hook`).
#[wasm_bindgen]
pub fn test_state() -> String {
    crate::app::platform::test_hook::state()
}

/// A command from the page's HTML controls (index.html): `play`, `reset`,
/// `preset NAME`, `speed V`, `r V`, `goal X,Y` (and the page tests' `plan_budget
/// MS` in a test-hook build). Returns "" when queued, else the
/// message naming the field and its range (the page shows it by the control).
#[wasm_bindgen]
pub fn page_command(name: &str, value: &str) -> String {
    crate::app::platform::page_controls::push(name, value).err().unwrap_or_default()
}

/// What the page's HTML controls show (JSON; see `app::page_controls::state`).
#[wasm_bindgen]
pub fn page_controls_state() -> String {
    crate::app::platform::test_hook::controls_state()
}
