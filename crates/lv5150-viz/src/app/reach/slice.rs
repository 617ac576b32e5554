//! The geometry and colours of the reachability overlay, as plain functions: the colour
//! ramp, which voxel layer a slice position falls in, the slice's squares, the sparse
//! cloud, and picking (the cursor's ray against the slice plane, the voxel it meets).

use lv5150_kin::ReachabilityMap;
use nalgebra::{Point3, Unit, Vector3};

use crate::camera::ViewBasis;
use crate::color::Rgba;
use crate::scene::Square;

/// The ramp's stops (8-bit sRGB), one hue that no part of the arms uses: a pale pink for a
/// voxel reached at few approach angles (faint on the light background), red at half, a dark
/// crimson at every angle (strong). The one ramp of the map: the slice and cloud here, the
/// PLY of `lv5150 reach` and Python's `lv5150.reach.fraction_colours` use it too.
pub const RAMP_SRGB8: [[u8; 3]; 3] = [[252, 205, 185], [239, 90, 70], [140, 10, 35]];

/// A slice's edge as a fraction of the voxel edge: the squares keep a small gap so that a
/// voxel reads as one.
pub const SQUARE_FILL: f64 = 0.85;

/// The most voxels drawn as the cloud (every `stride`-th voxel an axis beyond that).
pub const MAX_CLOUD_POINTS: usize = 8000;

/// The most voxels a slice or the cloud visits (a map of any shape, 1 × 1 × 2.5·10⁷
/// included, is thinned to it: every `stride`-th voxel an axis, drawn `stride` times wider).
pub const MAX_DRAWN_VOXELS: usize = 1 << 16;

