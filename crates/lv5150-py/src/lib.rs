//! Python bindings of [`lv5150_kin`]: the compiled module `lv5150._lv5150`.
//!
//! A thin layer: it converts numpy arrays to the core's nalgebra types and back, maps the
//! core's errors to Python exceptions (all in `error.rs`), and runs batches without the GIL.
//! Every kinematic computation is the core's.

mod arm;
mod batch;
mod candidate;
mod convert;
mod effort;
mod error;
mod interrupt;
mod parallel;
mod reach;
mod tracker;
mod urdf;

use pyo3::prelude::*;

/// Exact closed-form kinematics of the Lab-Volt 5150 family (compiled core of `lv5150`).
#[pymodule]
#[pyo3(name = "_lv5150")]
fn lv5150_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<arm::PyArm>()?;
    m.add_class::<candidate::PyCandidate>()?;
    tracker::register(m)?;
    m.add("IkError", py.get_type::<error::IkError>())?;
    m.add("UnreachableError", py.get_type::<error::UnreachableError>())?;
    m.add("JointLimitError", py.get_type::<error::JointLimitError>())?;
    m.add("CollisionError", py.get_type::<error::CollisionError>())?;
    m.add("ModelError", py.get_type::<error::ModelError>())?;
    m.add("PlanError", py.get_type::<error::PlanError>())?;
    m.add("InertiaWarning", py.get_type::<error::InertiaWarning>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
