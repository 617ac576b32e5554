//! The draw of [`Scene::squares`]: unlit flat squares (`shaders/square.wgsl`), one instance a
//! square and six vertices made in the shader. Kept beside the renderer's own pipelines, with
//! its pipelines per colour format and sample count, and its instance buffer.

use std::collections::HashMap;

use crate::Scene;
use crate::convert::{push_f32s, to_f32};
use crate::shaders::{self, SQUARE_BYTES};

use super::{GHOST_BLEND, PipelineKind, PipelineTarget, grow_buffer};

/// The squares' shader, pipelines and instances.
pub(super) struct SquarePass {
    module: wgpu::ShaderModule,
    pipelines: HashMap<(wgpu::TextureFormat, u32), wgpu::RenderPipeline>,
    buffer: Option<wgpu::Buffer>,
    count: u32,
    key: Option<(wgpu::TextureFormat, u32)>,
}

impl SquarePass {
    /// The shader module on `device`; pipelines come with the first frame of a format.
    pub(super) fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(shaders::SQUARE.file_name),
            source: wgpu::ShaderSource::Wgsl(shaders::SQUARE.wgsl.into()),
        });
        Self {
            module,
            pipelines: HashMap::new(),
            buffer: None,
            count: 0,
            key: None,
        }
    }

    /// Makes the pipeline for the target and uploads the scene's squares (through `queue`,
    /// effective at the next submit).
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::PipelineLayout,
        scene: &Scene,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) {
        let key = (format, sample_count);
        self.key = Some(key);
        self.count = 0;
        if scene.squares.is_empty() {
            return;
        }
        if !self.pipelines.contains_key(&key) {
            let buffers = [Some(wgpu::VertexBufferLayout {
                array_stride: SQUARE_BYTES,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &wgpu::vertex_attr_array![
                    0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32x4
                ],
            })];
            let target = PipelineTarget {
                device,
                layout,
                format,
                sample_count,
            };
            let pipeline = target.create(&PipelineKind {
                label: "squares",
                module: &self.module,
                buffers: &buffers,
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                blend: Some(GHOST_BLEND),
                depth_write: true,
            });
            self.pipelines.insert(key, pipeline);
        }
        let mut bytes = Vec::with_capacity(scene.squares.len() * 64);
        for s in &scene.squares {
            let c = s.centre_in_world_m;
            let (u, v) = (s.half_u_in_world_m, s.half_v_in_world_m);
            push_f32s(&mut bytes, &[to_f32(c.x), to_f32(c.y), to_f32(c.z), 1.0]);
            push_f32s(&mut bytes, &[to_f32(u.x), to_f32(u.y), to_f32(u.z), 0.0]);
            push_f32s(&mut bytes, &[to_f32(v.x), to_f32(v.y), to_f32(v.z), 0.0]);
            push_f32s(&mut bytes, &s.color.to_linear());
        }
        let buffer = grow_buffer(
            device,
            &mut self.buffer,
            bytes.len() as u64,
            wgpu::BufferUsages::VERTEX,
            "squares",
        );
        queue.write_buffer(buffer, 0, &bytes);
        self.count = u32::try_from(scene.squares.len()).unwrap_or(u32::MAX);
    }

    /// Draws the squares [`SquarePass::prepare`] uploaded (the frame's bind group is set).
    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        let (Some(buffer), Some(key), true) = (&self.buffer, self.key, self.count > 0) else {
            return;
        };
        if let Some(pipeline) = self.pipelines.get(&key) {
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..self.count);
        }
    }
}
