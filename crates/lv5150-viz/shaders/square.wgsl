// Unlit flat squares (a reachability map's voxels), one instance a square, six vertices
// (two triangles) made from the vertex index: no vertex buffer. The colour is exactly the
// instance's, whatever the light, so that a legend can name it.

// `struct Frame`, `frame`, `encode_srgb` and `target_color` are in common/frame.wgsl.

struct InstanceIn {
    // xyz: the square's centre, world frame (m).
    @location(0) centre_in_world: vec4<f32>,
    // xyz: half of one edge, world frame (m).
    @location(1) half_u_in_world: vec4<f32>,
    // xyz: half of the other edge, world frame (m).
    @location(2) half_v_in_world: vec4<f32>,
    // Linear-light RGB and alpha.
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, instance: InstanceIn) -> VertexOut {
    // Corners (-1,-1) (1,-1) (1,1), (-1,-1) (1,1) (-1,1).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0),
        vec2<f32>(1.0, -1.0),
        vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0),
        vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, 1.0),
    );
    let c = corners[vertex % 6u];
    let p = instance.centre_in_world.xyz + c.x * instance.half_u_in_world.xyz
        + c.y * instance.half_v_in_world.xyz;
    var out: VertexOut;
    out.clip_position = frame.clip_from_world * vec4<f32>(p, 1.0);
    out.color = instance.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return target_color(in.color.rgb, in.color.a);
}
