//! Another arm from a URDF: the kinematics from the core's loader, the visuals (or the
//! collision geometry) from the links' primitives and mesh files, each on the DH frame its
//! link rides on, the file's gripper joints moving the fingers.
//!
//! Mesh files are read through a [`MeshSource`] ([`super::mesh_source`]): files next to the
//! URDF on the desktop, the files of a dropped folder or zip in the browser. A mesh that cannot
//! be read is drawn as nothing and listed; the rest of the robot shows. A model none of
//! whose meshes could be read, or with no drawable visual at all, is drawn as capsules
//! between its joints (`skeleton`), and the summary says how to supply the meshes.

mod gripper;
mod skeleton;

pub use gripper::gripper_joints;

use gripper::{gripper_joint, joint_steps};
use skeleton::skeleton_parts;

pub use skeleton::HOW_TO_SUPPLY_MESHES;

use std::collections::HashMap;
use std::sync::Arc;

use lv5150_kin::mesh_file::{MeshData, MeshPart};
use lv5150_kin::urdf::{Geometry, UrdfModel};
use nalgebra::{Isometry3, Vector3};

use super::arm_scene::{ArmVisuals, FrameRef, JointStep, PartKind, VisualPart};
use super::mesh_source::{MeshSource, package_roots, texture_color};
use crate::color::Rgba;
use crate::error::VizError;
use crate::mesh::Mesh;

/// Most triangles drawn for one robot (all its meshes); meshes beyond are skipped and listed.
pub const MAX_ROBOT_TRIANGLES: usize = 4_000_000;

/// Which geometry of the links to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GeometrySet {
    /// The `<visual>` elements.
    #[default]
    Visual,
    /// The `<collision>` elements.
    Collision,
}

/// What building the visuals gave.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct VisualsReport {
    /// Primitive elements drawn.
    pub primitives: usize,
    /// Mesh elements drawn.
    pub meshes: usize,
    /// Triangles of the meshes drawn.
    pub mesh_triangles: usize,
    /// Elements left out, each with its link, reference and reason.
    pub skipped: Vec<String>,
    /// No mesh of the model could be drawn (or it has no visual): its links are shown as
    /// capsules between the joints (the primitives sized from its DH lengths when even
    /// those are lacking).
    pub look_alike: bool,
}

impl GeometrySet {
    /// `visual` or `collision`, as a report names the elements.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            GeometrySet::Visual => "visual",
            GeometrySet::Collision => "collision",
        }
    }
}

impl std::fmt::Display for VisualsReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} meshes ({} triangles), {} primitives",
            self.meshes, self.mesh_triangles, self.primitives
        )?;
        if !self.skipped.is_empty() {
            write!(
                f,
                "; {} not drawn: {}",
                self.skipped.len(),
                self.skipped.join("; ")
            )?;
        }
        if self.look_alike && self.skipped.is_empty() {
            write!(
                f,
                "; it has no visuals, so its links are drawn as capsules between the joints"
            )?;
        } else if self.look_alike {
            write!(f, "; {HOW_TO_SUPPLY_MESHES}")?;
        }
        Ok(())
    }
}

/// What loading a URDF text gave.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadSummary {
    /// The robot's name.
    pub robot: String,
    /// What was drawn and what not.
    pub visuals: VisualsReport,
}

impl std::fmt::Display for LoadSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.robot, self.visuals)
    }
}

/// The frame and part kind of DH frame `k`.
fn frame_and_kind(k: usize) -> (FrameRef, PartKind) {
    match k {
        0 => (FrameRef::Base, PartKind::Pedestal),
        1 => (FrameRef::Link(0), PartKind::Turntable),
        2 => (FrameRef::Link(1), PartKind::UpperArm),
        3 => (FrameRef::Link(2), PartKind::Forearm),
        4 => (FrameRef::Link(3), PartKind::Wrist),
        5 => (FrameRef::Link(4), PartKind::Gripper),
        _ => (FrameRef::Tool, PartKind::Gripper),
    }
}

#[allow(clippy::cast_possible_truncation, reason = "colour channels in 0..=1")]
fn rgba(c: [f64; 4]) -> Rgba {
    Rgba::new(c[0] as f32, c[1] as f32, c[2] as f32, 1.0)
}

