//! Position-only targets: the orientation of the last command at the target's azimuth, with
//! the pitch nearest the last one at which the position is within reach (closed form).

use std::f64::consts::PI;

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};

use crate::arm::Arm;
use crate::arm::Joints;
use crate::fk::{Trig, flange_from_trig};
use crate::vocabulary::Shoulder;

/// The tool pose for `position` (root frame, m) on `shoulder`'s side: the facing direction
/// of the position, the last command's roll, and the pitch nearest its pitch that puts the
/// wrist point within the reach of the upper arm and forearm (or, out of reach at every
/// pitch, the pitch that comes closest).
pub(super) fn position_target(
    arm: &Arm,
    position: &Vector3<f64>,
    prev: &Joints,
    shoulder: Shoulder,
) -> IsometryMatrix3<f64> {
    let th = arm.thetas(prev);
    let p_tool = match &arm.root_from_base {
        Some(m) => m.inverse_transform_point(&(*position).into()).coords,
        None => *position,
    };
    let dh = arm.dh();
    // The branch's facing direction (θ1): at the point, or behind it for the back shoulder;
    // on the base axis the last command's.
    let facing = |p: &Vector3<f64>| {
        let ph = p.xy().norm();
        if ph <= 1e-9 * arm.scale() {
            return (th[0].cos(), th[0].sin());
        }
        match shoulder {
            Shoulder::Front => (p.x / ph, p.y / ph),
            Shoulder::Back => (-p.x / ph, -p.y / ph),
        }
    };
    let tool = arm
        .flange_from_tool
        .map_or_else(Vector3::zeros, |t| t.translation.vector);
    let mut phi = th[1] + th[2] + th[3];
    // The plane is the flange point's, and with a tool offset the flange point depends on
    // the facing and the pitch: a few fixed-point passes (the offset is small against the
    // reach), as `Arm::pose_from_xyzpr` does.
    let passes = if tool == Vector3::zeros() { 1 } else { 4 };
    let mut p = p_tool;
    for _ in 0..passes {
        let (c1, s1) = facing(&p);
        phi = reachable_pitch(arm, (p.x * c1 + p.y * s1 - dh.a1, p.z - dh.d1), phi);
        p = p_tool - rotation(arm, c1, s1, phi, th[4]) * tool;
    }
    let (c1, s1) = facing(&p);
    let r = rotation(arm, c1, s1, phi, th[4]);
    let flange = IsometryMatrix3::from_parts(
        Translation3::from(p_tool - r * tool),
        Rotation3::from_matrix_unchecked(r),
    );
    arm.in_root(arm.at_tool(flange))
}

/// The flange rotation of facing `(c1, s1)`, approach pitch `phi` (θ2 + θ3 + θ4) and roll θ5.
fn rotation(arm: &Arm, c1: f64, s1: f64, phi: f64, theta5: f64) -> Matrix3<f64> {
    let (s234, c234) = phi.sin_cos();
    let (s5, c5) = theta5.sin_cos();
    let trig = Trig {
        c1,
        s1,
        c2: 1.0,
        s2: 0.0,
        c23: 1.0,
        s23: 0.0,
        c234,
        s234,
        c5,
        s5,
    };
    // The rotation does not depend on θ2 and θ3 (the position, which does, is not used).
    flange_from_trig(arm, &trig).0
}

/// The pitch nearest `phi0` at which the flange point `d` (in the arm's plane, from the
/// shoulder axis: radial, height) leaves the wrist point within the annulus
/// `[|a2 − a3|, a2 + a3]`.
///
/// The wrist point is `d − Rot(φ)·(a4, −d5)`, so its squared distance from the shoulder axis
/// is `|d|² + L² − 2·|d|·L·cos ψ` with `ψ = φ + β − δ` (β the angle of `(a4, −d5)`, δ that of
/// `d`): the pitches that reach are two intervals of ψ, symmetric about 0.
fn reachable_pitch(arm: &Arm, d: (f64, f64), phi0: f64) -> f64 {
    let dh = arm.dh();
    let (l_sum, l_diff) = (dh.a2 + dh.a3, (dh.a2 - dh.a3).abs());
    let dn = d.0.hypot(d.1);
    let lever = dh.a4.hypot(dh.d5);
    if dn * lever < 1e-18 {
        return phi0;
    }
    let beta = (-dh.d5).atan2(dh.a4);
    let delta = d.1.atan2(d.0);
    let base = dn * dn + lever * lever;
    let c_far = (base - l_sum * l_sum) / (2.0 * dn * lever);
    let c_near = (base - l_diff * l_diff) / (2.0 * dn * lever);
    // |ψ| within [lo, hi] reaches.
    let hi = if c_far <= -1.0 {
        PI
    } else {
        c_far.min(1.0).acos()
    };
    let lo = if c_near >= 1.0 {
        0.0
    } else {
        c_near.max(-1.0).acos()
    };
    let psi0 = wrap(phi0 + beta - delta);
    let psi = if lo > hi {
        // Out of reach at every pitch: the pitch that comes closest.
        if c_far > 1.0 { 0.0 } else { PI }
    } else {
        // The nearer of the two intervals' points nearest ψ0.
        let same = psi0.signum() * psi0.abs().clamp(lo, hi);
        if wrap(same - psi0).abs() <= wrap(-same - psi0).abs() {
            same
        } else {
            -same
        }
    };
    phi0 + wrap(psi - psi0)
}

/// `x` in (−π, π].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI { y - 2.0 * PI } else { y }
}
