//! Raw bytes as a mesh file (STL, Collada, OBJ by name): the reader returns triangles or an
//! error, never panics, hangs or allocates beyond its stated bounds.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_kin::mesh_file::parse_mesh_bytes;

fuzz_target!(|data: &[u8]| {
    for name in ["mesh.stl", "mesh.dae", "mesh.obj"] {
        if let Ok(mesh) = parse_mesh_bytes(data, name) {
            let n = mesh.triangle_count();
            assert!(n <= lv5150_kin::MAX_MESH_TRIANGLES);
            // Hull points of whatever was read stay bounded too.
            let points: Vec<_> = mesh
                .scaled_points(&nalgebra::Vector3::new(1.0, 1.0, 1.0))
                .collect();
            let hull = lv5150_kin::hull_support_points(&points);
            assert!(hull.len() <= points.len());
            if points.len() > lv5150_kin::HULL_POINT_BUDGET {
                assert!(hull.len() <= lv5150_kin::HULL_DIRECTIONS);
            }
        }
    }
});
