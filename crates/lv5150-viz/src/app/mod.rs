//! The lv5150 viewer and command line (feature `app`; the window and CLI need `native`).
//!
//! - [`arm_scene`]: the arm's scene from its state, for any target (window, image, canvas).
//! - [`state`]: the viewer's state and logic (FK/IK modes, candidates, moves), GUI-free.
//! - [`ui`]: the egui panels over that state; [`torque_view`]: its torque bars and plot.
//! - [`wording`]: numbers and messages as a person reads them (joints `q1`…`q5`).
//! - [`report`]: the FK/IK reports printed by the CLI and shown in the viewer.
//! - `batch`, `cli`, `window` (native only): CSV batches, the `lv5150` commands, the window.

pub mod arm_scene;
mod error;
pub mod fonts;
pub mod report;
pub mod state;
pub mod torque_view;
pub mod ui;
pub mod wording;

#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod batch;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod cli;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod output;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod reach;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod robot_args;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod torque;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod window;

pub use error::AppError;

/// Parses `N` comma-separated numbers, e.g. `45,24,-128,104,0`.
///
/// # Errors
/// [`AppError::InvalidArgument`] naming `what` when there are not `N` finite numbers.
pub fn parse_list<const N: usize>(what: &'static str, text: &str) -> Result<[f64; N], AppError> {
    let invalid = |reason: String| AppError::InvalidArgument {
        what,
        value: text.to_string(),
        reason,
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(invalid(format!(
            "expected {N} comma-separated numbers, got {}",
            parts.len()
        )));
    }
    let mut out = [0.0; N];
    for (slot, part) in out.iter_mut().zip(&parts) {
        let v: f64 = part
            .parse()
            .map_err(|_| invalid(format!("`{part}` is not a number")))?;
        if !v.is_finite() {
            return Err(invalid(format!("`{part}` is not finite")));
        }
        *slot = v;
    }
    Ok(out)
}

/// The largest image side the command line renders, in pixels: 8192 × 8192 RGBA is the
/// 256 MiB a GPU buffer may hold everywhere (the read-back of a larger image fails on
/// lavapipe even where textures of 16384 are allowed).
pub const MAX_IMAGE_SIDE_PX: u32 = 8192;

const SIZE_RULE: &str = "size must be WIDTHxHEIGHT with whole numbers from 1 to 8192";

/// The largest gripper opening (mm) the command line draws.
pub const MAX_GRIPPER_MM: f64 = 60.0;

/// Checks a gripper opening in mm: finite, from 0 to [`MAX_GRIPPER_MM`].
///
/// # Errors
/// [`AppError::InvalidArgument`] naming `--gripper-mm` and the range otherwise.
pub fn parse_gripper_mm(value: f64) -> Result<f64, AppError> {
    if value.is_finite() && (0.0..=MAX_GRIPPER_MM).contains(&value) {
        Ok(value)
    } else {
        Err(AppError::InvalidArgument {
            what: "--gripper-mm",
            value: value.to_string(),
            reason: format!("the opening must be from 0 to {MAX_GRIPPER_MM} mm"),
        })
    }
}

/// Checks the opening of a URDF arm's gripper joints: finite, from 0 (closed) to 1 (open).
///
/// # Errors
/// [`AppError::InvalidArgument`] naming `--gripper-open` and the range otherwise.
pub fn parse_gripper_open(value: f64) -> Result<f64, AppError> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(AppError::InvalidArgument {
            what: "--gripper-open",
            value: value.to_string(),
            reason: "the opening is a fraction from 0 (closed) to 1 (open)".into(),
        })
    }
}

/// Parses an image size such as `1280x720`.
///
/// # Errors
/// [`AppError::InvalidArgument`] unless it is `WIDTHxHEIGHT` with both from 1 to
/// [`MAX_IMAGE_SIDE_PX`].
pub fn parse_size(text: &str) -> Result<(u32, u32), AppError> {
    let invalid = |reason: &str| AppError::InvalidArgument {
        what: "--size",
        value: text.to_string(),
        reason: reason.to_string(),
    };
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| {
        invalid("expected WIDTHxHEIGHT, e.g. 1280x720 (whole numbers from 1 to 8192)")
    })?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (1..=MAX_IMAGE_SIDE_PX).contains(v))
            .ok_or_else(|| invalid(SIZE_RULE))
    };
    Ok((parse(w)?, parse(h)?))
}

/// Parses a view name: `front`, `side`, `top` or `iso`.
///
/// # Errors
/// [`AppError::InvalidArgument`] for another name.
pub fn parse_view(text: &str) -> Result<crate::ViewPreset, AppError> {
    match text.to_ascii_lowercase().as_str() {
        "front" => Ok(crate::ViewPreset::Front),
        "side" => Ok(crate::ViewPreset::Side),
        "top" => Ok(crate::ViewPreset::Top),
        "iso" => Ok(crate::ViewPreset::Iso),
        _ => Err(AppError::InvalidArgument {
            what: "--view",
            value: text.to_string(),
            reason: "expected front, side, top or iso".into(),
        }),
    }
}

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
    let mut options = lv5150_kin::urdf::UrdfOptions::default();
    options.tool_link.clone_from(&request.tool_link);
    options.base_link.clone_from(&request.base_link);
    // The loader bounds the file (size, depth, no entities) before parsing and resolves
    // meshes next to the file only.
    lv5150_kin::urdf::load_urdf(&request.path, &options).map_err(|e| AppError::Urdf {
        path: request.path.clone(),
        reason: e.to_string(),
    })
}

/// Replaces the viewer's arm by the one a URDF file describes: its kinematics from the core's
/// loader, its visuals (primitives and mesh files) on their DH frames, the camera fitted to
/// it. The view options and the camera's direction stay.
///
/// # Errors
/// [`AppError::Urdf`] with the loader's reason (not XML, not an arm of the family, a mesh
/// outside the allowed folders, too large); the previous arm stays.
pub fn load_urdf(state: &mut state::AppState, path: &std::path::Path) -> Result<(), AppError> {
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
pub fn load_urdf_request(
    state: &mut state::AppState,
    request: &UrdfRequest,
) -> Result<(), AppError> {
    let model = load_urdf_model(request)?;
    let path = &request.path;
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    state.replace_with_model(&model, &name, &mut crate::web::urdf_visuals::FileMeshes)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_urdf_file_replaces_the_arm_and_a_bad_one_keeps_it() {
        let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
        let mut state = state::AppState::new(lv5150_kin::Arm::lab_volt_5150()).unwrap();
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
    fn lists_sizes_and_views_parse_or_explain() {
        assert!(matches!(
            parse_list::<3>("x", "1, -2.5,3e2"),
            Ok([1.0, -2.5, 300.0])
        ));
        assert!(parse_list::<3>("x", "1,2").is_err());
        assert!(parse_list::<2>("x", "1,nan").is_err());
        assert!(matches!(parse_size("1280x720"), Ok((1280, 720))));
        assert!(parse_size("0x720").is_err());
        assert!(parse_size("big").is_err());
        assert!(parse_view("ISO").is_ok());
        assert!(parse_view("back").is_err());
    }
}
