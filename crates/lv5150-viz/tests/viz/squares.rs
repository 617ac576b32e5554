//! Unlit squares (`Scene::squares`, the reachability overlay's voxels): drawn in exactly
//! their colour whatever the light and the side they are seen from, hidden behind opaque
//! meshes by the depth test.

use lv5150_viz::{Lighting, Rgba, Scene, Square};
use nalgebra::{Point3, Unit, Vector3};

use crate::common::{
    BOX_HALF_M, HEIGHT, WIDTH, box_on_grid, camera, channel_difference, pixel_at, project, renderer,
};

const GREEN: Rgba = Rgba::opaque(0.2, 0.7, 0.3);

/// A 6 cm square in the vertical plane x = `x_m`, centred at (x, `y_m`, 0.05).
fn square(x_m: f64, y_m: f64, color: Rgba) -> Square {
    Square {
        centre_in_world_m: Point3::new(x_m, y_m, 0.05),
        half_u_in_world_m: Vector3::new(0.0, 0.03, 0.0),
        half_v_in_world_m: Vector3::new(0.0, 0.0, 0.03),
        color,
    }
}

#[test]
fn squares_show_their_own_colour_under_any_light() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let mut scene = Scene::new();
    scene.squares.push(square(0.0, 0.2, GREEN));
    let camera = camera();
    let centre = project(&camera, Point3::new(0.0, 0.2, 0.05));
    let lit = renderer
        .render_to_image(&scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    scene.lighting = Lighting {
        towards_light_in_world: Unit::new_normalize(Vector3::new(-1.0, 0.3, -0.2)),
        directional_intensity: 0.1,
        ambient_intensity: 0.05,
        ..Lighting::default()
    };
    let dark = renderer
        .render_to_image(&scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    let want = GREEN.to_srgba8();
    for image in [&lit, &dark] {
        let got = pixel_at(image, centre).unwrap();
        assert!(channel_difference(got, want) <= 1, "{got:?}, not {want:?}");
    }
    // Without the square the pixel is the background.
    scene.squares.clear();
    let empty = renderer
        .render_to_image(&scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    let got = pixel_at(&empty, centre).unwrap();
    assert!(
        channel_difference(got, scene.background.to_srgba8()) <= 1,
        "{got:?}"
    );
}

#[test]
fn an_opaque_box_in_front_hides_a_square() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let camera = camera();
    // The iso camera looks from +x, −y: a square behind the box (−x, +y) is hidden where
    // the box covers it; one beside it is not.
    let (mut scene, _) = box_on_grid(0.0, 0.0);
    let behind = Point3::new(-0.15, 0.15, BOX_HALF_M);
    let eye = camera.eye_in_world_m();
    let box_centre = Point3::new(0.0, 0.0, BOX_HALF_M);
    // Put the square on the line from the eye through the box's centre, behind the box.
    let direction = (box_centre - eye).normalize();
    let hidden_at = box_centre + direction * 0.25;
    scene.squares.push(Square {
        centre_in_world_m: hidden_at,
        half_u_in_world_m: Vector3::new(0.0, 0.02, 0.0),
        half_v_in_world_m: Vector3::new(0.0, 0.0, 0.02),
        color: GREEN,
    });
    scene.squares.push(square(behind.x, behind.y + 0.2, GREEN));
    let image = renderer
        .render_to_image(&scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    let want = GREEN.to_srgba8();
    let at_box = pixel_at(&image, project(&camera, hidden_at)).unwrap();
    assert!(
        crate::common::is_box_red(at_box),
        "the box hides the square: {at_box:?}"
    );
    let beside = pixel_at(
        &image,
        project(&camera, Point3::new(behind.x, behind.y + 0.2, 0.05)),
    )
    .unwrap();
    assert!(channel_difference(beside, want) <= 1, "{beside:?}");
}
