//! What the passes share: a pipeline of one colour target (format and sample count) made
//! from what differs between them ([`PipelineKind`]), the ghosts' blending, and the vertex
//! buffers that grow with the scene.

use crate::context::DEPTH_FORMAT;
use crate::shaders::ShaderSource;

/// Alpha blending that keeps the target's alpha at 1 over an opaque background.
pub(super) const GHOST_BLEND: wgpu::BlendState = wgpu::BlendState {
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

/// What every pipeline of one colour target shares.
pub(super) struct PipelineTarget<'a> {
    pub(super) device: &'a wgpu::Device,
    pub(super) layout: &'a wgpu::PipelineLayout,
    pub(super) format: wgpu::TextureFormat,
    pub(super) sample_count: u32,
}

/// What differs between the pipelines of the passes (meshes opaque and translucent, lines,
/// squares).
pub(super) struct PipelineKind<'a> {
    pub(super) label: &'a str,
    pub(super) module: &'a wgpu::ShaderModule,
    pub(super) buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub(super) topology: wgpu::PrimitiveTopology,
    pub(super) cull_mode: Option<wgpu::Face>,
    pub(super) blend: Option<wgpu::BlendState>,
    pub(super) depth_write: bool,
}

impl PipelineTarget<'_> {
    pub(super) fn create(&self, kind: &PipelineKind<'_>) -> wgpu::RenderPipeline {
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

/// The buffer in `slot`, replaced by a larger one (a power of two, at least 4 KiB) if it holds
/// fewer than `needed_bytes`.
pub(super) fn grow_buffer<'a>(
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

/// What every pass draws with: the device and queue, the renderer's pipeline layout (its
/// frame uniform) and the pass's shader module.
pub(super) struct PassGpu {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) layout: wgpu::PipelineLayout,
    pub(super) module: wgpu::ShaderModule,
}

impl PassGpu {
    /// The module of `shader` on `device`, drawing with `layout`.
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::PipelineLayout,
        shader: &ShaderSource,
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(shader.file_name),
            source: wgpu::ShaderSource::Wgsl(shader.wgsl.into()),
        });
        Self {
            device: device.clone(),
            queue: queue.clone(),
            layout: layout.clone(),
            module,
        }
    }

    /// Where a pipeline of this pass goes: a colour `format` at `sample_count`.
    pub(super) fn target(
        &self,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> PipelineTarget<'_> {
        PipelineTarget {
            device: &self.device,
            layout: &self.layout,
            format,
            sample_count,
        }
    }
}
