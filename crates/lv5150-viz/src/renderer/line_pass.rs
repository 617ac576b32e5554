//! The draw of [`Scene::lines`]: unlit, blended line segments (`shaders/line.wgsl`), with
//! their pipelines per colour format and sample count, and their vertex buffer.

use std::collections::HashMap;

use super::pipelines::{GHOST_BLEND, PassGpu, PipelineKind, grow_buffer};
use crate::convert::{push_f32s, to_f32};
use crate::scene::Scene;
use crate::shaders::{self, LINE_VERTEX_BYTES};

/// The lines' shader, pipelines, vertices and this frame's vertex count.
pub(super) struct LinePass {
    gpu: PassGpu,
    pipelines: HashMap<(wgpu::TextureFormat, u32), wgpu::RenderPipeline>,
    buffer: Option<wgpu::Buffer>,
    vertex_count: u32,
}

impl LinePass {
    /// The shader module on `device`, drawing with the renderer's pipeline `layout` (its
    /// frame uniform); pipelines come with the first frame of a format.
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::PipelineLayout,
    ) -> Self {
        Self {
            gpu: PassGpu::new(device, queue, layout, &shaders::LINE),
            pipelines: HashMap::new(),
            buffer: None,
            vertex_count: 0,
        }
    }

    /// Makes the pipeline of the target on first use and writes the line vertices
    /// (through the queue: effective at the next submit).
    pub(super) fn prepare(&mut self, scene: &Scene, key: (wgpu::TextureFormat, u32)) {
        if !self.pipelines.contains_key(&key) {
            let pipeline = self.create_pipeline(key.0, key.1);
            self.pipelines.insert(key, pipeline);
        }
        let mut bytes = Vec::new();
        for line in &scene.lines {
            let color = line.color.to_linear();
            for p in [line.start_in_world_m, line.end_in_world_m] {
                push_f32s(&mut bytes, &[to_f32(p.x), to_f32(p.y), to_f32(p.z)]);
                push_f32s(&mut bytes, &color);
            }
        }
        self.vertex_count = 0;
        if bytes.is_empty() {
            return;
        }
        let buffer = grow_buffer(
            &self.gpu.device,
            &mut self.buffer,
            bytes.len() as u64,
            wgpu::BufferUsages::VERTEX,
            "lines",
        );
        self.gpu.queue.write_buffer(buffer, 0, &bytes);
        self.vertex_count = u32::try_from(scene.lines.len() * 2).unwrap_or(u32::MAX);
    }

    /// Draws the lines written by [`LinePass::prepare`] (the frame's bind group set).
    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, key: (wgpu::TextureFormat, u32)) {
        if let (Some(buffer), Some(pipeline), true) = (
            &self.buffer,
            self.pipelines.get(&key),
            self.vertex_count > 0,
        ) {
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..self.vertex_count, 0..1);
        }
    }

    fn create_pipeline(
        &self,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> wgpu::RenderPipeline {
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: LINE_VERTEX_BYTES,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4],
        })];
        let target = self.gpu.target(format, sample_count);
        target.create(&PipelineKind {
            label: "lines",
            module: &self.gpu.module,
            buffers: &buffers,
            topology: wgpu::PrimitiveTopology::LineList,
            cull_mode: None,
            blend: Some(GHOST_BLEND),
            depth_write: true,
        })
    }
}
