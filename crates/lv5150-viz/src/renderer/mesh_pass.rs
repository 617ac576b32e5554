//! The draw of [`Scene::instances`]: lit meshes (`shaders/mesh.wgsl`), opaque ones grouped by
//! mesh, translucent ghosts far to near with blending and without depth writes. Its
//! pipelines per colour format and sample count, the meshes on the GPU (uploaded once, kept
//! while instances use them) and the instance buffer.

use std::collections::HashMap;
use std::ops::Range;

use wgpu::util::DeviceExt as _;

use super::pipelines::{GHOST_BLEND, PassGpu, PipelineKind, grow_buffer};
use crate::camera::OrbitCamera;
use crate::convert::{mat4_to_f32, push_f32s, to_f32};
use crate::mesh::Mesh;
use crate::scene::{Instance, Scene};
use crate::shaders::{self, INSTANCE_BYTES, MESH_VERTEX_BYTES};

/// A mesh left unused for this many frames is dropped from the GPU.
const MESH_EVICTION_FRAMES: u64 = 120;

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    last_used_frame: u64,
}

/// One draw call: a mesh and a range of consecutive instances.
struct Batch {
    mesh_id: u64,
    instances: Range<u32>,
}

/// The opaque and the translucent pipeline of one colour target.
struct MeshPipelines {
    opaque: wgpu::RenderPipeline,
    translucent: wgpu::RenderPipeline,
}

/// The meshes' shader, pipelines, GPU meshes, instances and this frame's draw batches.
pub(super) struct MeshPass {
    gpu: PassGpu,
    pipelines: HashMap<(wgpu::TextureFormat, u32), MeshPipelines>,
    meshes: HashMap<u64, GpuMesh>,
    instance_buffer: Option<wgpu::Buffer>,
    opaque: Vec<Batch>,
    translucent: Vec<Batch>,
}

impl MeshPass {
    /// The shader module on `device`, drawing with the renderer's pipeline `layout` (its
    /// frame uniform); pipelines come with the first frame of a format.
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::PipelineLayout,
    ) -> Self {
        Self {
            gpu: PassGpu::new(device, queue, layout, &shaders::MESH),
            pipelines: HashMap::new(),
            meshes: HashMap::new(),
            instance_buffer: None,
            opaque: Vec::new(),
            translucent: Vec::new(),
        }
    }

    /// Number of meshes held on the GPU.
    pub(super) fn meshes_on_gpu(&self) -> usize {
        self.meshes.len()
    }

    /// Makes the pipelines of the target on first use, uploads the scene's new meshes and
    /// writes its instances (through the queue: effective at the next submit).
    pub(super) fn prepare(
        &mut self,
        scene: &Scene,
        camera: &OrbitCamera,
        key: (wgpu::TextureFormat, u32),
        frame: u64,
    ) {
        if !self.pipelines.contains_key(&key) {
            let pipelines = self.create_pipelines(key.0, key.1);
            self.pipelines.insert(key, pipelines);
        }
        self.upload_meshes(scene, frame);
        self.write_instances(scene, camera);
    }

    /// Draws the opaque instances (the frame's bind group set).
    pub(super) fn draw_opaque(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        key: (wgpu::TextureFormat, u32),
    ) {
        if let Some(p) = self.pipelines.get(&key) {
            self.draw_batches(pass, &p.opaque, &self.opaque);
        }
    }

    /// Draws the translucent instances, far to near.
    pub(super) fn draw_translucent(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        key: (wgpu::TextureFormat, u32),
    ) {
        if let Some(p) = self.pipelines.get(&key) {
            self.draw_batches(pass, &p.translucent, &self.translucent);
        }
    }

    /// Drops the meshes no instance used for [`MESH_EVICTION_FRAMES`] frames.
    pub(super) fn evict(&mut self, frame: u64) {
        self.meshes
            .retain(|_, mesh| frame - mesh.last_used_frame <= MESH_EVICTION_FRAMES);
    }

    fn draw_batches(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        batches: &[Batch],
    ) {
        let Some(instances) = &self.instance_buffer else {
            return;
        };
        if batches.is_empty() {
            return;
        }
        pass.set_vertex_buffer(1, instances.slice(..));
        pass.set_pipeline(pipeline);
        for batch in batches {
            if let Some(mesh) = self.meshes.get(&batch.mesh_id) {
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, batch.instances.clone());
            }
        }
    }

    fn create_pipelines(&self, format: wgpu::TextureFormat, sample_count: u32) -> MeshPipelines {
        let buffers = [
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
        let target = self.gpu.target(format, sample_count);
        let triangles = wgpu::PrimitiveTopology::TriangleList;
        MeshPipelines {
            opaque: target.create(&PipelineKind {
                label: "opaque meshes",
                module: &self.gpu.module,
                buffers: &buffers,
                topology: triangles,
                // Both sides: URDF meshes do not always wind consistently.
                cull_mode: None,
                blend: None,
                depth_write: true,
            }),
            translucent: target.create(&PipelineKind {
                label: "translucent meshes",
                module: &self.gpu.module,
                buffers: &buffers,
                topology: triangles,
                cull_mode: Some(wgpu::Face::Back),
                blend: Some(GHOST_BLEND),
                depth_write: false,
            }),
        }
    }

    fn upload_meshes(&mut self, scene: &Scene, frame: u64) {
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
            let buffer = |label, contents: &[u8], usage| {
                self.gpu
                    .device
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(label),
                        contents,
                        usage,
                    })
            };
            let vertices = buffer("mesh vertices", &vertex_bytes, wgpu::BufferUsages::VERTEX);
            let indices = buffer("mesh indices", &index_bytes, wgpu::BufferUsages::INDEX);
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
    /// instance buffer, keeping the draw batches of each.
    fn write_instances(&mut self, scene: &Scene, camera: &OrbitCamera) {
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
        self.opaque.clear();
        self.translucent.clear();
        let mut index = 0_u32;
        for instance in &opaque {
            push_instance(&mut bytes, instance);
            match self.opaque.last_mut() {
                Some(batch) if batch.mesh_id == instance.mesh.id() => batch.instances.end += 1,
                _ => self.opaque.push(Batch {
                    mesh_id: instance.mesh.id(),
                    instances: index..index + 1,
                }),
            }
            index += 1;
        }
        for (_, instance) in &translucent {
            push_instance(&mut bytes, instance);
            self.translucent.push(Batch {
                mesh_id: instance.mesh.id(),
                instances: index..index + 1,
            });
            index += 1;
        }
        if !bytes.is_empty() {
            let buffer = grow_buffer(
                &self.gpu.device,
                &mut self.instance_buffer,
                bytes.len() as u64,
                wgpu::BufferUsages::VERTEX,
                "instances",
            );
            self.gpu.queue.write_buffer(buffer, 0, &bytes);
        }
    }
}

/// Appends one instance's data: `world_from_mesh` with scale (4 columns), the normal matrix
/// (3 columns padded to vec4), and the linear colour.
fn push_instance(bytes: &mut Vec<u8>, instance: &Instance) {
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
