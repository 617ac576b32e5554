//! Real robots from `../shared/robots/` with their meshes: golden images of the WidowX-250
//! and the youBot, and geometric checks that do not depend on the goldens (the FK tool point
//! on gripper-mesh pixels, a joint moving only the links after it), the command line with
//! `--urdf`, and the gripper control driving the file's gripper joints.
//!
//! The robots are read where the project keeps them for tests; without them these tests fail
//! unless `LV5150_SKIP_ROBOTS=1`. Golden tolerance as in `pixels.rs`.

use std::path::PathBuf;

use lv5150_kin::joints_from_deg;
use lv5150_viz::app::UrdfRequest;
use lv5150_viz::app::arm_scene::{PartKind, SceneOptions};
use lv5150_viz::app::state::{AppState, Mode};
use lv5150_viz::{Renderer, ViewPreset};
use nalgebra::Point3;

use crate::common::{check_golden_image, project, renderer, shows};
use crate::robots_cli::run;

/// The URDF of a shared robot, or `None` (skipped) when the folder is absent and
/// `LV5150_SKIP_ROBOTS=1`.
pub(crate) fn robot(relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots")
        .join(relative);
    if path.is_file() {
        return Some(path);
    }
    if std::env::var("LV5150_SKIP_ROBOTS").is_ok_and(|v| v == "1") {
        eprintln!("skipping: {} is absent", path.display());
        return None;
    }
    panic!(
        "{} is absent: these tests read the shared robots (set LV5150_SKIP_ROBOTS=1 to skip)",
        path.display()
    );
}

/// The viewer's state for a robot file: meshes loaded, the camera fitted.
pub(crate) fn state_of(path: &std::path::Path) -> AppState {
    let mut state = AppState::new(lv5150_kin::Arm::lab_volt_5150()).unwrap();
    lv5150_viz::app::load_urdf_request(
        &mut state,
        &UrdfRequest {
            path: path.to_path_buf(),
            ..UrdfRequest::default()
        },
    )
    .unwrap();
    state
}

/// The state posed at `q_deg`, showing the arm alone in flat colours by part (each link's
/// kind colour, not the file's), so that a pixel tells which link it is.
fn by_part(state: &AppState, q_deg: [f64; 5]) -> AppState {
    let mut s = state.clone();
    for part in &mut s.visuals.parts {
        part.color = None;
    }
    s.options = SceneOptions::arm_only_flat();
    s.mode = Mode::Fk;
    s.gripper_fraction = 0.0;
    s.joints_deg = q_deg;
    s
}

fn render(renderer: &mut Renderer, state: &AppState, w: u32, h: u32) -> image::RgbaImage {
    renderer
        .render_to_image(&state.scene(), &state.camera, w, h)
        .unwrap()
}

fn check_golden(renderer: &mut Renderer, state: &AppState, name: &str) {
    let image = render(renderer, state, 640, 360);
    check_golden_image(&image, name);
}

/// A pose of each robot that shows every link from the iso view.
const WX250_Q_DEG: [f64; 5] = [20.0, -20.0, 30.0, 30.0, 20.0];
const YOUBOT_Q_DEG: [f64; 5] = [169.0, 80.0, -120.0, 160.0, 169.0];

/// The wx250 against its golden image. The youBot has none committed: its meshes are
/// GPLv3, and a render of them is not ours to ship; its pictures are checked by the
/// geometric tests below (tool point on gripper pixels, joints moving only later links).
#[test]
fn the_wx250_matches_its_golden_image() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let Some(path) = robot("wx250/wx250.urdf") else {
        return;
    };
    let mut state = state_of(&path);
    assert!(state.visuals.parts.len() >= 8, "{}", state.model_source);
    state.joints_deg = WX250_Q_DEG;
    state.camera.set_view(ViewPreset::Iso);
    state.fit_camera(640.0 / 360.0);
    check_golden(&mut renderer, &state, "app_wx250");
}

