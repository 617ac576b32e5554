//! Geometric checks: projected points land on the right colours; moving an instance changes
//! exactly the pixels it covered and now covers; ghosts blend; bad sizes are errors.

use lv5150_viz::{Instance, OFFSCREEN_FORMAT, OrbitCamera, Rgba, VizError};
use nalgebra::{Isometry3, Point2, Point3};

use crate::common::{
    BOX_HALF_M, HEIGHT, WIDTH, box_on_grid, camera, channel_difference, is_box_red, pixel_at,
    project, renderer,
};

/// Points on the three faces of the box that the iso camera sees (+x, −y, +z), pulled 20 %
/// towards each face's centre from its corners, plus the face centres.
fn visible_face_points(x_m: f64, y_m: f64) -> Vec<Point3<f64>> {
    let h = BOX_HALF_M;
    let c = Point3::new(x_m, y_m, h);
    let mut points = Vec::new();
    for (normal, u, v) in [
        (
            nalgebra::Vector3::x(),
            nalgebra::Vector3::y(),
            nalgebra::Vector3::z(),
        ),
        (
            -nalgebra::Vector3::y(),
            nalgebra::Vector3::x(),
            nalgebra::Vector3::z(),
        ),
        (
            nalgebra::Vector3::z(),
            nalgebra::Vector3::x(),
            nalgebra::Vector3::y(),
        ),
    ] {
        let centre = c + normal * h;
        points.push(centre);
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            points.push(centre + (u * su + v * sv) * (0.8 * h));
        }
    }
    points
}

/// Pixel-space bounding box of the box's eight corners, grown by `margin_px`.
fn box_footprint(
    camera: &OrbitCamera,
    x_m: f64,
    y_m: f64,
    margin_px: f64,
) -> (Point2<f64>, Point2<f64>) {
    let h = BOX_HALF_M;
    let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for dx in [-h, h] {
        for dy in [-h, h] {
            for z in [0.0, 2.0 * h] {
                let p = project(camera, Point3::new(x_m + dx, y_m + dy, z));
                lo = lo.inf(&p);
                hi = hi.sup(&p);
            }
        }
    }
    (
        lo - nalgebra::Vector2::repeat(margin_px),
        hi + nalgebra::Vector2::repeat(margin_px),
    )
}

#[test]
fn projected_box_points_land_on_box_pixels() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let camera = camera();
    let (scene, _) = box_on_grid(0.15, 0.1);
    let image = renderer
        .render_to_image(&scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    for point in visible_face_points(0.15, 0.1) {
        let pixel = project(&camera, point);
        let colour = pixel_at(&image, pixel).unwrap();
        assert!(
            is_box_red(colour),
            "{point} projects to {pixel} which is {colour:?}, not the box"
        );
    }
    // Between grid lines, away from everything: the background.
    let floor = project(&camera, Point3::new(-0.25, 0.25, 0.0));
    let background = scene.background.to_srgba8();
    let colour = pixel_at(&image, floor).unwrap();
    assert!(
        channel_difference(colour, background) <= 3,
        "floor at {floor} is {colour:?}, background {background:?}"
    );
    // The middle of the world x axis (red line) is drawn near its projection.
    let on_axis = project(&camera, Point3::new(0.075, 0.0, 0.0));
    let red_nearby = (-1..=1)
        .flat_map(|dx| (-1..=1).map(move |dy| (dx, dy)))
        .any(|(dx, dy)| {
            pixel_at(
                &image,
                on_axis + nalgebra::Vector2::new(f64::from(dx), f64::from(dy)),
            )
            .is_some_and(|[r, g, b, _]| {
                i32::from(r) > i32::from(g) + 40 && i32::from(r) > i32::from(b) + 40
            })
        });
    assert!(red_nearby, "no red x-axis pixel near {on_axis}");
}

