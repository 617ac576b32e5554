// Lit mesh instances: Lambert + ambient + a small Blinn-Phong highlight, lit on both sides.
// Used by the opaque pipeline and, with blending and no depth writes, by the ghost pipeline.

// A translucent instance (a ghost) is drawn as if this fraction of its distance farther from
// the eye: the same pixels (the point moves along its ray), but where a ghost surface
// coincides with an opaque one (a link the ghost shares with the solid arm, a round part
// turned about its axis) the opaque surface wins the depth test instead of speckling. At 1 m
// that is 2 mm, far above the depth buffer's resolution and below what a person tells apart.
const GHOST_DEPTH_PUSH: f32 = 0.002;

// `struct Frame`, `frame`, `encode_srgb` and `target_color` are in common/frame.wgsl.

struct VertexIn {
    @location(0) position_in_mesh: vec3<f32>,
    @location(1) normal_in_mesh: vec3<f32>,
};

struct InstanceIn {
    @location(2) world_from_mesh_0: vec4<f32>,
    @location(3) world_from_mesh_1: vec4<f32>,
    @location(4) world_from_mesh_2: vec4<f32>,
    @location(5) world_from_mesh_3: vec4<f32>,
    @location(6) normal_from_mesh_0: vec4<f32>,
    @location(7) normal_from_mesh_1: vec4<f32>,
    @location(8) normal_from_mesh_2: vec4<f32>,
    // Linear-light RGB and alpha.
    @location(9) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) position_in_world: vec3<f32>,
    @location(1) normal_in_world: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(vertex: VertexIn, instance: InstanceIn) -> VertexOut {
    let world_from_mesh = mat4x4<f32>(
        instance.world_from_mesh_0,
        instance.world_from_mesh_1,
        instance.world_from_mesh_2,
        instance.world_from_mesh_3,
    );
    let normal_from_mesh = mat3x3<f32>(
        instance.normal_from_mesh_0.xyz,
        instance.normal_from_mesh_1.xyz,
        instance.normal_from_mesh_2.xyz,
    );
    let position_in_world = world_from_mesh * vec4<f32>(vertex.position_in_mesh, 1.0);
    var out: VertexOut;
    var drawn_at = position_in_world.xyz;
    if instance.color.a < 1.0 {
        drawn_at = frame.eye_in_world.xyz + (drawn_at - frame.eye_in_world.xyz) * (1.0 + GHOST_DEPTH_PUSH);
    }
    out.clip_position = frame.clip_from_world * vec4<f32>(drawn_at, 1.0);
    out.position_in_world = position_in_world.xyz;
    out.normal_in_world = normal_from_mesh * vertex.normal_in_mesh;
    out.color = instance.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let to_eye = normalize(frame.eye_in_world.xyz - in.position_in_world);
    var n = normalize(in.normal_in_world);
    // Light the side that faces the eye, whatever the triangle's winding.
    if dot(n, to_eye) < 0.0 {
        n = -n;
    }
    let to_light = normalize(frame.towards_light_in_world.xyz);
    let n_dot_l = max(dot(n, to_light), 0.0);
    let diffuse = n_dot_l * frame.towards_light_in_world.w;
    let half_way = normalize(to_light + to_eye);
    let lit = select(0.0, 1.0, n_dot_l > 0.0);
    let specular = lit * frame.shading.y * pow(max(dot(n, half_way), 0.0), frame.shading.z);
    let rgb = in.color.rgb * (frame.shading.x + diffuse) + vec3<f32>(specular);
    return target_color(rgb, in.color.a);
}
