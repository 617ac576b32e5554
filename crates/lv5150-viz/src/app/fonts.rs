//! The UI font, shipped with the crate (egui's own default fonts are not used).
//!
//! `DejaVu` Sans (Bitstream Vera licence, see `assets/fonts/DejaVuSans-LICENSE.txt`).

use std::sync::Arc;

/// The TTF bytes of `DejaVu` Sans.
pub const DEJAVU_SANS: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");

/// Installs `DejaVu` Sans as the proportional and the monospace font of `ctx`.
pub fn install(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "DejaVuSans".to_owned(),
        Arc::new(egui::FontData::from_static(DEJAVU_SANS)),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["DejaVuSans".to_owned()]);
    }
    ctx.set_fonts(fonts);
}
