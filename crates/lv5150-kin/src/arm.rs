//! The arm model: DH lengths of the family, joints (offset, direction, limits, weight), and
//! the fixed mount and tool transforms.

use std::f64::consts::PI;

use nalgebra::{Isometry3, IsometryMatrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{Joints, ModelError};

/// Largest magnitude accepted for a length (m) in an arm model.
pub const MAX_LENGTH: f64 = 1.0e3;
/// Largest magnitude accepted for a joint value, a finite limit or an offset (rad).
///
/// Joint values are reduced by whole turns, so nothing real needs more; the bound keeps
/// `q + 2πk` exact to far better than the solver's tolerances.
pub const MAX_JOINT_MAGNITUDE: f64 = 1.0e4;

/// Shortest upper arm or forearm (`a2`, `a3`) accepted: a micron (m).
pub const MIN_LINK: f64 = 1.0e-6;

/// Largest joint weight accepted in the displacement the choice minimises.
pub const MAX_WEIGHT: f64 = 1.0e6;

/// The DH lengths of the family (standard DH, `A_i = Rz(θi)·Tz(di)·Tx(ai)·Rx(αi)`), in metres.
///
/// | row | α | a | d |
/// |---|---|---|---|
/// | 1 | 90° | `a1` | `d1` |
/// | 2 | 0 | `a2` | 0 |
/// | 3 | 0 | `a3` | 0 |
/// | 4 | 90° | `a4` | 0 |
/// | 5 | 0 | 0 | `d5` |
///
/// The Lab-Volt 5150 has `a1 = a4 = 0`, `a2 = a3 = 0.19025`, `d5 = 0.115` (the paper's "d4",
/// the tool length) and, on its base, `d1 = 0.2554`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DhParams {
    /// Height of the shoulder axis above the base frame (m).
    pub d1: f64,
    /// Shoulder offset along the arm, from the base axis to the shoulder axis (m).
    pub a1: f64,
    /// Upper arm: shoulder axis to elbow axis (m), > 0.
    pub a2: f64,
    /// Forearm: elbow axis to wrist-pitch axis (m), > 0.
    pub a3: f64,
    /// Offset from the wrist-pitch axis to the roll axis, perpendicular to the roll axis (m).
    pub a4: f64,
    /// Tool length: wrist-pitch axis to the tool point along the roll axis (m).
    pub d5: f64,
}

/// Whether a joint turns with or against its DH angle: `θ = sign·q + offset`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Direction {
    /// `θ = q + offset`.
    #[default]
    Positive,
    /// `θ = −q + offset`.
    Negative,
}

impl Direction {
    /// `+1.0` or `-1.0`.
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Direction::Positive => 1.0,
            Direction::Negative => -1.0,
        }
    }

    /// The direction of a sign; `None` unless it is exactly `1.0` or `-1.0`.
    #[must_use]
    #[allow(clippy::float_cmp)] // exactly ±1 is the contract
    pub fn from_sign(sign: f64) -> Option<Self> {
        if sign == 1.0 {
            Some(Direction::Positive)
        } else if sign == -1.0 {
            Some(Direction::Negative)
        } else {
            None
        }
    }
}

/// One joint: its name, how its value maps to the DH angle, its limits, and its weight in the
/// displacement measure used to choose among solutions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// A name a person reads (`"shoulder"`), also used to match URDF joints.
    pub name: String,
    /// DH angle at `q = 0` (rad).
    pub offset: f64,
    /// Whether `q` turns with the DH angle.
    pub direction: Direction,
    /// Lower limit of `q` (rad); `-inf` for none.
    pub lower: f64,
    /// Upper limit of `q` (rad); `+inf` for none.
    pub upper: f64,
    /// Weight of `|Δq|` in the displacement measure (≥ 0).
    pub weight: f64,
}

impl Joint {
    /// A joint with zero offset, positive direction and unit weight.
    #[must_use]
    pub fn new(name: impl Into<String>, lower: f64, upper: f64) -> Self {
        Joint {
            name: name.into(),
            offset: 0.0,
            direction: Direction::Positive,
            lower,
            upper,
            weight: 1.0,
        }
    }

