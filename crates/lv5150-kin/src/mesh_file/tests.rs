//! The formats read, and a corpus of broken files written here (never copied from
//! elsewhere): each gives a clear message naming the file.

use super::*;

/// A binary STL of `triangles`, the header claiming `count`.
fn binary_stl(count: u32, triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0_u8; 80];
    b.extend_from_slice(&count.to_le_bytes());
    for t in triangles {
        b.extend_from_slice(&[0_u8; 12]);
        for c in t.iter().flatten() {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(&[0_u8; 2]);
    }
    b
}

const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

/// A Collada file: one triangle in millimetres, moved 10 mm along x by its node, red.
fn collada(geometry_url: &str, triangle_count: &str) -> String {
    format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.001" name="millimeter"/><up_axis>Z_UP</up_axis></asset>
  <library_effects><effect id="red-fx"><profile_COMMON><technique sid="t"><phong>
<diffuse><color>0.8 0.1 0.1 1</color></diffuse>
  </phong></technique></profile_COMMON></effect></library_effects>
  <library_materials><material id="red" name="red"><instance_effect url="#red-fx"/></material></library_materials>
  <library_geometries><geometry id="tri" name="tri"><mesh>
<source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 100 0 0 0 100 0</float_array>
  <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
    <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
  </accessor></technique_common></source>
<vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
<triangles material="mat" count="{triangle_count}"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n">
<translate>10 0 0</translate>
<instance_geometry url="{geometry_url}"><bind_material><technique_common>
  <instance_material symbol="mat" target="#red"/>
</technique_common></bind_material></instance_geometry>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>"##
    )
}

fn refused(bytes: &[u8], name: &str, needle: &str) {
    match parse_mesh_bytes(bytes, name) {
        Err(e @ ModelError::MeshFile { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains(needle) && msg.contains(name),
                "expected '{needle}' in: {msg}"
            );
        }
        other => panic!("{name}: expected an error with '{needle}', got {other:?}"),
    }
}

#[test]
fn stl_binary_and_ascii_load() {
    let data = parse_mesh_bytes(&binary_stl(1, &[TRIANGLE]), "t.stl").unwrap();
    assert_eq!(data.triangle_count(), 1);
    let p = data.parts[0].positions[1];
    assert!((p[0] - 1.0).abs() < 1e-9 && p[1].abs() < 1e-9 && p[2].abs() < 1e-9);
    let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                 vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let data = parse_mesh_bytes(ascii.as_bytes(), "T.STL").unwrap();
    assert_eq!(data.triangle_count(), 1);
}

#[test]
fn ascii_stl_with_white_space_a_bom_or_a_utf8_name_loads() {
    // Issue 25, item 9: these were taken for binary ("claims 1953654134 triangles").
    let body = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                vertex 0 1 0\nendloop\nendfacet\n";
    let padded = format!("solid t\n{}endsolid t\n", body.repeat(4));
    for text in [
        format!("  \n\t{padded}"),
        format!("\u{feff}{padded}"),
        format!(
            "solid r\u{f4}bot \u{2014} bras\n{}endsolid\n",
            body.repeat(4)
        ),
    ] {
        let data = parse_mesh_bytes(text.as_bytes(), "ascii.stl")
            .unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(data.triangle_count(), 4, "{text:?}");
    }
    // A binary STL whose header begins with "solid" is still binary (its size says so).
    let mut binary = binary_stl(1, &[TRIANGLE]);
    binary[..5].copy_from_slice(b"solid");
    assert_eq!(
        parse_mesh_bytes(&binary, "bin.stl")
            .unwrap()
            .triangle_count(),
        1
    );
}

#[test]
fn collada_applies_its_node_transform_unit_and_colour() {
    let data = parse_mesh_bytes(collada("#tri", "1").as_bytes(), "t.dae").unwrap();
    assert_eq!(data.triangle_count(), 1);
    let part = &data.parts[0];
    let xs: Vec<f32> = part.positions.iter().map(|p| p[0]).collect();
    // 0 and 100 mm, moved by 10 mm: 0.01 m and 0.11 m.
    assert!(xs.iter().any(|x| (x - 0.01).abs() < 1e-6), "{xs:?}");
    assert!(xs.iter().any(|x| (x - 0.11).abs() < 1e-6), "{xs:?}");
    let rgba = part.rgba.unwrap();
    assert!((rgba[0] - 0.8).abs() < 1e-6 && (rgba[1] - 0.1).abs() < 1e-6);
}

#[test]
fn collada_nested_nodes_compose_parent_first() {
    // A parent node turning a quarter about z holds a child node moving 10 mm along x:
    // the origin lands at y = 10 mm.
    let text = collada("#tri", "1")
        .replace(
            "<node id=\"n\">",
            "<node id=\"p\"><rotate>0 0 1 90</rotate><node id=\"n\">",
        )
        .replace("</node></visual_scene>", "</node></node></visual_scene>");
    let data = parse_mesh_bytes(text.as_bytes(), "nested.dae").unwrap();
    let first = data.parts[0].positions[0];
    assert!(
        (first[0]).abs() < 1e-6 && (first[1] - 0.01).abs() < 1e-6,
        "{first:?}"
    );
}

