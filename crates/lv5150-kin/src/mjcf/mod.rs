//! MuJoCo models (MJCF): the kinematic tree of `<worldbody>` read into the same
//! [`UrdfModel`] a URDF gives, so that the chain, the tool frame, the family fit, the
//! exactness to the file and the refinement are the URDF loader's own.
//!
//! Read: `<compiler angle eulerseq meshdir assetdir autolimits>`, `<default>` classes (nested,
//! inherited) with `class` and `childclass`, `<include file>` (inside the model's folder),
//! bodies with `pos` and `quat` (w x y z), `axisangle`, `euler`, `xyaxes` or `zaxis`; hinge
//! and slide joints (`axis`, `range`, `limited`, `pos`: a joint away from the body's origin),
//! `<inertial>` (`diaginertia` with its `quat`, or `fullinertia`), geoms (mesh through
//! `<asset><mesh>`, box, sphere, capsule, cylinder, `fromto`) drawn and, unless
//! `contype = conaffinity = 0`, collided (group 3 is collision only), and named `<site>`s
//! as links fixed to their body (candidate tool frames: name one with
//! [`UrdfOptions::tool_link`]). Frames: `world` is the base link, so poses are MuJoCo's
//! world coordinates; a body's link has its frame at its joint's `pos`.
//! Refused with the file, line and element: free and ball joints, several joints in one
//! body, a joint `ref`, unknown classes and mesh assets, bad numbers.
//!
//! ```
//! use lv5150_kin::mjcf::load_mjcf_str;
//! use lv5150_kin::urdf::UrdfOptions;
//!
//! let xml = r#"<mujoco><compiler angle="radian"/><worldbody>
//!   <body name="base"><joint name="yaw" range="-3 3"/><geom size="0.05"/>
//!   <body name="upper" pos="0 0 0.1"><joint name="shoulder" axis="0 1 0" range="-2 2"/>
//!   <body name="fore" pos="0.2 0 0"><joint name="elbow" axis="0 1 0" range="-2 2"/>
//!   <body name="wrist" pos="0.2 0 0"><joint name="pitch" axis="0 1 0" range="-2 2"/>
//!   <body name="hand" pos="0.05 0 0"><joint name="roll" axis="1 0 0" range="-3 3"/>
//!   <site name="tool" pos="0.1 0 0"/></body></body></body></body></body>
//! </worldbody></mujoco>"#;
//! let model = load_mjcf_str(xml, &UrdfOptions::default())?;
//! assert_eq!(model.links[model.tool_link].name, "tool");
//! let home = model.arm.fk(&lv5150_kin::Joints::zeros());
//! assert!((home.translation.vector - nalgebra::Vector3::new(0.55, 0.0, 0.1)).norm() < 1e-12);
//! # Ok::<(), lv5150_kin::ModelError>(())
//! ```

mod convert;
mod defaults;
mod frames;
mod xml;

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Isometry3;

use crate::arm::Arm;
use crate::error::{ModelError, UrdfError};
use crate::urdf::{UrdfModel, UrdfOptions, load_urdf_str};
pub use xml::MAX_INCLUDE_DEPTH;
use xml::{El, Fail};

impl Fail {
    fn into_error(self, top: &str) -> ModelError {
        ModelError::Urdf {
            file: top.to_owned(),
            error: UrdfError::Mjcf {
                file: self.file,
                line: self.line,
                element: self.element,
                reason: self.reason,
            },
        }
    }
}

/// The MJCF file at `path` as URDF text (meshes relative to its folder).
///
/// # Errors
/// [`ModelError::Urdf`] with [`UrdfError::Mjcf`] naming the file, line and element.
pub fn mjcf_to_urdf(path: impl AsRef<Path>) -> Result<String, ModelError> {
    let path = path.as_ref();
    let top = path.display().to_string();
    let root = xml::read(path).map_err(|f| f.into_error(&top))?;
    convert_root(&root).map_err(|f| f.into_error(&top))
}

/// The MJCF file at `path` in a set of files in memory (see
/// [`MemoryFiles`](crate::urdf::MemoryFiles)) as URDF text: its `<include>`s come from the
/// set, inside the model's folder; mesh paths stay relative to that folder.
///
/// # Errors
/// As [`mjcf_to_urdf`].
pub fn mjcf_to_urdf_in(
    files: &dyn crate::urdf::MemoryFiles,
    path: &str,
) -> Result<String, ModelError> {
    let root = xml::read_in(files, path).map_err(|f| f.into_error(path))?;
    convert_root(&root).map_err(|f| f.into_error(path))
}

/// Whether MJCF text is a MuJoCo model: its first 4 KiB hold `<mujoco`.
#[must_use]
pub fn is_mjcf_text(text: &[u8]) -> bool {
    let head = &text[..text.len().min(4096)];
    String::from_utf8_lossy(head).contains("<mujoco")
}

