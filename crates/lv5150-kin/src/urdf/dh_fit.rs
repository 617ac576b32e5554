//! The family's DH model nearest a URDF chain, from the joint axes (all in the root frame at
//! the zero configuration).
//!
//! With `z_k` the DH axis of joint k, `x_k` the DH x axis of frame k and `o_k` its origin:
//! `z0 = ±w0` (pointing up rather than down), `o0` the root origin's foot on the yaw axis,
//! `x0` the root's x (or y) made perpendicular to `z0`. The shoulder axis must be
//! perpendicular to `z0`; `z1 = ±w1` with `x1 = z0 × z1` chosen so that `a1 ≥ 0`; `o1` is where
//! the shoulder axis crosses the arm's plane (through the yaw axis, perpendicular to `z1`);
//! `d1`, `a1` are its coordinates along `z0`, `x1`. The elbow and wrist-pitch axes must be
//! parallel to `z1`; `o2`, `o3` are where they cross the plane, `a2 = |o2 − o1|`,
//! `a3 = |o3 − o2|` (> 0) and `x2`, `x3` point along them. The roll axis must be
//! perpendicular to `z1` and lie in the plane; `o4` is the foot of `o3` on it, `z4 = ±w4`
//! pointing to the tool point (`d5 ≥ 0`), `x4 = z1 × z4`, `a4 = (o4 − o3)·x4`. `x5` is the
//! tool's x made perpendicular to `z4`. Offsets are the angles from `x_k` to `x_{k+1}` about
//! `z_k`, directions the signs of `w_k · z_k`; the tool transform is what remains.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::Tree;
use crate::arm::Joints;
use crate::arm::{Arm, ArmSpec, DhParams, Direction, Joint, MotionLimits};
use crate::error::{ModelError, UrdfError};

pub(super) fn not_family(joint: &str, condition: impl Into<String>, value: f64) -> ModelError {
    ModelError::from(UrdfError::NotFamily {
        joint: joint.to_owned(),
        condition: condition.into(),
        value,
    })
}

/// The signed angle from `a` to `b` about `n` (all unit, `a`, `b` perpendicular to `n`).
fn angle(a: &Vector3<f64>, b: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
    let t = n.dot(&a.cross(b)).atan2(a.dot(b));
    if t.abs() < 1e-15 { 0.0 } else { t }
}

fn orthogonal(v: &Vector3<f64>, to: &Vector3<f64>) -> Vector3<f64> {
    (v - v.dot(to) * to).normalize()
}

fn snap(x: f64) -> f64 {
    if x.abs() < 1e-15 { 0.0 } else { x }
}

/// An isometry with tiny translations and rotations set exactly to zero, so that identity
/// mounts and tools are recognised.
pub(super) fn clean(t: Isometry3<f64>) -> Isometry3<f64> {
    let v = t.translation.vector.map(snap);
    let r = if t.rotation.angle() < 1e-15 {
        UnitQuaternion::identity()
    } else {
        t.rotation
    };
    Isometry3::from_parts(Translation3::from(v), r)
}

/// The chain's joint axes `w` and joint origins `c` in the root frame at zero, and what the
/// checks need to name a joint.
struct ChainAxes<'a> {
    tree: &'a Tree,
    arm_joints: &'a [usize; 5],
    w: [Vector3<f64>; 5],
    c: [Vector3<f64>; 5],
    tol: f64,
}

/// The DH frames found on the chain: each frame's z axis, x axis and origin, and the lengths
/// (filled frame by frame).
struct DhFrames {
    z: [Vector3<f64>; 5],
    x: [Vector3<f64>; 6],
    o: [Vector3<f64>; 5],
    dh: DhParams,
}

impl DhFrames {
    fn empty() -> DhFrames {
        DhFrames {
            z: [Vector3::zeros(); 5],
            x: [Vector3::zeros(); 6],
            o: [Vector3::zeros(); 5],
            dh: DhParams {
                d1: 0.0,
                a1: 0.0,
                a2: 0.0,
                a3: 0.0,
                a4: 0.0,
                d5: 0.0,
            },
        }
    }
}

