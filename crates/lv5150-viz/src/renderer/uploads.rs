//! What a frame writes to the GPU before the draw: the frame uniform (camera and light),
//! new meshes (and the eviction of unused ones), the instances batched by mesh, the lines.

use std::ops::Range;

use wgpu::util::DeviceExt as _;

use super::Renderer;
use crate::camera::OrbitCamera;
use crate::convert::{mat4_to_f32, push_f32s, to_f32};
use crate::mesh::Mesh;
use crate::scene::{Instance, Scene};

/// A mesh left unused for this many frames is dropped from the GPU.
pub(super) const MESH_EVICTION_FRAMES: u64 = 120;

pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    pub(super) last_used_frame: u64,
}

/// One draw call: a mesh and a range of consecutive instances.
pub(super) struct Batch {
    pub(super) mesh_id: u64,
    pub(super) instances: Range<u32>,
}

impl Renderer {
    pub(super) fn write_frame_uniform(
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

    pub(super) fn upload_meshes(&mut self, scene: &Scene) {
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
    pub(super) fn write_instances(
        &mut self,
        scene: &Scene,
        camera: &OrbitCamera,
    ) -> (Vec<Batch>, Vec<Batch>) {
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
    pub(super) fn write_lines(&mut self, scene: &Scene) -> u32 {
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
