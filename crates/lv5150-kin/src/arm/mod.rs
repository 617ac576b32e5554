//! The arm: a validated [`ArmSpec`] with what the solver caches (signs, offsets, the mount
//! and tool as rotation matrices, the scale), the Lab-Volt preset, and the accessors.
//!
//! `spec.rs` holds the plain data, `validate.rs` the checks of [`Arm::new`].

mod spec;
mod validate;

use nalgebra::{Isometry3, IsometryMatrix3};

use crate::error::ModelError;
use crate::vocabulary::JointSet;

pub use spec::{
    ArmSpec, DhParams, Direction, Joint, Joints, LIMIT_TOLERANCE, MAX_JOINT_MAGNITUDE, MAX_LENGTH,
    MAX_WEIGHT, MIN_LINK, MotionLimits, joints_from_deg, joints_to_deg,
};
#[cfg(feature = "collision")]
pub(crate) use validate::{check_rigid, check_serial_chain};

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
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "StoredArm", into = "StoredArm"))]
pub struct Arm {
    spec: ArmSpec,
    /// Attached collision model (not serialised: rebuild it from the URDF after loading).
    #[cfg(feature = "collision")]
    pub(crate) collision: Option<std::sync::Arc<crate::collision::CollisionModel>>,
    /// Attached dynamics model (serialised beside the spec).
    pub(crate) dynamics: Option<std::sync::Arc<crate::dynamics::Dynamics>>,
    /// Whether the planners refuse moves over the effort limits (not serialised; on).
    pub(crate) effort_check: bool,
    pub(crate) signs: [f64; 5],
    pub(crate) offsets: [f64; 5],
    /// The spec's mount and tool as rotation-matrix isometries, `None` for the identity
    /// (composed by [`Arm::in_root`] and [`Arm::at_tool`]).
    pub(crate) root_from_base: Option<IsometryMatrix3<f64>>,
    pub(crate) flange_from_tool: Option<IsometryMatrix3<f64>>,
    pub(crate) scale: f64,
}

impl Arm {
    /// `root_from_x` of `base_from_x`: a pose in the DH base frame put in the root frame.
    #[inline]
    pub(crate) fn in_root(&self, base_from_x: IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
        match &self.root_from_base {
            Some(m) => m * base_from_x,
            None => base_from_x,
        }
    }

    /// `x_from_tool` of `x_from_flange`: the tool frame where the flange (DH frame 5) is.
    #[inline]
    pub(crate) fn at_tool(&self, x_from_flange: IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
        match &self.flange_from_tool {
            Some(t) => x_from_flange * t,
            None => x_from_flange,
        }
    }
}

impl PartialEq for Arm {
    /// Same description, the same dynamics model (or none), the same effort check, and
    /// collision models built from the same data (or none).
    fn eq(&self, other: &Arm) -> bool {
        self.spec == other.spec
            && self.dynamics() == other.dynamics()
            && self.effort_check == other.effort_check
            && self.same_collision(other)
    }
}

impl Arm {
    #[cfg(feature = "collision")]
    fn same_collision(&self, other: &Arm) -> bool {
        match (&self.collision, &other.collision) {
            (None, None) => true,
            (Some(a), Some(b)) => std::sync::Arc::ptr_eq(a, b) || a.spec() == b.spec(),
            _ => false,
        }
    }

    #[cfg(not(feature = "collision"))]
    #[allow(clippy::unused_self)] // the same signature with and without the feature
    fn same_collision(&self, _other: &Arm) -> bool {
        true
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
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct StoredArm {
    #[serde(flatten)]
    spec: ArmSpec,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dynamics: Option<crate::dynamics::Dynamics>,
}

#[cfg(feature = "serde")]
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

#[cfg(feature = "serde")]
impl From<Arm> for StoredArm {
    fn from(arm: Arm) -> Self {
        StoredArm {
            dynamics: arm.dynamics().cloned(),
            spec: arm.spec,
        }
    }
}

impl Arm {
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
            Ok(arm) => arm.with_dynamics(crate::dynamics::Dynamics::lab_volt_estimate(arm.chain())),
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

    /// The indices of the joints of `q` outside their limits (with [`LIMIT_TOLERANCE`]).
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

    #[cfg(feature = "serde")]
    #[test]
    fn serde_round_trip_validates() {
        let arm = Arm::lab_volt_5150();
        let json = serde_json::to_string(&arm).unwrap();
        let back: Arm = serde_json::from_str(&json).unwrap();
        assert_eq!(arm, back);
        let bad = json.replace("0.19025", "-0.19025");
        assert!(serde_json::from_str::<Arm>(&bad).is_err());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_and_equality_keep_the_dynamics_and_the_payload() {
        let arm = Arm::lab_volt_5150();
        let payload = crate::dynamics::Payload::point(0.25, nalgebra::Vector3::new(0.0, 0.0, 0.02));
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
