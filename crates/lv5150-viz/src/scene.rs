//! What to draw: mesh instances, lines, light and background. Knows nothing of the arm.

use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Matrix4, Point3, Unit, Vector3};

use crate::color::Rgba;
use crate::mesh::Mesh;

/// One placed copy of a mesh.
///
/// The mesh is scaled (per mesh axis) first, then placed by `world_from_mesh`:
/// `point_in_world = world_from_mesh * (scale ∘ point_in_mesh)`.
#[derive(Clone, Debug)]
pub struct Instance {
    /// The mesh, shared.
    pub mesh: Arc<Mesh>,
    /// Pose of the mesh frame in the world frame (metres).
    pub world_from_mesh: Isometry3<f64>,
    /// Scale factors along the mesh's own x, y and z axes (URDF `<mesh scale>`).
    pub scale: Vector3<f64>,
    /// Colour; alpha below 1 draws a translucent ghost.
    pub color: Rgba,
}

impl Instance {
    /// An unscaled instance.
    #[must_use]
    pub fn new(mesh: Arc<Mesh>, world_from_mesh: Isometry3<f64>, color: Rgba) -> Self {
        Self {
            mesh,
            world_from_mesh,
            scale: Vector3::repeat(1.0),
            color,
        }
    }

    /// The same instance with per-axis scale factors.
    #[must_use]
    pub fn with_scale(self, scale: Vector3<f64>) -> Self {
        Self { scale, ..self }
    }

    /// Whether it is drawn as a translucent ghost.
    #[must_use]
    pub fn is_translucent(&self) -> bool {
        self.color.is_translucent()
    }

    /// `world_from_mesh` with the scale folded in, as a 4×4 matrix.
    #[must_use]
    pub fn world_from_mesh_scaled(&self) -> Matrix4<f64> {
        self.world_from_mesh.to_homogeneous() * Matrix4::new_nonuniform_scaling(&self.scale)
    }

    /// The matrix that takes mesh normals to world normals (inverse transpose of the linear
    /// part); zero scale factors are treated as tiny, not infinite.
    #[must_use]
    pub fn world_from_mesh_normals(&self) -> Matrix3<f64> {
        let inverse_scale = self.scale.map(|s| {
            if s.abs() < 1e-12 {
                1e12 * s.signum()
            } else {
                1.0 / s
            }
        });
        self.world_from_mesh
            .rotation
            .to_rotation_matrix()
            .into_inner()
            * Matrix3::from_diagonal(&inverse_scale)
    }
}

/// A straight line segment, drawn one pixel wide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSegment {
    /// Start point, world frame, metres.
    pub start_in_world_m: Point3<f64>,
    /// End point, world frame, metres.
    pub end_in_world_m: Point3<f64>,
    /// Colour; alpha below 1 blends.
    pub color: Rgba,
}

/// A flat square drawn unlit in exactly its colour (a reachability map's voxel): the
/// parallelogram `centre ± half_u ± half_v`, both sides visible, depth-tested with the rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Square {
    /// Its centre, world frame, metres.
    pub centre_in_world_m: Point3<f64>,
    /// Half of one edge, world frame, metres.
    pub half_u_in_world_m: Vector3<f64>,
    /// Half of the other edge, world frame, metres.
    pub half_v_in_world_m: Vector3<f64>,
    /// Colour; alpha below 1 blends over what is drawn before it.
    pub color: Rgba,
}

/// One directional light (like the sun), plus the scene's ambient term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Unit direction from the scene towards the light, world frame.
    pub towards_light_in_world: Unit<Vector3<f64>>,
    /// Strength of the directional (Lambert) term; 1 is full.
    pub directional_intensity: f32,
    /// Strength of the ambient term, lighting every surface alike.
    pub ambient_intensity: f32,
    /// Strength of the small Blinn–Phong highlight; 0 turns it off.
    pub specular_intensity: f32,
    /// Blinn–Phong exponent: higher is a smaller, sharper highlight.
    pub shininess: f32,
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            towards_light_in_world: Unit::new_normalize(Vector3::new(0.4, -0.6, 1.0)),
            directional_intensity: 0.75,
            ambient_intensity: 0.3,
            specular_intensity: 0.15,
            shininess: 32.0,
        }
    }
}

/// Everything the renderer draws in one frame, in the world frame (right-handed, z up,
/// metres). Build it anew each frame, or keep one and change it; meshes are shared and
/// uploaded to the GPU only once.
///
/// ```
/// use std::sync::Arc;
/// use lv5150_viz::{Instance, Mesh, Rgba, Scene};
/// use nalgebra::{Isometry3, Vector3};
///
/// let mut scene = Scene::new();
/// scene.add_grid(&Isometry3::identity(), 0.5, 0.1, Rgba::GREY);
/// scene.add_axes(&Isometry3::identity(), 0.2);
/// let cube = Arc::new(Mesh::cuboid(&Vector3::repeat(0.05))?);
/// scene.add_instance(Instance::new(cube, Isometry3::translation(0.0, 0.0, 0.05), Rgba::RED));
/// assert_eq!(scene.instances.len(), 1);
/// # Ok::<(), lv5150_viz::VizError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Scene {
    /// Mesh instances; translucent ones are drawn after the opaque ones, far to near.
    pub instances: Vec<Instance>,
    /// Line segments (grid, axes, trails, markers).
    pub lines: Vec<LineSegment>,
    /// Unlit squares (drawn after the opaque meshes, before the lines).
    pub squares: Vec<Square>,
    /// The light.
    pub lighting: Lighting,
    /// The colour behind everything.
    pub background: Rgba,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            instances: Vec::new(),
            lines: Vec::new(),
            squares: Vec::new(),
            lighting: Lighting::default(),
            background: Rgba::opaque(0.92, 0.93, 0.95),
        }
    }
}

