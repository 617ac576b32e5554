//! The arm model as plain data: DH lengths of the family, joints (offset, direction, limits,
//! weight), motion limits, and the fixed mount and tool transforms. [`super::Arm::new`]
//! validates it.

use nalgebra::Isometry3;

/// Joint values of the five joints, base to wrist roll (rad).
pub type Joints = nalgebra::Vector5<f64>;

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

/// A joint value this close outside a limit (rad) counts as at the limit: rounding of a
/// solution computed exactly at a limit must not lose it.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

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
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

    /// Whether `q` is within the limits, allowing [`LIMIT_TOLERANCE`] for rounding.
    #[must_use]
    #[inline]
    pub fn within_limits(&self, q: f64) -> bool {
        q >= self.lower - LIMIT_TOLERANCE && q <= self.upper + LIMIT_TOLERANCE
    }
}

/// Per-joint speed limits for motion planning, in joint units (rad/s, rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

/// Everything that defines an arm, as plain data. [`Arm::new`](crate::Arm::new) validates it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    #[cfg_attr(feature = "serde", serde(default))]
    pub motion: MotionLimits,
    /// The chain of the URDF the DH model above was derived from, and the fit between them
    /// (`None` for the preset and DH arms). When the fit is not exact, FK is this chain's and
    /// IK refines each closed-form candidate on it.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub chain: Option<crate::chain::ChainFit>,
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
