//! The lv5150 viewer and command line (feature `app`; the window and CLI need `native`).
//!
//! - [`arm_scene`]: the arm's scene from its state, for any target (window, image, canvas).
//! - [`mesh_source`]: where mesh files come from (files, nothing, the page's files).
//! - [`urdf_visuals`]: a URDF model's visuals and collision geometry as the arm's scene parts.
//! - [`state`]: the viewer's state and logic (FK/IK modes, candidates, moves), GUI-free.
//! - [`open`]: another robot from a URDF file or text, into the state.
//! - [`ui`]: the egui panels over that state; [`torque_view`]: its torque bars and plot;
//!   [`layout`]: where the panel goes; [`fonts`]: the UI font.
//! - [`wording`]: numbers and messages as a person reads them (joints `q1`…`q5`).
//! - [`reach_overlay`]: the reachability map overlay's state ([`reach_compute`]: computed
//!   block by block; [`reach_slice`]: its slice, colours and picking; [`reach_npz`]: `.npz`
//!   files; [`reach_view`]: its panel section and the value under the cursor).
//! - [`gamepad`]: a gamepad's reading as the Teleop jog (the window's gamepads: feature
//!   `gamepad`).
//! - [`frame`]: one frame (UI, 3D view, egui, present), shared by the window and the page.
//! - [`report`]: the FK/IK reports printed by the CLI and shown in the viewer.
//! - `batch`, `cli`, `window` (native only): CSV batches, the `lv5150` commands, the window.
//!
//! The layers, lowest first: `error`, `wording`, `arm_scene`, `mesh_source`, `urdf_visuals`,
//! `torques`, `reach_slice`, `reach_compute`, `reach_npz`, `reach_overlay`, `state`, `gamepad`, `report`,
//! `open`, `layout`, `torque_view`, `reach_view`, `ui`, `fonts`, `frame`, then the front ends
//! (`window`, `cli`; the page in `crate::web`). A module imports only from the ones below it
//! (and a module's parts, in the folder of its name, from their parent).

pub mod arm_scene;
mod error;
pub mod fonts;
pub mod frame;
pub mod gamepad;
pub mod layout;
pub mod mesh_source;
pub mod open;
pub mod reach_compute;
pub mod reach_npz;
pub mod reach_overlay;
pub mod reach_slice;
pub mod reach_view;
pub mod report;
pub mod state;
pub mod torque_view;
pub mod torques;
pub mod ui;
pub mod urdf_visuals;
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
pub mod reach_write;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod robot_args;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod torque;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod track;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod window;

pub use error::AppError;
pub use open::{UrdfRequest, load_urdf, load_urdf_model, load_urdf_request, load_urdf_text};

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
pub fn parse_view(text: &str) -> Result<crate::camera::ViewPreset, AppError> {
    match text.to_ascii_lowercase().as_str() {
        "front" => Ok(crate::camera::ViewPreset::Front),
        "side" => Ok(crate::camera::ViewPreset::Side),
        "top" => Ok(crate::camera::ViewPreset::Top),
        "iso" => Ok(crate::camera::ViewPreset::Iso),
        _ => Err(AppError::InvalidArgument {
            what: "--view",
            value: text.to_string(),
            reason: "expected front, side, top or iso".into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
