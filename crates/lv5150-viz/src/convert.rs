//! Narrowing conversions for data sent to the GPU, in one place.

use nalgebra::Matrix4;

/// `f64` (the toolkit's precision) to `f32` (the GPU's).
#[allow(
    clippy::cast_possible_truncation,
    reason = "GPU data is f32; the scene's metre-scale values fit with room to spare"
)]
pub(crate) fn to_f32(x: f64) -> f32 {
    x as f32
}

/// Column-major `f32` elements of a matrix, as WGSL's `mat4x4<f32>` expects.
pub(crate) fn mat4_to_f32(m: &Matrix4<f64>) -> [f32; 16] {
    let mut out = [0.0; 16];
    for (o, v) in out.iter_mut().zip(m.iter()) {
        *o = to_f32(*v);
    }
    out
}

/// Appends `f32`s to a byte buffer in the machine's byte order (what the GPU reads).
pub(crate) fn push_f32s(bytes: &mut Vec<u8>, values: &[f32]) {
    for v in values {
        bytes.extend_from_slice(&v.to_ne_bytes());
    }
}
