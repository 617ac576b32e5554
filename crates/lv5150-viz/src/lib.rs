#![doc = include_str!("../README.md")]

mod camera;
mod color;
mod context;
mod convert;
mod error;
mod mesh;
mod renderer;
mod scene;
pub mod shaders;

#[cfg(feature = "app")]
pub mod app;
#[cfg(feature = "app")]
pub mod web;

pub use camera::{OrbitCamera, ViewBasis, ViewPreset};
pub use color::Rgba;
pub use context::RenderContext;
pub use error::VizError;
pub use mesh::Mesh;
pub use renderer::{OFFSCREEN_FORMAT, RenderTarget, Renderer};
pub use scene::{Instance, Lighting, LineSegment, Scene, Square};

/// The wgpu version this crate is built on, re-exported so apps use the same one.
pub use wgpu;
