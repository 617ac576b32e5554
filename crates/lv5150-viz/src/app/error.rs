//! The one error type of the app side (viewer, command line, batch files).

use std::path::PathBuf;

use crate::error::VizError;

/// Everything that can go wrong in the viewer and the command line.
///
/// ```
/// use lv5150_viz::app::{AppError, args::parse_list};
///
/// let err = parse_list::<5>("--joints-deg", "1,2,x,4,5").unwrap_err();
/// assert!(matches!(err, AppError::InvalidArgument { .. }));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AppError {
    /// A command-line value could not be understood.
    #[error("invalid {what} `{value}`: {reason}")]
    InvalidArgument {
        /// Which argument.
        what: &'static str,
        /// What was given.
        value: String,
        /// What is wrong with it.
        reason: String,
    },

    /// The renderer failed (no adapter, bad size, GPU error).
    #[error(transparent)]
    Viz(#[from] VizError),

    /// The kinematics refused the input (a value that is not finite, an absurd size).
    #[error("kinematics: {0}")]
    Kinematics(#[from] lv5150_kin::IkError),

    /// Reading or writing a file failed.
    #[error("cannot {action} `{}`: {source}", path.display())]
    Io {
        /// `read`, `write`, `create`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },

    /// Writing a PNG failed.
    #[error("cannot write the image `{}`: {source}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// What the encoder said.
        #[source]
        source: image::ImageError,
    },

    /// A CSV file is malformed beyond single rows (no header, missing columns).
    #[error("{}: {reason}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// JSON output failed.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),

    /// There is no display to open a window on.
    #[error(
        "cannot open the viewer: {reason}.\n\
         Without a display, render an image instead, e.g.\n  \
         lv5150 render --joints-deg 45,24,-128,104,0 --out arm.png"
    )]
    NoDisplay {
        /// Why (no `DISPLAY`/`WAYLAND_DISPLAY`, the event loop failed, no surface).
        reason: String,
    },

    /// The window system or the surface failed while running.
    #[error("the viewer window failed: {reason}")]
    Window {
        /// What failed.
        reason: String,
    },

    /// A robot description could not be used.
    #[error("cannot use the robot description `{}`: {}", path.display(), without_path(path, reason))]
    Urdf {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// A reachability map file (`.npz`) could not be read.
    #[error("cannot read the reachability map `{}`: {reason}", path.display())]
    ReachMap {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// `reason` without a leading `path: `, which the core's messages start with (the path is
/// said once, by the variant).
fn without_path<'r>(path: &std::path::Path, reason: &'r str) -> &'r str {
    let shown = path.display().to_string();
    reason
        .strip_prefix(shown.as_str())
        .and_then(|rest| rest.strip_prefix(": "))
        .unwrap_or(reason)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_description_error_says_its_path_once() {
        let error = AppError::Urdf {
            path: PathBuf::from("arm.urdf"),
            reason: "arm.urdf: not a well-formed URDF: eof".into(),
        };
        assert_eq!(
            error.to_string(),
            "cannot use the robot description `arm.urdf`: not a well-formed URDF: eof"
        );
    }
}
