//! The app's fonts: egui's Ubuntu Light and Hack, subset to the characters the app
//! can show (assets/fonts/, made by scripts/subset_fonts.py), instead of eframe's
//! `default_fonts`, which embeds the whole fonts in the page's wasm.
//!
//! The families are egui's defaults (proportional: Ubuntu Light; monospace: Hack,
//! then Ubuntu Light), so the text renders as it did with the full fonts, with
//! Hack added after Ubuntu Light for the arrows Ubuntu lacks.

use std::sync::Arc;

use eframe::egui::{self, FontData, FontDefinitions, FontFamily};

const UBUNTU_LIGHT: &[u8] = include_bytes!("../../../assets/fonts/Ubuntu-Light-subset.ttf");
const HACK: &[u8] = include_bytes!("../../../assets/fonts/Hack-Regular-subset.ttf");

/// The font definitions: egui's names and fallback order.
pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts.font_data.insert("Ubuntu-Light".to_owned(), Arc::new(FontData::from_static(UBUNTU_LIGHT)));
    fonts.font_data.insert("Hack".to_owned(), Arc::new(FontData::from_static(HACK)));
    // Hack last: the arrows of the hover texts (← / →) are only in it.
    fonts.families.insert(FontFamily::Proportional, vec!["Ubuntu-Light".to_owned(), "Hack".to_owned()]);
    fonts.families.insert(FontFamily::Monospace, vec!["Hack".to_owned(), "Ubuntu-Light".to_owned()]);
    fonts
}

/// Gives `ctx` the app's fonts (from the next pass on).
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lays `text` out in `family` once, panicking on a character no font has.
    fn lay_out(family: FontFamily, text: &str) {
        let ctx = egui::Context::default();
        install(&ctx);
        ctx.set_missing_glyph_policy(egui::MissingGlyphPolicy::Panic);
        let mut output = ctx.run_ui(egui::RawInput::default(), |ui| {
            ui.label(egui::RichText::new(text).family(family.clone()));
        });
        output.textures_delta.clear();
    }

    fn chars(ranges: &[(u32, u32)], has: impl Fn(char) -> bool) -> String {
        ranges.iter().flat_map(|&(lo, hi)| lo..=hi).filter_map(char::from_u32).filter(|&c| has(c)).collect()
    }

    /// ASCII, Latin-1 and the app's Greek and maths, in both families.
    #[test]
    fn the_subset_fonts_have_the_apps_characters() {
        let common = "×−≈∂ωθε…←→²³’°±·½÷ΣαδκξπρΔΩ√∞∫≠–—é";
        let ascii_latin1 = chars(&[(0x20, 0x7E), (0xA0, 0xFF)], |c| c != '\u{AD}');
        lay_out(FontFamily::Monospace, &format!("{ascii_latin1}{common}⁻⌊⌋∝"));
        lay_out(FontFamily::Proportional, &ascii_latin1);
        // Arrows are only in Hack, which proportional text falls back to.
        lay_out(FontFamily::Proportional, common);
    }

    #[test]
    #[should_panic(expected = "No glyph")]
    fn a_character_outside_the_subset_panics_under_the_test_policy() {
        lay_out(FontFamily::Proportional, "Ж");
    }
}