impl ChainAxes<'_> {
    fn name(&self, k: usize) -> &str {
        self.tree.joints[self.arm_joints[k]].name.as_str()
    }

    /// Frame 0: `z0` the yaw axis pointing up, `o0` the root origin's foot on it, `x0` the
    /// root's x (or y) made perpendicular.
    fn base(&self, f: &mut DhFrames) {
        let (w, c) = (&self.w, &self.c);
        let z0 = if w[0].z >= 0.0 { w[0] } else { -w[0] };
        let o0 = c[0] - c[0].dot(&z0) * z0;
        let reference = if Vector3::x().dot(&z0).abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        (f.z[0], f.o[0], f.x[0]) = (z0, o0, orthogonal(&reference, &z0));
    }

    /// Frame 1, the shoulder: perpendicular to the yaw axis, `x1 = z0 × z1` with `a1 ≥ 0`.
    fn shoulder(&self, f: &mut DhFrames) -> Result<(), ModelError> {
        let (w, c, tol) = (&self.w, &self.c, self.tol);
        let (z0, o0) = (f.z[0], f.o[0]);
        let dev = w[1].dot(&z0);
        if dev.abs() > tol {
            return Err(not_family(
                self.name(1),
                format!(
                    "the shoulder axis must be perpendicular to the yaw axis of {:?}",
                    self.name(0)
                ),
                dev,
            ));
        }
        let mut z1 = orthogonal(&w[1], &z0);
        let o1 = c[1] - (c[1] - o0).dot(&z1) * z1;
        let mut x1 = z0.cross(&z1);
        let mut a1 = (o1 - o0).dot(&x1);
        if a1 < -tol {
            z1 = -z1;
            x1 = -x1;
            a1 = -a1;
        }
        (f.z[1], f.o[1], f.x[1]) = (z1, o1, x1);
        (f.dh.a1, f.dh.d1) = (a1, (o1 - o0).dot(&z0));
        Ok(())
    }

    /// Frames 2 and 3, elbow and wrist pitch: parallel to the shoulder, apart from it and
    /// from each other (`a2`, `a3 > 0`).
    fn pitches(&self, f: &mut DhFrames) -> Result<(), ModelError> {
        let (w, c, tol) = (&self.w, &self.c, self.tol);
        let (z1, o1) = (f.z[1], f.o[1]);
        for (k, wk) in w.iter().enumerate().take(4).skip(2) {
            let dev = wk.cross(&z1).norm();
            if dev > tol {
                return Err(not_family(
                    self.name(k),
                    format!(
                        "the axis must be parallel to the shoulder axis of {:?}",
                        self.name(1)
                    ),
                    dev,
                ));
            }
        }
        let foot = |p: &Vector3<f64>| p - (p - o1).dot(&z1) * z1;
        let (o2, o3) = (foot(&c[2]), foot(&c[3]));
        let a2 = (o2 - o1).norm();
        if a2 <= tol {
            return Err(not_family(
                self.name(2),
                format!(
                    "the axis must be apart from the shoulder axis of {:?} (a2 > 0)",
                    self.name(1)
                ),
                a2,
            ));
        }
        let a3 = (o3 - o2).norm();
        if a3 <= tol {
            return Err(not_family(
                self.name(3),
                format!(
                    "the axis must be apart from the elbow axis of {:?} (a3 > 0)",
                    self.name(2)
                ),
                a3,
            ));
        }
        (f.z[2], f.z[3]) = (z1, z1);
        (f.o[2], f.o[3]) = (o2, o3);
        (f.x[2], f.x[3]) = ((o2 - o1) / a2, (o3 - o2) / a3);
        (f.dh.a2, f.dh.a3) = (a2, a3);
        Ok(())
    }

    /// Frame 4, the roll axis: in the arm's plane, perpendicular to the pitch axes, `z4`
    /// pointing to the tool point (`d5 ≥ 0`), `x4 = z1 × z4`.
    fn roll(&self, f: &mut DhFrames, tool0: &Isometry3<f64>) -> Result<(), ModelError> {
        let (w, c, tol) = (&self.w, &self.c, self.tol);
        let (z1, o1, o3) = (f.z[1], f.o[1], f.o[3]);
        let dev = w[4].dot(&z1);
        if dev.abs() > tol {
            return Err(not_family(
                self.name(4),
                "the roll axis must be perpendicular to the pitch axes",
                dev,
            ));
        }
        let lateral = (c[4] - o1).dot(&z1);
        if lateral.abs() > tol {
            return Err(not_family(
                self.name(4),
                "the roll axis must lie in the arm's plane (through the yaw axis, perpendicular \
                 to the pitch axes), it is offset across it",
                lateral,
            ));
        }
        let mut z4 = orthogonal(&w[4], &z1);
        let c4 = c[4] - lateral * z1;
        let o4 = c4 + (o3 - c4).dot(&z4) * z4;
        let mut d5 = (tool0.translation.vector - o4).dot(&z4);
        if d5 < -tol {
            z4 = -z4;
            d5 = -d5;
        }
        let x4 = z1.cross(&z4);
        (f.z[4], f.o[4], f.x[4]) = (z4, o4, x4);
        (f.dh.a4, f.dh.d5) = ((o4 - o3).dot(&x4), d5);
        Ok(())
    }

    /// The joints: offsets (the angles from `x_k` to `x_{k+1}` about `z_k`), directions
    /// (the signs of `w_k · z_k`) and the file's limits.
    fn joints(&self, f: &DhFrames) -> [Joint; 5] {
        std::array::from_fn(|k| {
            let j = &self.tree.joints[self.arm_joints[k]];
            Joint {
                name: j.name.clone(),
                offset: angle(&f.x[k], &f.x[k + 1], &f.z[k]),
                direction: if self.w[k].dot(&f.z[k]) > 0.0 {
                    Direction::Positive
                } else {
                    Direction::Negative
                },
                lower: j.lower,
                upper: j.upper,
                weight: 1.0,
            }
        })
    }
}

