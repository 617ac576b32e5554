//! Pipelines, GPU buffers and the draw itself, for any colour target (window surface,
//! texture, or the built-in offscreen image).

use std::collections::HashMap;
use std::ops::Range;

use wgpu::util::DeviceExt as _;

use crate::convert::{mat4_to_f32, push_f32s, to_f32};
use crate::shaders::{
    self, FRAME_UNIFORM_BYTES, INSTANCE_BYTES, LINE_VERTEX_BYTES, MESH_VERTEX_BYTES,
};
use crate::{Mesh, OrbitCamera, RenderContext, Rgba, Scene, VizError};

#[cfg(not(target_arch = "wasm32"))]
mod offscreen;
mod squares;

/// Depth buffer format.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Colour format of [`Renderer::render_to_image`]'s target (8-bit sRGB, like the PNG).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// A mesh left unused for this many frames is dropped from the GPU.
const MESH_EVICTION_FRAMES: u64 = 120;

/// Alpha blending that keeps the target's alpha at 1 over an opaque background.
const GHOST_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::SrcAlpha,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
};

struct Pipelines {
    opaque: wgpu::RenderPipeline,
    translucent: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    last_used_frame: u64,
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

/// One draw call: a mesh and a range of consecutive instances.
struct Batch {
    mesh_id: u64,
    instances: Range<u32>,
}

/// Draws [`Scene`]s. Knows nothing of windows: it draws into any texture view, or into its
/// own offscreen image ([`Renderer::render_to_image`]).
///
/// Pipelines are made per colour format on first use, meshes are uploaded once and kept
/// while instances use them. Opaque instances are drawn first, then lines, then translucent
/// ghosts far to near with blending and without depth writes. MSAA is 4× where the adapter
/// supports it, else 1×.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: wgpu::Adapter,
    mesh_module: wgpu::ShaderModule,
    line_module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    pipelines: HashMap<(wgpu::TextureFormat, u32), Pipelines>,
    meshes: HashMap<u64, GpuMesh>,
    instance_buffer: Option<wgpu::Buffer>,
    line_buffer: Option<wgpu::Buffer>,
    targets: Option<FrameTargets>,
    #[cfg(not(target_arch = "wasm32"))]
    offscreen: Option<offscreen::Offscreen>,
    frame_counter: u64,
    /// Upper bound on the MSAA sample count (4 or 1).
    max_samples: u32,
    /// The unlit squares' pipelines and instances (`renderer/squares.rs`).
    squares: squares::SquarePass,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("pipelines", &self.pipelines.len())
            .field("meshes_on_gpu", &self.meshes.len())
            .field("frame_counter", &self.frame_counter)
            .finish_non_exhaustive()
    }
}

