// Shared by every shader: `src/shaders.rs` puts this text before each of them. The per-frame
// uniform (its layout is `FrameUniform` in src/renderer.rs; a test checks the size) and the
// colour written to the target.

struct Frame {
    clip_from_world: mat4x4<f32>,
    eye_in_world: vec4<f32>,
    // xyz: unit direction towards the light, world frame; w: directional intensity.
    towards_light_in_world: vec4<f32>,
    // x: ambient, y: specular intensity, z: shininess, w: 1 to sRGB-encode the output.
    shading: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

fn encode_srgb(linear: vec3<f32>) -> vec3<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

// The colour a fragment writes: linear light, sRGB-encoded when the target is not an sRGB
// format (`frame.shading.w`).
fn target_color(rgb: vec3<f32>, alpha: f32) -> vec4<f32> {
    if frame.shading.w > 0.5 {
        return vec4<f32>(encode_srgb(rgb), alpha);
    }
    return vec4<f32>(rgb, alpha);
}

