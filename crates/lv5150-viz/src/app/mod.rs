//! The lv5150 viewer and command line (feature `app`; the window and CLI need `native`).
//!
//! - [`args`]: the arguments a person types, parsed once (the CLI, the window, the page).
//! - [`arm_scene`]: the arm's scene from its state, for any target (window, image, canvas).
//! - [`mesh_source`]: where mesh files come from (files, nothing, the page's files).
//! - [`urdf_visuals`]: a URDF model's visuals and collision geometry as the arm's scene parts.
//! - [`state`]: the viewer's state and logic (FK/IK modes, candidates, moves), GUI-free.
//! - [`open`]: another robot from a URDF file or text, into the state.
//! - [`ui`]: the egui panels over that state; [`layout`]: where the panel goes; [`fonts`]:
//!   the UI font.
//! - [`torque`]: the torque numbers and their bars and plot.
//! - [`reach`]: the reachability map overlay (computing, slice, `.npz` files, panel).
//! - [`wording`]: numbers and messages as a person reads them (joints `q1`…`q5`).
//! - [`gamepad`]: a gamepad's reading as the Teleop jog (the window's gamepads: feature
//!   `gamepad`).
//! - [`frame`]: one frame (UI, 3D view, egui, present), shared by the window and the page.
//! - [`report`]: the FK/IK reports printed by the CLI and shown in the viewer.
//! - `output`, `window`, `cli` (native only): files written whole, the window, the `lv5150`
//!   commands.
//!
//! The layers, lowest first: `error`, `wording`, `args`, `arm_scene`, `mesh_source`,
//! `urdf_visuals`, `torque::numbers`, `reach` (below `state` but for its panel,
//! `reach::view`), `state`, `gamepad`, `report`, `open`, `layout`, `torque::view`, `reach::view`, `ui`,
//! `fonts`, `frame`, `output`, then the front ends (`window`, `cli`; the page in
//! `crate::web`). A module imports only from the ones below it (and a module's parts, in the
//! folder of its name, from their parent).

pub mod args;
pub mod arm_scene;
mod error;
pub mod fonts;
pub mod frame;
pub mod gamepad;
pub mod layout;
pub mod mesh_source;
pub mod open;
pub mod reach;
pub mod report;
pub mod state;
pub mod torque;
pub mod ui;
pub mod urdf_visuals;
pub mod wording;

#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod cli;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod output;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod window;

pub use error::AppError;
pub use open::{UrdfRequest, load_urdf, load_urdf_model, load_urdf_request, load_urdf_text};
