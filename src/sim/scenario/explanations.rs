//! Teaching texts for the presets: what each dissertation figure shows and what to
//! look for in the running sleigh. The prose is `assets/explanations.md`, one
//! `## fig-…` section each, kept apart from the parameter table so the numbers
//! and the words can be read (and reviewed) separately.
//!
//! The numbers quoted (radii, rates, momenta) follow from MODEL.md with each
//! preset's parameters: the held-mass limit circle R = -I13/I23 (a straight line
//! when I23 = 0), and direct integration for the runs with the mass on its spring.

use std::sync::OnceLock;

const TEXT: &str = include_str!("../../../assets/explanations.md");

/// A short text for the preset `name`: what the figure shows, what to watch for.
pub fn for_preset(name: &str) -> Option<&'static str> {
    static ALL: OnceLock<Vec<(String, String)>> = OnceLock::new();
    let all = ALL.get_or_init(|| {
        crate::sim::scenario::texts::sections(TEXT)
            .into_iter()
            .map(|(name, paragraphs)| (name, paragraphs.join(" ")))
            .collect()
    });
    all.iter().find(|(n, _)| n == name).map(|(_, text)| text.as_str())
}

#[cfg(test)]
mod tests {
    use super::for_preset;
    use crate::sim::scenario::presets::all;

    #[test]
    fn every_preset_has_a_text_of_teaching_length() {
        for p in all() {
            let text = for_preset(&p.name).unwrap_or_else(|| panic!("no teaching text for {}", p.name));
            let n = text.chars().count();
            assert!((150..=700).contains(&n), "{}: {n} characters", p.name);
            assert!(!text.contains("  "), "{}: double space (a broken line continuation?)", p.name);
            assert!(!text.contains(['*', '`', '#', '_']), "{}: plain text, no markdown", p.name);
        }
        assert_eq!(for_preset("nope"), None);
    }

    #[test]
    fn texts_are_specific_to_their_figure() {
        let texts: Vec<&str> = all().iter().filter_map(|p| for_preset(&p.name)).collect();
        for (i, a) in texts.iter().enumerate() {
            assert!(texts[i + 1..].iter().all(|b| a != b), "text {i} is repeated");
        }
    }
}