    /// The DH angle of joint value `q` (rad).
    #[must_use]
    #[inline]
    pub fn theta(&self, q: f64) -> f64 {
        self.direction.sign() * q + self.offset
    }

    /// The joint value of DH angle `theta` (rad), not reduced to the limits.
    #[must_use]
    #[inline]
    pub fn q_of_theta(&self, theta: f64) -> f64 {
        self.direction.sign() * (theta - self.offset)
    }

    /// Whether `q` is within the limits, allowing [`crate::LIMIT_TOLERANCE`] for rounding.
    #[must_use]
    #[inline]
    pub fn within_limits(&self, q: f64) -> bool {
        q >= self.lower - crate::LIMIT_TOLERANCE && q <= self.upper + crate::LIMIT_TOLERANCE
    }
}

/// A set of joints (indices 0 to 4), as a bit set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct JointSet(u8);

impl JointSet {
    /// The empty set.
    pub const EMPTY: JointSet = JointSet(0);

    /// Adds joint `i` (0 to 4); other indices are ignored.
    pub fn insert(&mut self, i: usize) {
        if i < 5 {
            self.0 |= 1 << i;
        }
    }

    /// Whether joint `i` is in the set.
    #[must_use]
    pub fn contains(self, i: usize) -> bool {
        i < 5 && self.0 & (1 << i) != 0
    }

    /// Whether the set is empty.
    #[must_use]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The joints in the set, in increasing order.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..5).filter(move |&i| self.contains(i))
    }
}

/// Per-joint speed limits for motion planning, in joint units (rad/s, rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotionLimits {
    /// Largest joint speed (rad/s), > 0.
    pub velocity: [f64; 5],
    /// Largest joint acceleration (rad/s²), > 0.
    pub acceleration: [f64; 5],
}

impl Default for MotionLimits {
    /// Conservative figures for a small stepper-driven arm: 0.5 rad/s (about 29°/s) and
    /// 1 rad/s² on every joint. The Lab-Volt preset uses these; they are an assumption, not
    /// a datasheet value, and belong to the model so they are easy to change.
    fn default() -> Self {
        MotionLimits {
            velocity: [0.5; 5],
            acceleration: [1.0; 5],
        }
    }
}

/// Everything that defines an arm, as plain data. [`Arm::new`] validates it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmSpec {
    /// A name a person reads.
    pub name: String,
    /// The DH lengths of the family (m).
    pub dh: DhParams,
    /// The five joints, base to wrist roll.
    pub joints: [Joint; 5],
    /// `root_from_base`: where the DH base frame sits in the frame poses are given in
    /// (identity for the Lab-Volt; a URDF arm's root link frame otherwise).
    pub mount: Isometry3<f64>,
    /// `flange_from_tool`: the tool frame relative to DH frame 5. Identity for the Lab-Volt,
    /// whose tool point is part of the DH table (`d5`).
    pub tool: Isometry3<f64>,
    /// The tool looks the same after a half turn of roll (a two-finger gripper): selection
    /// then also accepts `roll + π` as the same grasp.
    pub symmetric_tool: bool,
    /// A rest configuration within the limits (rad), the default "current" configuration.
    pub home: [f64; 5],
    /// Joint speed and acceleration limits for motion planning.
    #[serde(default)]
    pub motion: MotionLimits,
    /// The chain of the URDF the DH model above was derived from, and the fit between them
    /// (`None` for the preset and DH arms). When the fit is not exact, FK is this chain's and
    /// IK refines each closed-form candidate on it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<crate::ChainFit>,
}

