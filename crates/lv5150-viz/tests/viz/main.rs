//! Integration tests of the renderer, as one binary.
//!
//! GPU tests need an adapter (a GPU, or Mesa's lavapipe from `scripts/install-system-deps`).
//! Without one they fail, unless `LV5150_SKIP_GPU=1` is set. Golden images live in
//! `tests/golden/` at the workspace root; `LV5150_BLESS=1` rewrites them.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests report failure by panicking"
)]

mod common;
mod geometry;
mod golden;
mod shader_validation;
mod squares;
mod targets;