#[test]
fn obj_loads_with_and_without_its_material_library() {
    let obj = "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";
    let data = parse_mesh_bytes(obj.as_bytes(), "t.obj");
    match data {
        Ok(d) => assert_eq!(d.triangle_count(), 2),
        Err(e) => assert!(e.to_string().contains("t.obj"), "{e}"),
    }
    let data = parse_mesh_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj").unwrap();
    assert_eq!(data.triangle_count(), 1);
}

#[cfg(unix)]
#[test]
fn an_obj_s_material_library_is_read_as_a_mesh_file_is() {
    // Issue 25, item 9: a FIFO as the .mtl hung the load; a link out of the folder was read.
    let dir = std::env::temp_dir().join(format!("lv5150-mtl-{}", std::process::id()));
    let outside = dir.join("outside");
    let inside = dir.join("mesh");
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::create_dir_all(&inside).unwrap();
    let obj = "mtllib m.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::fs::write(inside.join("t.obj"), obj).unwrap();
    std::fs::write(outside.join("m.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
    let _ = std::fs::remove_file(inside.join("m.mtl"));
    std::os::unix::fs::symlink(outside.join("m.mtl"), inside.join("m.mtl")).unwrap();
    // Read through the link, the colour would be red; refused, the part has none.
    let data = read_mesh_file(&inside.join("t.obj"));
    if let Ok(d) = &data {
        assert_eq!(
            d.parts[0].rgba, None,
            "the linked .mtl outside the folder was read"
        );
    }
    std::fs::remove_file(inside.join("m.mtl")).unwrap();
    let status = std::process::Command::new("mkfifo")
        .arg(inside.join("m.mtl"))
        .status()
        .unwrap();
    assert!(status.success());
    let (send, receive) = std::sync::mpsc::channel();
    let path = inside.join("t.obj");
    std::thread::spawn(move || {
        let _ = send.send(read_mesh_file(&path).map(|d| d.triangle_count()));
    });
    let result = receive
        .recv_timeout(std::time::Duration::from_secs(10))
        .expect("a FIFO as the material library hangs the load");
    let _ = std::fs::remove_dir_all(&dir);
    if let Ok(n) = result {
        assert_eq!(n, 1);
    }
}

#[test]
fn truncated_stl_is_refused() {
    let full = binary_stl(2, &[TRIANGLE, TRIANGLE]);
    refused(&full[..full.len() - 30], "cut.stl", "truncated");
    refused(
        &full[..50],
        "short.stl",
        "shorter than a binary STL's header",
    );
    let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
    refused(ascii.as_bytes(), "cut_ascii.stl", "not a readable STL");
}

#[test]
fn an_absurd_triangle_count_is_refused_before_parsing() {
    let t = std::time::Instant::now();
    refused(
        &binary_stl(u32::MAX, &[TRIANGLE]),
        "count.stl",
        "claims 4294967295",
    );
    refused(
        collada("#tri", "4000000000").as_bytes(),
        "count.dae",
        "count=\"4000000000\" triangles, its <p> holds 1 (absurd or truncated)",
    );
    refused(
        collada("#tri", "99999999999999999999999").as_bytes(),
        "count2.dae",
        "is not a count",
    );
    assert!(t.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn zero_triangles_are_refused() {
    refused(&binary_stl(0, &[]), "empty.stl", "no triangles");
    refused(b"v 0 0 0\nv 1 0 0\n", "points.obj", "no triangles");
    refused(b"solid e\nendsolid e\n", "empty_ascii.stl", "no triangles");
}

#[test]
fn a_collada_file_with_a_bad_reference_is_refused_or_empty() {
    // The node names a geometry that does not exist: nothing drawable is referenced.
    match parse_mesh_bytes(collada("#nothing", "1").as_bytes(), "badref.dae") {
        Err(e) => assert!(e.to_string().contains("badref.dae"), "{e}"),
        // mesh-loader keeps geometries that no node references, untransformed.
        Ok(d) => assert_eq!(d.triangle_count(), 1),
    }
    // A triangle list that refers to a source that does not exist.
    let broken = collada("#tri", "1").replace("source=\"#tri-vtx\"", "source=\"#gone\"");
    // mesh-loader panics on it (`todo!`); the guard makes that an error.
    refused(broken.as_bytes(), "badsource.dae", "not a readable");
    refused(b"<COLLADA", "garbage.dae", "not a readable Collada file");
}

#[test]
fn out_of_range_indices_and_non_finite_vertices_are_refused() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
    assert!(parse_mesh_bytes(obj.as_bytes(), "index.obj").is_err());
    let mut t = TRIANGLE;
    t[1][0] = f32::NAN;
    refused(&binary_stl(1, &[t]), "nan.stl", "not finite");
}

#[test]
fn unknown_formats_and_missing_or_huge_files_are_refused() {
    refused(b"whatever", "mesh.ply", "not a mesh file read here");
    let missing = std::env::temp_dir().join("lv5150-no-such-mesh.stl");
    let e = read_mesh_file(&missing).unwrap_err();
    assert!(e.to_string().contains("lv5150-no-such-mesh.stl"), "{e}");
    let giant = std::env::temp_dir().join(format!("lv5150-giant-{}.stl", std::process::id()));
    let file = std::fs::File::create(&giant).unwrap();
    file.set_len(MAX_MESH_BYTES + 1).unwrap();
    drop(file);
    let e = read_mesh_file(&giant).unwrap_err();
    let _ = std::fs::remove_file(&giant);
    assert!(e.to_string().contains("more than the"), "{e}");
}

mod collada;