impl Scene {
    /// An empty scene with the default light and background.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The axis-aligned box (world frame, metres) holding every vertex of the opaque
    /// instances, or `None` when there are none.
    #[must_use]
    pub fn bounds(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        let mut min = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut max = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for instance in self.instances.iter().filter(|i| !i.is_translucent()) {
            let m = instance.world_from_mesh_scaled();
            for p in instance.mesh.positions_in_mesh_m() {
                let p = m.transform_point(&Point3::new(
                    f64::from(p[0]),
                    f64::from(p[1]),
                    f64::from(p[2]),
                ));
                min = min.inf(&p);
                max = max.sup(&p);
            }
        }
        (min.x <= max.x).then_some((min, max))
    }

    /// Removes every instance and line, keeping light and background.
    pub fn clear(&mut self) {
        self.instances.clear();
        self.lines.clear();
        self.squares.clear();
    }

    /// Adds a mesh instance.
    pub fn add_instance(&mut self, instance: Instance) {
        self.instances.push(instance);
    }

    /// Adds one line segment.
    pub fn add_line(
        &mut self,
        start_in_world_m: Point3<f64>,
        end_in_world_m: Point3<f64>,
        color: Rgba,
    ) {
        self.lines.push(LineSegment {
            start_in_world_m,
            end_in_world_m,
            color,
        });
    }

    /// Adds a polyline through the points in order (a path trail).
    pub fn add_polyline(&mut self, points_in_world_m: &[Point3<f64>], color: Rgba) {
        for pair in points_in_world_m.windows(2) {
            self.add_line(pair[0], pair[1], color);
        }
    }

    /// Adds a square grid in the xy plane of `world_from_grid`, centred on its origin,
    /// reaching `half_size_m` each way with a line every `spacing_m`. The lines through the
    /// origin are drawn slightly darker. Nothing is added for non-positive sizes.
    pub fn add_grid(
        &mut self,
        world_from_grid: &Isometry3<f64>,
        half_size_m: f64,
        spacing_m: f64,
        color: Rgba,
    ) {
        if !(half_size_m > 0.0 && spacing_m > 0.0 && half_size_m.is_finite()) {
            return;
        }
        let steps = (half_size_m / spacing_m + 1e-9).floor();
        if steps > 10_000.0 {
            return;
        }
        let darker = Rgba::new(color.r * 0.7, color.g * 0.7, color.b * 0.7, color.a);
        let mut k = -steps;
        while k <= steps {
            let c = k * spacing_m;
            let line_color = if k == 0.0 { darker } else { color };
            for (a, b) in [
                (
                    Point3::new(c, -half_size_m, 0.0),
                    Point3::new(c, half_size_m, 0.0),
                ),
                (
                    Point3::new(-half_size_m, c, 0.0),
                    Point3::new(half_size_m, c, 0.0),
                ),
            ] {
                self.add_line(world_from_grid * a, world_from_grid * b, line_color);
            }
            k += 1.0;
        }
    }

    /// Adds a frame's axes: x red, y green, z blue, each `length_m` long.
    pub fn add_axes(&mut self, world_from_frame: &Isometry3<f64>, length_m: f64) {
        let origin = world_from_frame * Point3::origin();
        for (axis, color) in [
            (Vector3::x(), Rgba::RED),
            (Vector3::y(), Rgba::GREEN),
            (Vector3::z(), Rgba::BLUE),
        ] {
            let end = world_from_frame * Point3::from(axis * length_m);
            self.add_line(origin, end, color);
        }
    }

    /// Adds a marker: three crossed segments of `size_m` centred on the point, along the
    /// world axes.
    pub fn add_marker(&mut self, center_in_world_m: &Point3<f64>, size_m: f64, color: Rgba) {
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            let half = axis * (size_m / 2.0);
            self.add_line(center_in_world_m - half, center_in_world_m + half, color);
        }
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_abs_diff_eq;

    use super::*;

    #[test]
    fn grid_has_two_lines_per_step() {
        let mut scene = Scene::new();
        scene.add_grid(&Isometry3::identity(), 0.5, 0.1, Rgba::GREY);
        assert_eq!(scene.lines.len(), 2 * 11);
        scene.add_grid(&Isometry3::identity(), 0.5, 0.0, Rgba::GREY);
        assert_eq!(scene.lines.len(), 2 * 11);
    }

    #[test]
    fn normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale() {
        let mesh = Mesh::cuboid(&Vector3::repeat(1.0));
        let Ok(mesh) = mesh else { return };
        let instance = Instance::new(
            Arc::new(mesh),
            Isometry3::rotation(Vector3::new(0.3, -0.2, 0.5)),
            Rgba::WHITE,
        )
        .with_scale(Vector3::new(2.0, 0.5, 3.0));
        // A tangent and a normal of a slanted plane in the mesh frame.
        let tangent = Vector3::new(1.0, -1.0, 0.0);
        let normal = Vector3::new(1.0, 1.0, 0.0);
        let m = instance
            .world_from_mesh_scaled()
            .fixed_view::<3, 3>(0, 0)
            .into_owned();
        let tangent_w = m * tangent;
        let normal_w = instance.world_from_mesh_normals() * normal;
        assert_abs_diff_eq!(tangent_w.dot(&normal_w), 0.0, epsilon = 1e-12);
    }
}
