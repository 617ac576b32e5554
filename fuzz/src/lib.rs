//! Shared pieces of the fuzz targets: value generators that mix edge cases with raw bit
//! patterns, the arms under test, and the invariant checks (by the reference DH product).

mod arms;
mod checks;
pub mod collada_gen;
mod mesh;
pub mod urdf_gen;
mod values;

pub use arms::{arm, arms};
pub use mesh::check_mesh;
pub use checks::{
    check_candidates, check_solution, exercise_model, residual, rotation_angle, round_trip,
};
pub use values::{Current, JointPick, Num, config_within};
