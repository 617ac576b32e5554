//! An orbit camera with a perspective projection.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Point2, Point3, Rotation3, Translation3, Unit, UnitQuaternion,
    Vector3, Vector4,
};

/// The standard views.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ViewPreset {
    /// From +x towards the target (the arm faces you), y to the right.
    Front,
    /// From −y towards the target, x to the right.
    Side,
    /// From +z straight down, x to the right and y up on the image.
    Top,
    /// Isometric, from the (+x, −y, +z) octant.
    Iso,
}

impl ViewPreset {
    /// Every preset, in menu order.
    pub const ALL: [Self; 4] = [Self::Front, Self::Side, Self::Top, Self::Iso];

    /// `(yaw_rad, pitch_rad)` of the preset.
    #[must_use]
    pub fn yaw_pitch_rad(self) -> (f64, f64) {
        match self {
            Self::Front => (0.0, 0.0),
            Self::Side => (-FRAC_PI_2, 0.0),
            Self::Top => (-FRAC_PI_2, FRAC_PI_2),
            // True isometric: the view direction makes equal angles with x, y and z.
            Self::Iso => (-FRAC_PI_2 / 2.0, (1.0 / 2.0_f64.sqrt()).atan()),
        }
    }
}

/// Unit directions of the camera in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewBasis {
    /// Towards the image's right edge.
    pub right_in_world: Unit<Vector3<f64>>,
    /// Towards the image's top edge.
    pub up_in_world: Unit<Vector3<f64>>,
    /// The viewing direction, from the eye towards the target.
    pub forward_in_world: Unit<Vector3<f64>>,
}

/// A camera orbiting a target point, in the world frame (right-handed, z up, metres).
///
/// The eye sits at `distance_m` from `target_in_world_m`, in the direction given by `yaw_rad`
/// (about +z, measured from +x) and `pitch_rad` (elevation above the xy plane). The projection
/// is perspective with depth mapped to `0..=1` (wgpu's convention).
///
/// [`OrbitCamera::project`] uses the very matrix the shaders get
/// ([`OrbitCamera::clip_from_world`]), so a test can check where a 3D point lands.
///
/// ```
/// use lv5150_viz::{OrbitCamera, ViewPreset};
/// use nalgebra::Point3;
///
/// let target = Point3::new(0.0, 0.0, 0.2);
/// let camera = OrbitCamera::preset(ViewPreset::Iso, target, 1.5);
/// let pixel = camera.project(&target, 640, 480).unwrap();
/// assert!((pixel.x - 320.0).abs() < 1e-9 && (pixel.y - 240.0).abs() < 1e-9);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point the camera looks at and orbits around, world frame, metres.
    pub target_in_world_m: Point3<f64>,
    /// Azimuth of the eye around +z from +x, radians.
    pub yaw_rad: f64,
    /// Elevation of the eye above the target's xy plane, radians, within ±π/2.
    pub pitch_rad: f64,
    /// Eye-to-target distance, metres.
    pub distance_m: f64,
    /// Vertical field of view, radians.
    pub vertical_fov_rad: f64,
    /// Near clipping distance, metres.
    pub near_m: f64,
    /// Far clipping distance, metres.
    pub far_m: f64,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self::preset(ViewPreset::Iso, Point3::new(0.0, 0.0, 0.2), 1.5)
    }
}

impl OrbitCamera {
    /// Smallest orbit distance [`OrbitCamera::zoom`] allows, metres.
    pub const MIN_DISTANCE_M: f64 = 0.01;

    /// A camera looking at `target_in_world_m` from `distance_m` in the preset's direction,
    /// with a 45° vertical field of view.
    #[must_use]
    pub fn preset(view: ViewPreset, target_in_world_m: Point3<f64>, distance_m: f64) -> Self {
        let (yaw_rad, pitch_rad) = view.yaw_pitch_rad();
        Self {
            target_in_world_m,
            yaw_rad,
            pitch_rad,
            distance_m,
            vertical_fov_rad: 45.0_f64.to_radians(),
            near_m: 0.01,
            far_m: 100.0,
        }
    }

    /// Turns the camera to a preset direction, keeping target and distance.
    pub fn set_view(&mut self, view: ViewPreset) {
        (self.yaw_rad, self.pitch_rad) = view.yaw_pitch_rad();
    }

    /// Aims at the centre of the box `min`..`max` (world, metres) from far enough that the
    /// sphere around it fills the view of width/height ratio `aspect` (with a small margin),
    /// keeping the camera's direction. A box that is not finite changes nothing.
    pub fn fit_box(&mut self, min: &Point3<f64>, max: &Point3<f64>, aspect: f64) {
        let centre = nalgebra::center(min, max);
        let radius = (max - min).norm() / 2.0;
        if !(radius.is_finite() && centre.coords.iter().all(|c| c.is_finite())) {
            return;
        }
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let half_v = self.vertical_fov_rad / 2.0;
        let half_h = (half_v.tan() * aspect).atan();
        let half = half_v.min(half_h);
        self.target_in_world_m = centre;
        self.distance_m = (1.05 * radius.max(0.01) / half.sin()).max(Self::MIN_DISTANCE_M);
        self.near_m = (self.distance_m * 0.01).clamp(0.001, 0.05);
        self.far_m = (self.distance_m * 20.0).max(10.0);
    }