impl Renderer {
    /// A renderer on the context's device (it keeps its own handles to device and queue).
    #[must_use]
    pub fn new(context: &RenderContext) -> Self {
        let device = context.device().clone();
        let module = |source: shaders::ShaderSource| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(source.file_name),
                source: wgpu::ShaderSource::Wgsl(source.wgsl.into()),
            })
        };
        let mesh_module = module(shaders::MESH);
        let line_module = module(shaders::LINE);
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
        let squares = squares::SquarePass::new(&device, context.queue(), &pipeline_layout);
        Self {
            squares,
            queue: context.queue().clone(),
            adapter: context.adapter().clone(),
            device,
            mesh_module,
            line_module,
            pipeline_layout,
            frame_buffer,
            frame_bind_group,
            pipelines: HashMap::new(),
            meshes: HashMap::new(),
            instance_buffer: None,
            line_buffer: None,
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
        self.meshes.len()
    }

    /// Draws the scene into `target` (a view of format `format`, `width` × `height` pixels),
    /// submitting the work.
    ///
    /// # Errors
    /// [`VizError::InvalidImageSize`] for a zero or too large size.
    #[allow(
        clippy::too_many_arguments,
        reason = "the target is described by view, format and size"
    )]
    pub fn render_to_view(
        &mut self,
        scene: &Scene,
        camera: &OrbitCamera,
        target: &wgpu::TextureView,
        format: wgpu::TextureFormat,
        width: u32,
        height: u32,
    ) -> Result<(), VizError> {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("render_to_view"),
            });
        self.encode(&mut encoder, scene, camera, target, format, width, height)?;
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Records the draw of the scene into `encoder`, clearing `target` (a view of format
    /// `format`, `width` × `height` pixels) to the background first. Uploads (uniforms,
    /// instances, new meshes) go through the queue and take effect at the next submit.
    ///
    /// # Errors
    /// [`VizError::InvalidImageSize`] for a zero or too large size.
    #[allow(
        clippy::too_many_arguments,
        reason = "the target is described by view, format and size"
    )]
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &Scene,
        camera: &OrbitCamera,
        target: &wgpu::TextureView,
        format: wgpu::TextureFormat,
        width: u32,
        height: u32,
    ) -> Result<(), VizError> {
        self.check_size(width, height)?;
        self.frame_counter += 1;
        let sample_count = self.sample_count_for(format);
        let key = TargetKey {
            width,
            height,
            format,
            sample_count,
        };
        self.ensure_pipelines(format, sample_count);
        self.ensure_targets(key);
        self.write_frame_uniform(scene, camera, width, height, format.is_srgb());
        self.upload_meshes(scene);
        let (opaque_batches, translucent_batches) = self.write_instances(scene, camera);
        let line_vertex_count = self.write_lines(scene);

        let (Some(pipelines), Some(targets)) = (
            self.pipelines.get(&(format, sample_count)),
            self.targets.as_ref(),
        ) else {
            return Ok(()); // both were just made; unreachable in practice
        };
        let clear = clear_color(scene.background, format.is_srgb());
        let (color_view, resolve_target, store) = match &targets.msaa_view {
            Some(msaa) => (msaa, Some(target), wgpu::StoreOp::Discard),
            None => (target, None, wgpu::StoreOp::Store),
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

        let draw_batches = |pass: &mut wgpu::RenderPass<'_>, batches: &[Batch]| {
            for batch in batches {
                if let Some(mesh) = self.meshes.get(&batch.mesh_id) {
                    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                    pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..mesh.index_count, 0, batch.instances.clone());
                }
            }
        };
        if let Some(instances) = &self.instance_buffer {
            pass.set_vertex_buffer(1, instances.slice(..));
            pass.set_pipeline(&pipelines.opaque);
            draw_batches(&mut pass, &opaque_batches);
        }
        self.squares.draw(&mut pass, scene, format, sample_count);
        if let (Some(lines), true) = (&self.line_buffer, line_vertex_count > 0) {
            pass.set_pipeline(&pipelines.lines);
            pass.set_vertex_buffer(0, lines.slice(..));
            pass.draw(0..line_vertex_count, 0..1);
        }
        if let Some(instances) = &self.instance_buffer {
            pass.set_vertex_buffer(1, instances.slice(..));
            pass.set_pipeline(&pipelines.translucent);
            draw_batches(&mut pass, &translucent_batches);
        }
        drop(pass);

        let frame = self.frame_counter;
        self.meshes
            .retain(|_, mesh| frame - mesh.last_used_frame <= MESH_EVICTION_FRAMES);
        Ok(())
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

    fn ensure_pipelines(&mut self, format: wgpu::TextureFormat, sample_count: u32) {
        if self.pipelines.contains_key(&(format, sample_count)) {
            return;
        }
        let mesh_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: MESH_VERTEX_BYTES,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: INSTANCE_BYTES,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![
                    2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
                    6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4
                ],
            }),
        ];
        let line_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: LINE_VERTEX_BYTES,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4],
        })];
        let target = PipelineTarget {
            device: &self.device,
            layout: &self.pipeline_layout,
            format,
            sample_count,
        };
        let triangles = wgpu::PrimitiveTopology::TriangleList;
        let pipelines = Pipelines {
            opaque: target.create(&PipelineKind {
                label: "opaque meshes",
                module: &self.mesh_module,
                buffers: &mesh_buffers,
                topology: triangles,
                // Both sides: URDF meshes do not always wind consistently.
                cull_mode: None,
                blend: None,
                depth_write: true,
            }),
            translucent: target.create(&PipelineKind {
                label: "translucent meshes",
                module: &self.mesh_module,
                buffers: &mesh_buffers,
                topology: triangles,
                cull_mode: Some(wgpu::Face::Back),
                blend: Some(GHOST_BLEND),
                depth_write: false,
            }),
            lines: target.create(&PipelineKind {
                label: "lines",
                module: &self.line_module,
                buffers: &line_buffers,
                topology: wgpu::PrimitiveTopology::LineList,
                cull_mode: None,
                blend: Some(GHOST_BLEND),
                depth_write: true,
            }),
        };
        self.pipelines.insert((format, sample_count), pipelines);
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

    fn write_frame_uniform(
        &self,
        scene: &Scene,
        camera: &OrbitCamera,
        width: u32,
        height: u32,
        target_is_srgb: bool,
    ) {
        let lighting = &scene.lighting;
        let eye = camera.eye_in_world_m();
        let towards_light = lighting.towards_light_in_world;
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
                if target_is_srgb { 0.0 } else { 1.0 },
            ],
        );
        self.queue.write_buffer(&self.frame_buffer, 0, &bytes);
    }

    fn upload_meshes(&mut self, scene: &Scene) {
        let frame = self.frame_counter;
        for instance in &scene.instances {
            let mesh: &Mesh = &instance.mesh;
            if let Some(gpu) = self.meshes.get_mut(&mesh.id()) {
                gpu.last_used_frame = frame;
                continue;
            }
            let mut vertex_bytes = Vec::new();
            for (p, n) in mesh
                .positions_in_mesh_m()
                .iter()
                .zip(mesh.normals_in_mesh())
            {
                push_f32s(&mut vertex_bytes, p);
                push_f32s(&mut vertex_bytes, n);
            }
            let index_bytes: Vec<u8> = mesh
                .indices()
                .iter()
                .flat_map(|i| i.to_ne_bytes())
                .collect();
            let vertices = self
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("mesh vertices"),
                    contents: &vertex_bytes,
                    usage: wgpu::BufferUsages::VERTEX,
                });
            let indices = self
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("mesh indices"),
                    contents: &index_bytes,
                    usage: wgpu::BufferUsages::INDEX,
                });
            self.meshes.insert(
                mesh.id(),
                GpuMesh {
                    vertices,
                    indices,
                    index_count: u32::try_from(mesh.indices().len()).unwrap_or(u32::MAX),
                    last_used_frame: frame,
                },
            );
        }
    }

    /// Writes opaque instances (grouped by mesh) then translucent ones (far to near) into the
    /// instance buffer, returning the draw batches of each.
    fn write_instances(&mut self, scene: &Scene, camera: &OrbitCamera) -> (Vec<Batch>, Vec<Batch>) {
        let eye = camera.eye_in_world_m();
        let forward = camera.basis_in_world().forward_in_world;
        let mut opaque: Vec<_> = scene
            .instances
            .iter()
            .filter(|i| !i.is_translucent())
            .collect();
        opaque.sort_by_key(|i| i.mesh.id());
        let mut translucent: Vec<_> = scene
            .instances
            .iter()
            .filter(|i| i.is_translucent())
            .map(|i| {
                let depth = (i.world_from_mesh.translation.vector - eye.coords).dot(&forward);
                (depth, i)
            })
            .collect();
        translucent.sort_by(|a, b| b.0.total_cmp(&a.0));

        let mut bytes = Vec::new();
        let mut opaque_batches: Vec<Batch> = Vec::new();
        let mut translucent_batches = Vec::new();
        let mut index = 0_u32;
        for instance in &opaque {
            push_instance(&mut bytes, instance);
            match opaque_batches.last_mut() {
                Some(batch) if batch.mesh_id == instance.mesh.id() => batch.instances.end += 1,
                _ => opaque_batches.push(Batch {
                    mesh_id: instance.mesh.id(),
                    instances: index..index + 1,
                }),
            }
            index += 1;
        }
        for (_, instance) in &translucent {
            push_instance(&mut bytes, instance);
            translucent_batches.push(Batch {
                mesh_id: instance.mesh.id(),
                instances: index..index + 1,
            });
            index += 1;
        }
        if !bytes.is_empty() {
            let buffer = grow_buffer(
                &self.device,
                &mut self.instance_buffer,
                bytes.len() as u64,
                wgpu::BufferUsages::VERTEX,
                "instances",
            );
            self.queue.write_buffer(buffer, 0, &bytes);
        }
        (opaque_batches, translucent_batches)
    }

    /// Writes the line vertices, returning how many there are.
    fn write_lines(&mut self, scene: &Scene) -> u32 {
        let mut bytes = Vec::new();
        for line in &scene.lines {
            let color = line.color.to_linear();
            for p in [line.start_in_world_m, line.end_in_world_m] {
                push_f32s(&mut bytes, &[to_f32(p.x), to_f32(p.y), to_f32(p.z)]);
                push_f32s(&mut bytes, &color);
            }
        }
        if bytes.is_empty() {
            return 0;
        }
        let buffer = grow_buffer(
            &self.device,
            &mut self.line_buffer,
            bytes.len() as u64,
            wgpu::BufferUsages::VERTEX,
            "lines",
        );
        self.queue.write_buffer(buffer, 0, &bytes);
        u32::try_from(scene.lines.len() * 2).unwrap_or(u32::MAX)
    }
}

