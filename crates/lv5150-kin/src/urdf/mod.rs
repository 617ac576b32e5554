//! Loading an arm of the family from URDF (with urdf-rs), and the links' geometry for the
//! viewer and the collision checks.
//!
//! [`Arm::from_urdf_file`] and [`Arm::from_urdf_str`] give the [`Arm`];
//! [`load_urdf`] and [`load_urdf_str`] give a [`UrdfModel`]: the arm, and for every URDF link
//! its visual and collision geometry, its materials, and the DH frame it rides on.
//!
//! The text is checked before urdf-rs parses it (size, nesting, no DTD, so no entity
//! expansion), and the parsed robot is validated for everything urdf-rs accepts silently:
//! joints naming missing links, cycles, links with two parents, revolute joints without
//! limits, NaN or huge numbers, zero axes, non-positive sizes, mesh paths leaving their roots.
//! The arm's chain (root to tool link) must have five revolute joints: a yaw axis, three
//! parallel pitch axes perpendicular to it, and a roll axis in the arm's plane perpendicular
//! to them; the family's DH parameters, joint offsets and directions, the mount and the tool
//! transform are derived from the joint origins and axes. A model that is not of the family
//! gets a [`ModelError`] naming the joint and the condition, never an approximation.

mod dh_fit;
mod dynamics;
mod family;
mod inertial;
mod joints;
pub(crate) mod memory;
mod mesh;
mod model;
mod quiet;
mod scan;
mod select;
mod tree;
mod values;
mod warning;
mod xacro;

use std::path::{Path, PathBuf};

use crate::arm::Arm;
use crate::error::ModelError;
use crate::error::UrdfError;

pub use memory::MemoryFiles;
pub use model::{
    Collision, Geometry, JointKind, Material, Mimic, MissingMesh, UrdfJoint, UrdfLink, UrdfModel,
    UrdfOptions, Visual, dh_frame,
};
pub use scan::{MAX_BYTES, MAX_DEPTH, MAX_ELEMENTS};
pub(crate) use tree::Tree;
pub(crate) use values::pose;
pub use warning::UrdfWarning;
pub use xacro::{
    MAX_INCLUDE_DEPTH, MAX_MACRO_DEPTH, MAX_STEPS, expand_xacro, expand_xacro_in, expand_xacro_str,
    is_xacro_path,
};
/// Loads a URDF file: the arm and every link's geometry. A xacro file (a name ending in
/// `.xacro`) is expanded first ([`expand_xacro`], with [`UrdfOptions::xacro_args`]).
///
/// # Errors
/// [`ModelError`]: the file cannot be read, is too large or malformed, is not a valid URDF,
/// is not an arm of the family, or names meshes that are missing or outside their roots.
pub fn load_urdf(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    let path = path.as_ref();
    read_and_load(path, options).map_err(|e| e.in_file(&path.display().to_string()))
}

/// [`load_urdf`], with URDF errors not yet naming the file.
fn read_and_load(path: &Path, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    let text = if is_xacro_path(path) {
        expand_xacro(path, options)?
    } else {
        read_text(path)?
    };
    let base_dir = options
        .base_dir
        .clone()
        .or_else(|| path.parent().map(Path::to_path_buf));
    let mut model = load(&text, base_dir, options)?;
    model.source = Some(path.to_path_buf());
    Ok(model)
}

/// The text of a regular file of at most [`MAX_BYTES`], in UTF-8.
pub(crate) fn read_text(path: &Path) -> Result<String, ModelError> {
    use std::io::Read;
    let io = |e: std::io::Error| {
        ModelError::from(UrdfError::Io {
            reason: e.to_string(),
        })
    };
    let too_large = |size: u64| {
        ModelError::from(UrdfError::TooLarge {
            what: "bytes",
            size,
            max: MAX_BYTES,
        })
    };
    // Regular files only: opening a FIFO blocks until a writer comes, a device never ends.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ModelError::from(UrdfError::Io {
            reason: "not a regular file".into(),
        }));
    }
    let f = std::fs::File::open(path).map_err(io)?;
    let meta = f.metadata().map_err(io)?;
    if meta.len() > MAX_BYTES {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::new();
    f.take(MAX_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        ModelError::from(UrdfError::Syntax {
            reason: format!("not UTF-8: {e}"),
        })
    })
}

