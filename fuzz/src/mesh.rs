//! The invariants of a mesh file that was read.

use lv5150_kin::mesh_file::MeshData;

/// A mesh read from any file: within the triangle bound, every part's indices in range and
/// by triangles, vertices finite, one normal per vertex or none, colours in 0..=1; the hull
/// of its points bounded too.
pub fn check_mesh(mesh: &MeshData) {
    assert!(mesh.triangle_count() <= lv5150_kin::mesh_file::MAX_MESH_TRIANGLES);
    assert!(!mesh.parts.is_empty());
    for part in &mesh.parts {
        let n = part.positions.len();
        assert!(part.indices.len() % 3 == 0 && !part.indices.is_empty());
        assert!(part.indices.iter().all(|&i| (i as usize) < n));
        assert!(part.positions.iter().flatten().all(|c| c.is_finite()));
        assert!(part.normals.is_empty() || part.normals.len() == n);
        assert!(part.normals.iter().flatten().all(|c| c.is_finite()));
        if let Some(c) = part.rgba {
            assert!(c.iter().all(|v| (0.0..=1.0).contains(v)));
        }
    }
    let points: Vec<_> = mesh
        .scaled_points(&nalgebra::Vector3::new(1.0, 1.0, 1.0))
        .collect();
    let hull = lv5150_kin::hull_support_points(&points);
    assert!(hull.len() <= points.len());
    if points.len() > lv5150_kin::limits::HULL_POINT_BUDGET {
        assert!(hull.len() <= lv5150_kin::limits::HULL_DIRECTIONS);
    }
}
