//! The offscreen target and its read-back into an image (native only: it blocks).

use std::sync::{Arc, Mutex, PoisonError};

use super::{OFFSCREEN_FORMAT, RenderTarget, Renderer};
use crate::camera::OrbitCamera;
use crate::error::VizError;
use crate::scene::Scene;

/// The error scopes pushed around one offscreen render, popped when it is submitted.
struct ErrorScopes {
    validation: wgpu::ErrorScopeGuard,
    out_of_memory: wgpu::ErrorScopeGuard,
}

pub(super) struct Offscreen {
    width: u32,
    height: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_bytes_per_row: u32,
}

impl Renderer {
    /// Renders the scene into a new image of `width` × `height` pixels (8-bit sRGB RGBA),
    /// blocking until the GPU is done.
    ///
    /// # Errors
    /// [`VizError::InvalidImageSize`] for a zero or too large size, [`VizError::Gpu`] if the
    /// GPU reports an error, the read-back variants if the image cannot be read back.
    pub fn render_to_image(
        &mut self,
        scene: &Scene,
        camera: &OrbitCamera,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, VizError> {
        self.check_size(width, height)?;
        let out_of_memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let scopes = ErrorScopes {
            validation,
            out_of_memory,
        };
        let offscreen = self.take_offscreen(width, height);
        let result = self.render_offscreen(&offscreen, scene, camera, scopes);
        if result.is_ok() {
            // Keep it for the next image; after a failure it may still be mapped, so drop it.
            self.offscreen = Some(offscreen);
        }
        result
    }

    /// The body of [`Renderer::render_to_image`], with the offscreen target lent to it; pops
    /// the error scopes.
    fn render_offscreen(
        &mut self,
        offscreen: &Offscreen,
        scene: &Scene,
        camera: &OrbitCamera,
        scopes: ErrorScopes,
    ) -> Result<image::RgbaImage, VizError> {
        let (width, height) = (offscreen.width, offscreen.height);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("render_to_image"),
            });
        let target = RenderTarget {
            view: &offscreen.view,
            format: OFFSCREEN_FORMAT,
            size_px: [width, height],
        };
        self.encode(&mut encoder, scene, camera, &target)?;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &offscreen.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &offscreen.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(offscreen.padded_bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        let submission = self.queue.submit([encoder.finish()]);
        let gpu_error = pollster::block_on(scopes.validation.pop())
            .or_else(|| pollster::block_on(scopes.out_of_memory.pop()));
        if let Some(error) = gpu_error {
            return Err(VizError::Gpu {
                during: "rendering an offscreen image",
                message: error.to_string(),
            });
        }

        let mapped: Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>> =
            Arc::new(Mutex::new(None));
        let sink = Arc::clone(&mapped);
        offscreen
            .readback
            .map_async(wgpu::MapMode::Read, .., move |result| {
                *sink.lock().unwrap_or_else(PoisonError::into_inner) = Some(result);
            });
        self.device.poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: None,
        })?;
        let map_result = mapped.lock().unwrap_or_else(PoisonError::into_inner).take();
        match map_result {
            Some(result) => result?,
            None => return Err(VizError::ReadbackIncomplete),
        }
        let row_bytes = width as usize * 4;
        let padded = offscreen.padded_bytes_per_row as usize;
        let pixels = offscreen.readback.get_mapped_range(..).map(|view| {
            let mut pixels = Vec::with_capacity(row_bytes * height as usize);
            for row in view.chunks(padded).take(height as usize) {
                pixels.extend_from_slice(row.get(..row_bytes).unwrap_or_default());
            }
            pixels
        });
        offscreen.readback.unmap();
        let pixels = pixels?;
        image::RgbaImage::from_raw(width, height, pixels).ok_or(VizError::ReadbackIncomplete)
    }

    /// Takes the offscreen target out of `self` (to lend it to [`Renderer::encode`]),
    /// making a new one if the size changed. Put it back when done.
    fn take_offscreen(&mut self, width: u32, height: u32) -> Offscreen {
        if let Some(offscreen) = self.offscreen.take()
            && offscreen.width == width
            && offscreen.height == height
        {
            return offscreen;
        }
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen colour"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OFFSCREEN_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let padded_bytes_per_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("offscreen read-back"),
            size: u64::from(padded_bytes_per_row) * u64::from(height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Offscreen {
            width,
            height,
            texture,
            view,
            readback,
            padded_bytes_per_row,
        }
    }
}