/// GPU meshes of one mesh file's parts, with the parts' own colours.
type Drawable = Vec<(Arc<Mesh>, Option<Rgba>)>;

fn to_meshes(data: &MeshData) -> Result<Drawable, VizError> {
    data.parts
        .iter()
        .map(|part| {
            Ok((
                Arc::new(part_mesh(part)?),
                part.rgba.map(|c| Rgba::new(c[0], c[1], c[2], 1.0)),
            ))
        })
        .collect()
}

/// The renderer's mesh of a file part: its own normals when they are all usable, else flat
/// normals of each triangle.
fn part_mesh(part: &MeshPart) -> Result<Mesh, VizError> {
    let usable = part.normals.len() == part.positions.len()
        && part
            .normals
            .iter()
            .all(|n| (n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1.0).abs() < 0.1);
    if usable {
        return Mesh::new(
            part.positions.clone(),
            part.normals.clone(),
            part.indices.clone(),
        );
    }
    let soup: Vec<[f32; 3]> = part
        .indices
        .iter()
        .filter_map(|&i| part.positions.get(i as usize).copied())
        .collect();
    Mesh::from_triangle_soup(&soup)
}

/// Unit primitives shared by the parts.
struct Primitives {
    cuboid: Arc<Mesh>,
    cylinder: Arc<Mesh>,
    sphere: Arc<Mesh>,
}

/// The state of one pass over a model's elements: the unit primitives, the meshes read so
/// far, the texture colours, the parts placed and the report.
struct Builder<'a> {
    unit: Primitives,
    source: &'a mut dyn MeshSource,
    roots: HashMap<String, std::path::PathBuf>,
    textures: HashMap<String, Option<Rgba>>,
    cache: HashMap<std::path::PathBuf, Result<Drawable, String>>,
    parts: Vec<VisualPart>,
    report: VisualsReport,
}

/// Where an element goes: its frame, its pose there, the arm's part it belongs to and the
/// gripper joints it rides on.
struct Placement<'a> {
    link: &'a str,
    frame: FrameRef,
    frame_from_mesh: Isometry3<f64>,
    kind: PartKind,
    steps: &'a [JointStep],
    color: Option<Rgba>,
}

impl Placement<'_> {
    fn part(
        &self,
        mesh: Arc<Mesh>,
        scale: Vector3<f64>,
        color: Option<Rgba>,
        symmetric: bool,
    ) -> VisualPart {
        VisualPart {
            frame: self.frame,
            frame_from_mesh: self.frame_from_mesh,
            mesh,
            scale,
            kind: self.kind,
            finger_side: None,
            symmetric,
            color,
            joint_steps: self.steps.to_vec(),
        }
    }
}

