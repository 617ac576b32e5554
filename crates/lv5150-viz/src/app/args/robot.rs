//! The arm a command works on: the built-in Lab-Volt, or one from a URDF (or xacro, or
//! MuJoCo model) with its links.

use std::path::PathBuf;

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
    /// With --urdf or --mjcf: draw the collision geometry instead of the visuals.
    #[arg(long, requires = "model")]
    pub collision: bool,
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
