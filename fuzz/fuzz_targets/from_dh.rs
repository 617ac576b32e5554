//! Arbitrary ArmSpec fields into `Arm::new`; on an arm it accepts, FK, IK and the rest.
//! For arms of moderate size, FK of a configuration within the limits is never reported
//! unreachable, and every reported solution is exact.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use lv5150_fuzz::{Current, JointPick, Num, config_within, round_trip};
use lv5150_kin::{Arm, ArmSpec, DhParams, Direction, Joint, MotionLimits};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

#[derive(Arbitrary, Debug)]
struct JointIn {
    offset: Num,
    negative: bool,
    lower: Num,
    upper: Num,
    weight: Num,
    empty_name: bool,
}

#[derive(Arbitrary, Debug)]
enum Rigid {
    Identity,
    /// Translation and a rotation vector (always a unit quaternion).
    Axis([Num; 3], [Num; 3]),
    /// Translation and a quaternion taken as given (maybe not unit).
    Raw([Num; 3], [Num; 4]),
}

impl Rigid {
    fn get(&self) -> Isometry3<f64> {
        match self {
            Rigid::Identity => Isometry3::identity(),
            Rigid::Axis(t, r) => Isometry3::from_parts(
                Translation3::new(t[0].get(), t[1].get(), t[2].get()),
                UnitQuaternion::from_scaled_axis(Vector3::new(r[0].get(), r[1].get(), r[2].get())),
            ),
            Rigid::Raw(t, q) => Isometry3::from_parts(
                Translation3::new(t[0].get(), t[1].get(), t[2].get()),
                UnitQuaternion::new_unchecked(Quaternion::new(
                    q[0].get(),
                    q[1].get(),
                    q[2].get(),
                    q[3].get(),
                )),
            ),
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    dh: [Num; 6],
    joints: [JointIn; 5],
    mount: Rigid,
    tool: Rigid,
    /// Tool along the roll axis only (so that a symmetric tool is accepted).
    tool_z: Option<(Num, Num)>,
    symmetric: bool,
    home: Option<[Num; 5]>,
    motion: Option<[Num; 10]>,
    q: [JointPick; 5],
    current: Current,
}

fuzz_target!(|input: Input| {
    let d = input.dh.map(Num::get);
    let names = ["j1", "j2", "j3", "j4", "j5"];
    let joints: [Joint; 5] = std::array::from_fn(|i| {
        let j = &input.joints[i];
        Joint {
            name: if j.empty_name {
                " ".into()
            } else {
                names[i].into()
            },
            offset: j.offset.get(),
            direction: if j.negative {
                Direction::Negative
            } else {
                Direction::Positive
            },
            lower: j.lower.get(),
            upper: j.upper.get(),
            weight: j.weight.get(),
        }
    });
    let home = input.home.map_or_else(
        || {
            std::array::from_fn(|i| {
                let (l, u) = (joints[i].lower, joints[i].upper);
                if l.is_finite() && u.is_finite() {
                    0.5 * (l + u)
                } else if l <= 0.0 && u >= 0.0 {
                    0.0
                } else if l.is_finite() {
                    l
                } else {
                    u
                }
            })
        },
        |h| h.map(Num::get),
    );
    let motion = input
        .motion
        .map_or_else(MotionLimits::default, |m| MotionLimits {
            velocity: std::array::from_fn(|i| m[i].get()),
            acceleration: std::array::from_fn(|i| m[i + 5].get()),
        });
    let tool = match input.tool_z {
        Some((z, roll)) => Isometry3::from_parts(
            Translation3::new(0.0, 0.0, z.get()),
            UnitQuaternion::from_scaled_axis(Vector3::z() * roll.get()),
        ),
        None => input.tool.get(),
    };
    let spec = ArmSpec {
        name: "fuzz".into(),
        dh: DhParams {
            d1: d[0],
            a1: d[1],
            a2: d[2],
            a3: d[3],
            a4: d[4],
            d5: d[5],
        },
        joints,
        mount: input.mount.get(),
        tool,
        symmetric_tool: input.symmetric,
        home,
        motion,
        chain: None,
    };
    let Ok(arm) = Arm::new(spec) else {
        return;
    };
    // Moderate arms: every length zero or between 1 mm and 10 m, the mount and tool within
    // 10 m. Beyond, only exactness of what is reported is checked.
    let moderate_len = |v: f64| v == 0.0 || (1e-3..=10.0).contains(&v.abs());
    let s = arm.spec();
    let moderate = d.iter().all(|&v| moderate_len(v))
        && s.mount.translation.vector.norm() <= 10.0
        && s.tool.translation.vector.norm() <= 10.0;
    let home = arm.home();
    round_trip(&arm, &home, &home, moderate);
    let q = config_within(&arm, &input.q);
    let current = input.current.get(&arm);
    round_trip(&arm, &q, &current, moderate);
    let _ = arm.jacobian(&q);
    let _ = arm.manipulability(&q);
    let _ = arm.link_frames(&q);
    let x = arm.fk_xyzpr(&q);
    if let Ok(s) = arm.ik_xyzpr(&x, &current) {
        let t = arm.fk_frame(&s.q);
        assert!(s.q.iter().all(|v| v.is_finite()), "{s:?} {t:?}");
    }
    let _ = arm.ik_nearest(&arm.fk(&q), &current);
});
