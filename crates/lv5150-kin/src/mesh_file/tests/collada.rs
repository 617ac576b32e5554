//! Hostile Collada files of our own, each under a few kilobytes (issue 25, item 5): every one
//! is an error or loads, within a second, without a hang, an abort or a panic.

use super::*;

/// Loads `text` as `name` in a thread with a small stack (a recursive reader would overflow
/// it on deep files), failing after `secs` seconds instead of hanging.
fn load_bounded(text: String, name: &'static str, secs: u64) -> Result<MeshData, ModelError> {
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || {
            let _ = send.send(parse_mesh_bytes(text.as_bytes(), name));
        })
        .unwrap();
    receive
        .recv_timeout(std::time::Duration::from_secs(secs))
        .unwrap_or_else(|_| panic!("{name}: no answer within {secs} s (a hang or a crash)"))
}

fn refused_bounded(text: String, name: &'static str, needle: &str) {
    match load_bounded(text, name, 10) {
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

/// The x coordinates of the first part's vertices.
fn xs(data: &MeshData) -> Vec<f32> {
    data.parts[0].positions.iter().map(|p| p[0]).collect()
}

fn has(xs: &[f32], x: f32) -> bool {
    xs.iter().any(|v| (v - x).abs() < 1e-6)
}

#[test]
fn a_name_array_in_a_mesh_source_does_not_hang() {
    let text = collada("#tri", "1").replace(
        "<vertices id",
        "<source id=\"names\"><Name_array id=\"names-array\" count=\"2\">a b</Name_array>\
         <technique_common><accessor source=\"#names-array\" count=\"2\" stride=\"1\">\
         <param name=\"JOINT\" type=\"name\"/></accessor></technique_common></source>\n<vertices id",
    );
    let data = load_bounded(text, "names.dae", 10).unwrap();
    assert_eq!(data.triangle_count(), 1);
}

#[test]
fn huge_counts_and_offsets_in_any_quoting_are_refused_or_ignored() {
    let base = collada("#tri", "1");
    let cases = [
        ("count='4000000000'", "float_array", "fq.dae"),
        ("count = \"4000000000\"", "float_array", "fs.dae"),
        ("offset='4000000000'", "input", "oq.dae"),
        ("offset = \"4000000000\"", "input", "os.dae"),
    ];
    for (attr, element, name) in cases {
        let text = match element {
            "float_array" => base.replace("count=\"9\"", attr),
            _ => base.replace("offset=\"0\"", attr),
        };
        // A float array's count is not trusted (the values are counted); an input offset
        // that large is refused.
        match load_bounded(text, name, 10) {
            Ok(d) => assert_eq!(d.triangle_count(), 1, "{name}"),
            Err(e) => assert!(
                e.to_string().contains("offset of 4000000000"),
                "{name}: {e}"
            ),
        }
    }
    let text = base.replace(
        "<triangles material=\"mat\" count=\"1\"",
        "<triangles material=\"mat\" count = '4000000000'",
    );
    refused_bounded(text, "tq.dae", "absurd or truncated");
    let polylist = base
        .replace(
            "<triangles material=\"mat\" count=\"1\">",
            "<polylist material=\"mat\" count = '1'>",
        )
        .replace(
            "<p>0 1 2</p></triangles>",
            "<vcount>4000000000</vcount><p>0 1 2</p></polylist>",
        );
    refused_bounded(polylist, "vq.dae", "absurd or truncated");
    let accessor = base.replace(
        "count=\"3\" stride=\"3\"",
        "count = '4000000000' stride='3'",
    );
    refused_bounded(accessor, "aq.dae", "absurd or truncated");
}

#[test]
fn ten_thousand_nested_nodes_are_refused_without_overflowing_the_stack() {
    let open = "<node>".repeat(10_000);
    let close = "</node>".repeat(10_000);
    let text = collada("#tri", "1")
        .replace("<node id=\"n\">", &format!("{open}<node id=\"n\">"))
        .replace(
            "</node></visual_scene>",
            &format!("</node>{close}</visual_scene>"),
        );
    refused_bounded(text, "deep.dae", "nested more than");
}

#[test]
fn a_vertex_input_naming_a_source_reads_it_as_positions() {
    let text = collada("#tri", "1").replace("source=\"#tri-vtx\"", "source=\"#tri-pos\"");
    let data = load_bounded(text, "direct.dae", 10).unwrap();
    assert_eq!(data.triangle_count(), 1);
    assert!(has(&xs(&data), 0.11), "{:?}", xs(&data));
}

#[test]
fn the_unit_is_read_as_xml_in_any_quoting_never_from_a_comment() {
    // meter='0.001' with the node's 10 mm translation: 0.01 and 0.11 m, as with "0.001".
    let text = collada("#tri", "1").replace("meter=\"0.001\"", "meter = '0.001'");
    let data = load_bounded(text, "quoted_unit.dae", 10).unwrap();
    assert!(
        has(&xs(&data), 0.01) && has(&xs(&data), 0.11),
        "{:?}",
        xs(&data)
    );
    // A unit inside a comment is no unit: the file is in metres.
    let text = collada("#tri", "1").replace(
        "<unit meter=\"0.001\" name=\"millimeter\"/>",
        "<!-- <unit meter=\"0.001\"/> -->",
    );
    let data = load_bounded(text, "comment_unit.dae", 10).unwrap();
    assert!(
        has(&xs(&data), 10.0) && has(&xs(&data), 110.0),
        "{:?}",
        xs(&data)
    );
}

/// The real Collada meshes of the youBot (`../shared/robots`, read in place), as mesh-loader
/// 0.1.13 read them: file, parts, triangles, vertices, normals, lower and upper bounds (m),
/// the parts' colours.
type Figures = (
    &'static str,
    usize,
    usize,
    usize,
    usize,
    [f32; 3],
    [f32; 3],
    [Option<[f32; 4]>; 1],
);
#[rustfmt::skip]
#[allow(clippy::unreadable_literal)]
const YOUBOT: [Figures; 16] = [
("youbot_arm/arm0.dae", 1, 9995, 29985, 29985, [-0.08942, -0.09371, -0.03182], [0.11683, 0.09279, 0.04618], [Some([0.43854, 0.43854, 0.43854, 1.0])]),
("youbot_arm/arm0_convex.dae", 1, 576, 1728, 1728, [-0.0894542, -0.0936308, -0.0324966], [0.116798, 0.0928731, 0.0455552], [None]),
("youbot_arm/arm1.dae", 1, 10798, 32394, 32394, [-0.08521514, -0.08509753, -0.075670004], [0.0853551, 0.08482261, 0.056108158], [Some([0.00392, 0.00392, 0.00392, 1.0])]),
("youbot_arm/arm1_convex.dae", 1, 1192, 3576, 3576, [-0.0848557, -0.0849444, -0.0498796], [0.0848557, 0.0849444, 0.0561106], [None]),
("youbot_arm/arm2.dae", 1, 8681, 26043, 26043, [-0.0364, -0.04999, -0.114], [0.03806, 0.03995, 0.106], [Some([0.00392, 0.00392, 0.00392, 1.0])]),
("youbot_arm/arm2_convex.dae", 1, 2674, 8022, 8022, [-0.0364091, -0.0500179, -0.114003], [0.0380539, 0.032304, 0.105981], [None]),
("youbot_arm/arm3.dae", 1, 5704, 17112, 17112, [-0.0321, -0.03656, -0.10753999], [0.03221, 0.04655, 0.084489994], [Some([0.00392, 0.00392, 0.00392, 1.0])]),
("youbot_arm/arm3_convex.dae", 1, 1578, 4734, 4734, [-0.0295978, -0.0285234, -0.107173], [0.0295429, 0.0465013, 0.0848143], [None]),
("youbot_arm/arm4.dae", 1, 6738, 20214, 20214, [-0.03334, -0.03939, -0.06201], [0.03361, 0.05936, 0.05482], [Some([1.0, 0.40724, 0.13843, 1.0])]),
("youbot_arm/arm4_convex.dae", 1, 3090, 9270, 9270, [-0.029071, -0.0392774, -0.0620432], [0.0289993, 0.0593938, 0.054759], [None]),
("youbot_arm/arm5.dae", 1, 2129, 6387, 6387, [-0.026670001, -0.0482, -0.029069997], [0.02653, 0.04817, 0.011659999], [Some([0.43854, 0.43854, 0.43854, 1.0])]),
("youbot_arm/arm5_convex.dae", 1, 964, 2892, 2892, [-0.0264992, -0.0481981, -0.0113134], [0.0264992, 0.0481981, 0.0113134], [None]),
("youbot_gripper/finger.dae", 1, 922, 2766, 2766, [-0.006996989, -0.01090282, -0.01208311], [0.007004082, 0.008097171, 0.03291702], [None]),
("youbot_gripper/finger_convex.dae", 1, 66, 198, 198, [-0.00700053, -0.0109028, -0.0120831], [0.00700053, 0.00809717, 0.032917], [None]),
("youbot_gripper/palm.dae", 1, 6177, 18531, 18531, [-0.02259963, -0.04662096, -0.02245724], [0.02807426, 0.04659992, 0.03246128], [Some([0.0, 0.0, 0.0, 1.0])]),
("youbot_gripper/palm_convex.dae", 1, 2384, 7152, 7152, [-0.0225997, -0.0466209, -0.0224572], [0.0280743, 0.0466, 0.0324613], [None]),
];

#[test]
fn the_youbot_meshes_load_as_mesh_loader_read_them() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots/youbot_arm/youbot_description/meshes");
    if !dir.is_dir() {
        eprintln!("no ../shared/robots beside the checkout: skipped");
        return;
    }
    for (name, parts, triangles, vertices, normals, lo, hi, rgba) in YOUBOT {
        let data = read_mesh_file(&dir.join(name)).unwrap();
        assert_eq!(data.parts.len(), parts, "{name}");
        assert_eq!(data.triangle_count(), triangles, "{name}");
        let part = &data.parts[0];
        assert_eq!(
            (part.positions.len(), part.normals.len()),
            (vertices, normals),
            "{name}"
        );
        assert_eq!(part.rgba, rgba[0], "{name}");
        for k in 0..3 {
            let (min, max) = part
                .positions
                .iter()
                .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p[k]), b.max(p[k])));
            // mesh-loader composed the node transforms in f32, this reader in f64: one or two
            // units in the last place apart.
            assert!(
                (min - lo[k]).abs() <= 1e-7 && (max - hi[k]).abs() <= 1e-7,
                "{name} axis {k}: {min} {max} vs {lo:?} {hi:?}"
            );
        }
        // Normals are turned with the node (mesh-loader left them in the geometry's frame):
        // they agree with the triangles' winding.
        if normals > 0 {
            let agree = part
                .positions
                .chunks(3)
                .zip(part.normals.chunks(3))
                .filter(|(p, n)| {
                    let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
                    let e2 = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
                    let g = [
                        e1[1] * e2[2] - e1[2] * e2[1],
                        e1[2] * e2[0] - e1[0] * e2[2],
                        e1[0] * e2[1] - e1[1] * e2[0],
                    ];
                    let m = n[0];
                    g[0] * m[0] + g[1] * m[1] + g[2] * m[2] >= 0.0
                })
                .count();
            assert!(
                agree * 10 >= 9 * triangles,
                "{name}: {agree} of {triangles} normals agree"
            );
        }
    }
}

