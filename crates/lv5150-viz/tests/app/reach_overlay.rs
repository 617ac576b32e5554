//! The reachability overlay (issue 16): the slice drawn in the ramp's colours where the view
//! showed nothing else, the value under the cursor through the panels, the panel computing a
//! map, a new arm clearing it, and `lv5150 view --reach map.npz` under Xvfb.

use std::process::Command;

use lv5150_kin::{Arm, ReachabilityMap};
use lv5150_viz::app::reach::slice::{self, fraction_color};
use lv5150_viz::app::state::AppState;
use lv5150_viz::app::ui::{self, UiRequests, UiState};
use lv5150_viz::{OrbitCamera, ViewPreset};
use nalgebra::Point3;

use crate::common::{bin, renderer, scratch, shows};

const W: u32 = 480;
const H: u32 = 400;

/// The Lab-Volt's map at 60 mm and 6 pitches (quick in a debug build).
fn coarse_map(arm: &Arm) -> ReachabilityMap {
    arm.reachability_map(0.06, 6, false, None).unwrap()
}

/// The Lab-Volt with its coarse map shown, looked at from the side (along +y, facing the
/// default slice, the plane y through the base axis).
fn state_with_map() -> AppState {
    let arm = Arm::lab_volt_5150();
    let map = coarse_map(&arm);
    let mut state = AppState::new(arm).unwrap();
    state.reach.set_map(map, "test".into());
    let (lower, upper) = state.arm.reach_bounds();
    state.camera = OrbitCamera::preset(ViewPreset::Side, Point3::from((lower + upper) / 2.0), 2.6);
    state
}

#[test]
fn the_slice_shows_each_voxels_colour_where_the_view_was_empty() {
    let Some(mut renderer) = renderer() else {
        return;
    };
    let mut state = state_with_map();
    let with = renderer
        .render_to_image(&state.scene(), &state.camera, W, H)
        .unwrap();
    state.reach.visible = false;
    let scene = state.scene();
    let without = renderer
        .render_to_image(&scene, &state.camera, W, H)
        .unwrap();
    let background = scene.background;
    let map = state.reach.map.clone().unwrap();
    let (axis, layer) = state.reach.layer().unwrap();
    assert_eq!(axis, 1, "the default slice is the plane y");
    let (mut coloured, mut empty) = (0, 0);
    for i in 0..map.shape[0] {
        for k in 0..map.shape[2] {
            let index = [i, layer, k];
            let f = map.get(index).unwrap();
            let centre = Point3::from(
                map.origin
                    + nalgebra::Vector3::from_fn(|a, _| (index[a] as f64 + 0.5) * map.resolution),
            );
            let Some(px) = state.camera.project(&centre, W, H) else {
                continue;
            };
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let (x, y) = (px.x as u32, px.y as u32);
            if x >= W || y >= H || !shows(without.get_pixel(x, y).0, background, 1) {
                continue; // off the image, or the arm, the grid or a line is there
            }
            let got = with.get_pixel(x, y).0;
            if let Some(c) = fraction_color(f) {
                assert!(
                    shows(got, c, 2),
                    "voxel {index:?} ({f}): {got:?}, not {c:?}"
                );
                coloured += 1;
            } else {
                assert!(
                    shows(got, background, 1),
                    "voxel {index:?} unreached: {got:?}"
                );
                empty += 1;
            }
        }
    }
    assert!(
        coloured > 40 && empty > 10,
        "{coloured} coloured, {empty} empty voxels checked"
    );
}

fn texts(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
    match shape {
        egui::Shape::Text(t) => out.push((
            t.galley.text().to_owned(),
            t.galley.rect.translate(t.pos.to_vec2()),
        )),
        egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| texts(s, out)),
        _ => {}
    }
}

/// The panels run headless (no GPU) at 1000 × 1400 points, one pixel a point.
struct Panels {
    ctx: egui::Context,
    ui_state: UiState,
    frame: f64,
}

