//! Raw bytes as a mesh file (STL, Collada, OBJ by name): the reader returns triangles or an
//! error, never panics, hangs or allocates beyond its stated bounds; what is read satisfies
//! `check_mesh`. (Generated Collada: `collada_structured`.)
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_kin::mesh_file::parse_mesh_bytes;

fuzz_target!(|data: &[u8]| {
    for name in ["mesh.stl", "mesh.dae", "mesh.obj"] {
        if let Ok(mesh) = parse_mesh_bytes(data, name) {
            lv5150_fuzz::check_mesh(&mesh);
        }
    }
});
