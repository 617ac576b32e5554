//! Shared set-up.

use std::path::PathBuf;

use lv5150_kin::{Arm, joints_from_deg, paper};
use lv5150_viz::app::arm_scene::{ArmSceneInput, ArmVisuals, SceneOptions, build_scene};
use lv5150_viz::{OrbitCamera, RenderContext, Renderer, Rgba, Scene, ViewPreset};
use nalgebra::Point3;

/// A renderer, or `None` when there is no adapter and `LV5150_SKIP_GPU=1`.
pub fn renderer() -> Option<Renderer> {
    match RenderContext::headless() {
        Ok(context) => Some(Renderer::new(&context)),
        Err(error) if std::env::var("LV5150_SKIP_GPU").is_ok_and(|v| v == "1") => {
            eprintln!("skipping a GPU test because LV5150_SKIP_GPU=1: {error}");
            None
        }
        Err(error) => panic!(
            "this GPU test needs a graphics adapter: {error}\n\
             run `scripts/install-system-deps` as root, or set LV5150_SKIP_GPU=1"
        ),
    }
}

/// The `lv5150` binary.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_lv5150"))
}

/// A scratch directory for this test run.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Table 2, case `n` (1 to 4), in radians.
pub fn table2(n: usize) -> lv5150_kin::Joints {
    joints_from_deg(paper::TABLE_2[n - 1].joints_deg)
}

/// The camera of the pixel tests: side view, framing the arm.
pub fn camera(arm: &Arm) -> OrbitCamera {
    OrbitCamera::preset(
        ViewPreset::Iso,
        lv5150_viz::app::arm_scene::default_camera_target(arm),
        0.9,
    )
}

/// The arm alone at `q`, flat colours, gripper closed.
pub fn arm_scene(arm: &Arm, visuals: &ArmVisuals, q: &lv5150_kin::Joints) -> Scene {
    build_scene(
        &ArmSceneInput {
            arm,
            visuals,
            q,
            gripper: lv5150_viz::app::arm_scene::Gripper::CLOSED,
            target: None,
            candidates: None,
            chosen: None,
            ghost_of: None,
            trail: &[],
            workspace: None,
        },
        &SceneOptions::arm_only_flat(),
    )
}

/// Whether a pixel shows `color` (flat-lit), within `tolerance` per channel.
pub fn shows(pixel: [u8; 4], color: Rgba, tolerance: u8) -> bool {
    let c = color.to_srgba8();
    pixel
        .iter()
        .zip(c)
        .take(3)
        .all(|(a, b)| a.abs_diff(b) <= tolerance)
}

/// A point of the world as a pixel of a `w` × `h` image, panicking off-screen.
pub fn project(camera: &OrbitCamera, p: &Point3<f64>, w: u32, h: u32) -> (u32, u32) {
    let px = camera.project(p, w, h).expect("in front of the camera");
    assert!(px.x >= 0.0 && px.y >= 0.0 && px.x < f64::from(w) && px.y < f64::from(h));
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "checked"
    )]
    (px.x.floor() as u32, px.y.floor() as u32)
}

/// A pixel differs from the golden when a channel differs by more than this (of 255)…
pub const CHANNEL_TOLERANCE: u8 = 8;
/// … and at most this fraction of the pixels may differ.
pub const MAX_DIFFERING_FRACTION: f64 = 0.005;

/// Compares `image` with `tests/golden/{name}.png` (or rewrites the golden with
/// `LV5150_BLESS=1`); on a mismatch saves the render beside the test's temporary files and
/// fails saying where.
pub fn check_golden_image(image: &image::RgbaImage, name: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/golden")
        .join(format!("{name}.png"));
    if std::env::var("LV5150_BLESS").is_ok_and(|v| v == "1") {
        image.save(&path).unwrap();
        return;
    }
    let expected = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; bless with LV5150_BLESS=1", path.display()))
        .to_rgba8();
    assert_eq!(image.dimensions(), expected.dimensions());
    let differing = image
        .pixels()
        .zip(expected.pixels())
        .filter(|(a, b)| {
            a.0.iter()
                .zip(b.0)
                .any(|(x, y)| x.abs_diff(y) > CHANNEL_TOLERANCE)
        })
        .count();
    let fraction = differing as f64 / f64::from(image.width() * image.height());
    if fraction > MAX_DIFFERING_FRACTION {
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.actual.png"));
        image.save(&out).unwrap();
        panic!(
            "{name}: {:.2} % of the pixels differ (at most {:.2} %); the render is at {}",
            fraction * 100.0,
            MAX_DIFFERING_FRACTION * 100.0,
            out.display()
        );
    }
}