#[test]
fn moving_the_box_changes_only_the_pixels_it_left_and_entered() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let camera = camera();
    let (before_scene, _) = box_on_grid(0.15, 0.1);
    let (mut after_scene, _) = box_on_grid(0.15, 0.1);
    let moved_to = (-0.1, -0.2);
    after_scene.instances[0].world_from_mesh =
        Isometry3::translation(moved_to.0, moved_to.1, BOX_HALF_M);
    let before = renderer
        .render_to_image(&before_scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    let after = renderer
        .render_to_image(&after_scene, &camera, WIDTH, HEIGHT)
        .unwrap();

    let old_top = project(&camera, Point3::new(0.15, 0.1, 2.0 * BOX_HALF_M));
    let new_top = project(
        &camera,
        Point3::new(moved_to.0, moved_to.1, 2.0 * BOX_HALF_M),
    );
    assert!(is_box_red(pixel_at(&before, old_top).unwrap()));
    assert!(
        !is_box_red(pixel_at(&after, old_top).unwrap()),
        "the box is still drawn where it was"
    );
    assert!(!is_box_red(pixel_at(&before, new_top).unwrap()));
    assert!(
        is_box_red(pixel_at(&after, new_top).unwrap()),
        "the box is not drawn where it went"
    );

    let old_area = box_footprint(&camera, 0.15, 0.1, 2.0);
    let new_area = box_footprint(&camera, moved_to.0, moved_to.1, 2.0);
    let inside = |(lo, hi): (Point2<f64>, Point2<f64>), x: f64, y: f64| {
        x >= lo.x && x <= hi.x && y >= lo.y && y <= hi.y
    };
    let mut changed = 0;
    for (x, y, pixel) in after.enumerate_pixels() {
        if channel_difference(pixel.0, before.get_pixel(x, y).0) > 8 {
            changed += 1;
            let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            assert!(
                inside(old_area, px, py) || inside(new_area, px, py),
                "pixel ({x}, {y}) changed, far from both box positions"
            );
        }
    }
    assert!(changed > 1000, "only {changed} pixels changed");
}

#[test]
fn ghosts_blend_over_what_is_behind_them() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let camera = camera();
    let (mut scene, cube) = box_on_grid(0.15, 0.1);
    // A blue ghost box between the camera and the red box, and another over the bare floor.
    let ghost = Rgba::opaque(0.1, 0.2, 1.0).with_alpha(0.35);
    let box_centre_m = Point3::new(0.15, 0.1, BOX_HALF_M);
    let towards_eye = (camera.eye_in_world_m() - box_centre_m).normalize();
    let in_front = Isometry3::from(box_centre_m.coords + towards_eye * 0.2);
    scene.add_instance(Instance::new(cube.clone(), in_front, ghost));
    scene.add_instance(Instance::new(
        cube,
        Isometry3::translation(-0.2, 0.2, BOX_HALF_M),
        ghost,
    ));
    let image = renderer
        .render_to_image(&scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    assert!(
        image.pixels().all(|p| p.0[3] == 255),
        "ghosts made the image transparent"
    );

    let background = scene.background.to_srgba8();
    let over_floor = pixel_at(
        &image,
        project(&camera, Point3::new(-0.2, 0.2, 2.0 * BOX_HALF_M)),
    )
    .unwrap();
    assert!(
        over_floor[2] > over_floor[0] + 20,
        "ghost over the floor is not bluish: {over_floor:?}"
    );
    assert!(
        over_floor[0] > 90,
        "ghost over the floor hides the background: {over_floor:?} vs {background:?}"
    );

    // The red box seen through the blue ghost: red still shows, blue is added.
    let (solid_scene, _) = box_on_grid(0.15, 0.1);
    let solid = renderer
        .render_to_image(&solid_scene, &camera, WIDTH, HEIGHT)
        .unwrap();
    let box_centre = project(&camera, box_centre_m);
    let seen_through = pixel_at(&image, box_centre).unwrap();
    let unobstructed = pixel_at(&solid, box_centre).unwrap();
    assert!(is_box_red(unobstructed));
    assert!(
        seen_through[2] > unobstructed[2] + 30,
        "{seen_through:?} vs {unobstructed:?}"
    );
    assert!(
        seen_through[0] > 80,
        "the ghost hides the box behind it: {seen_through:?}"
    );
}

#[test]
fn bad_image_sizes_are_errors() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let (scene, _) = box_on_grid(0.0, 0.0);
    for (w, h) in [(0, 10), (10, 0), (1 << 20, 10)] {
        let result = renderer.render_to_image(&scene, &camera(), w, h);
        assert!(
            matches!(result, Err(VizError::InvalidImageSize { .. })),
            "{w}x{h}: {result:?}"
        );
    }
    // The renderer still works afterwards, at odd sizes too (row padding).
    let image = renderer.render_to_image(&scene, &camera(), 33, 17).unwrap();
    assert_eq!(image.dimensions(), (33, 17));
    eprintln!(
        "MSAA samples: {}",
        renderer.sample_count_for(OFFSCREEN_FORMAT)
    );
}
