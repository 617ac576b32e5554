//! The viewer in a browser (`wasm32-unknown-unknown`, see `docs/viewer.md`): the desktop
//! app's state, scene, egui panels and frame on a canvas, drawn by WebGPU or, where that is
//! missing, WebGL2.
//!
//! - [`config`]: the configuration a link carries (`?joints_deg=…`, `?target=…`,
//!   `?backend=webgl`), parsed without panicking on any input.
//! - [`robot_files`]: a robot from a set of files (a folder or a zip picked or dropped on the
//!   page, never a path): its URDF, xacro or MuJoCo model; [`file_meshes`]: its meshes put
//!   back; [`robot_fetch`]: what to fetch for a robot given by URL.
//! - On wasm32 only: the wasm-bindgen entry point (`entry`: `WebViewer`, used by
//!   `web/main.js`, its start-up and frame), its script API (`api`: input, poses, targets,
//!   views; `files`: robots from files; `reach_api`: the reachability map; `teleop_api`: Teleop mode and the gamepad), what a link asks for, applied (`link`), what the
//!   page reads back (`state_json`), the console and JS errors (`js`), and the translation
//!   of DOM input into egui's (`input`).
//!
//! The modules above are target-independent, so the native tests cover them.

pub mod config;
pub mod file_meshes;
pub mod robot_fetch;
pub mod robot_files;

#[cfg(target_arch = "wasm32")]
mod api;
#[cfg(target_arch = "wasm32")]
mod entry;
#[cfg(target_arch = "wasm32")]
mod files;
#[cfg(target_arch = "wasm32")]
mod input;
#[cfg(target_arch = "wasm32")]
mod js;
#[cfg(target_arch = "wasm32")]
mod link;
#[cfg(target_arch = "wasm32")]
mod reach_api;
#[cfg(target_arch = "wasm32")]
mod state_json;
#[cfg(target_arch = "wasm32")]
mod teleop_api;
