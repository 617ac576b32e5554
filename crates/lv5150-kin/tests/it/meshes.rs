//! Hostile STL files for `collision::stl_points` (the convex hulls of collision meshes):
//! truncated, giant, NaN vertices, counts and facets that do not add up. Each gives a clear
//! error or a bounded load. The files are written at test time, not committed.
//!
//! Bounds: a file larger than `MAX_MESH_BYTES` (64 MiB) is refused from its size before a
//! byte is read, so a binary STL holds at most (64 MiB − 84) / 50 ≈ 1.34 million triangles
//! and an ASCII one fewer; more than `MAX_MESH_TRIANGLES` (2 million) is refused as well.
//! Every vertex must be finite and within `MAX_LENGTH` (1 km) after scaling.

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use lv5150_kin::mesh_file::MAX_MESH_BYTES;
use lv5150_kin::{ModelError, stl_points};
use nalgebra::Vector3;

/// A file in the temporary folder, removed when dropped.
struct TempFile(PathBuf);

impl TempFile {
    fn new(name: &str, bytes: &[u8]) -> TempFile {
        static N: AtomicUsize = AtomicUsize::new(0);
        let path = std::env::temp_dir().join(format!(
            "lv5150-mesh-{}-{}-{name}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::write(&path, bytes).unwrap();
        TempFile(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A binary STL of `triangles`, with the header's count `count`.
fn binary_stl(count: u32, triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&count.to_le_bytes());
    for t in triangles {
        b.extend_from_slice(&[0u8; 12]); // normal
        for v in t {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

fn tetrahedron() -> Vec<[[f32; 3]; 3]> {
    let p = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    vec![
        [p[0], p[2], p[1]],
        [p[0], p[1], p[3]],
        [p[0], p[3], p[2]],
        [p[1], p[2], p[3]],
    ]
}

fn load(file: &TempFile) -> Result<Vec<nalgebra::Point3<f64>>, ModelError> {
    stl_points("link", &file.0, &Vector3::new(0.01, 0.01, 0.01))
}

fn refused(file: &TempFile, needle: &str) {
    match load(file) {
        Err(e @ ModelError::InvalidCollisionShape { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains(needle) && msg.contains("link"),
                "expected '{needle}' in: {msg}"
            );
        }
        other => panic!("expected an error with '{needle}', got {other:?}"),
    }
}

#[test]
fn a_valid_mesh_loads_scaled() {
    let f = TempFile::new("ok.stl", &binary_stl(4, &tetrahedron()));
    let points = load(&f).unwrap();
    assert_eq!(points.len(), 4);
    assert!(points.iter().any(|p| (p.x - 0.01).abs() < 1e-12));
}

#[test]
fn truncated_files_are_refused() {
    let full = binary_stl(4, &tetrahedron());
    for cut in [0, 10, 80, 83, 84 + 25, full.len() - 1] {
        let f = TempFile::new("cut.stl", &full[..cut]);
        assert!(load(&f).is_err(), "cut at {cut}: {:?}", load(&f));
    }
    let ascii = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n";
    let f = TempFile::new("cut_ascii.stl", ascii.as_bytes());
    refused(&f, "not a readable STL");
}

#[test]
fn a_triangle_count_beyond_the_file_is_refused_without_allocating_for_it() {
    // The header claims 4 294 967 295 triangles (200 GB); the file holds four. Refused as
    // unreadable, and quickly: nothing is reserved for the claimed count.
    let f = TempFile::new("count.stl", &binary_stl(u32::MAX, &tetrahedron()));
    let t = std::time::Instant::now();
    assert!(load(&f).is_err());
    assert!(t.elapsed().as_secs_f64() < 5.0);
    // A count smaller than the data: trailing bytes are not triangles.
    let f = TempFile::new("short_count.stl", &binary_stl(2, &tetrahedron()));
    if let Ok(points) = load(&f) {
        assert!(points.len() <= 4);
    }
}

#[test]
fn nan_and_huge_vertices_are_refused() {
    for bad in [f32::NAN, f32::INFINITY, -f32::INFINITY] {
        let mut t = tetrahedron();
        t[2][1][0] = bad;
        let f = TempFile::new("nan.stl", &binary_stl(4, &t));
        refused(&f, "not finite");
        let ascii = format!(
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex {bad} 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n"
        );
        let f = TempFile::new("nan_ascii.stl", ascii.as_bytes());
        assert!(load(&f).is_err(), "{bad}");
    }
    // Finite in f32 but beyond 1 km once scaled.
    let mut t = tetrahedron();
    t[0][0][0] = 1e30;
    let f = TempFile::new("huge.stl", &binary_stl(4, &t));
    refused(&f, "too large");
}

#[test]
fn facets_that_are_not_triangles_are_refused() {
    // STL stores each triangle's vertices inline, so there is no index to be out of range;
    // the loader still checks every face index against the vertex count. The file-level
    // equivalents are facets with too few or too many vertices.
    for n in [2, 4] {
        let mut s = String::from("solid t\nfacet normal 0 0 1\nouter loop\n");
        for i in 0..n {
            s.push_str(&format!("vertex {i} 0 0\n"));
        }
        s.push_str("endloop\nendfacet\nendsolid t\n");
        let f = TempFile::new("facet.stl", s.as_bytes());
        refused(&f, "not a readable STL");
    }
    let f = TempFile::new("garbage.stl", b"solid \xff\xfe not an stl at all");
    assert!(load(&f).is_err());
}

#[test]
fn files_larger_than_the_bound_are_refused_from_their_size() {
    // A sparse file: 64 MiB + 1 byte on paper, nothing on the disk, never read.
    let f = TempFile::new("giant.stl", b"");
    let file = std::fs::OpenOptions::new().write(true).open(&f.0).unwrap();
    file.set_len(MAX_MESH_BYTES + 1).unwrap();
    drop(file);
    let t = std::time::Instant::now();
    refused(&f, "more than the");
    assert!(t.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn a_large_mesh_within_the_bounds_loads() {
    // 100 000 triangles (5 MB), all on a grid: a bounded load with every vertex kept once.
    let n = 100_000u32;
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&n.to_le_bytes());
    for i in 0..n {
        let (x, y) = ((i % 1000) as f32, (i / 1000) as f32);
        b.extend_from_slice(&[0u8; 12]);
        for v in [[x, y, 0.0], [x + 1.0, y, 0.0], [x, y + 1.0, 1.0]] {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    let f = TempFile::new("large.stl", &b);
    let points = load(&f).unwrap();
    assert!(points.len() <= 3 * n as usize && points.len() > n as usize);
}

/// Near the byte bound: 1.3 million triangles (65 MB would be refused; this is 62 MiB).
/// Slow in a debug build, so run it on request:
/// `cargo test --release -p lv5150-kin --test it meshes -- --ignored --nocapture`.
#[test]
#[ignore = "writes and parses a 62 MiB mesh"]
fn a_mesh_at_the_byte_bound_loads_in_bounded_time() {
    let n = 1_300_000u32;
    let path = TempFile::new("bound.stl", b"");
    {
        let mut w = std::io::BufWriter::new(std::fs::File::create(&path.0).unwrap());
        w.write_all(&[0u8; 80]).unwrap();
        w.write_all(&n.to_le_bytes()).unwrap();
        for i in 0..n {
            let (x, y) = ((i % 1000) as f32, (i / 1000) as f32);
            w.write_all(&[0u8; 12]).unwrap();
            for v in [[x, y, 0.0], [x + 1.0, y, 0.0], [x, y + 1.0, 1.0]] {
                for c in v {
                    w.write_all(&c.to_le_bytes()).unwrap();
                }
            }
            w.write_all(&[0u8; 2]).unwrap();
        }
    }
    let t = std::time::Instant::now();
    let points = load(&path).unwrap();
    println!(
        "{} triangles, {} vertices in {:.2} s",
        n,
        points.len(),
        t.elapsed().as_secs_f64()
    );
}
