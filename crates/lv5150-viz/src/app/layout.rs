//! Where the panel goes: beside the 3D view on a wide screen, below it on a narrow one (a
//! phone held upright), so the view keeps its size either way.

/// Below this width (points, CSS pixels in the browser) the panel goes below the view.
pub const NARROW_WIDTH_PT: f32 = 600.0;

/// The share of a narrow screen's height the panel starts with (it is resizable).
const NARROW_PANEL_SHARE: f32 = 0.45;

/// Whether a screen of `width_pt` points is narrow.
#[must_use]
pub fn is_narrow(width_pt: f32) -> bool {
    width_pt < NARROW_WIDTH_PT
}

/// The controls' panel for a screen `screen` (points): on the left, 430 points wide, on a
/// wide screen; at the bottom, under half the height, on a narrow one. Both resizable.
pub fn controls_panel(screen: egui::Rect) -> egui::Panel {
    if is_narrow(screen.width()) {
        let height = screen.height();
        egui::Panel::bottom("controls below the view")
            .resizable(true)
            .default_size(height * NARROW_PANEL_SHARE)
            .min_size(48.0)
            .max_size((height - 120.0).max(48.0))
    } else {
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(430.0)
    }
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
