//! The Python exceptions of `lv5150` and the one place where core errors become them.
//!
//! | core | Python |
//! |---|---|
//! | `IkError::OutOfReach`, `IkError::OrientationUnreachable` | `lv5150.UnreachableError` |
//! | `IkError::OutsideLimits` | `lv5150.JointLimitError` |
//! | `IkError::Collision` | `lv5150.CollisionError` |
//! | `IkError::NoExactSolution` (also a URDF arm whose refinement on the file did not converge), any later variant | `lv5150.IkError` |
//! | `IkError::InvalidPose`, `IkError::InvalidCurrent` | `ValueError` |
//! | `ModelError::OutOfMemory` | `MemoryError` |
//! | `ModelError`, every other variant (`ModelError::Urdf { file, error }` of the URDF loader included, whatever its `UrdfError`: `MimicCycle`, `MeshNotFound` when a collision model needs the mesh, ...) | `lv5150.ModelError` |
//! | `PlanError` | `lv5150.PlanError` |
//!
//! `UnreachableError`, `JointLimitError` and `CollisionError` subclass `IkError`, which
//! subclasses `ValueError`, as do `ModelError` and `PlanError`. Messages are the core's, with its figures.

use lv5150_kin::{IkError as CoreIkError, ModelError as CoreModelError};
use pyo3::PyErr;
use pyo3::exceptions::{PyTypeError, PyValueError};

pyo3::create_exception!(
    lv5150,
    IkError,
    PyValueError,
    "No configuration reaches the target pose; the message says why, with figures."
);
pyo3::create_exception!(
    lv5150,
    UnreachableError,
    IkError,
    "The position is out of reach, or the orientation is one a 5-DOF arm cannot take."
);
pyo3::create_exception!(
    lv5150,
    JointLimitError,
    IkError,
    "Exact solutions exist, but each has a joint outside its limits."
);
pyo3::create_exception!(
    lv5150,
    CollisionError,
    IkError,
    "Every exact solution within the limits is blocked by a collision."
);
pyo3::create_exception!(
    lv5150,
    PlanError,
    PyValueError,
    "A motion could not be planned; the message says where (sample, time, position) and why."
);
pyo3::create_exception!(
    lv5150,
    ModelError,
    PyValueError,
    "An arm description (DH lengths, joints, limits, a URDF file) was refused."
);

pyo3::create_exception!(
    lv5150,
    InertiaWarning,
    pyo3::exceptions::PyUserWarning,
    "The dynamics rest on a link whose <inertial> is not a rigid body's, used as the file gives it (see Arm.warnings)."
);

/// A core IK error as the Python exception a caller catches.
pub(crate) fn ik_error(err: &CoreIkError) -> PyErr {
    let message = err.to_string();
    match err {
        CoreIkError::InvalidPose { .. } | CoreIkError::InvalidCurrent { .. } => {
            PyValueError::new_err(message)
        }
        CoreIkError::OutOfReach { .. } | CoreIkError::OrientationUnreachable { .. } => {
            UnreachableError::new_err(message)
        }
        CoreIkError::OutsideLimits { .. } => JointLimitError::new_err(message),
        CoreIkError::Collision { .. } => CollisionError::new_err(message),
        _ => IkError::new_err(message),
    }
}

/// A core planning error as `lv5150.PlanError`.
pub(crate) fn plan_error(err: &lv5150_kin::PlanError) -> PyErr {
    PlanError::new_err(err.to_string())
}

/// A core model error as `lv5150.ModelError` (`MemoryError` for a result too large to
/// allocate).
pub(crate) fn model_error(err: &CoreModelError) -> PyErr {
    match err {
        CoreModelError::OutOfMemory { .. } => {
            pyo3::exceptions::PyMemoryError::new_err(err.to_string())
        }
        _ => ModelError::new_err(err.to_string()),
    }
}

/// An argument that has the wrong shape or a value outside its domain.
pub(crate) fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// An argument of the wrong type.
pub(crate) fn type_error(message: impl Into<String>) -> PyErr {
    PyTypeError::new_err(message.into())
}

/// A pickled state that does not describe an arm.
pub(crate) fn state_error(err: &serde_json::Error) -> PyErr {
    PyValueError::new_err(format!("not a pickled lv5150.Arm: {err}"))
}
