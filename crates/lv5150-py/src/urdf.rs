//! `Arm.from_urdf` and `Arm.from_urdf_string`: the loader's options from Python, and what a
//! URDF arm knows beyond the core `Arm` (its base and tool links, the driven joints left out
//! of the chain, the meshes that could not be found, the warnings), kept beside it and
//! pickled with it.

use std::path::PathBuf;

use lv5150_kin::CollisionModel;
use lv5150_kin::urdf::{UrdfModel, UrdfOptions, UrdfWarning};
use pyo3::prelude::*;

use crate::error::{model_error, value_error};
use crate::interrupt::detach_interruptible;

/// A mesh a URDF names that could not be resolved: (link, reference, reason).
pub(crate) type MissingMesh = (String, String, String);

/// Something doubtful the URDF says that loads anyway: (kind, element, sentence), e.g.
/// `("inertia", "link3", "link \"link3\": inertial … is not a rigid body's: …")`.
pub(crate) type Warning = (String, String, String);

/// What a URDF arm knows beyond its kinematics.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct UrdfInfo {
    /// The link the chain starts from (the arm's root frame).
    pub(crate) base_link: String,
    /// The link whose frame is the tool frame.
    pub(crate) tool_link: String,
    /// Driven joints below the arm's fifth joint, left out of the chain (jaw, fingers).
    pub(crate) gripper_joints: Vec<String>,
    /// Other links the default tool-link rule could have picked as well.
    pub(crate) tool_link_alternatives: Vec<String>,
    /// Visual or collision meshes left out because they could not be found.
    pub(crate) missing_meshes: Vec<MissingMesh>,
    /// What the file says that loads but is doubtful (links whose inertias are not rigid
    /// bodies').
    pub(crate) warnings: Vec<Warning>,
}

/// The pickled form of [`UrdfInfo`] but its warnings and tool-link alternatives (pickled
/// apart, so that older pickles, without them, still load).
pub(crate) type UrdfState = (String, String, Vec<String>, Vec<MissingMesh>);

/// A core warning as its tuple.
fn warning(w: &UrdfWarning) -> Warning {
    let (kind, element) = match w {
        UrdfWarning::Inertia { link, .. } => ("inertia", link.clone()),
        _ => ("other", String::new()),
    };
    (kind.to_owned(), element, w.to_string())
}

impl UrdfInfo {
    fn of(model: &UrdfModel) -> Self {
        let link = |i: usize| {
            model
                .links
                .get(i)
                .map(|l| l.name.clone())
                .unwrap_or_default()
        };
        UrdfInfo {
            base_link: link(model.base_link),
            tool_link: link(model.tool_link),
            gripper_joints: model
                .gripper_joints
                .iter()
                .filter_map(|&j| model.joints.get(j).map(|j| j.name.clone()))
                .collect(),
            tool_link_alternatives: model.tool_link_alternatives.clone(),
            missing_meshes: model
                .missing_meshes
                .iter()
                .map(|m| (m.link.clone(), m.reference.clone(), m.reason.clone()))
                .collect(),
            warnings: model.warnings.iter().map(warning).collect(),
        }
    }

    pub(crate) fn state(&self) -> UrdfState {
        (
            self.base_link.clone(),
            self.tool_link.clone(),
            self.gripper_joints.clone(),
            self.missing_meshes.clone(),
        )
    }

    /// From the pickled state and what is pickled apart (absent from older pickles).
    pub(crate) fn from_state(
        state: UrdfState,
        warnings: Vec<Warning>,
        tool_link_alternatives: Vec<String>,
    ) -> Self {
        let (base_link, tool_link, gripper_joints, missing_meshes) = state;
        UrdfInfo {
            base_link,
            tool_link,
            gripper_joints,
            tool_link_alternatives,
            missing_meshes,
            warnings,
        }
    }
}

/// The keyword arguments both loaders share.
pub(crate) struct LoadArgs {
    pub(crate) tool_link: Option<String>,
    pub(crate) base_link: Option<String>,
    pub(crate) collision: bool,
    pub(crate) tolerance: Option<f64>,
    pub(crate) package_paths: Option<Vec<PathBuf>>,
    pub(crate) base_dir: Option<PathBuf>,
    pub(crate) strict_inertia: bool,
    /// The arguments of a xacro file.
    pub(crate) xacro_args: std::collections::BTreeMap<String, String>,
}

impl LoadArgs {
    fn options(&self) -> PyResult<UrdfOptions> {
        let mut options = UrdfOptions {
            tool_link: self.tool_link.clone(),
            base_link: self.base_link.clone(),
            strict_inertia: self.strict_inertia,
            package_paths: self.package_paths.clone().unwrap_or_default(),
            base_dir: self.base_dir.clone(),
            xacro_args: self.xacro_args.clone(),
            ..UrdfOptions::default()
        };
        if let Some(t) = self.tolerance {
            if !(t.is_finite() && t >= 0.0) {
                return Err(value_error(format!(
                    "tolerance must be a finite number >= 0 (rad for axis angles, m for \
                     offsets), got {t}"
                )));
            }
            options = options.with_tolerance(t);
        }
        Ok(options)
    }
}

/// Loads a URDF (a file, or text), attaches its collision model when asked.
pub(crate) fn load(
    py: Python<'_>,
    source: Source,
    args: &LoadArgs,
) -> PyResult<(lv5150_kin::Arm, UrdfInfo)> {
    let options = args.options()?;
    let model = py
        .detach(|| match source {
            Source::File(path) => lv5150_kin::urdf::load_urdf(path, &options),
            Source::Mjcf(path) => lv5150_kin::mjcf::load_mjcf(path, &options),
            Source::Text(xml) => lv5150_kin::urdf::load_urdf_str(&xml, &options),
        })
        .map_err(|e| model_error(&e))?;
    let info = UrdfInfo::of(&model);
    if !args.collision {
        return Ok((model.arm, info));
    }
    let checker =
        detach_interruptible(py, || CollisionModel::from_urdf(&model, true), model_error)?;
    Ok((model.arm.with_collision(checker), info))
}

/// Where a URDF comes from.
pub(crate) enum Source {
    File(PathBuf),
    /// A MuJoCo model (MJCF) file.
    Mjcf(PathBuf),
    Text(String),
}
