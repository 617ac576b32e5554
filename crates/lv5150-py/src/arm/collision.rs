//! `lv5150.Arm`: the collision model: obstacles and checks.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::{Obstacle, Shape, Target};
use nalgebra::Isometry3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{finite_joints, pose, vector3};
use crate::error::{ik_error, value_error};

use super::PyArm;

#[pymethods]
impl PyArm {
    /// Whether a collision model is attached (bool): the arm was loaded with `collision=True`.
    ///
    /// >>> lv5150.Arm.lab_volt_5150().has_collision
    /// False
    #[getter]
    fn has_collision(&self) -> bool {
        self.arm.collision().is_some()
    }

    /// The same arm with a box obstacle named `name` (replacing one of that name).
    ///
    /// Args:
    ///     name: str; T: (4, 4) the box's pose in the base frame (m); size: (3,) edge lengths (m).
    ///
    /// Returns:
    ///     a new `Arm`.
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model, or bad shapes or values.
    ///     lv5150.ModelError: a size the collision model refuses.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> T = np.eye(4); T[:3, 3] = [0.3, 0.0, 0.05]
    /// >>> arm.with_box("crate", T, [0.1, 0.1, 0.1]).has_collision
    /// True
    #[pyo3(signature = (name, T, size))]
    #[allow(non_snake_case)] // `T` as everywhere in this API
    fn with_box(
        &self,
        name: String,
        T: &Bound<'_, PyAny>,
        size: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        // Not a target of IK: the pose's fault is said as the obstacle's, as a ValueError.
        let frame = Target::to_frame(&pose(T, "T")?).map_err(|e| match e {
            lv5150_kin::IkError::InvalidPose { reason } => value_error(format!(
                "obstacle {name:?}: T is not a usable pose: {reason}"
            )),
            other => ik_error(&other),
        })?;
        let size = vector3(size, "size")?;
        self.with_obstacle(&Obstacle {
            name,
            root_from_shape: Isometry3::from_parts(
                frame.translation,
                nalgebra::UnitQuaternion::from_rotation_matrix(&frame.rotation),
            ),
            shape: Shape::Cuboid {
                half_extents: size * 0.5,
            },
        })
    }

    /// The same arm with a sphere obstacle `name` at `center` (3,) (m, base frame) of `radius` (m).
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model, or bad values.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> arm.with_sphere("ball", [0.3, 0.0, 0.1], 0.05) == arm
    /// False
    fn with_sphere(&self, name: String, center: &Bound<'_, PyAny>, radius: f64) -> PyResult<Self> {
        let center = vector3(center, "center")?;
        self.with_obstacle(&Obstacle {
            name,
            root_from_shape: Isometry3::translation(center.x, center.y, center.z),
            shape: Shape::Sphere { radius },
        })
    }

    /// The same arm without the obstacle `name` (unchanged when there is none).
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> arm.with_sphere("ball", [0.3, 0.0, 0.1], 0.05).without_obstacle("ball") == arm
    /// True
    fn without_obstacle(&self, name: &str) -> PyResult<Self> {
        let mut model = self.collision_model()?.clone();
        model.remove_obstacle(name);
        Ok(PyArm {
            arm: self.arm.with_collision(model),
            urdf: self.urdf.clone(),
        })
    }

    /// The collision check at q (5,) rad.
    ///
    /// Returns:
    ///     dict: "colliding" list of (a, b, distance) pairs in contact, "min_distance" (m) the
    ///     smallest clearance, "closest" (a, b) its pair or None.
    ///
    /// Raises:
    ///     ValueError: the arm has no collision model, or bad q.
    ///
    /// >>> arm = lv5150.Arm.from_urdf(LAB_VOLT_URDF, collision=True)
    /// >>> report = arm.check_collision(arm.home)
    /// >>> report["colliding"], report["min_distance"] > 0
    /// ([], True)
    fn check_collision<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = finite_joints(q, "q")?;
        let report = self.collision_model()?.check(&self.arm, &q);
        let out = PyDict::new(py);
        let colliding: Vec<(String, String, f64)> = report
            .colliding
            .into_iter()
            .map(|p| (p.a, p.b, p.distance))
            .collect();
        out.set_item("colliding", colliding)?;
        out.set_item("min_distance", report.min_distance)?;
        out.set_item("closest", report.closest)?;
        Ok(out)
    }
}
