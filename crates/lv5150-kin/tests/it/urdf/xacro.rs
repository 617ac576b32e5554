//! xacro without ROS: our own files of every construct expand as ROS's xacro expands them
//! (its output, from `tests/xacro/ros_reference.py`, compared as canonical XML), our xacro
//! of the WidowX-250 loads with the FK of its URDF, and what is not supported is refused
//! with the file, the line and the construct.

use std::path::{Path, PathBuf};

use lv5150_kin::urdf::{UrdfOptions, expand_xacro, expand_xacro_str, load_urdf};
use lv5150_kin::{Arm, ModelError, UrdfError};

use super::{pose_diff, workspace};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/xacro")
}

/// An element as canonical text: its name, its attributes sorted (namespace declarations
/// left out), its child elements and non-blank texts, comments dropped.
fn canonical_node(n: roxmltree::Node<'_, '_>, out: &mut String) {
    out.push('<');
    out.push_str(n.tag_name().name());
    let mut attrs: Vec<_> = n.attributes().map(|a| (a.name(), a.value())).collect();
    attrs.sort_unstable();
    for (k, v) in attrs {
        out.push_str(&format!(" {k}={v:?}"));
    }
    out.push_str(">\n");
    for c in n.children() {
        if c.is_element() {
            canonical_node(c, out);
        } else if let Some(t) = c
            .text()
            .map(str::trim)
            .filter(|t| !t.is_empty() && c.is_text())
        {
            out.push_str(&format!("{t:?}\n"));
        }
    }
    out.push_str("</>\n");
}

fn canonical(xml: &str) -> String {
    let doc = roxmltree::Document::parse(xml).unwrap();
    let mut out = String::new();
    canonical_node(doc.root_element(), &mut out);
    out
}

fn options(args: &[(&str, &str)]) -> UrdfOptions {
    let mut o = UrdfOptions {
        use_ros_package_path: false,
        ..UrdfOptions::default()
    };
    for (k, v) in args {
        o = o.with_xacro_arg(*k, *v);
    }
    o
}

#[test]
fn expansion_equals_ros_xacro_output() {
    type Args = &'static [(&'static str, &'static str)];
    let cases: [(&str, &str, Args); 4] = [
        ("constructs", "xacro_test/urdf/constructs.urdf.xacro", &[]),
        (
            "constructs_args",
            "xacro_test/urdf/constructs.urdf.xacro",
            &[("prefix", "x_"), ("with_tool", "false"), ("scale", "3")],
        ),
        ("wx250", "arms/wx250.urdf.xacro", &[]),
        (
            "wx250_meshes",
            "arms/wx250.urdf.xacro",
            &[("meshes", "true"), ("robot_name", "wx250")],
        ),
    ];
    for (name, file, args) in cases {
        let ours = expand_xacro(dir().join(file), &options(args))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let ros = std::fs::read_to_string(dir().join(format!("ros/{name}.urdf"))).unwrap();
        assert_eq!(canonical(&ours), canonical(&ros), "{name}");
    }
}

/// The shared WidowX-250, or `None` (the test then says so and passes).
fn wx250_urdf() -> Option<PathBuf> {
    let p = workspace().join("../shared/robots/wx250/wx250.urdf");
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("no ../shared/robots beside the checkout: skipped");
        None
    }
}

#[test]
fn our_wx250_xacro_has_the_fk_of_its_urdf() {
    let Some(urdf) = wx250_urdf() else { return };
    let file = load_urdf(&urdf, &UrdfOptions::default()).unwrap();
    let packages = urdf.parent().unwrap().to_path_buf();
    let xacro = dir().join("arms/wx250.urdf.xacro");
    for args in [&[][..], &[("meshes", "true")][..]] {
        let o = options(args).with_package_path(&packages);
        let ours = load_urdf(&xacro, &o).unwrap();
        assert_eq!(
            ours.links[ours.tool_link].name,
            file.links[file.tool_link].name
        );
        assert_eq!(ours.gripper_joints.len(), file.gripper_joints.len());
        assert!(ours.missing_meshes.is_empty(), "{:?}", ours.missing_meshes);
        if !args.is_empty() {
            assert_eq!(ours.links[0].visuals.len(), 1);
        }
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..500 {
            let mut q = [0.0; 5];
            for (k, v) in q.iter_mut().enumerate() {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
                let j = &file.arm.spec().joints[k];
                *v = j.lower + u * (j.upper - j.lower);
            }
            let q = lv5150_kin::Joints::from(q);
            let d = pose_diff(&ours.arm.fk(&q), &file.arm.fk(&q));
            assert!(d < 1e-12, "q = {q:?}: {d:e}");
        }
        for (a, b) in ours.arm.spec().joints.iter().zip(&file.arm.spec().joints) {
            assert_eq!((a.lower, a.upper), (b.lower, b.upper), "{}", a.name);
        }
    }
    // The Arm entry point reads xacro the same way.
    let arm = Arm::from_urdf_file(&xacro, &options(&[])).unwrap();
    assert!(pose_diff(&arm.fk(&arm.home()), &file.arm.fk(&arm.home())) < 1e-12);
}

