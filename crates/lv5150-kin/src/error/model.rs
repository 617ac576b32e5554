//! [`ModelError`]: why an arm description was refused.

use super::{Q, Sig};

/// Why an arm model (its DH lengths, joints, transforms, or a file describing it) was refused.
///
/// ```
/// use lv5150_kin::{Arm, ModelError};
///
/// let mut spec = Arm::lab_volt_5150().spec().clone();
/// spec.joints[2].lower = 1.0;
/// spec.joints[2].upper = -1.0;
/// let err = Arm::new(spec).unwrap_err();
/// assert!(matches!(err, ModelError::InvalidLimits { joint: 2, .. }));
/// assert!(err.to_string().contains("elbow"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter is NaN or infinite, or larger than the model allows.
    #[error("{field} must be a finite number of at most {max:e} in magnitude, got {}", Sig(*value))]
    NotFinite {
        /// The parameter, e.g. `dh.a2` or `joints[3].offset`.
        field: String,
        /// The value given.
        value: f64,
        /// The largest magnitude accepted.
        max: f64,
    },
    /// A length or a motion limit that must be positive is zero, negative, or (for `a2`,
    /// `a3`) shorter than [`crate::MIN_LINK`].
    #[error("{field} must be positive (a2 and a3 at least a micron), got {value:e}")]
    NonPositiveLength {
        /// The parameter, e.g. `dh.a3`.
        field: String,
        /// The value given (m).
        value: f64,
    },
    /// A joint's limits are not an interval `lower < upper`.
    #[error(
        "{q} ({name}): limits must satisfy lower < upper, got [{lower}, {upper}] rad", q = Q(*.joint)
    )]
    InvalidLimits {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Name of the joint.
        name: String,
        /// Lower limit given (rad).
        lower: f64,
        /// Upper limit given (rad).
        upper: f64,
    },
    /// A joint's displacement weight is negative, not finite, or above [`crate::MAX_WEIGHT`].
    #[error(
        "{q} ({name}): the displacement weight must be from 0 to 1e6, got {value:e}", q = Q(*.joint)
    )]
    InvalidWeight {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Name of the joint.
        name: String,
        /// The weight given.
        value: f64,
    },
    /// The home configuration lies outside the joint limits.
    #[error(
        "{q} ({name}): home value {value} rad is outside the limits [{lower}, {upper}] rad", q = Q(*.joint)
    )]
    HomeOutsideLimits {
        /// Index of the joint, 0 to 4.
        joint: usize,
        /// Name of the joint.
        name: String,
        /// Home value (rad).
        value: f64,
        /// Lower limit (rad).
        lower: f64,
        /// Upper limit (rad).
        upper: f64,
    },
    /// A fixed transform (mount or tool) is not a proper rigid transform.
    #[error("the {which} transform is invalid: {reason}")]
    InvalidTransform {
        /// `mount` or `tool`.
        which: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A joint name is empty.
    #[error(
        "{q} has an empty name", q = Q(*.joint)
    )]
    EmptyJointName {
        /// Index of the joint, 0 to 4.
        joint: usize,
    },
    /// A collision shape or obstacle is not usable.
    #[error("collision body {body:?}: {reason}")]
    InvalidCollisionShape {
        /// The link or obstacle.
        body: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A URDF file could not be read.
    #[error("{file}: cannot read the URDF: {reason}")]
    UrdfIo {
        /// The file (or `the URDF text`).
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A URDF is larger than the loader accepts (bytes or XML elements).
    #[error("{file}: the URDF has {size} {what}, more than the {max} accepted")]
    UrdfTooLarge {
        /// The file (or `the URDF text`).
        file: String,
        /// `bytes` or `elements`.
        what: &'static str,
        /// The size found (for a file larger than the limit, at least `max + 1`).
        size: u64,
        /// The largest size accepted.
        max: u64,
    },
    /// The XML nests elements deeper than any URDF needs.
    #[error(
        "{file}: XML elements nest {depth} deep at byte {offset}, more than the {max} accepted"
    )]
    UrdfTooDeep {
        /// The file (or `the URDF text`).
        file: String,
        /// The depth reached.
        depth: usize,
        /// The largest depth accepted.
        max: usize,
        /// Byte offset of the element that went too deep.
        offset: usize,
    },
    /// The XML has a document type declaration (`<!DOCTYPE`, `<!ENTITY`): refused, so that
    /// entity expansion cannot blow up. URDF never needs one.
    #[error(
        "{file}: document type declarations and entities are not accepted in a URDF (byte {offset})"
    )]
    UrdfDoctype {
        /// The file (or `the URDF text`).
        file: String,
        /// Byte offset of the declaration.
        offset: usize,
    },
    /// The text is not well-formed XML, or not a URDF `<robot>` as urdf-rs reads it.
    #[error("{file}: not a well-formed URDF: {reason}")]
    UrdfSyntax {
        /// The file (or `the URDF text`).
        file: String,
        /// What the scanner or the parser found.
        reason: String,
    },
    /// A `<link>` or `<joint>` lacks a required attribute, or it is empty.
    #[error("{file}: a <{element}> has no {attribute:?} attribute (byte {offset})")]
    UrdfMissingAttribute {
        /// The file (or `the URDF text`).
        file: String,
        /// `link` or `joint`.
        element: String,
        /// The attribute (`name`, `type`).
        attribute: &'static str,
        /// Byte offset of the element.
        offset: usize,
    },
    /// A joint has a type URDF does not define.
    #[error("{file}: joint {joint:?} has the unknown type {value:?}")]
    UrdfUnknownJointType {
        /// The file (or `the URDF text`).
        file: String,
        /// The joint.
        joint: String,
        /// The type given.
        value: String,
    },
    /// Two links or two joints have the same name.
    #[error("{file}: two {kind}s are named {name:?}")]
    UrdfDuplicateName {
        /// The file (or `the URDF text`).
        file: String,
        /// `link` or `joint`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A joint refers to a link (or a mimic to a joint) that does not exist.
    #[error("{file}: joint {joint:?} refers to the {role} {link:?}, which does not exist")]
    UrdfDanglingJoint {
        /// The file (or `the URDF text`).
        file: String,
        /// The joint.
        joint: String,
        /// `parent link`, `child link` or `mimicked joint`.
        role: &'static str,
        /// The missing link (or joint).
        link: String,
    },
    /// Mimic joints follow each other in a circle.
    #[error("{file}: joint {joint:?} mimics itself through a circle of mimic joints")]
    UrdfMimicCycle {
        /// The file (or `the URDF text`).
        file: String,
        /// A joint on the circle.
        joint: String,
    },
    /// A link is the child of two joints.
    #[error("{file}: link {link:?} is the child of two joints, {first:?} and {second:?}")]
    UrdfTwoParents {
        /// The file (or `the URDF text`).
        file: String,
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second joint naming it as child.
        second: String,
    },
    /// The joints form a cycle.
    #[error("{file}: the joints form a cycle through link {link:?}")]
    UrdfCycle {
        /// The file (or `the URDF text`).
        file: String,
        /// A link on the cycle.
        link: String,
    },
    /// The URDF has no links, or more than one root link (links that are no joint's child).
    #[error(
        "{file}: a URDF needs exactly one root link, found {count}{}: {roots:?}",
        if *count > roots.len() { format!(", the first {}", roots.len()) } else { String::new() }
    )]
    UrdfRoot {
        /// The file (or `the URDF text`).
        file: String,
        /// The first root links found (at most ten).
        roots: Vec<String>,
        /// How many root links there are.
        count: usize,
    },
    /// A number in the URDF is NaN, infinite, absurdly large, or out of its range.
    #[error("{file}: {element}: {field} = {} is refused: {condition}", Sig(*value))]
    UrdfBadValue {
        /// The file (or `the URDF text`).
        file: String,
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
    #[error("{file}: joint {joint:?} has a zero axis {axis:?}")]
    UrdfZeroAxis {
        /// The file (or `the URDF text`).
        file: String,
        /// The joint.
        joint: String,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A revolute or prismatic joint has no `<limit>` (or an empty one, `lower = upper`).
    #[error(
        "{file}: {kind} joint {joint:?} has no range of motion: lower = upper = {value} (a missing <limit> reads as 0, 0); give lower < upper, or make it continuous for an unlimited joint"
    )]
    UrdfMissingLimits {
        /// The file (or `the URDF text`).
        file: String,
        /// The joint.
        joint: String,
        /// `revolute` or `prismatic`.
        kind: &'static str,
        /// The value of both limits.
        value: f64,
    },
    /// The tool link named in the options does not exist.
    #[error("{file}: there is no link {link:?}")]
    UrdfUnknownLink {
        /// The file (or `the URDF text`).
        file: String,
        /// The link asked for.
        link: String,
    },
    /// The arm's chain cannot be found without naming the tool link.
    #[error(
        "{file}: link {link:?}: {condition}; name the tool link (the `tool_link` option, `--tool-link` on the command line)"
    )]
    UrdfAmbiguousChain {
        /// The file (or `the URDF text`).
        file: String,
        /// The link where the chain branches.
        link: String,
        /// What is ambiguous.
        condition: String,
    },
    /// The chain from the root to the tool link does not have five revolute joints.
    #[error(
        "{file}: the chain from {root:?} to {tool:?} has {count} revolute joints {joints:?}; the family has 5 (yaw, three parallel pitches, roll): name the base or tool link if the arm starts or ends elsewhere"
    )]
    UrdfJointCount {
        /// The file (or `the URDF text`).
        file: String,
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
    #[error("{file}: joint {joint:?}: {condition} (value {value:e})")]
    UrdfNotFamily {
        /// The file (or `the URDF text`).
        file: String,
        /// The joint whose condition failed.
        joint: String,
        /// The condition that failed.
        condition: String,
        /// The measured deviation, length (m) or angle (rad, as a sine) as the condition says.
        value: f64,
    },
    /// A mesh reference is absolute, climbs out with `..`, uses another scheme than
    /// `package://`, or resolves (through a symbolic link) outside its root.
    #[error("{file}: link {link:?}: mesh {mesh:?} is refused: {condition}")]
    UrdfMeshOutsideRoots {
        /// The file (or `the URDF text`).
        file: String,
        /// The link.
        link: String,
        /// The mesh reference as written.
        mesh: String,
        /// Why it is refused.
        condition: String,
    },
    /// A mesh reference resolves to no file in the allowed roots.
    #[error(
        "{file}: link {link:?}: mesh {mesh:?} not found in the URDF's folder or the package paths"
    )]
    UrdfMeshNotFound {
        /// The file (or `the URDF text`).
        file: String,
        /// The link.
        link: String,
        /// The mesh reference as written.
        mesh: String,
        /// The candidate paths tried.
        searched: Vec<String>,
    },
    /// A caller's buffer of a batch call has the wrong length.
    #[error("{buffer} has {len} values, expected {expected}")]
    BufferLength {
        /// The buffer, e.g. `q_out`.
        buffer: &'static str,
        /// Its length.
        len: usize,
        /// The length the call needs.
        expected: usize,
    },
    /// A voxel grid (of a reachability map) that cannot be computed.
    #[error("invalid voxel grid: {reason}")]
    InvalidGrid {
        /// What is wrong, with the values.
        reason: String,
    },
    /// A link's `<inertial>` is not a rigid body's: a tensor that is not positive definite,
    /// principal moments violating the triangle inequality, or a tensor without a mass.
    #[error(
        "{file}: link {link:?}: inertia {inertia:?} (ixx ixy ixz iyy iyz izz) is refused: {condition}"
    )]
    UrdfBadInertia {
        /// The file (or `<string>`).
        file: String,
        /// The link.
        link: String,
        /// The six numbers as given: ixx, ixy, ixz, iyy, iyz, izz (kg·m²).
        inertia: [f64; 6],
        /// The condition it fails.
        condition: String,
    },
    /// A rigid body given in code (a payload, a body of a dynamics model) is not physical.
    #[error("{what} is refused: {condition}")]
    BadInertia {
        /// What it is, e.g. `payload`.
        what: String,
        /// The condition it fails.
        condition: String,
    },
    /// A mesh file (STL, Collada, OBJ) cannot be read or is outside the bounds of
    /// [`crate::mesh_file`].
    #[error("mesh {file}: {reason}")]
    MeshFile {
        /// The file (or the name it was given).
        file: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The hook of [`crate::interrupt::with_interrupt`] asked to stop (Ctrl-C from Python)
    /// while the model was being built.
    #[error("building the model was interrupted")]
    Interrupted,
}
