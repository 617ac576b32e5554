// Unlit flat squares (a reachability map's voxels), one instance a square, six vertices
// (two triangles) made from the vertex index: no vertex buffer. The colour is exactly the
// instance's, whatever the light, so that a legend can name it.

// Per-frame data. Keep in sync with mesh.wgsl and `FrameUniform` in src/renderer.rs.
struct Frame {
    clip_from_world: mat4x4<f32>,
    eye_in_world: vec4<f32>,
    towards_light_in_world: vec4<f32>,
    // w: 1 to sRGB-encode the output.
    shading: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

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

fn encode_srgb(linear: vec3<f32>) -> vec3<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var rgb = in.color.rgb;
    if frame.shading.w > 0.5 {
        rgb = encode_srgb(rgb);
    }
    return vec4<f32>(rgb, in.color.a);
}