/// The xacro error of `text` (expanded as text in `tests/xacro`).
fn refusal(text: &str) -> (String, u32, String, String) {
    let o = options(&[]).with_base_dir(dir().join("xacro_test/urdf"));
    match expand_xacro_str(text, &o) {
        Err(ModelError::Urdf {
            error:
                UrdfError::Xacro {
                    file,
                    line,
                    construct,
                    reason,
                },
            ..
        }) => (file, line, construct, reason),
        other => panic!("{text}: not a xacro error: {other:?}"),
    }
}

fn doc(body: &str) -> String {
    format!("<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n{body}\n</robot>")
}

#[test]
fn unsupported_constructs_are_refused_by_file_line_and_construct() {
    let cases = [
        ("<link name=\"$(env HOME)\"/>", "$(env HOME)", "environment"),
        (
            "<xacro:property name=\"y\" value=\"${xacro.load_yaml('a.yaml')}\"/><a b=\"${y}\"/>",
            "${y}",
            "not supported",
        ),
        ("<a b=\"${[1, 2][0]}\"/>", "${[1, 2][0]}", "lists"),
        ("<xacro:nothing/>", "xacro:nothing", "no macro"),
        (
            "<xacro:include filename=\"inc/common.xacro\" ns=\"c\"/>",
            "xacro:include",
            "namespaced",
        ),
        (
            "<xacro:include filename=\"inc/*.xacro\"/>",
            "xacro:include",
            "wildcard",
        ),
        (
            "<xacro:include filename=\"../../../../../../../etc/hostname\"/>",
            "xacro:include",
            "outside",
        ),
        (
            "<xacro:include filename=\"inc/missing.xacro\"/>",
            "xacro:include",
            "cannot open",
        ),
        ("<a b=\"$(arg nope)\"/>", "$(arg nope)", "not given"),
        ("<a b=\"$(eval 1 + 2)\"/>", "$(eval 1 + 2)", "not supported"),
        (
            "<xacro:property name=\"p\" value=\"${p + 1}\"/><a b=\"${p}\"/>",
            "${p}",
            "circular",
        ),
        (
            "<xacro:macro name=\"m\" params=\"x\"/><xacro:m/>",
            "xacro:m",
            "not given: x",
        ),
        (
            "<xacro:macro name=\"m\" params=\"\"/><xacro:m y=\"1\"/>",
            "xacro:m",
            "not a parameter",
        ),
        (
            "<xacro:macro name=\"m\" params=\"*b\"/><xacro:m/>",
            "xacro:m",
            "not enough blocks",
        ),
        ("<xacro:if value=\"maybe\"/>", "xacro:if", "not a boolean"),
        ("<a b=\"${1/0}\"/>", "${1/0}", "division by zero"),
        ("<a b=\"${abs(-1)}\"/>", "${abs(-1)}", "not defined"),
        (
            "<xacro:macro name=\"m\" params=\"\"><xacro:m/></xacro:macro><xacro:m/>",
            "xacro:m",
            "deeper than 100",
        ),
    ];
    for (body, construct, reason) in cases {
        let text = doc(body);
        let (file, line, c, r) = refusal(&text);
        assert_eq!(file, "the URDF text", "{body}");
        assert_eq!(line, 2, "{body}: {r}");
        assert!(c.contains(construct), "{body}: construct {c:?}");
        assert!(r.contains(reason), "{body}: {r}");
    }
}

