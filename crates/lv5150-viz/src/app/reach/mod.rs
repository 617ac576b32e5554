//! The reachability map in the viewer: where the gripper gets to, and at how many approach
//! angles.
//!
//! - [`compute`]: the map computed block by block (a background thread on the desktop, a
//!   block a frame on the page).
//! - [`slice`](mod@slice): the slice shown, its colours and picking.
//! - [`npz`]: reading `.npz` files (`lv5150 reach`'s and Python's); [`write`](mod@write) (native): the
//!   `.npz` and `.ply` writers of `lv5150 reach --out`.
//! - [`overlay`]: the overlay's state and what it adds to the scene.
//! - [`view`]: its panel section and the value under the cursor.
//!
//! Lowest first: `slice`, `compute`, `npz`, `write`, `overlay`, `view`.

pub mod compute;
pub mod npz;
pub mod overlay;
pub mod slice;
pub mod view;
#[cfg(all(feature = "native", not(target_arch = "wasm32")))]
pub mod write;