#[test]
fn meshes_are_drawn_with_the_files_colours_and_titles() {
    let (Some(wx), Some(yb)) = (
        robot("wx250/wx250.urdf"),
        robot("youbot_arm/youbot_arm.urdf"),
    ) else {
        return;
    };
    let wx = state_of(&wx);
    assert_eq!(wx.robot_name, "wx250");
    assert!(!wx.is_lab_volt, "Table 2 is not offered for the WidowX");
    assert!(wx.model_source.contains("10 meshes"), "{}", wx.model_source);
    // The texture-only material (interbotix_black.png) gives a near-black colour.
    let c = wx.visuals.parts[0].color.unwrap();
    assert!(c.r < 0.3 && c.g < 0.3 && c.b < 0.3, "{c:?}");
    // The gripper control drives the file's joints: the finger and its mimic.
    let names: Vec<&str> = wx
        .visuals
        .gripper_joints
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    assert!(names.contains(&"left_finger"), "{names:?}");
    assert!(wx.has_gripper());
    let yb = state_of(&yb);
    assert_eq!(yb.robot_name, "youbot");
    // The URDF's orange, from the youBot/Orange material, on arm_link_1's DAE.
    assert!(
        yb.visuals.parts.iter().any(|p| p
            .color
            .is_some_and(|c| (c.r - 1.0).abs() < 1e-6 && (c.g - 0.4).abs() < 1e-6)),
        "no orange part"
    );
    // The palm's material names an undefined colour ("Black"): its DAE's own colour is used.
    let gripper: Vec<_> = yb
        .visuals
        .parts
        .iter()
        .filter(|p| p.kind == PartKind::Gripper)
        .collect();
    assert!(
        gripper
            .iter()
            .any(|p| p.joint_steps.is_empty() && p.color.is_some())
    );
}

#[test]
fn the_fk_tool_point_lands_on_gripper_mesh_pixels() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let (w, h) = (480, 360);
    for (file, configs) in [
        (
            "wx250/wx250.urdf",
            [
                [0.0, 0.0, 0.0, 0.0, 0.0],
                WX250_Q_DEG,
                [-40.0, 10.0, -20.0, 60.0, -30.0],
            ],
        ),
        (
            "youbot_arm/youbot_arm.urdf",
            [
                YOUBOT_Q_DEG,
                [120.0, 60.0, -100.0, 120.0, 100.0],
                [200.0, 100.0, -140.0, 180.0, 169.0],
            ],
        ),
    ] {
        let Some(path) = robot(file) else { return };
        let base = state_of(&path);
        for q_deg in configs {
            let mut state = by_part(&base, q_deg);
            state.camera.set_view(ViewPreset::Iso);
            state.fit_camera(f64::from(w) / f64::from(h));
            let image = render(&mut renderer, &state, w, h);
            let tool = state.arm.fk(&joints_from_deg(q_deg));
            let (x, y) = project(&state.camera, &Point3::from(tool.translation.vector), w, h);
            let gripper = (x.saturating_sub(3)..=x + 3)
                .flat_map(|i| (y.saturating_sub(3)..=y + 3).map(move |j| (i, j)))
                .filter(|&(i, j)| shows(image.get_pixel(i, j).0, PartKind::Gripper.color(), 12))
                .count();
            assert!(
                gripper >= 3,
                "{file} at {q_deg:?}: the tool point's pixel ({x}, {y}) has {gripper} gripper \
                 pixels around it (shows {:?})",
                image.get_pixel(x, y).0
            );
        }
    }
}

#[test]
fn moving_the_elbow_moves_only_the_links_after_it() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let (w, h) = (480, 360);
    for (file, q) in [
        ("wx250/wx250.urdf", WX250_Q_DEG),
        ("youbot_arm/youbot_arm.urdf", YOUBOT_Q_DEG),
    ] {
        let Some(path) = robot(file) else { return };
        let base = state_of(&path);
        let mut moved = q;
        moved[2] += 20.0;
        let mut a = by_part(&base, q);
        a.camera.set_view(ViewPreset::Iso);
        a.fit_camera(f64::from(w) / f64::from(h));
        let mut b = by_part(&base, moved);
        b.camera = a.camera.clone();
        let (ia, ib) = (
            render(&mut renderer, &a, w, h),
            render(&mut renderer, &b, w, h),
        );
        let is = |p: [u8; 4], kinds: &[PartKind]| kinds.iter().any(|k| shows(p, k.color(), 12));
        let fixed = [PartKind::Pedestal, PartKind::Turntable, PartKind::UpperArm];
        let moving = [PartKind::Forearm, PartKind::Wrist, PartKind::Gripper];
        let (mut fixed_px, mut fixed_changed, mut moving_px, mut moving_changed) =
            (0_u32, 0_u32, 0_u32, 0_u32);
        for (pa, pb) in ia.pixels().zip(ib.pixels()) {
            if is(pa.0, &fixed) {
                fixed_px += 1;
                // A fixed link's pixel may be covered by a moved link, never changed else.
                if pa.0 != pb.0 && !is(pb.0, &moving) {
                    fixed_changed += 1;
                }
            }
            if is(pa.0, &moving) {
                moving_px += 1;
                if pa.0 != pb.0 {
                    moving_changed += 1;
                }
            }
        }
        assert!(fixed_px > 1000, "{file}: {fixed_px} fixed-link pixels");
        assert!(
            f64::from(fixed_changed) <= 0.005 * f64::from(fixed_px),
            "{file}: {fixed_changed} of {fixed_px} fixed-link pixels changed"
        );
        assert!(
            f64::from(moving_changed) > 0.2 * f64::from(moving_px),
            "{file}: only {moving_changed} of {moving_px} moving-link pixels changed"
        );
    }
}

