//! The reachable-workspace outline: where the tool point can be at a given approach pitch,
//! in the arm's vertical plane, from the closed form.

use std::f64::consts::TAU;

use lv5150_kin::Arm;
use nalgebra::Point3;

/// Where the reachable-workspace outline is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceSlice {
    /// Azimuth of the arm's vertical plane about the base axis (rad).
    pub azimuth_rad: f64,
    /// Approach pitch (rad).
    pub pitch_rad: f64,
}

/// Outline segments of the tool positions reachable with approach pitch `pitch_rad`, in the
/// vertical plane through the base axis at azimuth `azimuth_rad`, from the closed form.
///
/// The wrist can be anywhere in the annulus `|a2 − a3| ≤ |w − s| ≤ a2 + a3` around the
/// shoulder `s`; with the approach fixed by the pitch, the tool point is the wrist plus
/// `d5` along the approach, so the reachable tool points are that annulus moved by
/// `d5 (cos pitch, sin pitch)` (in radial/vertical coordinates), kept on its own side of the
/// base axis (behind the axis the approach points the other way). Circles are sampled with
/// `segments` segments each. Returns `(start, end)` pairs in the root frame.
#[must_use]
pub fn workspace_outline(
    arm: &Arm,
    azimuth_rad: f64,
    pitch_rad: f64,
    segments: usize,
) -> Vec<(Point3<f64>, Point3<f64>)> {
    let dh = arm.dh();
    let outer = dh.a2 + dh.a3;
    let inner = (dh.a2 - dh.a3).abs();
    let (sp, cp) = pitch_rad.sin_cos();
    let (s1, c1) = azimuth_rad.sin_cos();
    let base = arm.link_frames(&arm.home()).base;
    let to_world = |r: f64, z: f64| base * Point3::new(r * c1, r * s1, z);
    let n = segments.max(8);
    let mut out = Vec::new();
    // side = +1: tool in front of the base axis, approach outward; −1: behind it.
    for side in [1.0_f64, -1.0] {
        let center_r = side * (dh.a1 + dh.d5 * cp);
        let center_z = dh.d1 + dh.d5 * sp;
        for radius in [outer, inner] {
            if radius < 1e-9 {
                continue;
            }
            for k in 0..n {
                let t0 = k as f64 / n as f64 * TAU;
                let t1 = (k + 1) as f64 / n as f64 * TAU;
                let (r0, z0) = (center_r + radius * t0.cos(), center_z + radius * t0.sin());
                let (r1, z1) = (center_r + radius * t1.cos(), center_z + radius * t1.sin());
                // Keep the part on this side of the axis, cut exactly at r = 0.
                let (f0, f1) = (side * r0, side * r1);
                if f0 < 0.0 && f1 < 0.0 {
                    continue;
                }
                let (mut a, mut b) = ((r0, z0), (r1, z1));
                if f0 < 0.0 || f1 < 0.0 {
                    let t = f0 / (f0 - f1);
                    let cut = (0.0, z0 + t * (z1 - z0));
                    if f0 < 0.0 {
                        a = cut;
                    } else {
                        b = cut;
                    }
                }
                out.push((to_world(a.0, a.1), to_world(b.0, b.1)));
            }
        }
        // The straight edge on the base axis: where the outer circle meets r = 0, minus
        // the hole of the inner one.
        let d = center_r.abs();
        if d < outer {
            let h_out = (outer * outer - d * d).sqrt();
            let (lo, hi) = (center_z - h_out, center_z + h_out);
            if inner > d {
                let h_in = (inner * inner - d * d).sqrt();
                out.push((to_world(0.0, lo), to_world(0.0, center_z - h_in)));
                out.push((to_world(0.0, center_z + h_in), to_world(0.0, hi)));
            } else {
                out.push((to_world(0.0, lo), to_world(0.0, hi)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workspace_outline_points_are_reachable_at_that_pitch() {
        let arm = Arm::lab_volt_5150();
        let pitch = -0.6;
        let outline = workspace_outline(&arm, 0.4, pitch, 64);
        assert!(!outline.is_empty());
        let dh = arm.dh();
        for (a, _) in outline {
            // Tool point on the outer circle (or the axis edge) ⇒ wrist at most a2 + a3
            // from the shoulder.
            let r = a.x.hypot(a.y);
            let side = if (a.x * 0.4_f64.cos() + a.y * 0.4_f64.sin()) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let wrist_r = side * r - side * dh.d5 * pitch.cos();
            let wrist_z = a.z - dh.d5 * pitch.sin();
            let d = (wrist_r).hypot(wrist_z - dh.d1);
            assert!(d <= dh.a2 + dh.a3 + 1e-9, "{d}");
        }
    }
}