/// The least stride `s` with `Π ceil(n / s)` over `dims` at most `max`.
#[must_use]
pub fn stride_within(dims: &[usize], max: usize) -> usize {
    let cells = |s: usize| {
        dims.iter()
            .fold(1_usize, |p, &n| p.saturating_mul(n.div_ceil(s)))
    };
    let (mut lo, mut hi) = (1_usize, 1_usize);
    while cells(hi) > max {
        lo = hi;
        hi = hi.saturating_mul(2);
        if hi == usize::MAX {
            return hi;
        }
    }
    // cells(hi) <= max; the least such stride lies in (lo, hi] (or is 1).
    while lo < hi && cells(lo) > max {
        let mid = lo + (hi - lo) / 2;
        if cells(mid) > max {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    hi.min(lo.max(1))
}

/// The 8-bit sRGB colour of a fraction, `f` clamped to 0..=1: [`RAMP_SRGB8`] interpolated,
/// rounded half to even (as Python's `fraction_colours` rounds).
#[must_use]
pub fn fraction_srgb8(f: f32) -> [u8; 3] {
    let f = f64::from(f.clamp(0.0, 1.0));
    let [low, mid, high] = RAMP_SRGB8;
    std::array::from_fn(|c| {
        let (from, to) = (f64::from(low[c]), f64::from(mid[c]));
        let v = if f < 0.5 {
            from + (to - from) * (2.0 * f)
        } else {
            let (from, to) = (f64::from(mid[c]), f64::from(high[c]));
            from + (to - from) * (2.0 * f - 1.0)
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // within 0..=255
        {
            v.round_ties_even().clamp(0.0, 255.0) as u8
        }
    })
}

/// The colour of a fraction: `None` (not drawn) for 0 (and for anything not above 0),
/// else [`RAMP_SRGB8`] interpolated in sRGB, `f` clamped to 1.
#[must_use]
pub fn fraction_color(f: f32) -> Option<Rgba> {
    if f.is_nan() || f <= 0.0 {
        return None;
    }
    let f = f.min(1.0);
    let (from, to, t) = if f < 0.5 {
        (RAMP_SRGB8[0], RAMP_SRGB8[1], f * 2.0)
    } else {
        (RAMP_SRGB8[1], RAMP_SRGB8[2], f * 2.0 - 1.0)
    };
    let c = |i: usize| (f32::from(from[i]) + (f32::from(to[i]) - f32::from(from[i])) * t) / 255.0;
    Some(Rgba::opaque(c(0), c(1), c(2)))
}

/// The voxel layer along `axis` (0 = x, 1 = y, 2 = z) that holds the coordinate `coord_m`,
/// clamped to the map.
#[must_use]
pub fn layer_at(map: &ReachabilityMap, axis: usize, coord_m: f64) -> usize {
    let n = map.shape[axis];
    let layer = ((coord_m - map.origin[axis]) / map.resolution).floor();
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "clamped to 0..n first"
    )]
    if layer.is_nan() || layer < 0.0 {
        0
    } else {
        (layer as usize).min(n.saturating_sub(1))
    }
}

/// The coordinate along `axis` of the centre of `layer` (m).
#[must_use]
pub fn layer_centre_m(map: &ReachabilityMap, axis: usize, layer: usize) -> f64 {
    map.origin[axis] + (layer as f64 + 0.5) * map.resolution
}

/// The two axes of the slice plane normal to `axis`.
fn in_plane_axes(axis: usize) -> (usize, usize) {
    ((axis + 1) % 3, (axis + 2) % 3)
}

/// The centre of voxel `index` (m).
fn centre(map: &ReachabilityMap, index: [usize; 3]) -> Point3<f64> {
    Point3::from(map.origin + Vector3::from_fn(|a, _| (index[a] as f64 + 0.5) * map.resolution))
}

/// The squares of the reached voxels of `layer` along `axis`, each in the slice plane,
/// [`SQUARE_FILL`] of a voxel wide, coloured by [`fraction_color`]; a plane of more than
/// [`MAX_DRAWN_VOXELS`] voxels is thinned to every `stride`-th an axis, `stride` times wider.
#[must_use]
pub fn slice_squares(map: &ReachabilityMap, axis: usize, layer: usize) -> Vec<Square> {
    let (u, v) = in_plane_axes(axis);
    let stride = stride_within(&[map.shape[u], map.shape[v]], MAX_DRAWN_VOXELS);
    let half = map.resolution * SQUARE_FILL / 2.0 * stride as f64;
    let (half_u, half_v) = (Vector3::ith(u, half), Vector3::ith(v, half));
    let mut out = Vec::new();
    for a in (0..map.shape[u]).step_by(stride) {
        for b in (0..map.shape[v]).step_by(stride) {
            let mut index = [0; 3];
            index[axis] = layer;
            index[u] = a;
            index[v] = b;
            if let Some(color) = map.get(index).and_then(fraction_color) {
                out.push(Square {
                    centre_in_world_m: centre(map, index),
                    half_u_in_world_m: half_u,
                    half_v_in_world_m: half_v,
                    color,
                });
            }
        }
    }
    out
}

/// Every `stride`-th reached voxel an axis (the stride the least that keeps the cloud
/// within [`MAX_CLOUD_POINTS`] on a map reached evenly, and its visit within
/// [`MAX_DRAWN_VOXELS`] on a map of any shape), as small squares facing the camera.
#[must_use]
pub fn cloud_squares(map: &ReachabilityMap, basis: &ViewBasis) -> Vec<Square> {
    let reached = map.fractions.iter().filter(|&&f| f > 0.0).count();
    let mut stride = 1_usize;
    while reached / stride.saturating_pow(3) > MAX_CLOUD_POINTS {
        stride += 1;
    }
    let stride = stride.max(stride_within(&map.shape, MAX_DRAWN_VOXELS));
    let half = map.resolution * 0.3;
    let (half_u, half_v) = (
        basis.right_in_world.into_inner() * half,
        basis.up_in_world.into_inner() * half,
    );
    let [nx, ny, nz] = map.shape;
    let mut out = Vec::new();
    for i in (0..nx).step_by(stride) {
        for j in (0..ny).step_by(stride) {
            for k in (0..nz).step_by(stride) {
                if let Some(color) = map.get([i, j, k]).and_then(fraction_color) {
                    out.push(Square {
                        centre_in_world_m: centre(map, [i, j, k]),
                        half_u_in_world_m: half_u,
                        half_v_in_world_m: half_v,
                        color,
                    });
                }
            }
        }
    }
    out
}

/// Where the ray from `origin` along `direction` meets the plane `x[axis] = coord_m`: `None`
/// when it runs parallel to it or the plane is behind the origin.
#[must_use]
pub fn ray_hits_plane(
    origin: &Point3<f64>,
    direction: &Unit<Vector3<f64>>,
    axis: usize,
    coord_m: f64,
) -> Option<Point3<f64>> {
    let d = direction[axis];
    if d.abs() < 1e-12 {
        return None;
    }
    let t = (coord_m - origin[axis]) / d;
    (t.is_finite() && t > 0.0).then(|| origin + direction.into_inner() * t)
}

/// The voxel holding `point` (m), `None` outside the map.
#[must_use]
pub fn voxel_at(map: &ReachabilityMap, point: &Point3<f64>) -> Option<[usize; 3]> {
    let mut index = [0; 3];
    for (a, slot) in index.iter_mut().enumerate() {
        let i = ((point[a] - map.origin[a]) / map.resolution).floor();
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "checked to be within 0..shape"
        )]
        if i >= 0.0 && i < map.shape[a] as f64 {
            *slot = i as usize;
        } else {
            return None;
        }
    }
    Some(index)
}

