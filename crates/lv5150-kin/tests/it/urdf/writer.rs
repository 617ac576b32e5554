//! Writes a family member as URDF, with joint frames turned and shifted along their axes so
//! that the file does not spell out the DH table, and a fixed joint in the chain.

use std::fmt::Write as _;

use lv5150_kin::urdf::dh_frame;
use lv5150_kin::{Arm, Joints};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// How to disguise the DH frames: per joint a rotation (scaled axis) of the joint frame and
/// a shift along the joint axis; and a fixed transform inserted before the elbow.
#[derive(Debug, Clone)]
pub struct Disguise {
    pub spins: [[f64; 3]; 5],
    pub shifts: [f64; 5],
    pub fixed: ([f64; 3], [f64; 3]),
    /// Every number rounded to this many decimals (as CAD exports do), and the joints listed
    /// tip first; `None`: exact numbers in chain order.
    pub digits: Option<usize>,
}

fn num(x: f64, digits: Option<usize>) -> String {
    match digits {
        Some(d) => format!("{x:.d$}"),
        None => format!("{x}"),
    }
}

fn origin(t: &Isometry3<f64>, d: Option<usize>) -> String {
    let v = t.translation.vector;
    let (r, p, y) = t.rotation.euler_angles();
    let n = |x| num(x, d);
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        n(v.x),
        n(v.y),
        n(v.z),
        n(r),
        n(p),
        n(y)
    )
}

/// The URDF of `arm` (continuous joints where the arm is unlimited).
pub fn urdf_of(arm: &Arm, d: &Disguise) -> String {
    let frames = arm.link_frames(&Joints::zeros());
    let mut joint_frames = Vec::new();
    let mut axes = Vec::new();
    for k in 0..5 {
        let f = dh_frame(&frames, k);
        let r = UnitQuaternion::from_scaled_axis(Vector3::from(d.spins[k]));
        let j = f * Translation3::new(0.0, 0.0, d.shifts[k]) * r;
        let sign = arm.joints()[k].direction.sign();
        axes.push(r.inverse() * (Vector3::z() * sign));
        joint_frames.push(j);
    }
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n");
    for l in ["root", "l1", "l1b", "l2", "l3", "l4", "l5", "tip"] {
        writeln!(s, r#"  <link name="{l}"/>"#).unwrap();
    }
    let digits = d.digits;
    let n = |x| num(x, digits);
    let mut lines = Vec::new();
    let mut prev = Isometry3::identity();
    let parents = ["root", "l1b", "l2", "l3", "l4"];
    let children = ["l1", "l2", "l3", "l4", "l5"];
    let fixed = Isometry3::from_parts(
        Translation3::from(Vector3::from(d.fixed.0)),
        UnitQuaternion::from_scaled_axis(Vector3::from(d.fixed.1)),
    );
    for k in 0..5 {
        let j = &arm.joints()[k];
        let mut parent_frame = prev;
        if k == 1 {
            // A fixed joint l1 -> l1b before the shoulder.
            lines.push(format!(
                r#"  <joint name="fixed_1" type="fixed"><parent link="l1"/><child link="l1b"/>{}</joint>"#,
                origin(&fixed, digits)
            ));
            parent_frame = prev * fixed;
        }
        let o = parent_frame.inverse() * joint_frames[k];
        let a = axes[k];
        let (kind, limit) = if j.lower.is_finite() && j.upper.is_finite() {
            (
                "revolute",
                format!(
                    r#"<limit lower="{}" upper="{}" effort="1" velocity="1"/>"#,
                    j.lower, j.upper
                ),
            )
        } else {
            ("continuous", String::new())
        };
        lines.push(format!(
            r#"  <joint name="{}" type="{kind}"><parent link="{}"/><child link="{}"/>{}<axis xyz="{} {} {}"/>{limit}</joint>"#,
            j.name,
            parents[k],
            children[k],
            origin(&o, digits),
            n(a.x),
            n(a.y),
            n(a.z)
        ));
        prev = joint_frames[k];
    }
    let tip = prev.inverse() * frames.tool;
    lines.push(format!(
        r#"  <joint name="tip_joint" type="fixed"><parent link="l5"/><child link="tip"/>{}</joint>"#,
        origin(&tip, digits)
    ));
    if digits.is_some() {
        lines.reverse();
    }
    for line in lines {
        writeln!(s, "{line}").unwrap();
    }
    s.push_str("</robot>\n");
    s
}