/// A validated 5-DOF arm of the family: base yaw, three parallel pitch joints, wrist roll.
///
/// Construct it with [`Arm::lab_volt_5150`], [`Arm::new`] from an [`ArmSpec`], or (in the
/// URDF module) from a URDF file. All lengths in metres, angles in radians.
///
/// ```
/// use lv5150_kin::Arm;
///
/// let arm = Arm::lab_volt_5150();
/// assert_eq!(arm.joints()[1].name, "shoulder");
/// // Table 2 of the paper, case 1: θ = (45, 24, -128, 104, 0) degrees.
/// let q = lv5150_kin::joints_from_deg([45.0, 24.0, -128.0, 104.0, 0.0]);
/// let base_from_tool = arm.fk(&q);
/// let p_mm = base_from_tool.translation.vector * 1e3;
/// assert!((p_mm.x - 90.12).abs() < 0.3 && (p_mm.z - 33.19).abs() < 0.3);
/// ```
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "StoredArm", into = "StoredArm")]
pub struct Arm {
    spec: ArmSpec,
    /// Attached collision model (not serialised: rebuild it from the URDF after loading).
    pub(crate) collision: Option<std::sync::Arc<crate::CollisionModel>>,
    /// Attached dynamics model (serialised beside the spec).
    pub(crate) dynamics: Option<std::sync::Arc<crate::Dynamics>>,
    /// Whether the planners refuse moves over the effort limits (not serialised; on).
    pub(crate) effort_check: bool,
    pub(crate) signs: [f64; 5],
    pub(crate) offsets: [f64; 5],
    pub(crate) mount_m: Option<IsometryMatrix3<f64>>,
    pub(crate) tool_m: Option<IsometryMatrix3<f64>>,
    pub(crate) scale: f64,
}

impl PartialEq for Arm {
    /// Same description, the same dynamics model (or none), the same effort check, and
    /// collision models built from the same data (or none).
    fn eq(&self, other: &Arm) -> bool {
        self.spec == other.spec
            && self.dynamics() == other.dynamics()
            && self.effort_check == other.effort_check
            && match (&self.collision, &other.collision) {
                (None, None) => true,
                (Some(a), Some(b)) => std::sync::Arc::ptr_eq(a, b) || a.spec() == b.spec(),
                _ => false,
            }
    }
}

impl TryFrom<ArmSpec> for Arm {
    type Error = ModelError;
    fn try_from(spec: ArmSpec) -> Result<Self, ModelError> {
        Arm::new(spec)
    }
}

impl From<Arm> for ArmSpec {
    fn from(arm: Arm) -> Self {
        arm.spec
    }
}

/// The serialised form of an [`Arm`]: its [`ArmSpec`] and, when one is attached, its
/// dynamics model (with any payload) under `"dynamics"`. A plain `ArmSpec` reads as an arm
/// without dynamics. The collision model is not part of it (see
/// [`crate::CollisionModel::spec`]).
#[derive(Serialize, Deserialize)]
struct StoredArm {
    #[serde(flatten)]
    spec: ArmSpec,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dynamics: Option<crate::Dynamics>,
}

impl TryFrom<StoredArm> for Arm {
    type Error = ModelError;
    fn try_from(stored: StoredArm) -> Result<Self, ModelError> {
        let arm = Arm::new(stored.spec)?;
        Ok(match stored.dynamics {
            Some(d) => arm.with_dynamics(d),
            None => arm,
        })
    }
}

impl From<Arm> for StoredArm {
    fn from(arm: Arm) -> Self {
        StoredArm {
            dynamics: arm.dynamics().cloned(),
            spec: arm.spec,
        }
    }
}

fn check_finite(field: impl FnOnce() -> String, value: f64, max: f64) -> Result<(), ModelError> {
    if value.is_finite() && value.abs() <= max {
        Ok(())
    } else {
        Err(ModelError::NotFinite {
            field: field(),
            value,
            max,
        })
    }
}

pub(crate) fn check_rigid(which: &'static str, t: &Isometry3<f64>) -> Result<(), ModelError> {
    let v = t.translation.vector;
    let q = t.rotation.quaternion();
    if !(v.iter().all(|x| x.is_finite() && x.abs() <= MAX_LENGTH)) {
        return Err(ModelError::InvalidTransform {
            which,
            reason: format!("translation {v:?} is not finite or exceeds {MAX_LENGTH} m"),
        });
    }
    let norm = q.norm();
    if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
        return Err(ModelError::InvalidTransform {
            which,
            reason: format!("rotation quaternion has norm {norm}, not 1"),
        });
    }
    Ok(())
}