/// Appends one instance's data: `world_from_mesh` with scale (4 columns), the normal matrix
/// (3 columns padded to vec4), and the linear colour.
fn push_instance(bytes: &mut Vec<u8>, instance: &crate::Instance) {
    push_f32s(bytes, &mat4_to_f32(&instance.world_from_mesh_scaled()));
    let normals = instance.world_from_mesh_normals();
    for column in normals.column_iter() {
        push_f32s(
            bytes,
            &[to_f32(column[0]), to_f32(column[1]), to_f32(column[2]), 0.0],
        );
    }
    push_f32s(bytes, &instance.color.to_linear());
}

/// The buffer in `slot`, replaced by a larger one (a power of two, at least 4 KiB) if it holds
/// fewer than `needed_bytes`.
fn grow_buffer<'a>(
    device: &wgpu::Device,
    slot: &'a mut Option<wgpu::Buffer>,
    needed_bytes: u64,
    usage: wgpu::BufferUsages,
    label: &str,
) -> &'a wgpu::Buffer {
    if let Some(buffer) = slot.take()
        && buffer.size() >= needed_bytes
    {
        return slot.insert(buffer);
    }
    slot.insert(device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: needed_bytes.next_power_of_two().max(4096),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    }))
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

/// What every pipeline of one colour target shares.
struct PipelineTarget<'a> {
    device: &'a wgpu::Device,
    layout: &'a wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
}