/// What the cursor points at on the slice: the voxel, its centre (m) and its fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Picked {
    /// The voxel's index.
    pub index: [usize; 3],
    /// Its centre, root frame (m).
    pub centre_m: Point3<f64>,
    /// The fraction of the approach angles that reach it.
    pub fraction: f32,
}

/// The voxel of slice `layer` along `axis` where the ray meets the slice's plane (through
/// the layer's centres): `None` when it misses the plane or the map.
#[must_use]
pub fn pick(
    map: &ReachabilityMap,
    axis: usize,
    layer: usize,
    origin: &Point3<f64>,
    direction: &Unit<Vector3<f64>>,
) -> Option<Picked> {
    let hit = ray_hits_plane(origin, direction, axis, layer_centre_m(map, axis, layer))?;
    let mut index = voxel_at(map, &hit)?;
    index[axis] = layer; // the hit is on the layer's centre plane; rounding stays out of it
    Some(Picked {
        index,
        centre_m: centre(map, index),
        fraction: map.get(index)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4 × 3 × 2 map at 0.1 m from (−0.2, −0.15, 0), fraction = index / 24.
    fn small_map() -> ReachabilityMap {
        #[allow(clippy::cast_precision_loss, reason = "small numbers")]
        ReachabilityMap {
            fractions: (0..24).map(|i| i as f32 / 24.0).collect(),
            shape: [4, 3, 2],
            origin: Vector3::new(-0.2, -0.15, 0.0),
            resolution: 0.1,
            pitches: 12,
        }
    }

    #[test]
    fn the_ramp_runs_from_faint_to_strong() {
        assert_eq!(fraction_color(0.0), None);
        assert_eq!(fraction_color(-1.0), None);
        assert_eq!(fraction_color(f32::NAN), None);
        let srgb8 = |f| fraction_color(f).map(Rgba::to_srgba8);
        assert_eq!(srgb8(1e-6), Some([252, 205, 185, 255]));
        assert_eq!(srgb8(0.5), Some([239, 90, 70, 255]));
        assert_eq!(srgb8(1.0), Some([140, 10, 35, 255]));
        assert_eq!(srgb8(7.0), srgb8(1.0));
        // A quarter is half way between the first two stops.
        let quarter = srgb8(0.25).unwrap_or([0; 4]);
        for (c, mid) in quarter.iter().zip([245.5, 147.5, 127.5]) {
            assert!((f64::from(*c) - mid).abs() <= 0.5, "{quarter:?}");
        }
        // Darker (stronger against the light background) as the fraction grows.
        let luma = |f| {
            let [r, g, b, _] = srgb8(f).unwrap_or([0; 4]);
            0.3 * f64::from(r) + 0.59 * f64::from(g) + 0.11 * f64::from(b)
        };
        for w in [0.05, 0.3, 0.5, 0.7, 1.0].windows(2) {
            assert!(luma(w[1]) < luma(w[0]), "{w:?}");
        }
    }

    #[test]
    fn layers_clamp_to_the_map() {
        let map = small_map();
        assert_eq!(layer_at(&map, 0, -0.2), 0);
        assert_eq!(layer_at(&map, 0, -0.05), 1);
        assert_eq!(layer_at(&map, 0, 0.15), 3);
        assert_eq!(layer_at(&map, 0, 5.0), 3);
        assert_eq!(layer_at(&map, 2, -5.0), 0);
        assert!((layer_centre_m(&map, 1, 2) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn a_ray_meets_the_plane_in_front_only() {
        let down = Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0));
        let o = Point3::new(0.05, 0.02, 1.0);
        let hit = ray_hits_plane(&o, &down, 2, 0.05).unwrap();
        assert!((hit - Point3::new(0.05, 0.02, 0.05)).norm() < 1e-12);
        assert_eq!(ray_hits_plane(&o, &down, 2, 2.0), None, "behind the eye");
        let sideways = Unit::new_normalize(Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(ray_hits_plane(&o, &sideways, 2, 0.05), None, "parallel");
        let slanted = Unit::new_normalize(Vector3::new(1.0, 0.0, -1.0));
        let hit = ray_hits_plane(&o, &slanted, 2, 0.5).unwrap();
        assert!((hit - Point3::new(0.55, 0.02, 0.5)).norm() < 1e-12);
    }

    #[test]
    fn picking_finds_the_voxel_and_its_fraction() {
        let map = small_map();
        let down = Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0));
        // Above voxel (2, 1, ·), looking down onto the top layer (k = 1).
        let p = pick(&map, 2, 1, &Point3::new(0.04, 0.01, 2.0), &down).unwrap();
        assert_eq!(p.index, [2, 1, 1]);
        assert!((p.centre_m - Point3::new(0.05, 0.0, 0.15)).norm() < 1e-12);
        assert!((p.fraction - 15.0 / 24.0).abs() < 1e-6);
        assert_eq!(voxel_at(&map, &Point3::new(0.25, 0.0, 0.1)), None);
        assert_eq!(pick(&map, 2, 1, &Point3::new(0.3, 0.0, 2.0), &down), None);
        // A slanted ray through the y slice.
        let dir = Unit::new_normalize(Vector3::new(0.1, 1.0, 0.0));
        let p = pick(&map, 1, 0, &Point3::new(-0.2, -1.0, 0.12), &dir).unwrap();
        assert_eq!(p.index, [0, 0, 1], "hit at x = -0.11");
    }

    #[test]
    fn long_thin_maps_are_thinned_in_slices_and_clouds() {
        // 1 × 1 × 2.5·10⁷, every voxel reached: the slice along x once held 2.5·10⁷ squares.
        let n = 25_000_000;
        let map = ReachabilityMap {
            fractions: vec![0.5; n],
            shape: [1, 1, n],
            origin: Vector3::zeros(),
            resolution: 0.001,
            pitches: 4,
        };
        let slice = slice_squares(&map, 0, 0);
        assert!(
            !slice.is_empty() && slice.len() <= MAX_DRAWN_VOXELS,
            "{}",
            slice.len()
        );
        // Thinned squares are as much wider: the slice still spans the map.
        let last = slice.last().unwrap();
        assert!(
            last.centre_in_world_m.z > 0.99 * 25_000.0,
            "{}",
            last.centre_in_world_m.z
        );
        let basis = crate::camera::OrbitCamera::preset(
            crate::camera::ViewPreset::Iso,
            Point3::origin(),
            1.0,
        )
        .basis_in_world();
        let cloud = cloud_squares(&map, &basis);
        assert!(
            !cloud.is_empty() && cloud.len() <= MAX_DRAWN_VOXELS,
            "{}",
            cloud.len()
        );
        assert_eq!(stride_within(&[1, 25_000_000], 1 << 16), 382);
        assert_eq!(stride_within(&[10, 10], 100), 1);
        assert_eq!(stride_within(&[10, 10], 99), 2);
        assert_eq!(
            stride_within(&[usize::MAX, usize::MAX, usize::MAX], 1),
            usize::MAX
        );
    }

    #[test]
    fn slices_and_clouds_draw_only_reached_voxels() {
        let map = small_map();
        // Layer x = 0 holds fractions 0..6 / 24: the first is 0 and not drawn.
        let squares = slice_squares(&map, 0, 0);
        assert_eq!(squares.len(), 5);
        assert!(
            squares
                .iter()
                .all(|s| (s.centre_in_world_m.x + 0.15).abs() < 1e-12)
        );
        assert!(squares.iter().all(|s| s.half_u_in_world_m.x == 0.0));
        assert!((squares[0].half_u_in_world_m.norm() - 0.0425).abs() < 1e-12);
        assert_eq!(slice_squares(&map, 2, 1).len(), 12);
        let basis = crate::camera::OrbitCamera::preset(
            crate::camera::ViewPreset::Iso,
            Point3::origin(),
            1.0,
        )
        .basis_in_world();
        assert_eq!(cloud_squares(&map, &basis).len(), 23);
    }
}
