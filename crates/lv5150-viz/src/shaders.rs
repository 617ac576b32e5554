//! The WGSL sources, embedded from `shaders/*.wgsl`, each after the prelude every shader
//! shares, `shaders/common/frame.wgsl` (the per-frame uniform and the colour written to the
//! target): WGSL has no includes, so the text is joined here, once, at compile time.

/// A named WGSL shader source.
#[derive(Clone, Copy, Debug)]
pub struct ShaderSource {
    /// File name under the crate's `shaders/` folder.
    pub file_name: &'static str,
    /// The WGSL text: [`PRELUDE`], then the file's.
    pub wgsl: &'static str,
}

/// What every shader starts with: `shaders/common/frame.wgsl`.
pub const PRELUDE: &str = include_str!("../shaders/common/frame.wgsl");

/// Lit mesh instances (opaque and translucent pipelines).
pub const MESH: ShaderSource = ShaderSource {
    file_name: "mesh.wgsl",
    wgsl: concat!(
        include_str!("../shaders/common/frame.wgsl"),
        include_str!("../shaders/mesh.wgsl")
    ),
};

/// Unlit line segments.
pub const LINE: ShaderSource = ShaderSource {
    file_name: "line.wgsl",
    wgsl: concat!(
        include_str!("../shaders/common/frame.wgsl"),
        include_str!("../shaders/line.wgsl")
    ),
};

/// Unlit flat squares (a reachability map's voxels).
pub const SQUARE: ShaderSource = ShaderSource {
    file_name: "square.wgsl",
    wgsl: concat!(
        include_str!("../shaders/common/frame.wgsl"),
        include_str!("../shaders/square.wgsl")
    ),
};

/// Every shader the renderer uses; the validation test checks that this matches the folder.
pub const ALL: [ShaderSource; 3] = [MESH, LINE, SQUARE];

/// Size in bytes of the per-frame uniform (`struct Frame`) every shader declares.
pub const FRAME_UNIFORM_BYTES: u64 = 64 + 3 * 16;

/// Bytes per mesh vertex: position and normal, three `f32` each.
pub const MESH_VERTEX_BYTES: u64 = 6 * 4;

/// Bytes per instance: `world_from_mesh` (4 × vec4), the normal matrix (3 × vec4), colour.
pub const INSTANCE_BYTES: u64 = (4 + 3 + 1) * 16;

/// Bytes per line vertex: position (3 `f32`) and colour (4 `f32`).
pub const LINE_VERTEX_BYTES: u64 = 7 * 4;

/// Bytes per square instance: centre, two half edges (each a `vec4`) and colour.
pub const SQUARE_BYTES: u64 = 4 * 16;
