//! Shared scenes, GPU set-up and pixel helpers.

use std::sync::Arc;

use image::RgbaImage;
use lv5150_viz::{Instance, Mesh, OrbitCamera, RenderContext, Renderer, Rgba, Scene, ViewPreset};
use nalgebra::{Isometry3, Point2, Point3, Vector3};

/// Image size of the test renders.
pub const WIDTH: u32 = 320;
/// Image size of the test renders.
pub const HEIGHT: u32 = 240;

/// Half the side of the test box, metres.
pub const BOX_HALF_M: f64 = 0.05;

/// The box colour: a saturated red that no other scene element uses.
pub const BOX_COLOR: Rgba = Rgba::opaque(0.85, 0.15, 0.1);

/// A renderer on a headless context, or `None` when there is no adapter and
/// `LV5150_SKIP_GPU=1` is set. Without that variable a missing adapter fails the test.
pub fn renderer() -> Option<Renderer> {
    context().map(|context| Renderer::new(&context))
}

/// A headless context, with the same rule as [`renderer`] for a missing adapter.
pub fn context() -> Option<RenderContext> {
    match RenderContext::headless() {
        Ok(context) => {
            eprintln!("GPU tests on {}", context.adapter_description());
            Some(context)
        }
        Err(error) if std::env::var("LV5150_SKIP_GPU").is_ok_and(|v| v == "1") => {
            eprintln!("skipping a GPU test because LV5150_SKIP_GPU=1: {error}");
            None
        }
        Err(error) => panic!(
            "this GPU test needs a graphics adapter and found none: {error}\n\
             Install the drivers with `scripts/install-system-deps` (as root), \
             or set LV5150_SKIP_GPU=1 to skip the GPU tests."
        ),
    }
}

/// The camera of every test render: iso view of the area around the origin.
pub fn camera() -> OrbitCamera {
    OrbitCamera::preset(ViewPreset::Iso, Point3::new(0.0, 0.0, 0.05), 1.1)
}

/// A grid on the floor, the world axes, and a red box standing on the floor with its centre
/// above `(x, y)`.
pub fn box_on_grid(x_m: f64, y_m: f64) -> (Scene, Arc<Mesh>) {
    let mut scene = Scene::new();
    scene.add_grid(&Isometry3::identity(), 0.4, 0.1, Rgba::GREY);
    scene.add_axes(&Isometry3::identity(), 0.15);
    let cube = Arc::new(Mesh::cuboid(&Vector3::repeat(BOX_HALF_M)).unwrap());
    scene.add_instance(Instance::new(
        Arc::clone(&cube),
        Isometry3::translation(x_m, y_m, BOX_HALF_M),
        BOX_COLOR,
    ));
    (scene, cube)
}

/// The pixel a projected point falls in, if it is inside the image.
pub fn pixel_at(image: &RgbaImage, pixel: Point2<f64>) -> Option<[u8; 4]> {
    let (x, y) = (pixel.x.floor(), pixel.y.floor());
    if x < 0.0 || y < 0.0 || x >= f64::from(image.width()) || y >= f64::from(image.height()) {
        return None;
    }
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "range checked"
    )]
    Some(image.get_pixel(x as u32, y as u32).0)
}

/// Where a world point lands on the test image; panics if it is off the image.
pub fn project(camera: &OrbitCamera, point: Point3<f64>) -> Point2<f64> {
    camera
        .project(&point, WIDTH, HEIGHT)
        .unwrap_or_else(|| panic!("{point} is behind the camera"))
}

/// Whether a pixel shows the (lit) red box: red well above green and blue.
pub fn is_box_red(pixel: [u8; 4]) -> bool {
    let [r, g, b, _] = pixel.map(i32::from);
    r > g + 60 && r > b + 60
}

/// The largest per-channel difference of two pixels.
pub fn channel_difference(a: [u8; 4], b: [u8; 4]) -> u8 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.abs_diff(y))
        .max()
        .unwrap_or(0)
}
