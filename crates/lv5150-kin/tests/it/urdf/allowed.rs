//! What URDF allows and real files do: each used to be refused (or silently changed) and now
//! loads, or gets a message naming the cause.

use lv5150_kin::ModelError;
use lv5150_kin::UrdfError;
use lv5150_kin::urdf::{UrdfModel, UrdfOptions, load_urdf_str};

use super::workspace;

fn minimal() -> String {
    std::fs::read_to_string(workspace().join("tests/urdf_corpus/valid_minimal.urdf")).unwrap()
}

fn load(xml: &str) -> Result<UrdfModel, ModelError> {
    load_urdf_str(xml, &UrdfOptions::default())
}

#[test]
fn a_fixed_joint_needs_no_meaningful_axis() {
    let xml = minimal().replace(
        r#"<origin xyz="0 0 -0.06" rpy="3.141592653589793 0 0"/>"#,
        r#"<origin xyz="0 0 -0.06" rpy="3.141592653589793 0 0"/><axis xyz="0 0 0"/>"#,
    );
    assert!(load(&xml).is_ok());
    // A movable joint with a zero axis is still refused, by name.
    let bad = minimal().replacen(r#"<axis xyz="0 -1 0"/>"#, r#"<axis xyz="0 0 0"/>"#, 1);
    assert!(
        matches!(load(&bad), Err(ModelError::Urdf { error: UrdfError::ZeroAxis { joint, .. }, .. }) if joint == "j2")
    );
}

#[test]
fn a_movable_joint_without_axis_turns_about_x() {
    // The roll about -z becomes a roll about x with the frame turned: same arm.
    let xml = minimal().replace(
        r#"<origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>"#,
        r#"<origin xyz="0 0 -0.05" rpy="0 1.5707963267948966 0"/>"#,
    );
    let model = load(&xml).unwrap();
    assert_eq!(
        model.joints[model.arm_joints[4]].axis.into_inner(),
        nalgebra::Vector3::x()
    );
}

#[test]
fn continuous_joints_in_the_chain_are_unlimited_revolute_joints() {
    let xml = minimal().replacen(
        r#"type="revolute">
    <parent link="base"/>"#,
        r#"type="continuous">
    <parent link="base"/>"#,
        1,
    );
    let model = load(&xml).unwrap();
    assert!(model.arm.joints()[0].lower.is_infinite());
    // The representative nearest `current` is chosen.
    let arm = &model.arm;
    let q = lv5150_kin::Joints::new(0.3, 0.2, -0.5, 0.4, 0.1);
    let current = lv5150_kin::Joints::new(12.0, 0.2, -0.5, 0.4, 0.1);
    let s = arm.ik(&arm.fk(&q), &current).unwrap();
    assert!(
        (s.q[0] - (0.3 + 2.0 * std::f64::consts::TAU)).abs() < 1e-9,
        "{}",
        s.q[0]
    );
}

#[test]
fn names_may_be_shared_by_a_link_and_a_joint_and_contain_slashes() {
    let xml = minimal()
        .replace(r#""l5""#, r#""arm/l5""#)
        .replace(r#"name="j5""#, r#"name="arm/l5""#);
    let model = load(&xml).unwrap();
    assert_eq!(model.joints[model.arm_joints[4]].name, "arm/l5");
    assert_eq!(model.links[model.link_index("arm/l5").unwrap()].dh_frame, 5);
}

#[test]
fn a_base_link_below_the_root_gives_poses_in_its_frame() {
    let xml = minimal().replace(
        r#"<link name="base"/>"#,
        r#"<link name="world"/><link name="base"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/><origin xyz="1 2 3" rpy="0 0 0.5"/></joint>"#,
    );
    let in_world = load(&xml).unwrap();
    let in_base = load_urdf_str(&xml, &UrdfOptions::default().with_base_link("base")).unwrap();
    let flat = load(&minimal()).unwrap();
    let q = lv5150_kin::Joints::new(0.3, 0.2, -0.5, 0.4, 0.1);
    let d = (in_base.arm.fk(&q).translation.vector - flat.arm.fk(&q).translation.vector).norm();
    assert!(d < 1e-12);
    let d = (in_world.arm.fk(&q).translation.vector - flat.arm.fk(&q).translation.vector).norm();
    assert!(d > 1.0);
    // A base link hanging from the root by a movable joint is refused.
    let moving = xml.replace(
        r#"name="mount" type="fixed""#,
        r#"name="mount" type="continuous""#,
    );
    let r = load_urdf_str(&moving, &UrdfOptions::default().with_base_link("l1"));
    assert!(
        matches!(
            r,
            Err(ModelError::Urdf {
                error: UrdfError::NotFamily { .. },
                ..
            })
        ),
        "{r:?}"
    );
}

#[test]
fn mimic_cycles_are_refused() {
    let xml = minimal().replace(
        "</robot>",
        r#"<link name="fa"/><link name="fb"/>
  <joint name="a" type="prismatic"><parent link="tool"/><child link="fa"/><axis xyz="0 1 0"/><limit lower="0" upper="0.01" effort="1" velocity="1"/><mimic joint="b"/></joint>
  <joint name="b" type="prismatic"><parent link="tool"/><child link="fb"/><axis xyz="0 1 0"/><limit lower="0" upper="0.01" effort="1" velocity="1"/><mimic joint="a"/></joint>
</robot>"#,
    );
    assert!(
        matches!(
            load(&xml),
            Err(ModelError::Urdf {
                error: UrdfError::MimicCycle { .. },
                ..
            })
        ),
        "{:?}",
        load(&xml)
    );
    // A mimic of a driven finger is a gripper joint's follower.
    let fine = xml.replacen(r#"<mimic joint="b"/>"#, "", 1);
    let model = load(&fine).unwrap();
    assert_eq!(model.gripper_joints.len(), 1);
}

#[test]
fn absurd_speed_limits_are_refused_not_replaced() {
    let xml = minimal().replacen(r#"velocity="1""#, r#"velocity="1e7""#, 1);
    let r = load(&xml);
    assert!(
        matches!(&r, Err(ModelError::Urdf { error: UrdfError::BadValue { field, .. }, .. }) if *field == "limit velocity"),
        "{r:?}"
    );
}

#[test]
fn a_chain_that_is_not_of_the_family_says_what_was_found() {
    // Four revolute joints, then the tool.
    let xml = minimal().replace(
        r#"<joint name="j5" type="revolute">"#,
        r#"<joint name="j5" type="fixed">"#,
    );
    let e = load(&xml).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("4 revolute joints") && text.contains("j4"),
        "{text}"
    );
    assert!(!text.contains("<string>"), "{text}");
}

#[test]
fn a_missing_mesh_never_blocks_the_arm_but_a_collision_model_names_it() {
    let xml = minimal().replace(
        r#"<link name="l2"/>"#,
        r#"<link name="l2"><visual><geometry><mesh filename="meshes/gone.dae"/></geometry></visual><collision><geometry><mesh filename="meshes/none.stl"/></geometry></collision></link>"#,
    );
    let model = load_urdf_str(&xml, &UrdfOptions::default().with_base_dir("/nonexistent")).unwrap();
    assert_eq!(model.missing_meshes.len(), 2, "{:?}", model.missing_meshes);
    assert!(
        model.links[model.link_index("l2").unwrap()]
            .visuals
            .is_empty()
    );
    let r = lv5150_kin::CollisionModel::from_urdf(&model, false);
    assert!(
        matches!(&r, Err(ModelError::InvalidCollisionShape { body, reason }) if body == "l2" && reason.contains("none.stl")),
        "{r:?}"
    );
}
