//! The render pipelines of one colour target (format and sample count): opaque meshes,
//! translucent ghosts (blended, no depth writes) and lines.

use super::Renderer;
use crate::context::DEPTH_FORMAT;
use crate::shaders::{INSTANCE_BYTES, LINE_VERTEX_BYTES, MESH_VERTEX_BYTES};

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

pub(super) struct Pipelines {
    pub(super) opaque: wgpu::RenderPipeline,
    pub(super) translucent: wgpu::RenderPipeline,
    pub(super) lines: wgpu::RenderPipeline,
}

impl Renderer {
    pub(super) fn ensure_pipelines(&mut self, format: wgpu::TextureFormat, sample_count: u32) {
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
}

/// What every pipeline of one colour target shares.
pub(super) struct PipelineTarget<'a> {
    pub(super) device: &'a wgpu::Device,
    pub(super) layout: &'a wgpu::PipelineLayout,
    pub(super) format: wgpu::TextureFormat,
    pub(super) sample_count: u32,
}

/// What differs between the opaque, translucent and line pipelines.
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
