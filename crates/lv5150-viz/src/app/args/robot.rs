//! The arm a command works on: the built-in Lab-Volt, or one from a URDF (or xacro, or
//! MuJoCo model) with its links.

use std::path::{Path, PathBuf};

use clap::Args;
use lv5150_kin::Arm;

use crate::app::AppError;
use crate::app::state::AppState;

/// The arm to use: the built-in Lab-Volt, or one from a URDF file.
#[derive(Debug, Default, Clone, Args)]
#[command(group = clap::ArgGroup::new("model").args(["urdf", "mjcf"]))]
pub struct RobotArgs {
    /// A robot description (URDF, or xacro: `.urdf.xacro`, `.xacro`) to use instead of the
    /// built-in Lab-Volt 5150.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// A MuJoCo model (MJCF, `.xml`) to use instead of the built-in Lab-Volt 5150; name its
    /// tool site with --tool-link.
    #[arg(long, value_name = "FILE", conflicts_with = "urdf")]
    pub mjcf: Option<PathBuf>,
    /// With a xacro --urdf: an argument of the file, `NAME:=VALUE` (repeat for more); the
    /// others take their `<xacro:arg>` defaults.
    #[arg(long = "xacro-arg", value_name = "NAME:=VALUE", requires = "urdf", value_parser = xacro_arg)]
    pub xacro_args: Vec<(String, String)>,
    /// With --urdf or --mjcf: the link whose frame is the base frame (default: the root
    /// link; `world` for MJCF).
    #[arg(long, value_name = "LINK", requires = "model")]
    pub base_link: Option<String>,
    /// With --urdf or --mjcf: the link (or MJCF site) whose frame is the tool frame
    /// (default: the loader's rule).
    #[arg(long, value_name = "LINK", requires = "model")]
    pub tool_link: Option<String>,
    /// With --urdf or --mjcf, in `render` and `view`: draw the collision geometry instead of
    /// the visuals (the commands that draw nothing warn and ignore it).
    #[arg(long, requires = "model")]
    pub collision: bool,
}

/// The robot files of a folder given where a file was expected: the `.urdf`, `.xacro` and
/// `.xml` files in it, by name (the first 20).
fn robot_files_in(folder: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(folder)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file() || t.is_symlink()))
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|name| {
            let lower = name.to_ascii_lowercase();
            [".urdf", ".xacro", ".xml"]
                .iter()
                .any(|ext| lower.ends_with(ext))
        })
        .collect();
    names.sort();
    names.truncate(20);
    names
}

/// [`AppError::InvalidArgument`] naming `what` when `path` is a folder: the robot files in it
/// (or that it has none), so that the user picks one.
///
/// # Errors
/// When `path` is a folder.
pub fn not_a_folder(what: &'static str, path: &Path) -> Result<(), AppError> {
    if !path.is_dir() {
        return Ok(());
    }
    let files = robot_files_in(path);
    let reason = if files.is_empty() {
        "this is a folder with no .urdf, .xacro or .xml file in it; give the robot's file".into()
    } else {
        format!(
            "this is a folder; give one of its robot files: {}",
            files
                .iter()
                .map(|f| path.join(f).display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    Err(AppError::InvalidArgument {
        what,
        value: path.display().to_string(),
        reason,
    })
}

/// `NAME:=VALUE` (as ROS's xacro takes its arguments) as a pair.
fn xacro_arg(text: &str) -> Result<(String, String), String> {
    match text.split_once(":=") {
        Some((name, value)) if !name.trim().is_empty() => {
            Ok((name.trim().to_owned(), value.to_owned()))
        }
        _ => Err(format!("{text:?}: give a xacro argument as NAME:=VALUE")),
    }
}

impl RobotArgs {
    /// Refuses a folder given as `--urdf` or `--mjcf`, naming the robot files in it.
    fn check_not_a_folder(&self) -> Result<(), AppError> {
        if let Some(path) = &self.urdf {
            not_a_folder("--urdf", path)?;
        }
        if let Some(path) = &self.mjcf {
            not_a_folder("--mjcf", path)?;
        }
        Ok(())
    }

    /// Warns on stderr that `--collision` does nothing for `command`, which draws nothing.
    pub fn warn_unused_collision(&self, command: &str) {
        if let Some(warning) = self.unused_collision(command) {
            eprintln!("warning: {warning}");
        }
    }

    /// The warning of [`RobotArgs::warn_unused_collision`], if `--collision` was given.
    #[must_use]
    pub fn unused_collision(&self, command: &str) -> Option<String> {
        self.collision.then(|| {
            format!(
                "--collision draws the collision geometry in `render` and `view`; `{command}` \
                 draws nothing, so it is ignored"
            )
        })
    }

    /// The URDF to load, if any.
    #[must_use]
    pub fn request(&self) -> Option<crate::app::UrdfRequest> {
        self.urdf
            .as_ref()
            .or(self.mjcf.as_ref())
            .map(|path| crate::app::UrdfRequest {
                path: path.clone(),
                tool_link: self.tool_link.clone(),
                base_link: self.base_link.clone(),
                xacro_args: self.xacro_args.iter().cloned().collect(),
            })
    }

    /// The arm alone (kinematics, no visuals).
    ///
    /// # Errors
    /// [`AppError::Urdf`] when the file cannot be used.
    pub fn arm(&self) -> Result<Arm, AppError> {
        self.check_not_a_folder()?;
        match self.request() {
            Some(request) => Ok(crate::app::load_urdf_model(&request)?.arm),
            None => Ok(Arm::lab_volt_5150()),
        }
    }

    /// The viewer's state for this arm, with its visuals (mesh files read) and the camera
    /// fitted to it.
    ///
    /// # Errors
    /// [`AppError::Urdf`] when the file cannot be used.
    pub fn state(&self) -> Result<AppState, AppError> {
        self.check_not_a_folder()?;
        let mut state = AppState::new(Arm::lab_volt_5150())?;
        if let Some(request) = self.request() {
            crate::app::load_urdf_request(&mut state, &request)?;
            state.show_collision = self.collision;
        }
        Ok(state)
    }
}

#[cfg(test)]
mod tests {
    use super::xacro_arg;

    #[test]
    fn xacro_arguments_read_as_ros_writes_them() {
        assert_eq!(
            xacro_arg("prefix:=a/b").unwrap(),
            ("prefix".to_owned(), "a/b".to_owned())
        );
        assert_eq!(xacro_arg("x:=").unwrap(), ("x".to_owned(), String::new()));
        assert!(xacro_arg("x=1").is_err());
        assert!(xacro_arg(":=1").is_err());
    }
}
