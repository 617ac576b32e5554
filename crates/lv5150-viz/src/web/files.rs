//! Robots from files for [`WebViewer`]: a URDF text, a set of files (a folder, or a robot
//! file and what the page fetched for it, [`super::robot_fetch`]), a zip; the robot file of
//! a set a URDF, a xacro or a MuJoCo model. The arm stays when a robot cannot be opened;
//! the status line and the JS `Error` say why.

use wasm_bindgen::prelude::*;

use super::entry::WebViewer;
use super::js::js_error;
use super::robot_files::{RobotFiles, load_robot_files};
use crate::app::mesh_source::NoMeshes;
use crate::app::open::load_urdf_text;

#[wasm_bindgen]
impl WebViewer {
    /// Replaces the arm by the one a URDF text describes (`name`: the file's name). Returns
    /// a summary.
    ///
    /// # Errors
    /// The loader's reason (malformed, not an arm of the family, meshes); the arm stays.
    pub fn load_urdf(&mut self, name: &str, text: &str) -> Result<String, JsValue> {
        match load_urdf_text(&mut self.state, name, text, &mut NoMeshes) {
            Ok(summary) => {
                self.state.status = format!("opened {name}: {summary}");
                Ok(summary.to_string())
            }
            Err(e) => {
                self.state.post_load_error(&e.to_string());
                Err(js_error(e.to_string()))
            }
        }
    }

    /// Starts a new set of robot files (a folder, or a URDF and the meshes fetched next to
    /// it), dropping any set begun before.
    pub fn begin_files(&mut self) {
        self.pending_files = Some(RobotFiles::new());
    }

    /// Adds a file (`path` relative to the folder's root) to the set begun.
    ///
    /// # Errors
    /// No set begun, or a bound of the set broken (too large, too many files).
    pub fn add_file(&mut self, path: &str, bytes: Vec<u8>) -> Result<(), JsValue> {
        let files = self
            .pending_files
            .as_mut()
            .ok_or_else(|| js_error("add_file: call begin_files first"))?;
        files.add(path, bytes).map_err(js_error)
    }

    /// Names the robot file of the set begun (a robot fetched by URL), instead of the one
    /// nearest the root.
    ///
    /// # Errors
    /// No set begun.
    pub fn set_files_entry(&mut self, path: &str) -> Result<(), JsValue> {
        let files = self
            .pending_files
            .as_mut()
            .ok_or_else(|| js_error("set_files_entry: call begin_files first"))?;
        files.entry = super::robot_files::normalise(path);
        Ok(())
    }

    /// What the robot of the set begun still needs from the page's site, as a JSON array of
    /// arrays of site paths (each the alternatives for one file, the first found wins): an
    /// include a xacro or MJCF file lacks, else the meshes and textures not in the set.
    /// `[]` when nothing more is wanted.
    #[must_use]
    pub fn wanted_files(&self) -> String {
        let wanted = self
            .pending_files
            .as_ref()
            .map(super::robot_fetch::wanted)
            .unwrap_or_default();
        serde_json::to_string(&wanted).unwrap_or_else(|_| "[]".into())
    }

    /// Replaces the arm by the robot of the set begun (its robot file and meshes). Returns a
    /// summary: what was drawn, what could not be resolved.
    ///
    /// # Errors
    /// No set begun, no URDF in it, or the loader's reason; the arm stays.
    pub fn finish_files(&mut self) -> Result<String, JsValue> {
        let files = self
            .pending_files
            .take()
            .ok_or_else(|| js_error("finish_files: call begin_files first"))?;
        self.open_files(&files)
    }

    /// Replaces the arm by the robot a `.zip` holds (its `.urdf` and meshes).
    ///
    /// # Errors
    /// Not a readable zip, a bound broken, no URDF, or the loader's reason; the arm stays.
    pub fn load_zip(&mut self, name: &str, bytes: &[u8]) -> Result<String, JsValue> {
        match RobotFiles::from_zip(bytes) {
            Ok(files) => self.open_files(&files),
            Err(why) => {
                self.state
                    .post_load_error(&format!("cannot open {name}: {why}"));
                Err(js_error(format!("{name}: {why}")))
            }
        }
    }
}

impl WebViewer {
    fn open_files(&mut self, files: &RobotFiles) -> Result<String, JsValue> {
        match load_robot_files(&mut self.state, files) {
            Ok(summary) => {
                self.state.status = format!("opened {summary}");
                Ok(summary.to_string())
            }
            Err(e) => {
                self.state.post_load_error(&e.to_string());
                Err(js_error(e.to_string()))
            }
        }
    }
}
