//! Times the hulls of a collision model whose links name one mesh file 503 times (with the
//! Lab-Volt's nine primitives, `MAX_SHAPES` = 512 shapes), each reference at its own origin
//! (issue 25, item 9: 10.7 s when every reference was re-read and re-hulled). The model is
//! rebuilt from its plain data (`CollisionModel::from_spec`, what unpickling an arm does, and
//! the shape stage of `from_urdf` without its pair sampling) twice in one run: with the 503
//! references' points equal (one hull, shared) and, as the in-run baseline, with each
//! reference's points moved by its own 1e-12 m (503 hulls: what each reference cost before).
//! `cargo run --release -p lv5150-kin --example mesh_references -- [REFERENCES] [RINGS]`
//! (a UV sphere of RINGS × 2·RINGS quads, 4·RINGS² triangles; default 503 and 24).

#![allow(
    clippy::unwrap_used,
    reason = "an example set up wrongly should stop loudly"
)]
#![allow(
    clippy::cast_possible_truncation,
    reason = "the STL stores f32 vertices"
)]

use std::io::Write as _;
use std::time::Instant;

use lv5150_kin::{CollisionModel, CollisionSpec, LinkShape, PairSet, Shape, hull_support_points};
use nalgebra::{Isometry3, Vector3};
/// A binary STL of a UV sphere of radius 2 cm.
fn sphere_stl(rings: usize) -> Vec<u8> {
    let point = |i: usize, j: usize| {
        let (t, p) = (
            std::f64::consts::PI * i as f64 / rings as f64,
            std::f64::consts::PI * j as f64 / rings as f64,
        );
        [
            0.02 * t.sin() * p.cos(),
            0.02 * t.sin() * p.sin(),
            0.02 * t.cos(),
        ]
        .map(|v| v as f32)
    };
    let mut triangles = Vec::new();
    for i in 0..rings {
        for j in 0..2 * rings {
            let (a, b, c, d) = (
                point(i, j),
                point(i + 1, j),
                point(i + 1, j + 1),
                point(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&u32::try_from(triangles.len()).unwrap().to_le_bytes());
    for t in &triangles {
        out.extend_from_slice(&[0u8; 12]);
        for v in t {
            for c in v {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

fn main() {
    let mut args = std::env::args().skip(1);
    let references: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(503);
    let rings: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(24);
    let dir = std::env::temp_dir().join(format!("lv5150-mesh-references-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("part.stl");
    std::fs::File::create(&file)
        .unwrap()
        .write_all(&sphere_stl(rings))
        .unwrap();
    let begin = Instant::now();
    let points =
        hull_support_points(&lv5150_kin::stl_points("part", &file, &Vector3::repeat(1.0)).unwrap());
    let read = begin.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    let spec = |moved: bool| CollisionSpec {
        shapes: (0..references)
            .map(|r| {
                let d = if moved { 1e-12 * r as f64 } else { 0.0 };
                LinkShape {
                    link: ["upper_arm", "forearm"][r % 2].into(),
                    frame: 2 + r % 2,
                    frame_from_shape: Isometry3::translation(
                        0.2 * r as f64 / references as f64,
                        0.0,
                        0.0,
                    ),
                    shape: Shape::ConvexHull {
                        points: points.iter().map(|p| p + Vector3::repeat(d)).collect(),
                    },
                }
            })
            .collect(),
        table: true,
        obstacles: Vec::new(),
        margin: 0.0,
        pairs: PairSet::default(),
    };
    let time = |spec: &CollisionSpec| {
        let begin = Instant::now();
        CollisionModel::from_spec(spec).unwrap();
        begin.elapsed().as_secs_f64()
    };
    let (shared, apart) = (spec(false), spec(true));
    // Each twice, the better kept (the machine is shared).
    let one = time(&shared).min(time(&shared));
    let each = time(&apart).min(time(&apart));
    println!(
        "{references} references to one {}-triangle STL ({} hull points): read and reduced once \
         {read:.4} s; hulls: one shared {one:.4} s, one per reference {each:.4} s, ratio {:.1}",
        4 * rings * rings,
        points.len(),
        each / one
    );
}