#[test]
fn the_gripper_control_moves_the_fingers_only() {
    let Some(path) = robot("wx250/wx250.urdf") else {
        return;
    };
    let base = state_of(&path);
    let mut closed = by_part(&base, WX250_Q_DEG);
    closed.gripper_fraction = 0.0;
    let mut open = closed.clone();
    open.gripper_fraction = 1.0;
    let (a, b) = (closed.scene(), open.scene());
    assert_eq!(a.instances.len(), b.instances.len());
    let moved: Vec<usize> = a
        .instances
        .iter()
        .zip(&b.instances)
        .enumerate()
        .filter(|(_, (x, y))| {
            (x.world_from_mesh.translation.vector - y.world_from_mesh.translation.vector).norm()
                > 1e-6
                || x.world_from_mesh
                    .rotation
                    .angle_to(&y.world_from_mesh.rotation)
                    > 1e-6
        })
        .map(|(i, _)| i)
        .collect();
    // The two fingers (the left one and its mimic) and the turning gripper prop move.
    assert!(
        (2..=4).contains(&moved.len()),
        "{} parts moved: {moved:?}",
        moved.len()
    );
}

#[test]
fn collision_shows_the_collision_geometry_instead_of_the_visuals() {
    let Some(path) = robot("youbot_arm/youbot_arm.urdf") else {
        return;
    };
    let mut state = state_of(&path);
    let visual_triangles: usize = state
        .scene()
        .instances
        .iter()
        .map(|i| i.mesh.triangle_count())
        .sum();
    state.show_collision = true;
    let collision_triangles: usize = state
        .scene()
        .instances
        .iter()
        .map(|i| i.mesh.triangle_count())
        .sum();
    // The youBot's collision meshes are its convex hulls: far fewer triangles.
    assert!(collision_triangles > 100, "{collision_triangles}");
    assert!(
        collision_triangles * 2 < visual_triangles,
        "{collision_triangles} vs {visual_triangles}"
    );
    // And through the command line.
    let dir = crate::common::scratch("robots");
    let (visual, collision) = (dir.join("yb_visual.png"), dir.join("yb_collision.png"));
    for (png, extra) in [(&visual, None), (&collision, Some("--collision"))] {
        let mut args = vec![
            "render",
            "--urdf",
            path.to_str().unwrap(),
            "--joints-deg",
            "169,80,-120,160,169",
            "--size",
            "320x200",
            "--out",
            png.to_str().unwrap(),
        ];
        args.extend(extra);
        run(&args);
    }
    let (a, b) = (
        image::open(&visual).unwrap().to_rgba8(),
        image::open(&collision).unwrap().to_rgba8(),
    );
    let differ = a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    assert!(differ > 500, "{differ} pixels differ");
}

/// Every file under `dir`, keyed by its path relative to `dir`'s parent (as a dropped
/// folder gives them).
fn folder_as_files(dir: &std::path::Path) -> lv5150_viz::web::robot_files::RobotFiles {
    let mut files = lv5150_viz::web::robot_files::RobotFiles::new();
    let root = dir.parent().unwrap();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let rel = path
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                files.add(&rel, std::fs::read(&path).unwrap()).unwrap();
            }
        }
    }
    files
}

#[test]
fn a_robot_folder_given_as_files_shows_as_from_the_disk() {
    for file in ["so101/so101.urdf", "wx250/wx250.urdf"] {
        let Some(path) = robot(file) else { return };
        let from_disk = state_of(&path);
        let files = folder_as_files(path.parent().unwrap());
        let mut state = AppState::new(lv5150_kin::Arm::lab_volt_5150()).unwrap();
        let summary = lv5150_viz::web::robot_files::load_robot_files(&mut state, &files).unwrap();
        assert!(summary.visuals.skipped.is_empty(), "{summary}");
        assert!(summary.visuals.meshes >= 9, "{summary}");
        // The same parts at the same places as the robot read from the disk.
        let (a, b) = (from_disk.scene(), state.scene());
        assert_eq!(a.instances.len(), b.instances.len(), "{file}");
        for (x, y) in a.instances.iter().zip(&b.instances) {
            let d = (x.world_from_mesh.translation.vector - y.world_from_mesh.translation.vector)
                .norm();
            assert!(d < 1e-12, "{file}: a part is {d} m away");
            assert_eq!(x.mesh.triangle_count(), y.mesh.triangle_count());
            assert_eq!(x.color, y.color);
        }
    }
}
