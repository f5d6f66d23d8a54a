//! The "About the model" panel: the sleigh, the blade, the fluid's added mass, the
//! internal mass and the equations, from MODEL.md, for a student who has not read
//! the dissertation.

use eframe::egui;

use crate::sim::scenario::texts::Section;

/// Sections: a heading and paragraphs, from `assets/model-info.md`. Equations are
/// plain Unicode text, shown in monospace when a paragraph starts with "    ".
pub fn sections() -> &'static [Section] {
    static ALL: std::sync::OnceLock<Vec<Section>> = std::sync::OnceLock::new();
    ALL.get_or_init(|| crate::sim::scenario::texts::sections(include_str!("../../../assets/model-info.md")))
}

/// The running sleigh's body: what it is, how its fluid tensor was found, F and
/// the principal directions of its translational part (`sim::model::body_report::report`).
fn this_body(ui: &mut egui::Ui, params: &crate::sim::Params) {
    let r = crate::sim::model::body_report::report(params);
    egui::CollapsingHeader::new(format!("This body: {}", r.body)).default_open(!params.body.is_ellipse()).show(
        ui,
        |ui| {
            ui.label(format!("Added masses by the {}.", r.method));
            let rho = r.rho_F.map_or("given".to_string(), |v| format!("{v:.4}"));
            ui.monospace(format!("S = {:.4}   M = {:.4}   I_C = {:.4}   ρ_F = {rho}", r.area, r.M, r.I_C));
            ui.label("F about the centroid, ordered (rotation, f1, f2):");
            for row in r.F {
                ui.monospace(format!("  [{:>10.4} {:>10.4} {:>10.4}]", row[0], row[1], row[2]));
            }
            let (f11, f12, f22) = (r.F[1][1], r.F[1][2], r.F[2][2]);
            let angle = 0.5 * (2.0 * f12).atan2(f11 - f22);
            let (mean, half) = (0.5 * (f11 + f22), (0.25 * (f11 - f22).powi(2) + f12 * f12).sqrt());
            ui.label(format!(
                "Sliding, the fluid adds {:.4} along {:.1}° from f1 and {:.4} across it (the principal directions).",
                mean + half,
                angle.to_degrees(),
                mean - half
            ));
            if r.contact_inside == Some(false) {
                ui.label(
                    egui::RichText::new("The blade's contact point lies outside the outline (a blade on a strut).")
                        .small(),
                );
            }
        },
    );
}

/// Draws the body's numbers, then the sections (collapsing headers, the first open).
pub fn show(ui: &mut egui::Ui, params: &crate::sim::Params) {
    this_body(ui, params);
    for (k, (heading, paragraphs)) in sections().iter().enumerate() {
        egui::CollapsingHeader::new(heading.as_str()).default_open(k == 0).show(ui, |ui| {
            for p in paragraphs {
                if let Some(eq) = p.strip_prefix("    ") {
                    ui.monospace(eq);
                } else {
                    ui.label(p.as_str());
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::sections;

    /// Every word of the whole text (split at anything but letters, digits and '_').
    fn words() -> Vec<&'static str> {
        sections()
            .iter()
            .flat_map(|(h, ps)| std::iter::once(h.as_str()).chain(ps.iter().map(String::as_str)))
            .flat_map(|s| s.split(|c: char| !(c.is_alphanumeric() || c == '_')))
            .filter(|w| !w.is_empty())
            .collect()
    }

    #[test]
    fn every_section_has_a_heading_and_text() {
        assert_eq!(sections().len(), 9);
        for (heading, paragraphs) in sections() {
            assert!(!heading.trim().is_empty());
            assert!(!paragraphs.is_empty(), "{heading}");
            for p in paragraphs {
                let body = p.strip_prefix("    ").unwrap_or(p);
                assert!(!body.trim().is_empty(), "{heading}: an empty paragraph");
                assert_eq!(body, body.trim_start(), "{heading}: indent other than four spaces: {p:?}");
            }
        }
        let mut headings: Vec<_> = sections().iter().map(|(h, _)| h.as_str()).collect();
        headings.sort_unstable();
        headings.dedup();
        assert_eq!(headings.len(), sections().len(), "headings repeat");
    }

    #[test]
    fn names_the_symbols_the_ui_uses() {
        let words = words();
        use crate::sim::{model::params::PARAMS, scenario::INITIAL, scenario::WN};
        // Every slider's label (from the tables), and the mass's r.
        let params = PARAMS.iter().map(|f| f.label);
        let initial = INITIAL.iter().filter(|f| f.slider.is_some()).map(|f| f.label);
        for name in params.chain(initial).chain([WN.label, "r"]) {
            assert!(words.contains(&name), "the text never names {name}");
        }
    }

    #[test]
    fn paragraphs_are_short() {
        for (heading, paragraphs) in sections() {
            for p in paragraphs {
                assert!(p.chars().count() <= 400, "{heading}: a paragraph of {} characters", p.chars().count());
            }
        }
    }
}