#[test]
fn errors_in_included_files_name_that_file_and_line() {
    let tmp = std::env::temp_dir().join(format!("lv5150-xacro-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(
        tmp.join("inner.xacro"),
        doc("<a/>\n<b c=\"${undefined_name}\"/>"),
    )
    .unwrap();
    std::fs::write(
        tmp.join("top.urdf.xacro"),
        doc("<xacro:include filename=\"inner.xacro\"/>"),
    )
    .unwrap();
    let err = expand_xacro(tmp.join("top.urdf.xacro"), &options(&[])).unwrap_err();
    let ModelError::Urdf {
        file: top,
        error:
            UrdfError::Xacro {
                file,
                line,
                construct,
                reason,
            },
    } = &err
    else {
        panic!("{err:?}");
    };
    assert!(top.ends_with("top.urdf.xacro"), "{top}");
    assert!(file.ends_with("inner.xacro"), "{file}");
    assert_eq!((*line, construct.as_str()), (3, "${undefined_name}"));
    assert!(reason.contains("not defined"), "{reason}");
    assert!(
        err.to_string().contains("inner.xacro:3: ${undefined_name}"),
        "{err}"
    );
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn bounds_stop_hostile_files() {
    // A macro doubling itself ten levels deep is fine, forty is 2^40 elements: refused.
    let doubling = |depth: u32| {
        doc(&format!(
            "<xacro:macro name=\"d\" params=\"n\"><xacro:if value=\"${{n > 0}}\"><xacro:d n=\"${{n-1}}\"/><xacro:d n=\"${{n-1}}\"/></xacro:if><x/></xacro:macro><xacro:d n=\"{depth}\"/>"
        ))
    };
    let o = options(&[]);
    assert!(expand_xacro_str(&doubling(10), &o).is_ok());
    let (_, _, _, reason) = refusal(&doubling(40));
    assert!(reason.contains("steps"), "{reason}");
    // A macro whose body nests 30 deep, calling itself at the bottom: stopped by the
    // nesting bound before the stack runs out.
    let deep = format!(
        "<xacro:macro name=\"m\" params=\"\">{}<xacro:m/>{}</xacro:macro><xacro:m/>",
        "<a>".repeat(30),
        "</a>".repeat(30)
    );
    let (_, _, _, reason) = refusal(&doc(&deep));
    assert!(reason.contains("nest deeper than 256"), "{reason}");
    // A file including itself.
    let tmp = std::env::temp_dir().join(format!("lv5150-xacro-self-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(
        tmp.join("me.xacro"),
        doc("<xacro:include filename=\"me.xacro\"/>"),
    )
    .unwrap();
    let err = expand_xacro(tmp.join("me.xacro"), &o)
        .unwrap_err()
        .to_string();
    assert!(err.contains("includes itself"), "{err}");
    std::fs::remove_dir_all(&tmp).unwrap();
    // No DTD, so no entity expansion.
    let err =
        expand_xacro_str("<!DOCTYPE r [<!ENTITY a \"b\">]><robot name=\"r\"/>", &o).unwrap_err();
    assert!(
        matches!(
            err,
            ModelError::Urdf {
                error: UrdfError::Xacro { .. },
                ..
            }
        ),
        "{err}"
    );
    // A string growing past a mebibyte.
    let (_, _, _, reason) = refusal(&doc("<a b=\"${'x' * 2000000}\"/>"));
    assert!(reason.contains("longer"), "{reason}");
}

#[test]
fn dirname_optenv_and_arguments() {
    let file = dir().join("xacro_test/urdf/constructs.urdf.xacro");
    let text = doc(
        "<xacro:arg name=\"a\" default=\"1\"/><a d=\"$(dirname)\" o=\"$(optenv LV5150_UNSET fallback value)\" v=\"$(arg a)\"/>",
    );
    let tmp = std::env::temp_dir().join(format!("lv5150-xacro-dir-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(tmp.join("t.xacro"), &text).unwrap();
    let out = expand_xacro(tmp.join("t.xacro"), &options(&[("a", "given")])).unwrap();
    let real = tmp.canonicalize().unwrap();
    assert!(out.contains(&format!("d=\"{}\"", real.display())), "{out}");
    assert!(out.contains("o=\"fallback value\""), "{out}");
    assert!(out.contains("v=\"given\""), "{out}");
    let out = expand_xacro(tmp.join("t.xacro"), &options(&[])).unwrap();
    assert!(out.contains("v=\"1\""), "{out}");
    std::fs::remove_dir_all(&tmp).unwrap();
    assert!(file.is_file());
}