/// Frame 5: x along the tool's x (or y) made perpendicular to the roll axis.
fn flange_x(tool0: &Isometry3<f64>, z4: &Vector3<f64>) -> Vector3<f64> {
    let tool_r = tool0.rotation.to_rotation_matrix();
    let tx = tool_r.matrix().column(0).into_owned();
    let ty = tool_r.matrix().column(1).into_owned();
    if (tx - tx.dot(z4) * z4).norm() > 1e-6 {
        orthogonal(&tx, z4)
    } else {
        orthogonal(&ty, z4)
    }
}

/// A home within the limits: zero when allowed, else the middle (or the finite limit).
fn home_of(joints: &[Joint; 5]) -> [f64; 5] {
    std::array::from_fn(|k| {
        let j = &joints[k];
        if j.lower <= 0.0 && 0.0 <= j.upper {
            0.0
        } else if j.lower.is_finite() && j.upper.is_finite() {
            0.5 * (j.lower + j.upper)
        } else if j.lower.is_finite() {
            j.lower
        } else {
            j.upper
        }
    })
}

/// The family model nearest the chain: DH parameters, joint offsets and directions, mount
/// and tool, from the joint axes at the zero configuration (see the module documentation).
pub(super) fn fit_family(
    tree: &Tree,
    arm_joints: &[usize; 5],
    base_from_link: &[Isometry3<f64>],
    tool_link: usize,
    robot_name: &str,
    tol: f64,
) -> Result<ArmSpec, ModelError> {
    let joint_frame = |k: usize| {
        let j = &tree.joints[arm_joints[k]];
        base_from_link[j.parent] * j.parent_from_joint
    };
    let frames: [Isometry3<f64>; 5] = std::array::from_fn(joint_frame);
    let axes = ChainAxes {
        tree,
        arm_joints,
        w: std::array::from_fn(|k| {
            frames[k].rotation * tree.joints[arm_joints[k]].axis.into_inner()
        }),
        c: std::array::from_fn(|k| frames[k].translation.vector),
        tol,
    };
    let tool0 = base_from_link[tool_link];
    let mut f = DhFrames::empty();
    axes.base(&mut f);
    axes.shoulder(&mut f)?;
    axes.pitches(&mut f)?;
    axes.roll(&mut f, &tool0)?;
    f.x[5] = flange_x(&tool0, &f.z[4]);
    let joints = axes.joints(&f);
    let (x0, z0) = (f.x[0], f.z[0]);
    let y0 = z0.cross(&x0);
    let mount = clean(Isometry3::from_parts(
        Translation3::from(f.o[0]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[x0, y0, z0]),
        )),
    ));
    let dh = &f.dh;
    let mut spec = ArmSpec {
        name: if robot_name.trim().is_empty() {
            "URDF arm".to_owned()
        } else {
            robot_name.to_owned()
        },
        dh: DhParams {
            d1: snap(dh.d1),
            a1: snap(dh.a1),
            a2: dh.a2,
            a3: dh.a3,
            a4: snap(dh.a4),
            d5: snap(dh.d5),
        },
        home: home_of(&joints),
        joints,
        mount,
        tool: Isometry3::identity(),
        symmetric_tool: false,
        motion: motion_limits(tree, arm_joints),
        chain: None,
    };
    let flange = Arm::new(spec.clone())?.link_frames(&Joints::zeros()).links[4];
    spec.tool = clean(flange.inverse() * tool0);
    Ok(spec)
}

/// The URDF's velocity and acceleration limits where given (finite, > 0), the defaults of
/// [`MotionLimits`] elsewhere.
fn motion_limits(tree: &Tree, arm_joints: &[usize; 5]) -> MotionLimits {
    let mut m = MotionLimits::default();
    for (k, &ji) in arm_joints.iter().enumerate() {
        let j = &tree.joints[ji];
        if j.velocity.is_finite() && j.velocity > 0.0 && j.velocity <= 1e6 {
            m.velocity[k] = j.velocity;
        }
        if j.acceleration.is_finite() && j.acceleration > 0.0 && j.acceleration <= 1e6 {
            m.acceleration[k] = j.acceleration;
        }
    }
    m
}
