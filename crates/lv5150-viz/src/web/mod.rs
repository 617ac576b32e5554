//! The viewer in a browser (`wasm32-unknown-unknown`, see `WEB.md`): the desktop app's state,
//! scene and egui panels on a canvas, drawn by WebGPU or, where that is missing, WebGL2.
//!
//! - [`config`]: the configuration a link carries (`?joints_deg=…`, `?target=…`,
//!   `?backend=webgl`), parsed without panicking on any input.
//! - [`urdf_visuals`]: another arm and its visuals from a URDF text (a file picked or dropped
//!   on the page, never a path).
//! - On wasm32 only: the wasm-bindgen entry point (`WebViewer`, used by `web/main.js`) and
//!   the translation of DOM input into egui's.
//!
//! The two modules above are target-independent, so the native tests cover them.

pub mod config;
pub mod robot_files;
pub mod urdf_visuals;

#[cfg(target_arch = "wasm32")]
mod entry;
#[cfg(target_arch = "wasm32")]
mod input;
