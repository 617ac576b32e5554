//! Integration tests of the app side (scene, CLI, viewer), as one binary.
//!
//! GPU tests need an adapter (Mesa's lavapipe from `scripts/install-system-deps`); without one
//! they fail unless `LV5150_SKIP_GPU=1`. The viewer test needs `Xvfb`; without it it fails
//! unless `LV5150_SKIP_XVFB=1`. `LV5150_BLESS=1` rewrites the golden images.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests report failure by panicking"
)]

mod cli;
mod cli_interrupt;
mod cli_options;
mod cli_reliability;
mod cli_words;
mod common;
mod controls;
mod fields;
mod ghosts;
mod messages;
mod no_meshes;
mod panel_harness;
mod panels;
mod pixels;
mod reach_overlay;
mod robots;
mod robots_cli;
mod teleop;
mod torque_panel;
mod track_cli;
mod ui_image;
mod viewer;