/// A file's chain: rigid frames, unit axes, a finite fit.
fn check_chain(fit: &crate::ChainFit) -> Result<(), ModelError> {
    for (name, v) in [
        ("position_m", fit.fit.position_m),
        ("rotation_rad", fit.fit.rotation_rad),
    ] {
        check_finite(|| format!("chain.fit.{name}"), v, MAX_LENGTH)?;
    }
    for f in &fit.chain.frames {
        check_rigid("chain frame", f)?;
    }
    for a in &fit.chain.axes {
        let n = a.norm();
        if !(n.is_finite() && (n - 1.0).abs() <= 1e-9) {
            return Err(ModelError::InvalidTransform {
                which: "chain axis",
                reason: format!("axis {:?} is not a unit vector", a.into_inner()),
            });
        }
    }
    Ok(())
}

fn non_identity(t: &Isometry3<f64>) -> Option<IsometryMatrix3<f64>> {
    let m = IsometryMatrix3::from_parts(t.translation, t.rotation.to_rotation_matrix());
    if m.translation.vector == Vector3::zeros() && m.rotation.matrix().is_identity(0.0) {
        None
    } else {
        Some(m)
    }
}

impl Arm {
    /// Validates `spec` and builds the arm.
    ///
    /// # Errors
    /// [`ModelError`] naming the first field that is not finite, a link length that is not
    /// positive, limits that are not an interval, a negative weight, a home configuration
    /// outside the limits, or a mount or tool transform that is not rigid.
    #[allow(clippy::too_many_lines)] // the checks of every field, in the order of the spec
    pub fn new(spec: ArmSpec) -> Result<Arm, ModelError> {
        let dh = &spec.dh;
        for (name, v) in [
            ("d1", dh.d1),
            ("a1", dh.a1),
            ("a2", dh.a2),
            ("a3", dh.a3),
            ("a4", dh.a4),
            ("d5", dh.d5),
        ] {
            check_finite(|| format!("dh.{name}"), v, MAX_LENGTH)?;
        }
        for (name, v) in [("a2", dh.a2), ("a3", dh.a3)] {
            // Below a micron the two-link solve divides by rounding, not by a length.
            if v < MIN_LINK {
                return Err(ModelError::NonPositiveLength {
                    field: format!("dh.{name}"),
                    value: v,
                });
            }
        }
        for (i, j) in spec.joints.iter().enumerate() {
            if j.name.trim().is_empty() {
                return Err(ModelError::EmptyJointName { joint: i });
            }
            check_finite(|| format!("joints[{i}].offset"), j.offset, 2.0 * PI)?;
            for (which, v) in [("lower", j.lower), ("upper", j.upper)] {
                if !v.is_infinite() {
                    check_finite(|| format!("joints[{i}].{which}"), v, MAX_JOINT_MAGNITUDE)?;
                }
            }
            if j.lower.is_nan() || j.upper.is_nan() || j.lower >= j.upper {
                return Err(ModelError::InvalidLimits {
                    joint: i,
                    name: j.name.clone(),
                    lower: j.lower,
                    upper: j.upper,
                });
            }
            // Bounded so that a sum of weighted displacements cannot overflow.
            if !(j.weight.is_finite() && (0.0..=MAX_WEIGHT).contains(&j.weight)) {
                return Err(ModelError::InvalidWeight {
                    joint: i,
                    name: j.name.clone(),
                    value: j.weight,
                });
            }
            let h = spec.home[i];
            check_finite(|| format!("home[{i}]"), h, MAX_JOINT_MAGNITUDE)?;
            if !(h >= j.lower && h <= j.upper) {
                return Err(ModelError::HomeOutsideLimits {
                    joint: i,
                    name: j.name.clone(),
                    value: h,
                    lower: j.lower,
                    upper: j.upper,
                });
            }
        }
        for i in 0..5 {
            for (which, v) in [
                ("velocity", spec.motion.velocity[i]),
                ("acceleration", spec.motion.acceleration[i]),
            ] {
                check_finite(|| format!("motion.{which}[{i}]"), v, 1e6)?;
                if v <= 0.0 {
                    return Err(ModelError::NonPositiveLength {
                        field: format!("motion.{which}[{i}]"),
                        value: v,
                    });
                }
            }
        }
        check_rigid("mount", &spec.mount)?;
        check_rigid("tool", &spec.tool)?;
        if let Some(fit) = &spec.chain {
            check_chain(fit)?;
        }
        if spec.symmetric_tool {
            let t = &spec.tool;
            let z = t.rotation * Vector3::z();
            let v = t.translation.vector;
            if (z - Vector3::z()).amax() > 1e-9 || v.x.abs() > 1e-12 || v.y.abs() > 1e-12 {
                return Err(ModelError::InvalidTransform {
                    which: "tool",
                    reason: "a tool symmetric under a half turn of roll must sit on the roll axis \
                             (tool z along flange z, no offset across it)"
                        .into(),
                });
            }
        }
        let signs = spec.joints.clone().map(|j| j.direction.sign());
        let offsets = spec.joints.clone().map(|j| j.offset);
        let scale = dh.a2 + dh.a3 + dh.a1.abs() + dh.a4.abs() + dh.d5.abs() + dh.d1.abs();
        Ok(Arm {
            collision: None,
            dynamics: None,
            effort_check: true,
            mount_m: non_identity(&spec.mount),
            tool_m: non_identity(&spec.tool),
            signs,
            offsets,
            scale,
            spec,
        })
    }