/// Loads a MuJoCo model: the arm and every link's geometry, as [`crate::urdf::load_urdf`]
/// does for a URDF (the same options; `base_dir` defaults to the model's folder).
///
/// # Errors
/// As [`mjcf_to_urdf`], then as [`crate::urdf::load_urdf`] for the arm.
pub fn load_mjcf(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    let path = path.as_ref();
    let text = mjcf_to_urdf(path)?;
    let mut o = options.clone();
    if o.base_dir.is_none() {
        o.base_dir = path.parent().map(Path::to_path_buf);
    }
    let mut model = load_urdf_str(&text, &o).map_err(|e| e.in_file(&path.display().to_string()))?;
    model.source = Some(path.to_path_buf());
    Ok(model)
}

/// [`load_mjcf`] of MJCF text; includes and meshes resolve in [`UrdfOptions::base_dir`].
///
/// # Errors
/// As [`load_mjcf`].
pub fn load_mjcf_str(text: &str, options: &UrdfOptions) -> Result<UrdfModel, ModelError> {
    const TEXT: &str = "the MJCF text";
    let dir = options.base_dir.clone().unwrap_or_default();
    let root = xml::read_str(text, &dir).map_err(|f| f.into_error(TEXT))?;
    let urdf = convert_root(&root).map_err(|f| f.into_error(TEXT))?;
    load_urdf_str(&urdf, options).map_err(|e| e.in_file(TEXT))
}

impl Arm {
    /// The arm of a MuJoCo model (see the [`mjcf`](crate::mjcf) module).
    ///
    /// # Errors
    /// As [`load_mjcf`].
    pub fn from_mjcf_file(
        path: impl AsRef<Path>,
        options: &UrdfOptions,
    ) -> Result<Arm, ModelError> {
        load_mjcf(path, options).map(|m| m.arm)
    }
}

/// Whether a path looks like an MJCF model: an `.xml` or `.mjcf` file whose root is
/// `<mujoco>` (the first 4 KiB are read).
#[must_use]
pub fn is_mjcf_path(path: &Path) -> bool {
    use std::io::Read;
    let ext = path.extension().map(std::ffi::OsStr::to_ascii_lowercase);
    if !ext.is_some_and(|e| e == "xml" || e == "mjcf") {
        return false;
    }
    let mut head = [0u8; 4096];
    let n = std::fs::File::open(path)
        .and_then(|mut f| f.read(&mut head))
        .unwrap_or(0);
    String::from_utf8_lossy(&head[..n]).contains("<mujoco")
}

fn convert_root(root: &El) -> Result<String, Fail> {
    if root.name != "mujoco" {
        return Err(root.fail("the root element is not <mujoco>"));
    }
    let cx = context(root)?;
    let mut out = convert::Out::new();
    let model = root.attr("model").unwrap_or("mjcf");
    let _ = write!(
        out.text,
        "<robot name=\"{}\">\n<link name=\"world\"/>\n",
        model.replace(['"', '<', '&'], "_")
    );
    for wb in root.children.iter().filter(|c| c.name == "worldbody") {
        let class = wb.attr("childclass").unwrap_or("main");
        for b in wb.children.iter().filter(|c| c.name == "body") {
            cx.body(b, "world", &Isometry3::identity(), class, &mut out, 0)?;
        }
    }
    out.text.push_str("</robot>\n");
    Ok(out.text)
}

/// `<compiler>`, the mesh assets and the classes.
fn context(root: &El) -> Result<convert::Context, Fail> {
    let mut angles = frames::Angles::default();
    let mut autolimits = true;
    let (mut meshdir, mut assetdir) = (None, None);
    for c in root.children.iter().filter(|c| c.name == "compiler") {
        match c.attr("angle") {
            Some("radian") => angles.degrees = false,
            Some("degree") => angles.degrees = true,
            Some(other) => return Err(c.fail(format!("angle={other:?}: degree or radian"))),
            None => {}
        }
        if let Some(s) = c.attr("eulerseq") {
            s.clone_into(&mut angles.eulerseq);
        }
        if let Some(a) = c.attr("autolimits") {
            autolimits = a == "true";
        }
        meshdir = c.attr("meshdir").map(str::to_owned).or(meshdir);
        assetdir = c.attr("assetdir").map(str::to_owned).or(assetdir);
    }
    let mut meshes = Vec::new();
    for m in root
        .children
        .iter()
        .filter(|c| c.name == "asset")
        .flat_map(|a| a.children.iter().filter(|c| c.name == "mesh"))
    {
        let Some(file) = m.attr("file") else {
            return Err(m.fail("a mesh without a file is not read"));
        };
        let name = m.attr("name").map_or_else(
            || {
                Path::new(file)
                    .file_stem()
                    .map_or(String::new(), |s| s.to_string_lossy().into_owned())
            },
            str::to_owned,
        );
        meshes.push((
            name,
            file.to_owned(),
            m.attr("scale").unwrap_or("1 1 1").to_owned(),
        ));
    }
    Ok(convert::Context {
        angles,
        autolimits,
        meshdir: meshdir.or(assetdir).unwrap_or_default(),
        meshes,
        defaults: defaults::Defaults::read(root)?,
    })
}
