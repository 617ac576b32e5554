//! Where the panel goes on a narrow screen (a phone held upright): below the 3D view, which
//! keeps the full width (on a wide screen it is beside the view, see [`super::ui`]).

/// Below this width (points, CSS pixels in the browser) the panel goes below the view.
pub const NARROW_WIDTH_PT: f32 = 600.0;

/// The share of a narrow screen's height the panel starts with (it is resizable).
const NARROW_PANEL_SHARE: f32 = 0.45;

/// Whether a screen of `width_pt` points is narrow.
#[must_use]
pub fn is_narrow(width_pt: f32) -> bool {
    width_pt < NARROW_WIDTH_PT
}

/// The controls' panel on a narrow screen `screen` (points): at the bottom, under half the
/// height to start with, resizable and collapsible as the side panel of a wide screen.
pub fn panel_below_view(screen: egui::Rect) -> egui::Panel {
    let height = screen.height();
    egui::Panel::bottom("controls below the view")
        .resizable(true)
        .default_size(height * NARROW_PANEL_SHARE)
        .size_range(48.0..=(height - 120.0).max(48.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_phone_upright_is_narrow_a_laptop_is_not() {
        assert!(is_narrow(390.0));
        assert!(!is_narrow(1024.0));
        assert!(!is_narrow(1280.0));
    }
}