#[test]
fn the_reader_bounds_hold_on_its_own_hostile_files() {
    let base = collada("#tri", "1");
    // roxmltree compares each attribute with its element's others: bounded per element.
    let attrs: String = (0..5000)
        .map(|i| format!(" a{i}=\"\""))
        .collect::<Vec<_>>()
        .concat();
    refused_bounded(
        base.replace("<mesh>", &format!("<mesh{attrs}>")),
        "attrs.dae",
        "attributes",
    );
    let dtd = format!(
        "<!DOCTYPE c [<!ENTITY a \"aaaa\">]>{}",
        base.replace("<?xml version=\"1.0\" encoding=\"utf-8\"?>", "")
    );
    refused_bounded(dtd, "dtd.dae", "document type declaration");
    // A geometry of 1000 triangles drawn 2100 times: more triangles than accepted.
    let many = "<instance_geometry url=\"#tri\"/>".repeat(2100);
    let thousand = base
        .replace("count=\"1\"><input", "count=\"1000\"><input")
        .replace("<p>0 1 2</p>", &format!("<p>{}</p>", "0 1 2 ".repeat(1000)));
    refused_bounded(
        thousand.replace(
            "<node id=\"n\">",
            &format!("<node>{many}</node><node id=\"n\">"),
        ),
        "instances.dae",
        "triangles accepted",
    );
    refused_bounded(
        base.replace("<p>0 1 2</p>", "<p>0 1 7</p>"),
        "index.dae",
        "vertex index 7 of 3",
    );
    refused_bounded(
        base.replace("<p>0 1 2</p>", "<p>0 1 x</p>"),
        "nan_index.dae",
        "\"x\" in <p> is not a number",
    );
    refused_bounded(
        base.replace("stride=\"3\"", "stride=\"2\""),
        "stride.dae",
        "stride below 3",
    );
    refused_bounded(
        base.replace("0 0 1 90", "0 0 0 90")
            .replace("<translate>10 0 0</translate>", "<rotate>0 0 0 90</rotate>"),
        "axis.dae",
        "zero axis",
    );
    refused_bounded("<root/>".to_owned(), "root.dae", "not <COLLADA>");
}

