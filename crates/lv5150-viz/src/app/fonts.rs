//! The UI font, shipped with the crate (egui's own default fonts are not used).
//!
//! `DejaVu` Sans (Bitstream Vera licence, see the crate's `assets/fonts/DejaVuSans-LICENSE.txt`).
//! The desktop viewer builds it in ([`DEJAVU_SANS`]); the page fetches the same file beside the
//! `.wasm` (so the module stays smaller) and hands its bytes to [`install_font`].

use std::sync::Arc;

/// The TTF bytes of `DejaVu` Sans.
pub const DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Installs the built-in `DejaVu` Sans as the proportional and the monospace font of `ctx`.
pub fn install(ctx: &egui::Context) {
    install_font(ctx, egui::FontData::from_static(DEJAVU_SANS));
}

/// Installs `font` as the proportional and the monospace font of `ctx`.
pub fn install_font(ctx: &egui::Context, font: egui::FontData) {
    let mut fonts = egui::FontDefinitions::empty();
    fonts
        .font_data
        .insert("DejaVuSans".to_owned(), Arc::new(font));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["DejaVuSans".to_owned()]);
    }
    ctx.set_fonts(fonts);
}

/// Whether `bytes` start like a TrueType or OpenType font (egui cannot run without one).
#[must_use]
pub fn looks_like_font(bytes: &[u8]) -> bool {
    matches!(
        bytes.get(..4),
        Some([0, 1, 0, 0] | b"true" | b"OTTO" | b"typ1")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_font_is_a_font_and_text_is_not() {
        assert!(looks_like_font(DEJAVU_SANS));
        assert!(!looks_like_font(b"<!doctype html>"));
        assert!(!looks_like_font(b""));
    }
}
