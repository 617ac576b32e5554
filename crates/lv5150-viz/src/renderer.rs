//! Pipelines, GPU buffers and the draw itself, for any colour target (window surface,
//! texture, or the built-in offscreen image).
//!
//! This file holds [`Renderer`], the target it draws into ([`RenderTarget`]), the frame
//! uniform and the draw ([`Renderer::encode`]), which runs one pass per primitive; the
//! parts:
//!
//! - `mesh_pass`: lit meshes, opaque and translucent (the ghosts), and the meshes on the GPU;
//! - `line_pass`: unlit line segments;
//! - `square_pass`: the unlit squares of the reachability overlay;
//! - `pipelines`: what the passes share (a pipeline of a colour target, blending, buffers);
//! - `offscreen` (native only): the offscreen image and its read-back.

mod line_pass;
mod mesh_pass;
#[cfg(not(target_arch = "wasm32"))]
mod offscreen;
mod pipelines;
mod square_pass;

use line_pass::LinePass;
use mesh_pass::MeshPass;
use square_pass::SquarePass;

use crate::camera::OrbitCamera;
use crate::color::Rgba;
use crate::context::{DEPTH_FORMAT, RenderContext, sample_count_for};
use crate::convert::{mat4_to_f32, push_f32s, to_f32};
use crate::error::VizError;
use crate::scene::Scene;
use crate::shaders::FRAME_UNIFORM_BYTES;

/// Colour format of [`Renderer::render_to_image`]'s target (8-bit sRGB, like the PNG).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Where a draw goes: a texture view, its colour format and its size.
#[derive(Clone, Copy, Debug)]
pub struct RenderTarget<'a> {
    /// The view drawn into (cleared to the scene's background first).
    pub view: &'a wgpu::TextureView,
    /// Its colour format (an sRGB format is encoded by the hardware, others by the shaders).
    pub format: wgpu::TextureFormat,
    /// Its size, `[width, height]` in pixels.
    pub size_px: [u32; 2],
}

struct FrameTargets {
    key: TargetKey,
    /// Multisampled colour, resolved into the caller's target; `None` at one sample.
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

#[derive(Clone, Copy, PartialEq, Eq)]
struct TargetKey {
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    sample_count: u32,
}

/// Draws [`Scene`]s. Knows nothing of windows: it draws into any texture view, or into its
/// own offscreen image ([`Renderer::render_to_image`]).
///
/// Pipelines are made per colour format on first use, meshes are uploaded once and kept
/// while instances use them. Opaque instances are drawn first, then lines, then translucent
/// ghosts far to near with blending and without depth writes; a ghost is drawn as if 0.2 % of
/// its distance farther from the eye (the same pixels), so that where it lies on an opaque
/// surface the opaque one shows. MSAA is 4× where the adapter supports it, else 1×.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: wgpu::Adapter,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    /// One pass per primitive (`renderer/mesh_pass.rs`, `line_pass.rs`, `square_pass.rs`).
    meshes: MeshPass,
    lines: LinePass,
    squares: SquarePass,
    targets: Option<FrameTargets>,
    #[cfg(not(target_arch = "wasm32"))]
    offscreen: Option<offscreen::Offscreen>,
    frame_counter: u64,
    /// Upper bound on the MSAA sample count (4 or 1).
    max_samples: u32,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("meshes_on_gpu", &self.meshes.meshes_on_gpu())
            .field("frame_counter", &self.frame_counter)
            .finish_non_exhaustive()
    }
}

impl Renderer {
    /// A renderer on the context's device (it keeps its own handles to device and queue).
    #[must_use]
    pub fn new(context: &RenderContext) -> Self {
        let device = context.device().clone();
        let queue = context.queue();
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(FRAME_UNIFORM_BYTES),
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: FRAME_UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &bind_group_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        Self {
            meshes: MeshPass::new(&device, queue, &pipeline_layout),
            lines: LinePass::new(&device, queue, &pipeline_layout),
            squares: SquarePass::new(&device, queue, &pipeline_layout),
            queue: queue.clone(),
            adapter: context.adapter().clone(),
            device,
            frame_buffer,
            frame_bind_group,
            targets: None,
            #[cfg(not(target_arch = "wasm32"))]
            offscreen: None,
            frame_counter: 0,
            max_samples: 4,
        }
    }

    /// The MSAA sample count used for a colour format (4 if supported, else 1).
    #[must_use]
    pub fn sample_count_for(&self, color_format: wgpu::TextureFormat) -> u32 {
        sample_count_for(&self.adapter, color_format).min(self.max_samples)
    }

    /// Caps multisampling: `1` turns MSAA off (what an interactive view on a software
    /// rasteriser such as lavapipe wants: 4× MSAA costs it about four times the fill),
    /// anything larger allows the 4× the adapter supports (the default).
    pub fn set_max_samples(&mut self, samples: u32) {
        self.max_samples = if samples <= 1 { 1 } else { 4 };
    }

