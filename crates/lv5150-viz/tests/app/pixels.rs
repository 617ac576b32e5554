//! Offscreen renders of the arm: a golden image, and geometric pixel checks.
//!
//! Golden tolerance: a pixel differs when a channel differs by more than 8/255; at most 0.5 %
//! of the pixels may differ (rasteriser and MSAA rounding between Mesa versions, not a moved
//! link).

use lv5150_kin::Arm;
use lv5150_viz::app::arm_scene::{ArmVisuals, PartKind};
use lv5150_viz::app::state::{AppState, Mode};
use nalgebra::Point3;

use crate::common::{arm_scene, camera, check_golden_image, project, renderer, shows, table2};

#[test]
fn table2_case1_matches_the_golden_image() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.joints_deg = lv5150_kin::paper::TABLE_2[0].joints_deg;
    state.mode = Mode::Fk;
    let image = renderer
        .render_to_image(&state.scene(), &state.camera, 640, 360)
        .unwrap();
    check_golden_image(&image, "app_table2_case1");
}

#[test]
fn the_fk_tool_point_lands_on_the_rendered_gripper() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let arm = Arm::lab_volt_5150();
    let visuals = ArmVisuals::primitives(&arm).unwrap();
    let (w, h) = (480, 360);
    for case in 1..=4 {
        let q = table2(case);
        let cam = camera(&arm);
        let image = renderer
            .render_to_image(&arm_scene(&arm, &visuals, &q), &cam, w, h)
            .unwrap();
        // The tool point sits a millimetre inside the closed fingers' tips.
        let tool = arm.fk(&q);
        let tip = tool * Point3::new(0.0, 0.0, -0.002);
        let (x, y) = project(&cam, &tip, w, h);
        let hit = (x.saturating_sub(1)..=x + 1)
            .flat_map(|i| (y.saturating_sub(1)..=y + 1).map(move |j| (i, j)))
            .any(|(i, j)| shows(image.get_pixel(i, j).0, PartKind::Gripper.color(), 12));
        assert!(
            hit,
            "case {case}: pixel ({x}, {y}) of the tool point shows {:?}, not the gripper",
            image.get_pixel(x, y).0
        );
        // And the middle of the upper arm is upper-arm coloured.
        let frames = arm.link_frames(&q);
        let mid = frames.links[1] * Point3::new(-arm.dh().a2 / 2.0, 0.0, 0.0);
        let (x, y) = project(&cam, &mid, w, h);
        let pixel = image.get_pixel(x, y).0;
        assert!(
            shows(pixel, PartKind::UpperArm.color(), 12)
                || shows(pixel, PartKind::Turntable.color(), 12),
            "case {case}: upper arm midpoint shows {pixel:?}"
        );
    }
}

#[test]
fn changing_the_elbow_moves_forearm_pixels_only() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let arm = Arm::lab_volt_5150();
    let visuals = ArmVisuals::primitives(&arm).unwrap();
    let (w, h) = (480, 360);
    let cam = camera(&arm);
    let q = table2(3);
    let mut moved = q;
    moved[2] += 25_f64.to_radians();
    let a = renderer
        .render_to_image(&arm_scene(&arm, &visuals, &q), &cam, w, h)
        .unwrap();
    let b = renderer
        .render_to_image(&arm_scene(&arm, &visuals, &moved), &cam, w, h)
        .unwrap();
    let is = |p: [u8; 4], kinds: &[PartKind]| kinds.iter().any(|k| shows(p, k.color(), 12));
    let fixed = [PartKind::Pedestal, PartKind::Turntable, PartKind::UpperArm];
    let moving = [PartKind::Forearm, PartKind::Wrist, PartKind::Gripper];
    let (mut fixed_px, mut fixed_lost, mut moving_changed) = (0_u32, 0_u32, 0_u32);
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        if is(pa.0, &fixed) {
            fixed_px += 1;
            // A fixed link's pixel may be covered by the moved forearm, never uncovered.
            if !is(pb.0, &fixed) && !is(pb.0, &moving) {
                fixed_lost += 1;
            }
        }
        if is(pa.0, &moving) && pa.0 != pb.0 {
            moving_changed += 1;
        }
    }
    assert!(
        fixed_px > 2000,
        "only {fixed_px} pixels show the fixed links"
    );
    assert!(
        f64::from(fixed_lost) <= 0.005 * f64::from(fixed_px),
        "{fixed_lost} of {fixed_px} pixels of the fixed links changed to background"
    );
    assert!(
        moving_changed > 300,
        "only {moving_changed} forearm pixels changed"
    );
}