const SCREEN: egui::Vec2 = egui::vec2(1000.0, 1400.0);

impl Panels {
    fn new() -> Self {
        let ctx = egui::Context::default();
        lv5150_viz::app::fonts::install(&ctx);
        Self {
            ctx,
            ui_state: UiState::default(),
            frame: 0.0,
        }
    }

    /// One frame: the requests and the texts drawn, with their rectangles.
    fn run(
        &mut self,
        state: &mut AppState,
        events: Vec<egui::Event>,
    ) -> (UiRequests, Vec<(String, egui::Rect)>) {
        self.frame += 1.0;
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, SCREEN)),
            time: Some(self.frame * 0.05),
            events,
            ..egui::RawInput::default()
        };
        let mut requests = UiRequests::default();
        let ui_state = &mut self.ui_state;
        let mut output = self.ctx.run_ui(input, |ui| {
            requests = ui::show(ui, state, ui_state, None);
        });
        output.textures_delta.clear();
        let mut all = Vec::new();
        output.shapes.iter().for_each(|c| texts(&c.shape, &mut all));
        (requests, all)
    }

    /// Clicks the text `label` (which must be on screen) and lets the layout settle.
    fn click(&mut self, state: &mut AppState, label: &str) {
        let (_, shown) = self.run(state, Vec::new());
        let rect = shown
            .iter()
            .find(|(t, _)| t == label)
            .map_or_else(|| panic!("no `{label}` on screen"), |(_, r)| *r);
        let at = rect.center();
        let button = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        self.run(state, vec![egui::Event::PointerMoved(at)]);
        self.run(state, vec![button(true)]);
        self.run(state, vec![button(false)]);
        for _ in 0..3 {
            self.run(state, Vec::new());
        }
    }
}

