//! The hulls of shapes with the same points are made once and shared (issue 25, item 9: a
//! model of 512 references to one mesh file re-hulled it 512 times).

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use super::{CollisionModel, LinkShape, Shape};
use crate::arm::Arm;

/// The parry shapes of every part, by link, in the order given.
fn parts(model: &CollisionModel) -> Vec<(String, Vec<parry3d_f64::shape::SharedShape>)> {
    model
        .bodies
        .iter()
        .map(|b| {
            (
                b.name.clone(),
                b.parts.iter().map(|(_, s)| s.clone()).collect(),
            )
        })
        .collect()
}

fn hull(scale: f64) -> Shape {
    Shape::ConvexHull {
        points: [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ]
        .iter()
        .map(|p| Point3::from(Vector3::from(*p) * scale))
        .collect(),
    }
}

#[test]
fn shapes_with_the_same_points_share_one_hull() {
    let shape = |link: &str, frame: usize, x: f64, shape: Shape| LinkShape {
        link: link.into(),
        frame,
        frame_from_shape: Isometry3::translation(x, 0.0, 0.0),
        shape,
    };
    let shapes = [
        shape("upper", 2, 0.0, hull(0.01)),
        shape("upper", 2, 0.05, hull(0.01)),
        shape("upper", 2, 0.1, hull(0.02)),
        shape("fore", 3, 0.0, hull(0.01)),
        shape("fore", 3, 0.05, Shape::Sphere { radius: 0.01 }),
    ];
    let model = CollisionModel::new(&Arm::lab_volt_5150(), &shapes, false).unwrap();
    let p = parts(&model);
    let (upper, fore) = (&p[0].1, &p[1].1);
    assert!(Arc::ptr_eq(&upper[0].0, &upper[1].0));
    assert!(Arc::ptr_eq(&upper[0].0, &fore[0].0), "across links too");
    assert!(
        !Arc::ptr_eq(&upper[0].0, &upper[2].0),
        "other points, another hull"
    );
    // The rebuilt model (from its plain data) shares them the same way.
    let back = CollisionModel::from_spec(model.spec()).unwrap();
    let q = parts(&back);
    assert!(Arc::ptr_eq(&q[0].1[0].0, &q[1].1[0].0));
}

/// A binary STL of a tetrahedron with 1 cm edges along the axes.
fn tetrahedron_stl() -> Vec<u8> {
    let v = [
        [0.0f32, 0.0, 0.0],
        [0.01, 0.0, 0.0],
        [0.0, 0.01, 0.0],
        [0.0, 0.0, 0.01],
    ];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&4u32.to_le_bytes());
    for f in faces {
        out.extend_from_slice(&[0u8; 12]);
        for i in f {
            v[i].iter()
                .for_each(|c| out.extend_from_slice(&c.to_le_bytes()));
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

#[cfg(feature = "urdf")]
#[test]
fn a_mesh_named_by_many_links_is_hulled_once_per_scale() {
    let dir = std::env::temp_dir().join(format!("lv5150-hull-cache-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("part.stl"), tetrahedron_stl()).unwrap();
    let base = include_str!("../../../../assets/lv5150/lv5150.urdf");
    let reference = |x: f64, scale: &str| {
        format!(
            r#"<collision><origin xyz="{x} 0 0"/><geometry><mesh filename="part.stl" scale="{scale}"/></geometry></collision>"#
        )
    };
    let mut urdf = base.to_owned();
    for link in ["upper_arm", "forearm"] {
        let extra: String = (0..20)
            .map(|k| reference(0.01 * f64::from(k), if k < 15 { "1 1 1" } else { "2 2 2" }))
            .collect();
        let open = format!("<link name=\"{link}\">");
        urdf = urdf.replacen(&open, &format!("{open}{extra}"), 1);
    }
    let path = dir.join("many.urdf");
    std::fs::write(&path, urdf).unwrap();
    let model = crate::urdf::load_urdf(&path, &crate::urdf::UrdfOptions::default()).unwrap();
    let collision = CollisionModel::from_urdf(&model, true).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let mut distinct: Vec<parry3d_f64::shape::SharedShape> = Vec::new();
    let mut meshes = 0;
    for (link, shapes) in parts(&collision) {
        for s in shapes {
            if s.as_convex_polyhedron().is_none() {
                continue;
            }
            meshes += 1;
            if !distinct.iter().any(|d| Arc::ptr_eq(&d.0, &s.0)) {
                distinct.push(s);
            }
            assert!(link == "upper_arm" || link == "forearm", "{link}");
        }
    }
    assert_eq!((meshes, distinct.len()), (40, 2), "one hull for each scale");
}
