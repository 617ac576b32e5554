//! The validated tree of a parsed URDF: every check urdf-rs does not make (names, links of
//! joints, one parent, no cycle, one root, numbers and sizes, limits, mimic joints), the
//! links ordered parents first, and their geometry with the meshes that did not resolve.

use std::collections::HashMap;

use nalgebra::{Isometry3, Vector3};

use super::joints::{Names, check_mimic_cycles, joint};
use super::values::{bad, check_values, pose};
use super::{
    Collision, Geometry, Material, MissingMesh, UrdfJoint, UrdfLink, Visual, inertial, mesh,
};
use crate::arm::MAX_LENGTH;
use crate::error::ModelError;
use crate::error::UrdfError;

/// The validated tree, links ordered parents first.
pub(crate) struct Tree {
    pub links: Vec<UrdfLink>,
    pub joints: Vec<UrdfJoint>,
    pub missing: Vec<MissingMesh>,
}

fn geometry(
    element: &dyn Fn() -> String,
    link: &str,
    g: &urdf_rs::Geometry,
    roots: &mesh::MeshRoots,
) -> Result<Geometry, ModelError> {
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            check_values(element, "box size", &size.0, MAX_LENGTH, true)?;
            Geometry::Box {
                size: Vector3::from(size.0),
            }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            check_values(element, "cylinder radius", &[*radius], MAX_LENGTH, true)?;
            check_values(element, "cylinder length", &[*length], MAX_LENGTH, true)?;
            Geometry::Cylinder {
                radius: *radius,
                length: *length,
            }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            check_values(element, "capsule radius", &[*radius], MAX_LENGTH, true)?;
            check_values(element, "capsule length", &[*length], MAX_LENGTH, true)?;
            Geometry::Capsule {
                radius: *radius,
                length: *length,
            }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            check_values(element, "sphere radius", &[*radius], MAX_LENGTH, true)?;
            Geometry::Sphere { radius: *radius }
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map_or([1.0; 3], |s| s.0);
            check_values(element, "mesh scale", &scale, 1e6, true)?;
            Geometry::Mesh {
                path: roots.resolve(link, filename)?,
                reference: filename.clone(),
                scale: Vector3::from(scale),
            }
        }
    })
}

fn material(
    element: &dyn Fn() -> String,
    m: &urdf_rs::Material,
    named: &HashMap<&str, &urdf_rs::Material>,
) -> Result<Material, ModelError> {
    let color = m
        .color
        .as_ref()
        .or_else(|| named.get(m.name.as_str()).and_then(|g| g.color.as_ref()));
    let rgba = match color {
        Some(c) => {
            for &v in &c.rgba.0 {
                if !(0.0..=1.0).contains(&v) {
                    return Err(bad(element(), "material rgba", v, "must be in 0..=1"));
                }
            }
            Some(c.rgba.0)
        }
        None => None,
    };
    let texture = m
        .texture
        .as_ref()
        .or_else(|| named.get(m.name.as_str()).and_then(|g| g.texture.as_ref()))
        .map(|t| t.filename.clone());
    Ok(Material {
        name: m.name.clone(),
        rgba,
        texture,
    })
}

impl Tree {
    /// Validates a parsed URDF: names, joints, the link order, geometry.
    pub(super) fn build(
        robot: &urdf_rs::Robot,
        roots: &mesh::MeshRoots,
    ) -> Result<Tree, ModelError> {
        // Links and joints: unique, non-empty names.
        let link_index = unique_names(robot.links.iter().map(|l| l.name.as_str()), "link")?;
        if robot.links.is_empty() {
            return Err(ModelError::from(UrdfError::Root {
                roots: Vec::new(),
                count: 0,
            }));
        }
        let joint_index = unique_names(robot.joints.iter().map(|j| j.name.as_str()), "joint")?;
        // Joints: links exist, one parent per link, values sane.
        let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut joints = Vec::with_capacity(robot.joints.len());
        for (ji, j) in robot.joints.iter().enumerate() {
            let names = Names {
                robot,
                links: &link_index,
                joints: &joint_index,
            };
            joints.push(joint(&names, ji, j, &mut parent_of)?);
        }
        check_mimic_cycles(&joints)?;
        let order = link_order(robot, &joints, &parent_of)?;
        // Renumber links parents first.
        let mut new_index = vec![0; robot.links.len()];
        for (new, &old) in order.iter().enumerate() {
            new_index[old] = new;
        }
        for j in &mut joints {
            j.parent = new_index[j.parent];
            j.child = new_index[j.child];
        }
        let (links, missing) = links(robot, &order, &parent_of, roots)?;
        Ok(Tree {
            links,
            joints,
            missing,
        })
    }
}

