//! Integration tests of lv5150-kin, one binary with modules.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "in tests a panic is a failing test, with its message"
)]
#![allow(
    clippy::format_push_string,
    clippy::cast_possible_truncation,
    reason = "test reports"
)]

mod batch;
mod collision;
mod common;
mod dynamics;
mod errors;
mod fk;
mod meshes;
mod mjcf;
mod paper;
mod properties;
mod reach;
mod refine;
mod regressions;
mod rounded_targets;
mod singular;
mod tracker;
mod trajectory;
mod urdf;
