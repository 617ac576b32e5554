//! The number fields of the panels: a value shown with a fixed number of decimals, of a
//! width that does not change as it is typed in, which clicking into and away from leaves
//! exactly as it was (egui parses the shown text back on leaving; unchanged text is ignored
//! here, so the value is rounded only when the person typed).

use crate::app::wording::fixed;

/// The width of a number field (points): wide enough for "-1234.56 mm".
pub(super) const FIELD_WIDTH: f32 = 84.0;

/// A drag-or-type field for `value`, shown with `decimals` decimals and `suffix`, dragged by
/// `speed` a point.
pub(super) fn number_field<'a>(
    value: &'a mut f64,
    decimals: usize,
    suffix: &'a str,
    speed: f64,
) -> egui::DragValue<'a> {
    let shown = fixed(*value, decimals);
    egui::DragValue::new(value)
        .speed(speed)
        .suffix(suffix)
        .max_decimals(decimals)
        .min_size(egui::vec2(FIELD_WIDTH, 0.0))
        .custom_formatter(move |v, _| fixed(v, decimals))
        .custom_parser(move |text| {
            let text = text.trim();
            let text = text.strip_suffix(suffix.trim()).unwrap_or(text).trim();
            if text == shown {
                None // the shown text, unchanged: keep the exact value
            } else {
                text.parse().ok()
            }
        })
}
