//! Drawing into a caller's texture of another format (as a window or a browser canvas does)
//! gives the same picture as the built-in offscreen image.

use image::RgbaImage;
use lv5150_viz::{OFFSCREEN_FORMAT, RenderContext, Renderer};

use nalgebra::Point3;

use crate::common::{
    HEIGHT, WIDTH, box_on_grid, camera, channel_difference, context, pixel_at, project,
};

/// Renders into a fresh texture of `format` through [`Renderer::render_to_view`] and reads it
/// back (the test's own read-back, independent of the crate's).
fn render_via_view(
    context: &RenderContext,
    renderer: &mut Renderer,
    format: wgpu::TextureFormat,
) -> RgbaImage {
    let device = context.device();
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test target"),
        size: wgpu::Extent3d {
            width: WIDTH,
            height: HEIGHT,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let (scene, _) = box_on_grid(0.15, 0.1);
    renderer
        .render_to_view(
            &scene,
            &camera(),
            &lv5150_viz::RenderTarget {
                view: &view,
                format,
                size_px: [WIDTH, HEIGHT],
            },
        )
        .unwrap();

    let bytes_per_row = (WIDTH * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("test read-back"),
        size: u64::from(bytes_per_row * HEIGHT),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(bytes_per_row),
                rows_per_image: None,
            },
        },
        texture.size(),
    );
    context.queue().submit([encoder.finish()]);
    buffer.map_async(wgpu::MapMode::Read, .., |result| result.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let mapped = buffer.get_mapped_range(..).unwrap();
    let mut pixels = Vec::new();
    for row in mapped.chunks(bytes_per_row as usize) {
        pixels.extend_from_slice(&row[..WIDTH as usize * 4]);
    }
    RgbaImage::from_raw(WIDTH, HEIGHT, pixels).unwrap()
}

#[test]
fn non_srgb_target_looks_like_the_offscreen_image() {
    let Some(context) = context() else { return };
    let mut renderer = Renderer::new(&context);
    let (scene, _) = box_on_grid(0.15, 0.1);
    let reference = renderer
        .render_to_image(&scene, &camera(), WIDTH, HEIGHT)
        .unwrap();
    for format in [wgpu::TextureFormat::Rgba8Unorm, OFFSCREEN_FORMAT] {
        let image = render_via_view(&context, &mut renderer, format);
        // Inside surfaces the shader's sRGB encoding must match the hardware's.
        for point in [Point3::new(0.15, 0.1, 0.1), Point3::new(-0.25, 0.25, 0.0)] {
            let pixel = project(&camera(), point);
            let (a, b) = (
                pixel_at(&image, pixel).unwrap(),
                pixel_at(&reference, pixel).unwrap(),
            );
            assert!(
                channel_difference(a, b) <= 2,
                "{format:?} at {point}: {a:?} vs {b:?}"
            );
        }
        // Partly covered edge pixels resolve in another colour space on a non-sRGB target
        // (about 10 levels on the grid lines); a real difference is larger.
        let differing = image
            .pixels()
            .zip(reference.pixels())
            .filter(|(a, b)| channel_difference(a.0, b.0) > 32)
            .count();
        let fraction = differing as f64 / f64::from(WIDTH * HEIGHT);
        assert!(
            fraction < 0.005,
            "{format:?}: {differing} pixels differ from the offscreen image"
        );
    }
    assert!(context.take_gpu_errors().is_empty());
}
