//! Where the geometries are drawn: the `<instance_geometry>`s of the visual scene, each with
//! its node's transform composed parent first (`<matrix>`, `<translate>`, `<rotate>`,
//! `<scale>` in the order written; `<lookat>` and `<skew>` are not read), walked without
//! recursion; and the colour its bound material gives.

use std::collections::HashMap;

use nalgebra::{Matrix4, Rotation3, Unit, Vector3};
use roxmltree::Node;

use super::sources::{Doc, child, children, numbers, text};

/// One drawn geometry.
pub(super) struct Instance<'a, 'input> {
    pub geometry: Node<'a, 'input>,
    /// The scene's frame from the geometry's.
    pub scene_from_geometry: Matrix4<f64>,
    /// Material symbol → material id, from the instance's `<bind_material>`.
    pub materials: HashMap<&'a str, &'a str>,
}

/// The visual scene the file names in `<scene>`, else its first one.
fn visual_scene<'a, 'input>(doc: &Doc<'a, 'input>) -> Option<Node<'a, 'input>> {
    let named = child(doc.root, "scene")
        .and_then(|s| child(s, "instance_visual_scene"))
        .and_then(|i| i.attribute("url"))
        .and_then(|url| doc.by_url(url))
        .filter(|n| n.tag_name().name() == "visual_scene");
    named
        .or_else(|| child(doc.root, "library_visual_scenes").and_then(|l| child(l, "visual_scene")))
}

/// The geometries the visual scene draws, in document order.
pub(super) fn instances<'a, 'input>(
    doc: &Doc<'a, 'input>,
) -> Result<Vec<Instance<'a, 'input>>, String> {
    let mut out = Vec::new();
    let Some(scene) = visual_scene(doc) else {
        return Ok(out);
    };
    // Depth first, children in order: the stack holds them reversed.
    let mut stack: Vec<(Node, Matrix4<f64>)> = children(scene, "node")
        .map(|n| (n, Matrix4::identity()))
        .collect();
    stack.reverse();
    while let Some((node, parent)) = stack.pop() {
        let here = parent * local_transform(node)?;
        for geometry in children(node, "instance_geometry") {
            let Some(target) = geometry
                .attribute("url")
                .and_then(|url| doc.by_url(url))
                .filter(|g| g.tag_name().name() == "geometry")
            else {
                continue;
            };
            out.push(Instance {
                geometry: target,
                scene_from_geometry: here,
                materials: bound_materials(geometry),
            });
        }
        let first = stack.len();
        stack.extend(children(node, "node").map(|n| (n, here)));
        stack[first..].reverse();
    }
    Ok(out)
}

fn bound_materials<'a>(instance: Node<'a, '_>) -> HashMap<&'a str, &'a str> {
    let mut out = HashMap::new();
    let technique = child(instance, "bind_material").and_then(|b| child(b, "technique_common"));
    for m in technique
        .into_iter()
        .flat_map(|t| children(t, "instance_material"))
    {
        if let (Some(symbol), Some(target)) = (m.attribute("symbol"), m.attribute("target")) {
            out.entry(symbol).or_insert(target);
        }
    }
    out
}

fn values<const N: usize>(node: Node<'_, '_>) -> Result<[f64; N], String> {
    let what = format!("<{}>", node.tag_name().name());
    let v: Vec<f64> = numbers(text(node), &what)?;
    let v: [f64; N] = v
        .try_into()
        .map_err(|v: Vec<f64>| format!("{what} has {} numbers, not {N}", v.len()))?;
    if v.iter().any(|x| !x.is_finite()) {
        return Err(format!("{what} holds a number that is not finite"));
    }
    Ok(v)
}

/// The parent's frame from the node's: its transform elements composed in order.
fn local_transform(node: Node<'_, '_>) -> Result<Matrix4<f64>, String> {
    let mut m = Matrix4::identity();
    for t in node.children().filter(Node::is_element) {
        let step = match t.tag_name().name() {
            "matrix" => Matrix4::from_row_slice(&values::<16>(t)?),
            "translate" => Matrix4::new_translation(&Vector3::from(values::<3>(t)?)),
            "scale" => Matrix4::new_nonuniform_scaling(&Vector3::from(values::<3>(t)?)),
            "rotate" => {
                let [x, y, z, deg] = values::<4>(t)?;
                let Some(axis) = Unit::try_new(Vector3::new(x, y, z), 1e-12) else {
                    return Err("a <rotate> about a zero axis".into());
                };
                Rotation3::from_axis_angle(&axis, deg.to_radians()).to_homogeneous()
            }
            _ => continue,
        };
        m *= step;
    }
    Ok(m)
}

/// The diffuse colour the instance's binding gives the first primitive whose material it
/// binds (as mesh-loader chose it): the effect's `<diffuse><color>`, or the default grey
/// of an effect without one.
pub(super) fn colour(
    doc: &Doc<'_, '_>,
    instance: &Instance<'_, '_>,
    symbols: &[&str],
) -> Option<[f32; 4]> {
    let target = symbols.iter().find_map(|s| instance.materials.get(s))?;
    let material = doc
        .by_url(target)
        .filter(|m| m.tag_name().name() == "material")?;
    let effect = child(material, "instance_effect")
        .and_then(|e| e.attribute("url"))
        .and_then(|url| doc.by_url(url))
        .filter(|e| e.tag_name().name() == "effect")?;
    let technique = child(effect, "profile_COMMON").and_then(|p| child(p, "technique"))?;
    let shading = technique.children().find(|c| {
        matches!(
            c.tag_name().name(),
            "constant" | "lambert" | "phong" | "blinn"
        )
    })?;
    let Some(color) = child(shading, "diffuse").and_then(|d| child(d, "color")) else {
        return Some([0.6, 0.6, 0.6, 1.0]);
    };
    let v: Vec<f32> = numbers(text(color), "<color>").ok()?;
    match v[..] {
        [r, g, b] => Some([r, g, b, 1.0]),
        [r, g, b, a] => Some([r, g, b, a]),
        _ => None,
    }
}