/// Loads a URDF from a string: the arm and every link's geometry. Relative mesh paths
/// resolve against [`UrdfOptions::base_dir`].
///
/// # Errors
/// As [`load_urdf`].
pub fn load_urdf_str(xml: &str, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    load(xml, options.base_dir.clone(), options).map_err(|e| e.in_file(UrdfError::TEXT))
}

impl Arm {
    /// The arm described by a URDF file (see the [`urdf`](crate::urdf) module).
    ///
    /// ```
    /// use lv5150_kin::Arm;
    /// use lv5150_kin::urdf::UrdfOptions;
    ///
    /// # let dir = std::env::temp_dir().join(format!("lv5150-doc-{}", std::process::id()));
    /// # std::fs::create_dir_all(&dir).unwrap();
    /// # let path = dir.join("lv5150.urdf");
    /// # std::fs::write(&path, include_str!("../../data/lv5150.urdf")).unwrap();
    /// // `path`: the Lab-Volt's URDF file (a copy ships in the crate's `data/`).
    /// let arm = Arm::from_urdf_file(&path, &UrdfOptions::default())?;
    /// let preset = Arm::lab_volt_5150();
    /// let q = lv5150_kin::joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
    /// let d = arm.fk(&q).translation.vector - preset.fk(&q).translation.vector;
    /// assert!(d.norm() < 1e-12);
    /// # std::fs::remove_dir_all(&dir).unwrap();
    /// # Ok::<(), lv5150_kin::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// As [`load_urdf`].
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &UrdfOptions,
    ) -> Result<Arm, ModelError> {
        load_urdf(path, options).map(|m| m.arm)
    }

    /// The arm described by a URDF string.
    ///
    /// # Errors
    /// As [`load_urdf`].
    pub fn from_urdf_str(xml: &str, options: &UrdfOptions) -> Result<Arm, ModelError> {
        load_urdf_str(xml, options).map(|m| m.arm)
    }
}

fn load(
    text: &str,
    base_dir: Option<PathBuf>,
    options: &UrdfOptions,
) -> Result<UrdfModel, ModelError> {
    scan::prescan(text)?;
    // urdf-rs is a third-party parser of untrusted text: contain a panic of it as an error,
    // without the panic's message and backtrace on stderr.
    let parsed = quiet::catch_unwind(|| urdf_rs::read_from_string(text));
    let robot = match parsed {
        Ok(Ok(robot)) => robot,
        Ok(Err(e)) => {
            return Err(ModelError::from(UrdfError::Syntax {
                reason: bounded(&e.to_string(), 300),
            }));
        }
        Err(_) => {
            return Err(ModelError::from(UrdfError::Syntax {
                reason: "the URDF parser failed on this input".into(),
            }));
        }
    };
    let search = xacro::search_paths(options);
    let roots = mesh::MeshRoots { base_dir, search };
    let tree = Tree::build(&robot, &roots)?;
    let mut model = family::derive(tree, &robot.name, options)?;
    model.warnings = warning::inertia_warnings(&model.links);
    if options.strict_inertia
        && let Some(UrdfWarning::Inertia {
            link,
            inertia,
            condition,
            ..
        }) = model.warnings.first()
    {
        return Err(ModelError::from(UrdfError::BadInertia {
            link: link.clone(),
            inertia: *inertia,
            condition: condition.clone(),
        }));
    }
    model.arm = model
        .arm
        .with_dynamics(crate::dynamics::Dynamics::from_model(&model, &[]));
    Ok(model)
}

/// `text` cut to at most `max` characters (the parser echoes the offending input, which
/// can be megabytes), with the length said when cut.
fn bounded(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((end, _)) => format!(
            "{}… ({} characters in all)",
            &text[..end],
            text.chars().count()
        ),
        None => text.to_owned(),
    }
}
