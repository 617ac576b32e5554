// Unlit line segments (grid, axes, trails, markers), drawn with the line-list topology.

// `struct Frame`, `frame`, `encode_srgb` and `target_color` are in common/frame.wgsl.

struct VertexIn {
    @location(0) position_in_world: vec3<f32>,
    // Linear-light RGB and alpha.
    @location(1) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(vertex: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip_position = frame.clip_from_world * vec4<f32>(vertex.position_in_world, 1.0);
    out.color = vertex.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return target_color(in.color.rgb, in.color.a);
}
