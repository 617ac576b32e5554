//! The draw of [`Scene::squares`]: unlit flat squares (`shaders/square.wgsl`), one instance a
//! square and six vertices made in the shader, with their pipelines per colour format and
//! sample count, and their instance buffer.

use std::collections::HashMap;

use super::pipelines::{GHOST_BLEND, PassGpu, PipelineKind, grow_buffer};
use crate::convert::{push_f32s, to_f32};
use crate::scene::Scene;
use crate::shaders::{self, SQUARE_BYTES};

/// The squares' shader, pipelines, instances and this frame's count.
pub(super) struct SquarePass {
    gpu: PassGpu,
    pipelines: HashMap<(wgpu::TextureFormat, u32), wgpu::RenderPipeline>,
    buffer: Option<wgpu::Buffer>,
    count: u32,
}

impl SquarePass {
    /// The shader module on `device`, drawing with the renderer's pipeline `layout` (its
    /// frame uniform); pipelines come with the first frame of a format.
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::PipelineLayout,
    ) -> Self {
        Self {
            gpu: PassGpu::new(device, queue, layout, &shaders::SQUARE),
            pipelines: HashMap::new(),
            buffer: None,
            count: 0,
        }
    }

    /// Makes the pipeline of the target on first use and writes the squares' instances
    /// (through the queue: effective at the next submit).
    pub(super) fn prepare(&mut self, scene: &Scene, key: (wgpu::TextureFormat, u32)) {
        self.count = 0;
        if scene.squares.is_empty() {
            return;
        }
        if !self.pipelines.contains_key(&key) {
            let pipeline = self.pipeline(key.0, key.1);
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
            &self.gpu.device,
            &mut self.buffer,
            bytes.len() as u64,
            wgpu::BufferUsages::VERTEX,
            "squares",
        );
        self.gpu.queue.write_buffer(buffer, 0, &bytes);
        self.count = u32::try_from(scene.squares.len()).unwrap_or(u32::MAX);
    }

    /// Draws the squares written by [`SquarePass::prepare`] (the frame's bind group set).
    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, key: (wgpu::TextureFormat, u32)) {
        if let (Some(buffer), Some(pipeline), true) =
            (&self.buffer, self.pipelines.get(&key), self.count > 0)
        {
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..self.count);
        }
    }

    fn pipeline(&self, format: wgpu::TextureFormat, sample_count: u32) -> wgpu::RenderPipeline {
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: SQUARE_BYTES,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &wgpu::vertex_attr_array![
                0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32x4
            ],
        })];
        let target = self.gpu.target(format, sample_count);
        target.create(&PipelineKind {
            label: "squares",
            module: &self.gpu.module,
            buffers: &buffers,
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            blend: Some(GHOST_BLEND),
            depth_write: true,
        })
    }
}