    /// The Lab-Volt 5150 of the paper: Table 1 on its 255.4 mm base, so that the base frame
    /// is the table-top frame of the paper's Table 2.
    ///
    /// Joint values are the paper's DH angles (zero offsets, positive directions). The paper
    /// gives no joint limits; these are chosen to be plausible for the real arm and to contain
    /// Table 2 and the home pose with a margin (change them with [`Arm::with_limits`]):
    ///
    /// | joint | name | limits (deg) | reasoning |
    /// |---|---|---|---|
    /// | 1 | `waist` | −155 … 155 | a 310° base sweep, usual for belt-driven educational arms |
    /// | 2 | `shoulder` | −30 … 150 | from a little below horizontal (forward) to 60° past upright |
    /// | 3 | `elbow` | −145 … 145 | the forearm folds against the upper arm at about ±150° |
    /// | 4 | `wrist_pitch` | −40 … 220 | ±130° about the straight wrist, which is θ4 = 90° |
    /// | 5 | `wrist_roll` | −180 … 180 | one full turn of roll |
    ///
    /// Home is `(0, 90, −90, 0, 0)`°: upper arm upright, forearm horizontal, gripper down.
    /// The gripper is not declared symmetric, so FK of a solution is the target itself; use
    /// [`Arm::with_symmetric_tool`] to let selection turn the roll by a half turn.
    #[must_use]
    pub fn lab_volt_5150() -> Arm {
        let deg = f64::to_radians;
        let spec = ArmSpec {
            name: "Lab-Volt 5150".into(),
            dh: DhParams {
                d1: 0.2554,
                a1: 0.0,
                a2: 0.19025,
                a3: 0.19025,
                a4: 0.0,
                d5: 0.115,
            },
            joints: [
                Joint::new("waist", deg(-155.0), deg(155.0)),
                Joint::new("shoulder", deg(-30.0), deg(150.0)),
                Joint::new("elbow", deg(-145.0), deg(145.0)),
                Joint::new("wrist_pitch", deg(-40.0), deg(220.0)),
                Joint::new("wrist_roll", deg(-180.0), deg(180.0)),
            ],
            mount: Isometry3::identity(),
            tool: Isometry3::identity(),
            symmetric_tool: false,
            home: [0.0, deg(90.0), deg(-90.0), 0.0, 0.0],
            motion: MotionLimits::default(),
            chain: None,
        };
        // The preset is a constant that the unit tests validate; a failure here is a bug in
        // this function, not bad input, and `new` cannot fail on it.
        match Arm::new(spec) {
            Ok(arm) => arm.with_dynamics(crate::Dynamics::lab_volt_estimate(arm.chain())),
            Err(e) => unreachable!("the Lab-Volt preset is invalid: {e}"),
        }
    }

