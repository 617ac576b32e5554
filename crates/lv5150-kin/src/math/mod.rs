//! The arithmetic at the bottom of the crate, shared by the scalar FK and IK and by the
//! SIMD batch kernels above them: `lanes.rs` the one `sin_cos` and `atan2` of both (so that
//! a lane gives the scalar call's bits), `f64x4.rs` the four-`f64` vector they run on, and
//! two small helpers of the closed form.

use std::f64::consts::FRAC_1_SQRT_2;

use nalgebra::Matrix3;

pub(crate) mod f64x4;
pub(crate) mod lanes;

/// Angle of the rotation between two rotation matrices, precise for small angles:
/// `‖R1 − R2‖_F = 2√2·sin(θ/2)`.
#[inline]
pub(crate) fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let x = (a - b).norm() * (0.5 * FRAC_1_SQRT_2);
    if x < 1e-3 {
        // 2·asin(x) = 2x + x³/3 + O(x⁵): relative error below 1e-13 here, and no libm call.
        2.0 * x + x * x * x / 3.0
    } else {
        2.0 * libm::asin(x.min(1.0))
    }
}

/// `sqrt(x² + y²)` without `hypot`'s overflow care, which costs a libm call: every input here
/// is bounded by [`crate::pose::MAX_COORDINATE`] or is a unit-vector component.
#[inline]
pub(crate) fn len2(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}
