//! Scenario files in and out of the lab: opening one (checked exactly as the
//! command line checks it), saving the scenario as JSON, its run as CSV and the
//! scene as PNG. Each returns what it did in words, or why it failed; the action
//! path shows one or the other. The platform part (downloads, the picker) is
//! `share`.

use eframe::egui;

use crate::app::platform::share::{self, OpenedFile};
use crate::lab::Lab;
use crate::sim::{Scenario, scenario::presets};

/// File names start with the preset's name, when there is one.
fn stem(lab: &Lab) -> String {
    format!("sleigh-{}", lab.preset().unwrap_or("scenario"))
}

/// A scenario file (picked, dropped or named): a bad one is refused with the
/// command line's message and nothing changes; one equal to a preset opens as it.
pub fn open(lab: &mut Lab, file: OpenedFile) -> Result<String, String> {
    let parsed = file.text.and_then(|t| Scenario::from_json(&t).map_err(|e| e.to_string()));
    match parsed {
        Ok(s) => {
            let preset = presets::all().iter().find(|p| p.scenario == s).map(|p| p.name.clone());
            lab.load_scenario(s, preset, None);
            Ok(format!("opened {}", file.name))
        }
        Err(e) => Err(format!("{}: {e}", file.name)),
    }
}

/// Natively: the file whose path the user typed.
pub fn open_path(path: &str) -> Result<OpenedFile, String> {
    let path = path.trim();
    if path.is_empty() {
        return Err("Type a scenario file's path in the field below, or drop the file on the window.".into());
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"));
    Ok(OpenedFile { name: path.to_string(), text })
}

fn saved(r: Result<String, String>) -> Result<String, String> {
    r.map_err(|e| format!("could not save: {e}"))
}

/// The scenario as the JSON file `sleigh run` reads.
pub fn save_json(lab: &Lab) -> Result<String, String> {
    let text = lab.scenario().to_json_pretty();
    saved(share::save(&format!("{}.json", stem(lab)), "application/json", text.as_bytes()))
}

/// The scenario's whole run over [t_start, t_end] at its sample times, in the
/// command line's CSV columns (the same numbers as `sleigh run`).
pub fn save_csv(lab: &Lab) -> Result<String, String> {
    let bytes = lab.run_csv().map_err(|e| format!("CSV export: {e}"))?;
    saved(share::save(&format!("{}.csv", stem(lab)), "text/csv", &bytes))
}

/// The parameter map's cells as CSV (`sleigh sweep`'s columns).
pub fn save_map_csv(lab: &Lab) -> Result<String, String> {
    let text = lab.map().and_then(|m| m.csv()).ok_or("no map to export")?;
    saved(share::save(&format!("{}-map.csv", stem(lab)), "text/csv", text.as_bytes()))
}

/// The parameter map's picture as PNG: 8 pixels a cell, the colour bar under
/// it, and what it shows in its "Description" text chunk.
pub fn save_map_png(lab: &Lab) -> Result<String, String> {
    let map = lab.map().ok_or("no map to export")?;
    let g = map.shown().ok_or("the map has no complete level yet")?;
    let (w, h, rgba) = crate::app::windows::map::image(g, 8);
    let text = crate::app::windows::map::description(&map.spec, g);
    let bytes = share::encode_png(w, h, &rgba, &[("Title", "chaplygin-sleigh parameter map"), ("Description", &text)]);
    saved(bytes.and_then(|b| share::save(&format!("{}-map.png", stem(lab)), "image/png", &b)))
}

/// The section's points as CSV: time, the plane's two columns, which run.
pub fn save_section_csv(lab: &Lab) -> Result<String, String> {
    let s = lab.section().ok_or("no section to export")?;
    let mut text = format!("t,{},{},run\n", s.spec.x.name(), s.spec.y.name());
    for (run, points) in [("sleigh", &s.main), ("twin", &s.twin)] {
        for (t, [x, y]) in points.t.iter().zip(&points.xy) {
            text.push_str(&format!("{t},{x},{y},{run}\n"));
        }
    }
    saved(share::save(&format!("{}-section.csv", stem(lab)), "text/csv", text.as_bytes()))
}

/// The scene's part of a screenshot, as PNG.
pub fn save_png(lab: &Lab, image: &egui::ColorImage, scene: egui::Rect, ppp: f32) -> Result<String, String> {
    saved(
        share::png(image, scene, ppp).and_then(|bytes| share::save(&format!("{}.png", stem(lab)), "image/png", &bytes)),
    )
}
