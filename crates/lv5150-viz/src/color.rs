//! Colours.

/// A colour as a person picks it: red, green and blue sRGB-encoded in `0.0..=1.0`
/// (the values a colour picker or a PNG shows), alpha linear in `0.0..=1.0`.
///
/// Alpha below 1 makes an instance a translucent ghost, drawn after the opaque ones.
///
/// ```
/// use lv5150_viz::Rgba;
///
/// let ghost = Rgba::from_srgba8([255, 128, 0, 255]).with_alpha(0.3);
/// assert!(ghost.is_translucent());
/// assert_eq!(Rgba::WHITE.to_srgba8(), [255, 255, 255, 255]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgba {
    /// Red, sRGB-encoded, `0.0..=1.0`.
    pub r: f32,
    /// Green, sRGB-encoded, `0.0..=1.0`.
    pub g: f32,
    /// Blue, sRGB-encoded, `0.0..=1.0`.
    pub b: f32,
    /// Opacity, `0.0..=1.0`; below 1 is translucent.
    pub a: f32,
}

impl Rgba {
    /// Opaque white.
    pub const WHITE: Self = Self::opaque(1.0, 1.0, 1.0);
    /// Opaque black.
    pub const BLACK: Self = Self::opaque(0.0, 0.0, 0.0);
    /// Opaque red (the x axis).
    pub const RED: Self = Self::opaque(0.9, 0.1, 0.1);
    /// Opaque green (the y axis).
    pub const GREEN: Self = Self::opaque(0.1, 0.75, 0.1);
    /// Opaque blue (the z axis).
    pub const BLUE: Self = Self::opaque(0.1, 0.25, 0.95);
    /// Opaque mid grey.
    pub const GREY: Self = Self::opaque(0.5, 0.5, 0.5);

    /// A colour from sRGB-encoded components and a linear alpha, each in `0.0..=1.0`.
    #[must_use]
    pub const fn new(r: f32, g: f32, b: f32, a: f32) -> Self {
        Self { r, g, b, a }
    }

    /// An opaque colour from sRGB-encoded components in `0.0..=1.0`.
    #[must_use]
    pub const fn opaque(r: f32, g: f32, b: f32) -> Self {
        Self::new(r, g, b, 1.0)
    }

    /// A colour from 8-bit sRGB components and alpha, as in a PNG.
    #[must_use]
    pub fn from_srgba8([r, g, b, a]: [u8; 4]) -> Self {
        Self::new(
            f32::from(r) / 255.0,
            f32::from(g) / 255.0,
            f32::from(b) / 255.0,
            f32::from(a) / 255.0,
        )
    }

    /// The same colour with another alpha.
    #[must_use]
    pub const fn with_alpha(self, a: f32) -> Self {
        Self { a, ..self }
    }

    /// Whether the colour is drawn as a translucent ghost (alpha below 1).
    #[must_use]
    pub fn is_translucent(self) -> bool {
        self.a < 1.0
    }

    /// 8-bit sRGB components and alpha, clamped and rounded.
    #[must_use]
    pub fn to_srgba8(self) -> [u8; 4] {
        [self.r, self.g, self.b, self.a].map(unit_to_u8)
    }

    /// Linear-light components (what the shaders compute with), alpha unchanged.
    #[must_use]
    pub fn to_linear(self) -> [f32; 4] {
        [
            srgb_to_linear(self.r),
            srgb_to_linear(self.g),
            srgb_to_linear(self.b),
            self.a.clamp(0.0, 1.0),
        ]
    }
}

#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "the value is clamped to 0..=255 and rounded first"
)]
fn unit_to_u8(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The sRGB transfer function, decoding: sRGB-encoded `0..=1` to linear light.
fn srgb_to_linear(encoded: f32) -> f32 {
    let c = encoded.clamp(0.0, 1.0);
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_through_bytes() {
        for v in [0_u8, 1, 54, 128, 200, 255] {
            assert_eq!(Rgba::from_srgba8([v, v, v, v]).to_srgba8(), [v, v, v, v]);
        }
    }

    #[test]
    fn linear_decoding_matches_known_values() {
        let [r, g, b, a] = Rgba::new(0.0, 0.5, 1.0, 0.25).to_linear();
        assert!(r.abs() < 1e-6);
        assert!((g - 0.214_041).abs() < 1e-4);
        assert!((b - 1.0).abs() < 1e-6);
        assert!((a - 0.25).abs() < 1e-6);
    }
}