impl Builder<'_> {
    /// The colour of a visual's material: its RGBA, else its texture's mean colour.
    fn material_color(&mut self, material: Option<&lv5150_kin::urdf::Material>) -> Option<Rgba> {
        let material = material?;
        if let Some(c) = material.rgba {
            return Some(rgba(c));
        }
        let texture = material.texture.as_ref()?;
        if let Some(known) = self.textures.get(texture) {
            return *known;
        }
        let color = texture_color(texture, &self.roots, self.source);
        self.textures.insert(texture.clone(), color);
        color
    }

    /// Places one element: a primitive scaled from the unit ones, or a mesh file's parts
    /// (read once per file; listed in the report when it cannot be read or is too large).
    fn add(&mut self, at: &Placement<'_>, geometry: &Geometry) -> Result<(), VizError> {
        let color = at.color;
        let (mesh, scale, symmetric) = match geometry {
            Geometry::Box { size } => (Arc::clone(&self.unit.cuboid), *size, true),
            Geometry::Cylinder { radius, length } => (
                Arc::clone(&self.unit.cylinder),
                Vector3::new(2.0 * radius, 2.0 * radius, *length),
                true,
            ),
            Geometry::Capsule { radius, length } => (
                Arc::new(Mesh::capsule(*radius, *length, 24, 8)?),
                Vector3::repeat(1.0),
                false,
            ),
            Geometry::Sphere { radius } => (
                Arc::clone(&self.unit.sphere),
                Vector3::repeat(2.0 * radius),
                true,
            ),
            Geometry::Mesh {
                path,
                reference,
                scale,
            } => {
                self.add_mesh(at, path, reference, *scale);
                return Ok(());
            }
        };
        self.parts.push(at.part(mesh, scale, color, symmetric));
        self.report.primitives += 1;
        Ok(())
    }

    fn add_mesh(
        &mut self,
        at: &Placement<'_>,
        path: &std::path::Path,
        reference: &str,
        scale: Vector3<f64>,
    ) {
        let source = &mut *self.source;
        let loaded = self.cache.entry(path.to_path_buf()).or_insert_with(|| {
            source
                .mesh(path, reference)
                .and_then(|data| to_meshes(&data).map_err(|e| e.to_string()))
        });
        let meshes = match loaded {
            Ok(meshes) => meshes.clone(),
            Err(why) => {
                self.report.skipped.push(format!("{}: {why}", at.link));
                return;
            }
        };
        let triangles: usize = meshes.iter().map(|(m, _)| m.triangle_count()).sum();
        if self.report.mesh_triangles + triangles > MAX_ROBOT_TRIANGLES {
            self.report.skipped.push(format!(
                "{}: {reference}: more than the {MAX_ROBOT_TRIANGLES} triangles drawn for one robot",
                at.link
            ));
            return;
        }
        self.report.mesh_triangles += triangles;
        self.report.meshes += 1;
        for (mesh, own) in meshes {
            self.parts
                .push(at.part(mesh, scale, at.color.or(own), false));
        }
    }
}

/// Adds the meshes the loader could not resolve to the report's left-out elements, each
/// once (a mesh used by several elements of a link fails once), saying whether it is a
/// visual or a collision element.
fn list_missing(report: &mut VisualsReport, model: &UrdfModel, set: GeometrySet) {
    for missing in &model.missing_meshes {
        if missing.collision == (set == GeometrySet::Collision) {
            report.skipped.push(format!(
                "{}: {}: {}",
                missing.link, missing.reference, missing.reason
            ));
        }
    }
    let mut seen = std::collections::HashSet::new();
    report.skipped.retain(|s| seen.insert(s.clone()));
    for entry in &mut report.skipped {
        *entry = format!("{} ({})", entry, set.name());
    }
}

