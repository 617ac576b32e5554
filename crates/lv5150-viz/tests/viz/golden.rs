//! Offscreen renders compared with golden images.
//!
//! Tolerance: a pixel differs when any channel differs by more than [`CHANNEL_TOLERANCE`]
//! (out of 255); the test fails when more than [`MAX_DIFFERING_FRACTION`] of the pixels
//! differ. This absorbs rasteriser and MSAA rounding between drivers, not a moved or
//! recoloured object. `LV5150_BLESS=1` rewrites the golden images.

use std::path::PathBuf;
use std::sync::Arc;

use image::RgbaImage;
use lv5150_viz::{Instance, Mesh, Rgba};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::common::{HEIGHT, WIDTH, box_on_grid, camera, channel_difference, renderer};

/// Largest per-channel difference (of 255) for a pixel to count as equal.
const CHANNEL_TOLERANCE: u8 = 8;
/// Largest fraction of differing pixels for an image to match.
const MAX_DIFFERING_FRACTION: f64 = 0.005;

fn golden_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/golden")
        .join(format!("{name}.png"))
}

/// `Ok(fraction of differing pixels)` if the images match within the tolerance.
fn compare(actual: &RgbaImage, expected: &RgbaImage) -> Result<f64, String> {
    if actual.dimensions() != expected.dimensions() {
        return Err(format!(
            "size {:?}, expected {:?}",
            actual.dimensions(),
            expected.dimensions()
        ));
    }
    let differing = actual
        .pixels()
        .zip(expected.pixels())
        .filter(|(a, e)| channel_difference(a.0, e.0) > CHANNEL_TOLERANCE)
        .count();
    let fraction = differing as f64 / f64::from(actual.width() * actual.height());
    if fraction > MAX_DIFFERING_FRACTION {
        Err(format!(
            "{differing} pixels ({:.2} %) differ by more than {CHANNEL_TOLERANCE}/255; at most {:.2} % may",
            fraction * 100.0,
            MAX_DIFFERING_FRACTION * 100.0
        ))
    } else {
        Ok(fraction)
    }
}

fn check_against_golden(name: &str, actual: &RgbaImage) {
    let path = golden_path(name);
    if std::env::var("LV5150_BLESS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        actual.save(&path).unwrap();
        eprintln!("blessed {}", path.display());
        return;
    }
    let expected = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "cannot read golden image {}: {e}; create it with LV5150_BLESS=1",
                path.display()
            )
        })
        .to_rgba8();
    if let Err(why) = compare(actual, &expected) {
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.actual.png"));
        actual.save(&out).unwrap();
        panic!(
            "{name} does not match {}: {why}\nthe render is at {}",
            path.display(),
            out.display()
        );
    }
}

#[test]
fn box_on_grid_matches_golden() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let (scene, _) = box_on_grid(0.15, 0.1);
    let image = renderer
        .render_to_image(&scene, &camera(), WIDTH, HEIGHT)
        .unwrap();
    check_against_golden("viz_box_on_grid", &image);
}

#[test]
fn primitives_ghost_and_lines_match_golden() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let (mut scene, cube) = box_on_grid(0.15, 0.1);
    let place = |x, y, z| Isometry3::translation(x, y, z);
    let lying = |x, y, z| {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        )
    };
    scene.add_instance(Instance::new(
        Arc::new(Mesh::cylinder(0.04, 0.12, 24).unwrap()),
        place(-0.15, 0.1, 0.06),
        Rgba::opaque(0.2, 0.6, 0.9),
    ));
    scene.add_instance(Instance::new(
        Arc::new(Mesh::sphere(0.05, 24, 12).unwrap()),
        place(-0.15, -0.15, 0.05),
        Rgba::opaque(0.9, 0.8, 0.2),
    ));
    scene.add_instance(Instance::new(
        Arc::new(Mesh::capsule(0.03, 0.12, 24, 12).unwrap()),
        lying(0.15, -0.15, 0.03),
        Rgba::opaque(0.3, 0.8, 0.4),
    ));
    // A stretched translucent ghost of the box, in front of it.
    scene.add_instance(
        Instance::new(
            cube,
            place(0.28, 0.1, 0.05),
            Rgba::opaque(0.3, 0.3, 1.0).with_alpha(0.35),
        )
        .with_scale(Vector3::new(0.6, 1.5, 1.0)),
    );
    let trail: Vec<_> = (0..=20)
        .map(|i| {
            let t = f64::from(i) / 20.0;
            Point3::new(
                -0.3 + 0.6 * t,
                0.3 * (t * std::f64::consts::PI).sin(),
                0.2 * t,
            )
        })
        .collect();
    scene.add_polyline(&trail, Rgba::opaque(0.8, 0.2, 0.8));
    scene.add_marker(&Point3::new(0.3, 0.0, 0.2), 0.06, Rgba::BLACK);
    let image = renderer
        .render_to_image(&scene, &camera(), WIDTH, HEIGHT)
        .unwrap();
    check_against_golden("viz_primitives_ghost_lines", &image);
}

#[test]
fn comparison_rejects_a_moved_box() {
    // The tolerance must not be so loose that a visible change passes.
    let Some(mut renderer) = renderer() else {
        return;
    };
    let (scene, _) = box_on_grid(0.15, 0.1);
    let (moved, _) = box_on_grid(0.15, 0.12);
    let image = renderer
        .render_to_image(&scene, &camera(), WIDTH, HEIGHT)
        .unwrap();
    let again = renderer
        .render_to_image(&scene, &camera(), WIDTH, HEIGHT)
        .unwrap();
    let moved = renderer
        .render_to_image(&moved, &camera(), WIDTH, HEIGHT)
        .unwrap();
    assert_eq!(
        compare(&again, &image),
        Ok(0.0),
        "rendering is not repeatable"
    );
    assert!(
        compare(&moved, &image).is_err(),
        "a box moved by 2 cm passes the comparison"
    );
}
