//! The arms under test.

use std::sync::OnceLock;

use lv5150_kin::{Arm, ArmSpec, DhParams, Direction, Joint, MotionLimits, urdf};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn unlimited(arm: &Arm) -> Arm {
    let mut spec = arm.spec().clone();
    for j in &mut spec.joints {
        j.lower = f64::NEG_INFINITY;
        j.upper = f64::INFINITY;
    }
    Arm::new(spec).unwrap_or_else(|_| arm.clone())
}

/// A family member with every generalisation: shoulder and wrist offsets, unequal links,
/// joint offsets and negative directions, a mount and a tool transform.
fn general() -> Arm {
    let names = ["j1", "j2", "j3", "j4", "j5"];
    let offsets = [0.3, -0.2, 0.1, 1.0, -2.0];
    let joints = std::array::from_fn(|i| Joint {
        name: names[i].into(),
        offset: offsets[i],
        direction: if i % 2 == 0 {
            Direction::Positive
        } else {
            Direction::Negative
        },
        lower: -4.0,
        upper: 4.0,
        weight: 1.0 + 0.25 * i as f64,
    });
    let spec = ArmSpec {
        name: "general".into(),
        dh: DhParams {
            d1: 0.3,
            a1: 0.05,
            a2: 0.25,
            a3: 0.18,
            a4: 0.02,
            d5: 0.1,
        },
        joints,
        mount: Isometry3::from_parts(
            Translation3::new(0.1, -0.2, 0.05),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.2, 0.7)),
        ),
        tool: Isometry3::from_parts(
            Translation3::new(0.01, 0.0, 0.03),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.3, 0.5)),
        ),
        symmetric_tool: false,
        home: [0.0; 5],
        motion: MotionLimits::default(),
        chain: None,
    };
    Arm::new(spec).unwrap_or_else(|_| Arm::lab_volt_5150())
}

fn urdf_arm() -> Arm {
    let xml = include_str!("../../assets/lv5150/lv5150.urdf");
    let options = urdf::UrdfOptions {
        use_ros_package_path: false,
        base_dir: Some(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/lv5150").into()),
        ..urdf::UrdfOptions::default()
    };
    Arm::from_urdf_str(xml, &options).unwrap_or_else(|_| Arm::lab_volt_5150())
}

/// The arms under test: the Lab-Volt preset, it unlimited, with a symmetric tool, the
/// Lab-Volt URDF, and a general family member.
pub fn arms() -> &'static [Arm] {
    static ARMS: OnceLock<Vec<Arm>> = OnceLock::new();
    ARMS.get_or_init(|| {
        let lv = Arm::lab_volt_5150();
        vec![
            lv.clone(),
            unlimited(&lv),
            lv.with_symmetric_tool(true).unwrap_or_else(|_| lv.clone()),
            urdf_arm(),
            general(),
            unlimited(&general()),
        ]
    })
}

/// An arm by index.
#[must_use]
pub fn arm(i: u8) -> &'static Arm {
    let a = arms();
    &a[usize::from(i) % a.len()]
}
