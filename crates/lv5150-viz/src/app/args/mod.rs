//! The arguments a person types, parsed and checked once for the command line, the window
//! and the page: comma-separated numbers, image sizes, views, gripper openings; and
//! ([`robot`], native) the arm a command works on.

use lv5150_kin::format::Sig;

use super::AppError;

#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod robot;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub use robot::RobotArgs;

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
            value: Sig(value).to_string(),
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
            value: Sig(value).to_string(),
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