    /// Whether the adapter is a CPU (software) rasteriser, such as Mesa's lavapipe or
    /// llvmpipe, or `SwiftShader`.
    #[must_use]
    pub fn is_software(&self) -> bool {
        self.adapter.get_info().device_type == wgpu::DeviceType::Cpu
    }

    /// Number of meshes currently held on the GPU.
    #[must_use]
    pub fn meshes_on_gpu(&self) -> usize {
        self.meshes.meshes_on_gpu()
    }

    /// Draws the scene into `target`, submitting the work.
    ///
    /// # Errors
    /// [`VizError::InvalidImageSize`] for a zero or too large size.
    pub fn render_to_view(
        &mut self,
        scene: &Scene,
        camera: &OrbitCamera,
        target: &RenderTarget<'_>,
    ) -> Result<(), VizError> {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("render_to_view"),
            });
        self.encode(&mut encoder, scene, camera, target)?;
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Records the draw of the scene into `encoder`, clearing `target` to the background
    /// first: opaque meshes, squares, lines, then the translucent meshes. Uploads (uniforms,
    /// instances, new meshes) go through the queue and take effect at the next submit.
    ///
    /// # Errors
    /// [`VizError::InvalidImageSize`] for a zero or too large size.
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &Scene,
        camera: &OrbitCamera,
        target: &RenderTarget<'_>,
    ) -> Result<(), VizError> {
        let [width, height] = target.size_px;
        self.check_size(width, height)?;
        self.frame_counter += 1;
        let format = target.format;
        let sample_count = self.sample_count_for(format);
        let key = (format, sample_count);
        self.ensure_targets(TargetKey {
            width,
            height,
            format,
            sample_count,
        });
        self.write_frame_uniform(scene, camera, target);
        self.meshes.prepare(scene, camera, key, self.frame_counter);
        self.lines.prepare(scene, key);
        self.squares.prepare(scene, key);

        let Some(targets) = self.targets.as_ref() else {
            return Ok(()); // just made; unreachable in practice
        };
        let clear = clear_color(scene.background, format.is_srgb());
        let (color_view, resolve_target, store) = match &targets.msaa_view {
            Some(msaa) => (msaa, Some(target.view), wgpu::StoreOp::Discard),
            None => (target.view, None, wgpu::StoreOp::Store),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color_view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        self.meshes.draw_opaque(&mut pass, key);
        self.squares.draw(&mut pass, key);
        self.lines.draw(&mut pass, key);
        self.meshes.draw_translucent(&mut pass, key);
        drop(pass);
        self.meshes.evict(self.frame_counter);
        Ok(())
    }

    /// Writes the frame uniform: the camera, the eye, the light, and whether the shaders
    /// encode sRGB (a target that is not an sRGB format).
    fn write_frame_uniform(&self, scene: &Scene, camera: &OrbitCamera, target: &RenderTarget<'_>) {
        let lighting = &scene.lighting;
        let eye = camera.eye_in_world_m();
        let towards_light = lighting.towards_light_in_world;
        let [width, height] = target.size_px;
        let mut bytes = Vec::new();
        push_f32s(
            &mut bytes,
            &mat4_to_f32(&camera.clip_from_world(width, height)),
        );
        push_f32s(
            &mut bytes,
            &[to_f32(eye.x), to_f32(eye.y), to_f32(eye.z), 1.0],
        );
        push_f32s(
            &mut bytes,
            &[
                to_f32(towards_light.x),
                to_f32(towards_light.y),
                to_f32(towards_light.z),
                lighting.directional_intensity,
            ],
        );
        push_f32s(
            &mut bytes,
            &[
                lighting.ambient_intensity,
                lighting.specular_intensity,
                lighting.shininess.max(1.0),
                if target.format.is_srgb() { 0.0 } else { 1.0 },
            ],
        );
        self.queue.write_buffer(&self.frame_buffer, 0, &bytes);
    }

    fn check_size(&self, width: u32, height: u32) -> Result<(), VizError> {
        let max_px = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max_px || height > max_px {
            return Err(VizError::InvalidImageSize {
                width,
                height,
                max_px,
            });
        }
        Ok(())
    }

    fn ensure_targets(&mut self, key: TargetKey) {
        if self.targets.as_ref().is_some_and(|t| t.key == key) {
            return;
        }
        let texture = |label: &str, format: wgpu::TextureFormat| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: key.width,
                        height: key.height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: key.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let msaa_view = (key.sample_count > 1).then(|| texture("msaa colour", key.format));
        let depth_view = texture("depth", DEPTH_FORMAT);
        self.targets = Some(FrameTargets {
            key,
            msaa_view,
            depth_view,
        });
    }
}

/// The clear colour in the target's numbers: linear for an sRGB format (the hardware
/// encodes), already encoded otherwise.
fn clear_color(background: Rgba, target_is_srgb: bool) -> wgpu::Color {
    let [r, g, b, a] = if target_is_srgb {
        background.to_linear()
    } else {
        [background.r, background.g, background.b, background.a]
    };
    wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: f64::from(a),
    }
}