    /// The arm's description.
    #[must_use]
    pub fn spec(&self) -> &ArmSpec {
        &self.spec
    }

    /// The arm's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The DH lengths (m).
    #[must_use]
    pub fn dh(&self) -> &DhParams {
        &self.spec.dh
    }

    /// The five joints.
    #[must_use]
    pub fn joints(&self) -> &[Joint; 5] {
        &self.spec.joints
    }

    /// The home configuration (rad).
    #[must_use]
    pub fn home(&self) -> Joints {
        Joints::from(self.spec.home)
    }

    /// Lower limits (rad).
    #[must_use]
    pub fn lower_limits(&self) -> Joints {
        Joints::from_fn(|i, _| self.spec.joints[i].lower)
    }

    /// Upper limits (rad).
    #[must_use]
    pub fn upper_limits(&self) -> Joints {
        Joints::from_fn(|i, _| self.spec.joints[i].upper)
    }

    /// The indices of the joints of `q` outside their limits (with [`crate::LIMIT_TOLERANCE`]).
    #[must_use]
    pub fn limit_violations(&self, q: &Joints) -> JointSet {
        let mut set = JointSet::EMPTY;
        for (i, j) in self.spec.joints.iter().enumerate() {
            if !j.within_limits(q[i]) {
                set.insert(i);
            }
        }
        set
    }

    /// A typical length of the arm (m): the sum of the absolute DH lengths.
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The same arm with other limits for joint `joint` (0 to 4).
    ///
    /// # Errors
    /// [`ModelError::InvalidLimits`] when `joint` is out of range or `lower >= upper`, and
    /// [`ModelError::HomeOutsideLimits`] when the home configuration leaves them.
    pub fn with_limits(&self, joint: usize, lower: f64, upper: f64) -> Result<Arm, ModelError> {
        let mut spec = self.spec.clone();
        let Some(j) = spec.joints.get_mut(joint) else {
            return Err(ModelError::InvalidLimits {
                joint,
                name: String::from("(no such joint)"),
                lower,
                upper,
            });
        };
        j.lower = lower;
        j.upper = upper;
        Arm::new(spec).map(|a| Arm {
            dynamics: self.dynamics.clone(),
            effort_check: self.effort_check,
            ..a
        })
    }

    /// The same arm with the tool declared symmetric (or not) under a half turn of roll.
    ///
    /// # Errors
    /// [`ModelError::InvalidTransform`] when the tool is not on the roll axis.
    pub fn with_symmetric_tool(&self, symmetric: bool) -> Result<Arm, ModelError> {
        let mut spec = self.spec.clone();
        spec.symmetric_tool = symmetric;
        Arm::new(spec).map(|a| Arm {
            dynamics: self.dynamics.clone(),
            effort_check: self.effort_check,
            ..a
        })
    }

    /// The DH angles of `q` (rad).
    #[must_use]
    #[inline]
    pub fn thetas(&self, q: &Joints) -> [f64; 5] {
        std::array::from_fn(|i| self.signs[i] * q[i] + self.offsets[i])
    }
}

/// Joint values from degrees, for people and tables: `joints_from_deg([45.0, 24.0, ...])`.
#[must_use]
pub fn joints_from_deg(deg: [f64; 5]) -> Joints {
    Joints::from(deg.map(f64::to_radians))
}