/// The links in depth-first order from the one root (parents first); a cycle, a link not
/// reached, or several roots are refused.
fn link_order(
    robot: &urdf_rs::Robot,
    joints: &[UrdfJoint],
    parent_of: &[Option<usize>],
) -> Result<Vec<usize>, ModelError> {
    // One root, every link reachable from it (else a cycle).
    let root_links: Vec<usize> = (0..robot.links.len())
        .filter(|&i| parent_of[i].is_none())
        .collect();
    if root_links.is_empty() {
        return Err(ModelError::from(UrdfError::Cycle {
            link: robot.links[0].name.clone(),
        }));
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (ji, j) in joints.iter().enumerate() {
        children[j.parent].push(ji);
    }
    let mut order = Vec::with_capacity(robot.links.len());
    let mut reached = vec![false; robot.links.len()];
    for &r in &root_links {
        let mut stack = vec![r];
        while let Some(l) = stack.pop() {
            if reached[l] {
                continue;
            }
            reached[l] = true;
            order.push(l);
            for &ji in children[l].iter().rev() {
                stack.push(joints[ji].child);
            }
        }
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        return Err(ModelError::from(UrdfError::Cycle {
            link: robot.links[l].name.clone(),
        }));
    }
    if root_links.len() > 1 {
        return Err(ModelError::from(UrdfError::Root {
            roots: root_links
                .iter()
                .take(10)
                .map(|&i| robot.links[i].name.clone())
                .collect(),
            count: root_links.len(),
        }));
    }
    Ok(order)
}

/// Every link's visuals, collisions and inertial, in `order`; the meshes that did not
/// resolve, listed.
fn links(
    robot: &urdf_rs::Robot,
    order: &[usize],
    parent_of: &[Option<usize>],
    roots: &mesh::MeshRoots,
) -> Result<(Vec<UrdfLink>, Vec<MissingMesh>), ModelError> {
    let named: HashMap<&str, &urdf_rs::Material> = robot
        .materials
        .iter()
        .map(|m| (m.name.as_str(), m))
        .collect();
    let mut links = Vec::with_capacity(order.len());
    let mut missing = Vec::new();
    for &old in order {
        let l = &robot.links[old];
        let mut visuals = Vec::new();
        for (k, v) in l.visual.iter().enumerate() {
            let element = || format!("link {:?} visual {k}", l.name);
            let found = geometry(&element, &l.name, &v.geometry, roots);
            let Some(geometry) = keep_missing(found, &l.name, &v.geometry, false, &mut missing)?
            else {
                continue;
            };
            visuals.push(Visual {
                name: v.name.clone(),
                link_from_geometry: pose(&element, &v.origin)?,
                geometry,
                material: v
                    .material
                    .as_ref()
                    .map(|m| material(&element, m, &named))
                    .transpose()?,
            });
        }
        let mut collisions = Vec::new();
        for (k, c) in l.collision.iter().enumerate() {
            let element = || format!("link {:?} collision {k}", l.name);
            let found = geometry(&element, &l.name, &c.geometry, roots);
            let Some(geometry) = keep_missing(found, &l.name, &c.geometry, true, &mut missing)?
            else {
                continue;
            };
            collisions.push(Collision {
                name: c.name.clone(),
                link_from_geometry: pose(&element, &c.origin)?,
                geometry,
            });
        }
        links.push(UrdfLink {
            name: l.name.clone(),
            parent_joint: parent_of[old],
            dh_frame: 0,
            dh_frame_from_link: Isometry3::identity(),
            moving_joints: Vec::new(),
            visuals,
            collisions,
            inertial: inertial::parse(l)?,
        });
    }
    Ok((links, missing))
}

/// A resolved geometry, or `None` with the mesh listed in `missing` when its reference
/// cannot be resolved (kinematics needs no mesh); other errors pass through.
fn keep_missing(
    found: Result<Geometry, ModelError>,
    link: &str,
    g: &urdf_rs::Geometry,
    collision: bool,
    missing: &mut Vec<MissingMesh>,
) -> Result<Option<Geometry>, ModelError> {
    let reason = match found {
        Ok(g) => return Ok(Some(g)),
        Err(ModelError::Urdf {
            error: UrdfError::MeshNotFound { searched, .. },
            ..
        }) => {
            if searched.is_empty() {
                "not found: a URDF given as text resolves meshes only with a base folder".into()
            } else {
                let mut list = searched
                    .iter()
                    .take(4)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ");
                if searched.len() > 4 {
                    list = format!("{list} and {} more", searched.len() - 4);
                }
                format!("not found (looked for {list})")
            }
        }
        Err(ModelError::Urdf {
            error: UrdfError::MeshOutsideRoots { condition, .. },
            ..
        }) => format!("refused: {condition}"),
        Err(e) => return Err(e),
    };
    let reference = match g {
        urdf_rs::Geometry::Mesh { filename, .. } => filename.clone(),
        _ => String::new(),
    };
    missing.push(MissingMesh {
        link: link.to_owned(),
        reference,
        collision,
        reason,
    });
    Ok(None)
}

/// Index of each name, refusing an empty name or one given twice (`element`: `link` or
/// `joint`).
fn unique_names<'a>(
    names: impl Iterator<Item = &'a str>,
    element: &'static str,
) -> Result<HashMap<&'a str, usize>, ModelError> {
    let mut index = HashMap::new();
    for (i, name) in names.enumerate() {
        if name.trim().is_empty() {
            return Err(ModelError::from(UrdfError::MissingAttribute {
                element: element.into(),
                attribute: "name",
                offset: 0,
            }));
        }
        if index.insert(name, i).is_some() {
            return Err(ModelError::from(UrdfError::DuplicateName {
                kind: element,
                name: name.to_owned(),
            }));
        }
    }
    Ok(index)
}
