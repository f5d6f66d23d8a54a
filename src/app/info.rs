//! The "About the model" panel: the sleigh, the blade, the fluid's added mass, the
//! internal mass and the equations, from MODEL.md, for a student who has not read
//! the dissertation.

use eframe::egui;

use crate::sim::texts::Section;

/// Sections: a heading and paragraphs, from `assets/model-info.md`. Equations are
/// plain Unicode text, shown in monospace when a paragraph starts with "    ".
pub fn sections() -> &'static [Section] {
    static ALL: std::sync::OnceLock<Vec<Section>> = std::sync::OnceLock::new();
    ALL.get_or_init(|| crate::sim::texts::sections(include_str!("../../assets/model-info.md")))
}

/// Draws the sections (collapsing headers, the first open).
pub fn show(ui: &mut egui::Ui) {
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
        assert_eq!(sections().len(), 8);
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
        use crate::sim::{params::PARAMS, scenario::INITIAL, scenario::WN};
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