/// Joint values in degrees, for people and tables.
#[must_use]
pub fn joints_to_deg(q: &Joints) -> [f64; 5] {
    std::array::from_fn(|i| q[i].to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_is_valid_and_contains_table_2() {
        let arm = Arm::lab_volt_5150();
        for case in crate::paper::TABLE_2 {
            let q = joints_from_deg(case.joints_deg);
            assert!(arm.limit_violations(&q).is_empty(), "{case:?}");
        }
    }

    #[test]
    fn rejects_bad_fields_with_names() {
        let base = Arm::lab_volt_5150().spec().clone();

        let mut s = base.clone();
        s.dh.a2 = f64::NAN;
        let e = Arm::new(s).unwrap_err();
        assert!(
            matches!(&e, ModelError::NotFinite { field, .. } if field == "dh.a2"),
            "{e}"
        );

        let mut s = base.clone();
        s.dh.a3 = 0.0;
        assert!(matches!(
            Arm::new(s),
            Err(ModelError::NonPositiveLength { ref field, .. }) if field == "dh.a3"
        ));

        let mut s = base.clone();
        s.joints[4].weight = -1.0;
        assert!(matches!(
            Arm::new(s),
            Err(ModelError::InvalidWeight { joint: 4, .. })
        ));

        let mut s = base.clone();
        s.home[1] = 3.0;
        assert!(matches!(
            Arm::new(s),
            Err(ModelError::HomeOutsideLimits { joint: 1, .. })
        ));

        let mut s = base.clone();
        s.joints[0].offset = f64::INFINITY;
        assert!(matches!(Arm::new(s), Err(ModelError::NotFinite { .. })));

        let mut s = base.clone();
        s.joints[0].lower = f64::NAN;
        assert!(matches!(
            Arm::new(s),
            Err(ModelError::NotFinite { ref field, .. }) if field == "joints[0].lower"
        ));

        let mut s = base;
        s.tool.translation.vector.x = f64::NAN;
        assert!(matches!(
            Arm::new(s),
            Err(ModelError::InvalidTransform { which: "tool", .. })
        ));
    }

    #[test]
    fn unlimited_joints_are_accepted() {
        let mut s = Arm::lab_volt_5150().spec().clone();
        s.joints[4].lower = f64::NEG_INFINITY;
        s.joints[4].upper = f64::INFINITY;
        assert!(Arm::new(s).is_ok());
    }

    #[test]
    fn serde_round_trip_validates() {
        let arm = Arm::lab_volt_5150();
        let json = serde_json::to_string(&arm).unwrap();
        let back: Arm = serde_json::from_str(&json).unwrap();
        assert_eq!(arm, back);
        let bad = json.replace("0.19025", "-0.19025");
        assert!(serde_json::from_str::<Arm>(&bad).is_err());
    }

    #[test]
    fn serde_and_equality_keep_the_dynamics_and_the_payload() {
        let arm = Arm::lab_volt_5150();
        let payload = crate::Payload::point(0.25, Vector3::new(0.0, 0.0, 0.02));
        let loaded = arm.with_payload(payload).unwrap();
        assert_ne!(arm, loaded, "a payload changes the arm");
        assert_ne!(arm, arm.without_dynamics());
        assert_ne!(arm, arm.with_effort_check(false));
        let back: Arm = serde_json::from_str(&serde_json::to_string(&loaded).unwrap()).unwrap();
        assert_eq!(back, loaded);
        assert_eq!(
            back.dynamics().unwrap().payload(),
            loaded.dynamics().unwrap().payload()
        );
        // A plain spec (an older file) reads as an arm without dynamics.
        let spec = serde_json::to_string(arm.spec()).unwrap();
        let plain: Arm = serde_json::from_str(&spec).unwrap();
        assert!(plain.dynamics().is_none());
    }

    #[test]
    fn joint_set() {
        let mut s = JointSet::EMPTY;
        s.insert(1);
        s.insert(4);
        s.insert(9);
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![1, 4]);
        assert!(!s.contains(0) && s.contains(4) && !s.contains(9));
    }
}