/// The visuals (or collision geometry) of `model`'s links, each on its DH frame, coloured
/// by its URDF material, else its mesh file's colour, else the part of the arm it belongs
/// to; with what was drawn and what was left out.
///
/// # Errors
/// [`VizError::InvalidMesh`] for a primitive whose size the renderer refuses (the loader
/// already rejects non-positive and huge sizes, so in practice never).
pub fn visuals_from_model(
    model: &UrdfModel,
    set: GeometrySet,
    source: &mut dyn MeshSource,
) -> Result<(ArmVisuals, VisualsReport), VizError> {
    let drivers = gripper_joints(model);
    let mut builder = Builder {
        unit: Primitives {
            cuboid: Arc::new(Mesh::cuboid(&Vector3::repeat(0.5))?),
            cylinder: Arc::new(Mesh::cylinder(0.5, 1.0, 32)?),
            sphere: Arc::new(Mesh::sphere(0.5, 24, 12)?),
        },
        roots: package_roots(model),
        source,
        textures: HashMap::new(),
        cache: HashMap::new(),
        parts: Vec::new(),
        report: VisualsReport::default(),
    };
    for (li, link) in model.links.iter().enumerate() {
        let (rigid, steps) = joint_steps(model, li, &drivers);
        let (frame, kind) = frame_and_kind(model.links[rigid].dh_frame);
        let frame_from_link = if steps.is_empty() {
            link.dh_frame_from_link
        } else {
            Isometry3::identity()
        };
        let elements: Vec<(Isometry3<f64>, &Geometry, Option<Rgba>)> = match set {
            GeometrySet::Visual => link
                .visuals
                .iter()
                .map(|v| {
                    let color = builder.material_color(v.material.as_ref());
                    (v.link_from_geometry, &v.geometry, color)
                })
                .collect(),
            GeometrySet::Collision => link
                .collisions
                .iter()
                .map(|c| (c.link_from_geometry, &c.geometry, None))
                .collect(),
        };
        for (link_from_geometry, geometry, color) in elements {
            let at = Placement {
                link: &link.name,
                frame,
                frame_from_mesh: frame_from_link * link_from_geometry,
                kind,
                steps: &steps,
                color,
            };
            builder.add(&at, geometry)?;
        }
    }
    let mut report = builder.report;
    list_missing(&mut report, model, set);
    let mut parts = builder.parts;
    // None of the meshes could be read (or nothing to draw): the links as capsules, beside
    // the file's own primitives.
    if report.meshes == 0 && (parts.is_empty() || !report.skipped.is_empty()) {
        let skeleton = skeleton_parts(model)?;
        if skeleton.is_empty() && parts.is_empty() {
            report.look_alike = true;
            return Ok((ArmVisuals::primitives(&model.arm)?, report));
        }
        report.look_alike = !skeleton.is_empty();
        parts.extend(skeleton);
    }
    let gripper_joints = drivers.iter().map(|&ji| gripper_joint(model, ji)).collect();
    Ok((
        ArmVisuals {
            parts,
            gripper_joints,
        },
        report,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::mesh_source::FileMeshes;
    use lv5150_kin::urdf::UrdfOptions;

    const LV5150: &str = include_str!("../../../../assets/lv5150/lv5150.urdf");

    #[test]
    fn a_missing_or_broken_mesh_is_listed_and_the_rest_shows() {
        let dir = std::env::temp_dir().join(format!("lv5150-meshes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // One good binary STL (a triangle in mm), one truncated, one that is not there.
        let mut stl = vec![0_u8; 80];
        stl.extend_from_slice(&1_u32.to_le_bytes());
        stl.extend_from_slice(&[0_u8; 12]);
        for c in [0.0_f32, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 100.0, 0.0] {
            stl.extend_from_slice(&c.to_le_bytes());
        }
        stl.extend_from_slice(&[0_u8; 2]);
        std::fs::write(dir.join("good.stl"), &stl).unwrap();
        std::fs::write(dir.join("broken.stl"), &stl[..90]).unwrap();
        let mesh = |file: &str, rgba: &str| {
            format!(
                "<visual><origin xyz='0.1 0 0' rpy='0 0 0'/><geometry><mesh filename='{file}' \
                 scale='0.001 0.002 0.001'/></geometry><material name='m_{rgba}'><color \
                 rgba='{rgba}'/></material></visual>"
            )
        };
        let extra = [
            mesh("good.stl", "0.2 0.4 0.6 1"),
            mesh("broken.stl", "1 0 0 1"),
            mesh("missing.stl", "0 1 0 1"),
            mesh("missing.stl", "0 1 0 1"),
        ]
        .concat();
        let xml = LV5150.replacen(
            "<link name=\"base\">",
            &format!("<link name=\"base\">{extra}"),
            1,
        );
        let path = dir.join("arm.urdf");
        std::fs::write(&path, xml).unwrap();
        let model = lv5150_kin::urdf::load_urdf(&path, &UrdfOptions::default()).unwrap();
        let (visuals, report) =
            visuals_from_model(&model, GeometrySet::Visual, &mut FileMeshes).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(report.meshes, 1, "{report}");
        // The missing mesh, referenced twice, is listed once; each entry says its set.
        assert_eq!(report.skipped.len(), 2, "{report}");
        assert!(
            report.skipped.iter().all(|s| s.ends_with("(visual)")),
            "{report}"
        );
        assert!(
            report.skipped.iter().any(|s| s.contains("missing.stl")),
            "{report}"
        );
        assert!(
            report
                .skipped
                .iter()
                .any(|s| s.contains("broken.stl") && s.contains("truncated")),
            "{report}"
        );
        assert!(report.primitives > 5, "the primitives still show: {report}");
        // The good mesh: the URDF's scale and colour.
        let part = visuals
            .parts
            .iter()
            .find(|p| p.mesh.triangle_count() == 1)
            .unwrap();
        assert_eq!(part.scale, Vector3::new(0.001, 0.002, 0.001));
        let c = part.color.unwrap();
        assert!((c.r - 0.2).abs() < 1e-6 && (c.b - 0.6).abs() < 1e-6);
    }
}
