//! Opening another robot: a URDF file (the desktop and the command line) or a URDF text (the
//! page), its kinematics from the core's loader, its visuals from [`super::urdf_visuals`], put
//! into the viewer's [`AppState`].

use lv5150_kin::urdf::{UrdfOptions, load_urdf_str};

use super::error::AppError;
use super::mesh_source::{FileMeshes, MeshSource};
use super::state::AppState;
use super::urdf_visuals::LoadSummary;

/// How to read a robot description: the file, and the links of its chain.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct UrdfRequest {
    /// The URDF file.
    pub path: std::path::PathBuf,
    /// The tool link (`None`: the loader's rule).
    pub tool_link: Option<String>,
    /// The base link (`None`: the root link).
    pub base_link: Option<String>,
}

/// Loads a URDF file with the core's loader.
///
/// # Errors
/// [`AppError::Urdf`] with the loader's reason.
pub fn load_urdf_model(request: &UrdfRequest) -> Result<lv5150_kin::urdf::UrdfModel, AppError> {
    let mut options = UrdfOptions::default();
    options.tool_link.clone_from(&request.tool_link);
    options.base_link.clone_from(&request.base_link);
    // The loader bounds the file (size, depth, no entities) before parsing and resolves
    // meshes next to the file only.
    let model =
        lv5150_kin::urdf::load_urdf(&request.path, &options).map_err(|e| AppError::Urdf {
            path: request.path.clone(),
            reason: e.to_string(),
        })?;
    // What loads but is doubtful goes to stderr (the command line, the window's terminal);
    // the viewer shows it too (`AppState::model_warnings`).
    #[cfg(not(target_arch = "wasm32"))]
    for w in &model.warnings {
        eprintln!("lv5150: warning: {}: {w}", request.path.display());
    }
    Ok(model)
}

/// Replaces the viewer's arm by the one a URDF file describes: its kinematics from the core's
/// loader, its visuals (primitives and mesh files) on their DH frames, the camera fitted to
/// it. The view options and the camera's direction stay.
///
/// # Errors
/// [`AppError::Urdf`] with the loader's reason (not XML, not an arm of the family, a mesh
/// outside the allowed folders, too large); the previous arm stays.
pub fn load_urdf(state: &mut AppState, path: &std::path::Path) -> Result<(), AppError> {
    load_urdf_request(
        state,
        &UrdfRequest {
            path: path.to_path_buf(),
            ..UrdfRequest::default()
        },
    )
}

/// As [`load_urdf`], with the chain's links named.
///
/// # Errors
/// As [`load_urdf`].
pub fn load_urdf_request(state: &mut AppState, request: &UrdfRequest) -> Result<(), AppError> {
    let model = load_urdf_model(request)?;
    let path = &request.path;
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    state.replace_with_model(&model, &name, &mut FileMeshes)?;
    Ok(())
}

/// Replaces the viewer's arm by the one `xml` describes (`name` is the file's name, for
/// messages), with meshes from `source`, keeping the view options and the camera's
/// direction. On error the state is unchanged.
///
/// # Errors
/// [`AppError::Urdf`] with the loader's reason: malformed XML, not an arm of the family,
/// too large.
pub fn load_urdf_text(
    state: &mut AppState,
    name: &str,
    xml: &str,
    source: &mut dyn MeshSource,
) -> Result<LoadSummary, AppError> {
    let urdf_error = |reason: String| AppError::Urdf {
        path: name.into(),
        reason,
    };
    let options = UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    };
    let model = load_urdf_str(xml, &options).map_err(|e| urdf_error(e.to_string()))?;
    let summary = state.replace_with_model(&model, name, source)?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::mesh_source::NoMeshes;
    use lv5150_kin::Arm;

    const LV5150: &str = include_str!("../../../../assets/lv5150/lv5150.urdf");

    #[test]
    fn a_urdf_file_replaces_the_arm_and_a_bad_one_keeps_it() {
        let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
        let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
        load_urdf(&mut state, &assets.join("youbot/youbot_arm.urdf")).unwrap();
        assert!(
            (state.arm.dh().a3 - 0.135).abs() < 1e-12,
            "{:?}",
            state.arm.dh()
        );
        assert!(!state.visuals.parts.is_empty());
        assert!(state.model_source.contains("youbot_arm.urdf"));
        let dir = std::env::temp_dir().join(format!("lv5150-app-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.urdf");
        std::fs::write(&bad, "<robot name='x'><link name='a'/>").unwrap();
        let err = load_urdf(&mut state, &bad).unwrap_err();
        assert!(err.to_string().contains("bad.urdf"), "{err}");
        assert!(
            (state.arm.dh().a3 - 0.135).abs() < 1e-12,
            "the previous arm stays"
        );
        assert!(load_urdf(&mut state, &dir.join("missing.urdf")).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_shipped_urdf_loads_with_its_primitives() {
        let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
        let summary = load_urdf_text(&mut state, "lv5150.urdf", LV5150, &mut NoMeshes).unwrap();
        assert!(summary.visuals.primitives > 5, "{summary}");
        assert!(state.model_source.contains("lv5150.urdf"));
        let q = state.q();
        let preset = Arm::lab_volt_5150();
        let d = state.arm.fk(&q).translation.vector - preset.fk(&q).translation.vector;
        assert!(d.norm() < 1e-9);
        assert!(!state.scene().instances.is_empty());
    }

    #[test]
    fn a_bad_urdf_is_an_error_and_leaves_the_state() {
        let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
        let before = state.model_source.clone();
        for text in ["", "<robot", "<robot name='x'/>", "\u{0}\u{ffff}"] {
            assert!(load_urdf_text(&mut state, "bad.urdf", text, &mut NoMeshes).is_err());
        }
        assert_eq!(state.model_source, before);
    }
}