fn joined(shown: &[(String, egui::Rect)]) -> String {
    shown
        .iter()
        .map(|(t, _)| t.as_str())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn hovering_the_slice_shows_the_voxel_under_the_cursor() {
    let mut state = state_with_map();
    let mut panels = Panels::new();
    let mut requests = UiRequests::default();
    for _ in 0..3 {
        requests = panels.run(&mut state, Vec::new()).0;
    }
    let [w, h] = requests.view_size_px;
    let map = state.reach.map.clone().unwrap();
    let (_, layer) = state.reach.layer().unwrap();
    // A reached voxel of the slice and where its centre is on the screen (the view fills
    // the window right of the panel).
    let index = (0..map.shape[0])
        .flat_map(|i| (0..map.shape[2]).map(move |k| [i, layer, k]))
        .find(|&ix| map.get(ix).is_some_and(|f| f > 0.3 && f < 1.0))
        .unwrap();
    let centre = Point3::from(
        map.origin + nalgebra::Vector3::from_fn(|a, _| (index[a] as f64 + 0.5) * map.resolution),
    );
    let px = state.camera.project(&centre, w, h).unwrap();
    #[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
    let at = egui::pos2(SCREEN.x - w as f32 + px.x as f32, px.y as f32);
    panels.run(&mut state, vec![egui::Event::PointerMoved(at)]);
    let (_, shown) = panels.run(&mut state, Vec::new());
    let picked = state.reach.hovered.unwrap();
    assert_eq!(picked.index, index);
    let f = map.get(index).unwrap();
    let expected = format!("mm: {f:.2} of 6 pitches");
    let text = joined(&shown);
    assert!(text.contains(&expected), "{expected} not in:\n{text}");
    // Off the map (the view's top right corner): nothing picked, nothing said.
    panels.run(
        &mut state,
        vec![egui::Event::PointerMoved(egui::pos2(SCREEN.x - 3.0, 3.0))],
    );
    let (_, shown) = panels.run(&mut state, Vec::new());
    assert_eq!(state.reach.hovered, None);
    assert!(!joined(&shown).contains("pitches ("));
}

#[test]
fn the_panel_computes_the_map_and_a_new_arm_clears_it() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    let mut panels = Panels::new();
    state.reach.resolution_mm = 60.0;
    state.reach.pitches = 6;
    panels.click(&mut state, "Reachability");
    panels.click(&mut state, "compute the map");
    let (_, shown) = panels.run(&mut state, Vec::new());
    assert!(
        state.reach.progress().is_some() || state.reach.map.is_some(),
        "the button started nothing"
    );
    assert!(state.reach.map.is_some() || joined(&shown).contains("voxels"));
    // The frames' ticks (frame.rs calls them) until the map is in.
    let started = std::time::Instant::now();
    while state.reach.tick(&state.arm).is_some() {
        assert!(
            started.elapsed().as_secs() < 120,
            "no map after two minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let map = state.reach.map.clone().unwrap();
    assert_eq!(*map, coarse_map(&state.arm));
    for _ in 0..3 {
        panels.run(&mut state, Vec::new());
    }
    let text = joined(&panels.run(&mut state, Vec::new()).1);
    assert!(text.contains("voxels of 60.0 mm, 6 pitches"), "{text}");
    assert!(text.contains("slice:"), "{text}");
    // Another arm: no map.
    let urdf = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/lv5150/lv5150.urdf"),
    )
    .unwrap();
    lv5150_viz::app::load_urdf_text(
        &mut state,
        "lv5150.urdf",
        &urdf,
        &mut lv5150_viz::app::mesh_source::NoMeshes,
    )
    .unwrap();
    assert!(state.reach.map.is_none() && state.reach.progress().is_none());
    assert_eq!(
        state.scene().squares.len(),
        0,
        "no squares without a map ({} cloud points at most)",
        slice::MAX_CLOUD_POINTS
    );
}

#[test]
fn the_viewer_loads_a_map_from_the_command_line() {
    let Some((_xvfb, display)) = crate::viewer::start_xvfb() else {
        if std::env::var("LV5150_SKIP_XVFB").is_ok_and(|v| v == "1") {
            return;
        }
        panic!("this test needs Xvfb: run scripts/install-system-deps, or set LV5150_SKIP_XVFB=1");
    };
    let dir = scratch("reach_overlay");
    let npz = dir.join("map.npz");
    let out = Command::new(bin())
        .args(["reach", "--resolution-mm", "60", "--pitches", "6", "--out"])
        .arg(&npz)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A colour of the ramp (unlit, so exact on screen); nothing else in the scene is one.
    let ramp: Vec<[u8; 4]> = (1..=100)
        .filter_map(|f| fraction_color(f as f32 / 100.0))
        .map(lv5150_viz::Rgba::to_srgba8)
        .collect();
    let on_ramp = |p: &image::Rgba<u8>| {
        ramp.iter()
            .any(|&c| shows(p.0, lv5150_viz::Rgba::from_srgba8(c), 3))
    };
    let mut counts = Vec::new();
    for reach in [true, false] {
        let shot = dir.join(format!("view_reach_{reach}.png"));
        let _ = std::fs::remove_file(&shot);
        let mut cmd = Command::new(bin());
        cmd.arg("view");
        if reach {
            cmd.arg("--reach").arg(&npz);
        }
        let out = cmd
            .args(["--exit-after-frames", "6", "--screenshot"])
            .arg(&shot)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let image = image::open(&shot).unwrap().to_rgba8();
        counts.push(image.pixels().filter(|p| on_ramp(p)).count());
    }
    assert!(
        counts[0] > 300 && counts[1] < 20,
        "crimson pixels with and without: {counts:?}"
    );
    // A file that is not a map is explained and the viewer does not open.
    let out = Command::new(bin())
        .args(["view", "--reach"])
        .arg(dir.join("missing.npz"))
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("missing.npz"),
        "{stderr}"
    );
}
