//! Ghosts of the other IK candidates over the solid arm: where a ghost link coincides with the
//! solid one (the same link, or a round part turned a half turn about its axis), the solid
//! arm shows, not a speckle of the ghost's colour.

use lv5150_viz::ViewPreset;
use lv5150_viz::app::arm_scene::{SceneOptions, ShownCandidates};
use lv5150_viz::app::state::{AppState, Mode, TargetInput};
use nalgebra::Point3;

use crate::common::{CHANNEL_TOLERANCE, project, renderer};
use crate::robots::{robot, state_of};

const W: u32 = 1280;
const H: u32 = 720;

/// The WidowX-250 solving `300, 0, 200 mm, pitch 0`: the chosen solution has q1 = 0, four
/// candidates have q1 = −180° (their turntable, a round plate, lies on the solid one).
fn wx250_at_a_target() -> Option<AppState> {
    let mut state = state_of(&robot("wx250/wx250.urdf")?);
    state.set_mode(Mode::Ik);
    state.set_target(TargetInput {
        xyz_mm: [300.0, 0.0, 200.0],
        pitch_deg: 0.0,
        roll_deg: 0.0,
    });
    // As `lv5150 render --target`: the arm at the chosen solution, every candidate shown.
    let q = state.selected_q()?;
    state.joints_deg = lv5150_kin::joints_to_deg(&q);
    state.solve();
    state.options = SceneOptions {
        candidates: ShownCandidates::All,
        ..SceneOptions::arm_only_flat()
    };
    state.camera.set_view(ViewPreset::Side);
    state.fit_camera(f64::from(W) / f64::from(H));
    Some(state)
}

#[test]
fn ghosts_lying_on_the_solid_arm_do_not_speckle_it() {
    let Some(mut state) = wx250_at_a_target() else {
        return;
    };
    let Some(mut renderer) = renderer() else {
        return;
    };
    let candidates = &state.ik.as_ref().unwrap().candidates.candidates;
    assert!(
        candidates.iter().any(|c| c
            .q
            .is_some_and(|q| (q[0].abs() - std::f64::consts::PI).abs() < 1e-6)),
        "a candidate turns the waist a half turn"
    );
    let with_ghosts = renderer
        .render_to_image(&state.scene(), &state.camera, W, H)
        .unwrap();
    state.options.candidates = ShownCandidates::Chosen;
    let solid_only = renderer
        .render_to_image(&state.scene(), &state.camera, W, H)
        .unwrap();
    // The pedestal and turntable behind the waist axis and below the shoulder: no ghost
    // passes in front of them (the ghosts reach the target ahead of the arm), but the
    // half-turned ghost turntables lie exactly on them.
    let frames = state.arm.link_frames(&state.shown_q());
    let (axis_x, _) = project(
        &state.camera,
        &Point3::from(frames.base.translation.vector),
        W,
        H,
    );
    let (_, shoulder_y) = project(
        &state.camera,
        &Point3::from(frames.links[0].translation.vector),
        W,
        H,
    );
    let background = solid_only.get_pixel(0, 0).0;
    let (mut arm_px, mut speckled) = (0_u32, 0_u32);
    for y in shoulder_y + 8..H {
        for x in 0..axis_x {
            let solid = solid_only.get_pixel(x, y).0;
            if solid == background {
                continue;
            }
            arm_px += 1;
            let ghost = with_ghosts.get_pixel(x, y).0;
            if solid
                .iter()
                .zip(ghost)
                .any(|(a, b)| a.abs_diff(b) > CHANNEL_TOLERANCE)
            {
                speckled += 1;
            }
        }
    }
    assert!(arm_px > 5000, "only {arm_px} pixels of the pedestal");
    assert!(
        f64::from(speckled) < 0.002 * f64::from(arm_px),
        "{speckled} of {arm_px} pixels of the solid pedestal and turntable show a ghost"
    );
}