/// What differs between the opaque, translucent and line pipelines.
struct PipelineKind<'a> {
    label: &'a str,
    module: &'a wgpu::ShaderModule,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    topology: wgpu::PrimitiveTopology,
    cull_mode: Option<wgpu::Face>,
    blend: Option<wgpu::BlendState>,
    depth_write: bool,
}

impl PipelineTarget<'_> {
    fn create(&self, kind: &PipelineKind<'_>) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(kind.label),
                layout: Some(self.layout),
                vertex: wgpu::VertexState {
                    module: kind.module,
                    entry_point: Some("vs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: kind.buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: kind.topology,
                    strip_index_format: None,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: kind.cull_mode,
                    unclipped_depth: false,
                    polygon_mode: wgpu::PolygonMode::Fill,
                    conservative: false,
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(kind.depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: self.sample_count,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: kind.module,
                    entry_point: Some("fs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: self.format,
                        blend: kind.blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    }
}

/// 4 if the adapter can multisample `color_format` and the depth format 4×, else 1.
pub(crate) fn sample_count_for(adapter: &wgpu::Adapter, color_format: wgpu::TextureFormat) -> u32 {
    let supports_4x = |format| {
        adapter
            .get_texture_format_features(format)
            .flags
            .sample_count_supported(4)
    };
    if supports_4x(color_format) && supports_4x(DEPTH_FORMAT) {
        4
    } else {
        1
    }
}
