//! [`UrdfError`]: what is wrong in a URDF, carried by [`ModelError::Urdf`](super::ModelError::Urdf)
//! with the file it is in.

use super::Sig;

/// What is wrong in a URDF (the file is in the [`ModelError::Urdf`](super::ModelError::Urdf)
/// that carries it).
///
/// ```
/// use lv5150_kin::urdf::{UrdfOptions, load_urdf_str};
/// use lv5150_kin::{ModelError, UrdfError};
///
/// let err = load_urdf_str("<robot name=\"r\"><link/></robot>", &UrdfOptions::default()).unwrap_err();
/// assert!(matches!(
///     &err,
///     ModelError::Urdf { file, error: UrdfError::MissingAttribute { attribute: "name", .. } }
///         if file == "the URDF text"
/// ));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// A URDF file could not be read.
    #[error("cannot read the URDF: {reason}")]
    Io {
        /// The operating system's reason.
        reason: String,
    },
    /// A URDF is larger than the loader accepts (bytes or XML elements).
    #[error("the URDF has {size} {what}, more than the {max} accepted")]
    TooLarge {
        /// `bytes` or `elements`.
        what: &'static str,
        /// The size found (for a file larger than the limit, at least `max + 1`).
        size: u64,
        /// The largest size accepted.
        max: u64,
    },
    /// The XML nests elements deeper than any URDF needs.
    #[error("XML elements nest {depth} deep at byte {offset}, more than the {max} accepted")]
    TooDeep {
        /// The depth reached.
        depth: usize,
        /// The largest depth accepted.
        max: usize,
        /// Byte offset of the element that went too deep.
        offset: usize,
    },
    /// The XML has a document type declaration (`<!DOCTYPE`, `<!ENTITY`): refused, so that
    /// entity expansion cannot blow up. URDF never needs one.
    #[error("document type declarations and entities are not accepted in a URDF (byte {offset})")]
    Doctype {
        /// Byte offset of the declaration.
        offset: usize,
    },
    /// The text is not well-formed XML, or not a URDF `<robot>` as urdf-rs reads it.
    #[error("not a well-formed URDF: {reason}")]
    Syntax {
        /// What the scanner or the parser found.
        reason: String,
    },
    /// A xacro file cannot be expanded: a construct that is not supported, an expression
    /// that does not evaluate, a missing argument, macro or include, or a bound passed.
    #[error("{file}:{line}: {construct}: {reason}")]
    Xacro {
        /// The xacro file (the included one, when the error is in an include).
        file: String,
        /// The line of the element (1-based; 0 when not known).
        line: u32,
        /// The construct: an element such as `xacro:include`, or the text evaluated.
        construct: String,
        /// What is wrong.
        reason: String,
    },
    /// A MuJoCo model (MJCF) cannot be read: an element or value that is not supported or
    /// not valid.
    #[error("{file}:{line}: <{element}>: {reason}")]
    Mjcf {
        /// The MJCF file (the included one, when the error is in an include).
        file: String,
        /// The line of the element (1-based; 0 when not known).
        line: u32,
        /// The element, e.g. `joint`.
        element: String,
        /// What is wrong.
        reason: String,
    },
    /// A `<link>` or `<joint>` lacks a required attribute, or it is empty.
    #[error("a <{element}> has no {attribute:?} attribute (byte {offset})")]
    MissingAttribute {
        /// `link` or `joint`.
        element: String,
        /// The attribute (`name`, `type`).
        attribute: &'static str,
        /// Byte offset of the element.
        offset: usize,
    },
    /// A joint has a type URDF does not define.
    #[error("joint {joint:?} has the unknown type {value:?}")]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type given.
        value: String,
    },
    /// Two links or two joints have the same name.
    #[error("two {kind}s are named {name:?}")]
    DuplicateName {
        /// `link` or `joint`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A joint refers to a link (or a mimic to a joint) that does not exist.
    #[error("joint {joint:?} refers to the {role} {link:?}, which does not exist")]
    DanglingJoint {
        /// The joint.
        joint: String,
        /// `parent link`, `child link` or `mimicked joint`.
        role: &'static str,
        /// The missing link (or joint).
        link: String,
    },
    /// Mimic joints follow each other in a circle.
    #[error("joint {joint:?} mimics itself through a circle of mimic joints")]
    MimicCycle {
        /// A joint on the circle.
        joint: String,
    },
    /// A link is the child of two joints.
    #[error("link {link:?} is the child of two joints, {first:?} and {second:?}")]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second joint naming it as child.
        second: String,
    },
    /// The joints form a cycle.
    #[error("the joints form a cycle through link {link:?}")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// The URDF has no links, or more than one root link (links that are no joint's child).
    #[error(
        "a URDF needs exactly one root link, found {count}{}: {roots:?}",
        if *count > roots.len() { format!(", the first {}", roots.len()) } else { String::new() }
    )]
    Root {
        /// The first root links found (at most ten).
        roots: Vec<String>,
        /// How many root links there are.
        count: usize,
    },
    /// A number in the URDF is NaN, infinite, absurdly large, or out of its range.
    #[error("{element}: {field} = {} is refused: {condition}", Sig(*value))]
    BadValue {
        /// The element, e.g. `joint "elbow"` or `link "base" visual 0`.
        element: String,
        /// The field, e.g. `origin xyz` or `box size`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The condition it fails.
        condition: String,
    },
    /// A joint's axis is the zero vector.
    #[error("joint {joint:?} has a zero axis {axis:?}")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A revolute or prismatic joint has no `<limit>` (or an empty one, `lower = upper`).
    #[error(
        "{kind} joint {joint:?} has no range of motion: lower = upper = {value} (a missing <limit> reads as 0, 0); give lower < upper, or make it continuous for an unlimited joint"
    )]
    MissingLimits {
        /// The joint.
        joint: String,
        /// `revolute` or `prismatic`.
        kind: &'static str,
        /// The value of both limits.
        value: f64,
    },
    /// The tool link named in the options does not exist.
    #[error("there is no link {link:?}; the file's links are {}", name_list(links))]
    UnknownLink {
        /// The link asked for.
        link: String,
        /// The links the file has, in its order.
        links: Vec<String>,
    },
    /// The arm's chain cannot be found without naming the tool link.
    #[error(
        "link {link:?}: {condition}; name the tool link (the `tool_link` option, `--tool-link` on the command line)"
    )]
    AmbiguousChain {
        /// The link where the chain branches.
        link: String,
        /// What is ambiguous.
        condition: String,
    },
    /// The chain from the root to the tool link does not have five revolute joints.
    #[error(
        "the chain from {root:?} to {tool:?} has {count} revolute joints {joints:?}; the family has 5 (yaw, three parallel pitches, roll): name the base or tool link if the arm starts or ends elsewhere"
    )]
    JointCount {
        /// The root link.
        root: String,
        /// The tool link.
        tool: String,
        /// The number of revolute (or continuous) joints found.
        count: usize,
        /// Their names.
        joints: Vec<String>,
    },
    /// The chain is not of the family (a prismatic joint in it, axes not yaw, three parallel
    /// pitch joints and a roll, or a roll axis out of the arm's plane).
    #[error("joint {joint:?}: {condition} (value {value:e})")]
    NotFamily {
        /// The joint whose condition failed.
        joint: String,
        /// The condition that failed.
        condition: String,
        /// The measured deviation, length (m) or angle (rad, as a sine) as the condition says.
        value: f64,
    },
    /// A mesh reference is absolute, climbs out with `..`, uses another scheme than
    /// `package://`, or resolves (through a symbolic link) outside its root.
    #[error("link {link:?}: mesh {mesh:?} is refused: {condition}")]
    MeshOutsideRoots {
        /// The link.
        link: String,
        /// The mesh reference as written.
        mesh: String,
        /// Why it is refused.
        condition: String,
    },
    /// A mesh reference resolves to no file in the allowed roots.
    #[error("link {link:?}: mesh {mesh:?} not found in the URDF's folder or the package paths")]
    MeshNotFound {
        /// The link.
        link: String,
        /// The mesh reference as written.
        mesh: String,
        /// The candidate paths tried.
        searched: Vec<String>,
    },
    /// A link's `<inertial>` is not a rigid body's: a tensor that is not positive definite,
    /// principal moments violating the triangle inequality, or a tensor without a mass.
    #[error("link {link:?}: inertia {inertia:?} (ixx ixy ixz iyy iyz izz) is refused: {condition}")]
    BadInertia {
        /// The link.
        link: String,
        /// The six numbers as given: ixx, ixy, ixz, iyy, iyz, izz (kg·m²).
        inertia: [f64; 6],
        /// The condition it fails.
        condition: String,
    },
}

impl UrdfError {
    /// How messages name URDF text that came from no file.
    pub const TEXT: &'static str = "the URDF text";
}

/// Names as a message lists them: quoted, comma-separated, the first 40 and how many more.
fn name_list(names: &[String]) -> String {
    const SHOWN: usize = 40;
    let mut text = names
        .iter()
        .take(SHOWN)
        .map(|n| format!("{n:?}"))
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        use std::fmt::Write as _;
        let _ = write!(text, " and {} more", names.len() - SHOWN);
    }
    if text.is_empty() {
        text.push_str("none");
    }
    text
}
