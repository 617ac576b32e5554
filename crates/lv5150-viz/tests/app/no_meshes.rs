//! A robot whose meshes are missing: its links drawn as capsules between the joints, sized
//! from the arm (not a stray primitive, not the Lab-Volt's blocks and gripper row), the same
//! from a file (the desktop) and from a text without files (the page), and the summary says
//! how to supply the meshes.

use lv5150_kin::{Arm, joints_from_deg};
use lv5150_viz::app::arm_scene::SceneOptions;
use lv5150_viz::app::mesh_source::NoMeshes;
use lv5150_viz::app::state::{AppState, Mode};
use lv5150_viz::app::urdf_visuals::HOW_TO_SUPPLY_MESHES;
use nalgebra::Point3;

use crate::common::{project, renderer, scratch};
use crate::robots::robot;

/// The WidowX-250's URDF copied alone into a scratch folder: its meshes are not there.
fn wx250_without_meshes() -> Option<(std::path::PathBuf, String)> {
    let text = std::fs::read_to_string(robot("wx250/wx250.urdf")?).unwrap();
    let path = scratch("no_meshes").join("wx250.urdf");
    std::fs::write(&path, &text).unwrap();
    Some((path, text))
}

#[test]
fn an_arm_without_its_meshes_is_drawn_as_capsules_and_says_how_to_supply_them() {
    let Some((path, text)) = wx250_without_meshes() else {
        return;
    };
    // The desktop: the file, its meshes missing next to it.
    let mut desktop = AppState::new(Arm::lab_volt_5150()).unwrap();
    lv5150_viz::app::load_urdf(&mut desktop, &path).unwrap();
    // The page: the text alone, no files.
    let mut page = AppState::new(Arm::lab_volt_5150()).unwrap();
    let summary =
        lv5150_viz::app::open::load_urdf_text(&mut page, "wx250.urdf", &text, &mut NoMeshes)
            .unwrap();
    assert!(summary.visuals.look_alike, "{summary}");
    assert!(
        summary.to_string().contains(HOW_TO_SUPPLY_MESHES),
        "{summary}"
    );
    assert!(
        desktop.model_source.contains(HOW_TO_SUPPLY_MESHES),
        "{}",
        desktop.model_source
    );
    for state in [&desktop, &page] {
        let v = &state.visuals;
        assert!(v.parts.len() >= 5, "{} parts", v.parts.len());
        assert!(
            !v.has_primitive_fingers(),
            "the Lab-Volt's fingers (its mm row)"
        );
        // The same parts both ways: same frames, same places.
        assert_eq!(v.parts.len(), desktop.visuals.parts.len());
    }
    for (a, b) in desktop.visuals.parts.iter().zip(&page.visuals.parts) {
        assert_eq!(a.frame, b.frame);
        assert!(
            (a.frame_from_mesh.translation.vector - b.frame_from_mesh.translation.vector).norm()
                < 1e-12
        );
    }
    // Sized from the arm: no capsule longer than the arm's reach, each thinner than 3 cm.
    let reach = desktop.arm.dh().a2 + desktop.arm.dh().a3 + desktop.arm.dh().d5;
    for part in &desktop.visuals.parts {
        let extent = |axis: usize| {
            let values = part
                .mesh
                .positions_in_mesh_m()
                .iter()
                .map(|p| f64::from(p[axis]));
            values.clone().fold(f64::MIN, f64::max) - values.fold(f64::MAX, f64::min)
        };
        let size = nalgebra::Vector3::new(extent(0), extent(1), extent(2));
        assert!(size.x <= 0.061 && size.y <= 0.061, "{size}");
        assert!(size.z <= reach + 0.061, "{size} for a reach of {reach}");
    }
}

#[test]
fn the_capsules_cover_every_joint_of_the_rendered_arm() {
    let Some((path, _)) = wx250_without_meshes() else {
        return;
    };
    let Some(mut renderer) = renderer() else {
        return;
    };
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    lv5150_viz::app::load_urdf(&mut state, &path).unwrap();
    state.mode = Mode::Fk;
    state.options = SceneOptions::arm_only_flat();
    state.joints_deg = [20.0, -20.0, 30.0, 30.0, 20.0];
    state.fit_camera(640.0 / 360.0);
    let image = renderer
        .render_to_image(&state.scene(), &state.camera, 640, 360)
        .unwrap();
    let background = image.get_pixel(0, 0).0;
    let frames = state.arm.link_frames(&joints_from_deg(state.joints_deg));
    // The shoulder, elbow and wrist: on the drawn arm.
    for (k, frame) in frames.links.iter().enumerate().take(4).skip(1) {
        let (x, y) = project(
            &state.camera,
            &Point3::from(frame.translation.vector),
            640,
            360,
        );
        let hit = (x.saturating_sub(2)..=x + 2)
            .flat_map(|i| (y.saturating_sub(2)..=y + 2).map(move |j| (i, j)))
            .any(|(i, j)| image.get_pixel(i, j).0 != background);
        assert!(hit, "DH frame {} at ({x}, {y}) is on the background", k + 1);
    }
}