    /// Orbits by the given yaw and pitch increments; pitch stays within ±π/2.
    pub fn orbit(&mut self, delta_yaw_rad: f64, delta_pitch_rad: f64) {
        self.yaw_rad = (self.yaw_rad + delta_yaw_rad).rem_euclid(std::f64::consts::TAU);
        self.pitch_rad = (self.pitch_rad + delta_pitch_rad).clamp(-FRAC_PI_2, FRAC_PI_2);
    }

    /// Multiplies the distance by `factor` (below 1 zooms in), keeping at least
    /// [`OrbitCamera::MIN_DISTANCE_M`]. Non-finite or non-positive factors are ignored.
    pub fn zoom(&mut self, factor: f64) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m * factor).max(Self::MIN_DISTANCE_M);
        }
    }

    /// Moves the target (and with it the eye) in the image plane: `right_m` along the image's
    /// right direction and `up_m` along its up direction.
    pub fn pan(&mut self, right_m: f64, up_m: f64) {
        let basis = self.basis_in_world();
        self.target_in_world_m +=
            basis.right_in_world.into_inner() * right_m + basis.up_in_world.into_inner() * up_m;
    }

    /// The eye position, world frame, metres.
    #[must_use]
    pub fn eye_in_world_m(&self) -> Point3<f64> {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        self.target_in_world_m + Vector3::new(cp * cy, cp * sy, sp) * self.distance_m
    }

    /// The image's right and up directions and the viewing direction, in the world frame.
    /// Well defined at every pitch, straight up and down included.
    #[must_use]
    pub fn basis_in_world(&self) -> ViewBasis {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        let forward = Vector3::new(-cp * cy, -cp * sy, -sp);
        let right = Vector3::new(-sy, cy, 0.0);
        let up = right.cross(&forward);
        ViewBasis {
            right_in_world: Unit::new_normalize(right),
            up_in_world: Unit::new_normalize(up),
            forward_in_world: Unit::new_normalize(forward),
        }
    }

    /// The view transform: camera frame (x right, y up, looking along −z) from world.
    #[must_use]
    pub fn view_from_world(&self) -> Isometry3<f64> {
        let basis = self.basis_in_world();
        let view_from_world_rot = Rotation3::from_matrix_unchecked(Matrix3::from_rows(&[
            basis.right_in_world.transpose(),
            basis.up_in_world.transpose(),
            (-basis.forward_in_world.into_inner()).transpose(),
        ]));
        let eye = self.eye_in_world_m();
        Isometry3::from_parts(
            Translation3::from(-(view_from_world_rot * eye.coords)),
            UnitQuaternion::from_rotation_matrix(&view_from_world_rot),
        )
    }

    /// The perspective projection (right-handed, depth `0..=1`) for a width/height ratio.
    #[must_use]
    pub fn clip_from_view(&self, aspect: f64) -> Matrix4<f64> {
        let f = 1.0 / (self.vertical_fov_rad / 2.0).tan();
        let (n, far) = (self.near_m, self.far_m);
        let mut m = Matrix4::zeros();
        m[(0, 0)] = f / aspect;
        m[(1, 1)] = f;
        m[(2, 2)] = far / (n - far);
        m[(2, 3)] = n * far / (n - far);
        m[(3, 2)] = -1.0;
        m
    }

    /// The matrix the shaders use: clip space from world, for an image of the given size.
    #[must_use]
    pub fn clip_from_world(&self, width_px: u32, height_px: u32) -> Matrix4<f64> {
        let aspect = f64::from(width_px.max(1)) / f64::from(height_px.max(1));
        self.clip_from_view(aspect) * self.view_from_world().to_homogeneous()
    }

    /// Where a world point lands on an image of the given size, in pixels: origin at the
    /// top-left corner, x right, y down; pixel `(i, j)` covers `i..i+1`, `j..j+1`.
    ///
    /// `None` if the point is behind the camera or outside the near/far range. Points outside
    /// the image return coordinates outside `0..width`, `0..height`.
    #[must_use]
    pub fn project(
        &self,
        point_in_world: &Point3<f64>,
        width_px: u32,
        height_px: u32,
    ) -> Option<Point2<f64>> {
        let clip = self.clip_from_world(width_px, height_px) * point_in_world.to_homogeneous();
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        if !(0.0..=1.0).contains(&ndc.z) {
            return None;
        }
        Some(Point2::new(
            f64::midpoint(ndc.x, 1.0) * f64::from(width_px),
            f64::midpoint(1.0, -ndc.y) * f64::from(height_px),
        ))
    }

    /// The ray from the eye through a pixel position (as [`OrbitCamera::project`] returns):
    /// origin in world metres and unit direction, for picking and dragging.
    #[must_use]
    pub fn ray_through_pixel(
        &self,
        pixel: &Point2<f64>,
        width_px: u32,
        height_px: u32,
    ) -> (Point3<f64>, Unit<Vector3<f64>>) {
        let w = f64::from(width_px.max(1));
        let h = f64::from(height_px.max(1));
        let ndc_x = pixel.x / w * 2.0 - 1.0;
        let ndc_y = 1.0 - pixel.y / h * 2.0;
        let tan_half = (self.vertical_fov_rad / 2.0).tan();
        let direction_in_view = Vector4::new(ndc_x * tan_half * w / h, ndc_y * tan_half, -1.0, 0.0);
        let world_from_view = self.view_from_world().inverse().to_homogeneous();
        let direction = (world_from_view * direction_in_view).xyz();
        let eye = self.eye_in_world_m();
        (
            eye,
            Unit::try_new(direction, 0.0).unwrap_or_else(|| self.basis_in_world().forward_in_world),
        )
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_abs_diff_eq;

    use super::*;

    #[test]
    fn presets_look_along_the_documented_axes() {
        let target = Point3::origin();
        let front = OrbitCamera::preset(ViewPreset::Front, target, 2.0);
        assert_abs_diff_eq!(
            front.eye_in_world_m(),
            Point3::new(2.0, 0.0, 0.0),
            epsilon = 1e-12
        );
        let side = OrbitCamera::preset(ViewPreset::Side, target, 2.0);
        assert_abs_diff_eq!(
            side.eye_in_world_m(),
            Point3::new(0.0, -2.0, 0.0),
            epsilon = 1e-12
        );
        let top = OrbitCamera::preset(ViewPreset::Top, target, 2.0);
        assert_abs_diff_eq!(
            top.eye_in_world_m(),
            Point3::new(0.0, 0.0, 2.0),
            epsilon = 1e-12
        );
        let basis = top.basis_in_world();
        assert_abs_diff_eq!(
            basis.right_in_world.into_inner(),
            Vector3::x(),
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(
            basis.up_in_world.into_inner(),
            Vector3::y(),
            epsilon = 1e-12
        );
        let iso = OrbitCamera::preset(ViewPreset::Iso, target, 3.0_f64.sqrt());
        assert_abs_diff_eq!(
            iso.eye_in_world_m(),
            Point3::new(1.0, -1.0, 1.0),
            epsilon = 1e-12
        );
    }

    #[test]
    fn project_puts_image_axes_where_expected() {
        let camera = OrbitCamera::preset(ViewPreset::Side, Point3::origin(), 2.0);
        let centre = camera
            .project(&Point3::origin(), 200, 100)
            .unwrap_or(Point2::origin());
        assert_abs_diff_eq!(centre, Point2::new(100.0, 50.0), epsilon = 1e-9);
        // From −y, +x is to the right and +z is up (smaller pixel y).
        let px = camera.project(&Point3::new(0.1, 0.0, 0.0), 200, 100);
        let pz = camera.project(&Point3::new(0.0, 0.0, 0.1), 200, 100);
        assert!(px.is_some_and(|p| p.x > 100.0 && (p.y - 50.0).abs() < 1e-9));
        assert!(pz.is_some_and(|p| p.y < 50.0 && (p.x - 100.0).abs() < 1e-9));
        assert!(
            camera
                .project(&Point3::new(0.0, -3.0, 0.0), 200, 100)
                .is_none()
        );
    }

    #[test]
    fn view_transform_puts_the_eye_at_the_origin_looking_down_minus_z() {
        let camera = OrbitCamera {
            yaw_rad: 0.7,
            pitch_rad: -0.3,
            ..OrbitCamera::default()
        };
        let view_from_world = camera.view_from_world();
        assert_abs_diff_eq!(
            view_from_world * camera.eye_in_world_m(),
            Point3::origin(),
            epsilon = 1e-12
        );
        let target_in_view = view_from_world * camera.target_in_world_m;
        assert_abs_diff_eq!(
            target_in_view,
            Point3::new(0.0, 0.0, -camera.distance_m),
            epsilon = 1e-12
        );
    }

    #[test]
    fn ray_through_a_projected_point_passes_through_it() {
        let camera = OrbitCamera::default();
        let point = Point3::new(0.3, 0.1, 0.05);
        let pixel = camera.project(&point, 320, 240).unwrap_or(Point2::origin());
        let (origin, direction) = camera.ray_through_pixel(&pixel, 320, 240);
        let to_point = point - origin;
        let off_ray = to_point - direction.into_inner() * to_point.dot(&direction);
        assert!(off_ray.norm() < 1e-9, "ray misses by {} m", off_ray.norm());
    }

    #[test]
    fn orbit_clamps_pitch_and_zoom_keeps_a_minimum() {
        let mut camera = OrbitCamera::default();
        camera.orbit(0.0, 10.0);
        assert_abs_diff_eq!(camera.pitch_rad, FRAC_PI_2);
        camera.zoom(0.0);
        camera.zoom(1e-9);
        assert_abs_diff_eq!(camera.distance_m, OrbitCamera::MIN_DISTANCE_M);
    }
}