#[test]
fn polygons_strips_and_fans_become_triangles() {
    let square = |element: &str, body: &str| {
        collada("#tri", "1")
            .replace("count=\"9\">0 0 0 100 0 0 0 100 0", "count=\"12\">0 0 0 100 0 0 100 100 0 0 100 0")
            .replace("accessor source=\"#tri-pos-array\" count=\"3\"", "accessor source=\"#tri-pos-array\" count=\"4\"")
            .replace(
                "<triangles material=\"mat\" count=\"1\"><input semantic=\"VERTEX\" source=\"#tri-vtx\" offset=\"0\"/><p>0 1 2</p></triangles>",
                &format!("<{element} material=\"mat\" count=\"1\"><input semantic=\"VERTEX\" source=\"#tri-vtx\" offset=\"0\"/>{body}</{element}>"),
            )
    };
    for (element, body, triangles) in [
        ("polylist", "<vcount>4</vcount><p>0 1 2 3</p>", 2),
        (
            "polygons",
            "<p>0 1 2 3</p><ph><p>0 1 2</p><h>1 2 3</h></ph>",
            3,
        ),
        ("trifans", "<p>0 1 2 3</p>", 2),
        ("tristrips", "<p>0 1 3 2</p>", 2),
    ] {
        let data = load_bounded(square(element, body), "square.dae", 10).unwrap();
        assert_eq!(data.triangle_count(), triangles, "{element}");
        // Every triangle keeps the square's winding (normal along +z).
        for t in data.parts[0].positions.chunks(3) {
            let cross = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1])
                - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]);
            assert!(cross > 0.0, "{element}: {t:?}");
        }
    }
}

#[test]
fn utf16_files_are_read() {
    let text = collada("#tri", "1").replace("encoding=\"utf-8\"", "encoding=\"utf-16\"");
    let mut bytes = vec![0xFF, 0xFE];
    bytes.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
    let data = parse_mesh_bytes(&bytes, "utf16.dae").unwrap();
    assert!(has(&xs(&data), 0.11), "{:?}", xs(&data));
}
