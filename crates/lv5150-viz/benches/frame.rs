//! Frame time of the full arm scene (the chosen solution solid, the seven other candidates as
//! ghosts, floor, axes, trail, workspace outline) at 1280×720, and the wall time of
//! `lv5150 render`. On a machine without a GPU this measures Mesa's lavapipe.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a benchmark that cannot set up has nothing to measure"
)]

use std::process::Command;

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::Arm;
use lv5150_viz::app::state::{AppState, Mode, TargetInput};
use lv5150_viz::{RenderContext, Renderer};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;

/// A target with eight candidates that all have joint values: one solid, seven ghosts.
fn full_state() -> AppState {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.mode = Mode::Ik;
    state.options.workspace = true;
    state.set_target(TargetInput {
        xyz_mm: [200.0, 120.0, 80.0],
        pitch_deg: -45.0,
        roll_deg: 0.0,
    });
    state
}

fn frame(c: &mut Criterion) {
    let context = RenderContext::headless().expect("a GPU or lavapipe");
    eprintln!("benchmarking on {}", context.adapter_description());
    let mut renderer = Renderer::new(&context);
    let state = full_state();
    let ghosts = state.ik.as_ref().map_or(0, |ik| {
        ik.candidates
            .candidates
            .iter()
            .filter(|c| c.q.is_some())
            .count()
            - 1
    });
    let scene = state.scene();
    eprintln!(
        "scene: {} instances ({ghosts} ghost configurations), {} lines",
        scene.instances.len(),
        scene.lines.len()
    );
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let texture = context.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("bench target"),
        size: wgpu::Extent3d {
            width: WIDTH,
            height: HEIGHT,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let target = lv5150_viz::RenderTarget {
        view: &view,
        format,
        size_px: [WIDTH, HEIGHT],
    };
    let mut group = c.benchmark_group("frame_1280x720");
    group.sample_size(20);
    group.bench_function("scene_build", |b| b.iter(|| state.scene()));
    group.bench_function("draw_full_scene", |b| {
        b.iter(|| {
            renderer
                .render_to_view(&scene, &state.camera, &target)
                .unwrap();
            context
                .device()
                .poll(wgpu::PollType::wait_indefinitely())
                .unwrap();
        });
    });
    // What the window does on a software rasteriser: MSAA off.
    renderer.set_max_samples(1);
    group.bench_function("draw_full_scene_no_msaa", |b| {
        b.iter(|| {
            renderer
                .render_to_view(&scene, &state.camera, &target)
                .unwrap();
            context
                .device()
                .poll(wgpu::PollType::wait_indefinitely())
                .unwrap();
        });
    });
    renderer.set_max_samples(4);
    group.bench_function("build_and_draw_with_readback", |b| {
        b.iter(|| {
            let scene = state.scene();
            renderer
                .render_to_image(&scene, &state.camera, WIDTH, HEIGHT)
                .unwrap()
        });
    });
    group.finish();
}

fn cli_render(c: &mut Criterion) {
    let out = std::env::temp_dir().join("lv5150-bench-render.png");
    let mut group = c.benchmark_group("cli");
    group.sample_size(10);
    group.bench_function("lv5150_render_1280x720", |b| {
        b.iter(|| {
            let status = Command::new(env!("CARGO_BIN_EXE_lv5150"))
                .args([
                    "render",
                    "--target",
                    "200,120,80,-45,0",
                    "--workspace",
                    "--out",
                ])
                .arg(&out)
                .stderr(std::process::Stdio::null())
                .stdout(std::process::Stdio::null())
                .status()
                .unwrap();
            assert!(status.success());
        });
    });
    group.finish();
}

/// The WidowX-250 of `../shared/robots` with all its meshes against the primitive Lab-Volt,
/// in the same run: the frame (1280×720, the arm in FK mode, floor and axes; meshes uploaded
/// once and drawn instanced) and the loading of the robot's file and meshes. Skipped when the
/// shared robots are absent.
fn meshes(c: &mut Criterion) {
    let urdf = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots/wx250/wx250.urdf");
    if !urdf.is_file() {
        eprintln!("skipping the mesh benchmarks: {} is absent", urdf.display());
        return;
    }
    let request = lv5150_viz::app::UrdfRequest {
        path: urdf,
        ..lv5150_viz::app::UrdfRequest::default()
    };
    let lab_volt = AppState::new(Arm::lab_volt_5150()).unwrap();
    let mut wx250 = lab_volt.clone();
    lv5150_viz::app::load_urdf_request(&mut wx250, &request).unwrap();
    wx250.joints_deg = [20.0, -20.0, 30.0, 30.0, 20.0];
    let context = RenderContext::headless().expect("a GPU or lavapipe");
    let mut renderer = Renderer::new(&context);
    let mut group = c.benchmark_group("meshes_1280x720");
    group.sample_size(20);
    for (name, state) in [
        ("frame_lab_volt_primitives", &lab_volt),
        ("frame_wx250_meshes", &wx250),
    ] {
        let scene = state.scene();
        eprintln!(
            "{name}: {} instances, {} triangles",
            scene.instances.len(),
            scene
                .instances
                .iter()
                .map(|i| i.mesh.triangle_count())
                .sum::<usize>()
        );
        group.bench_function(name, |b| {
            b.iter(|| {
                renderer
                    .render_to_image(&state.scene(), &state.camera, WIDTH, HEIGHT)
                    .unwrap()
            });
        });
    }
    group.bench_function("load_wx250_with_meshes", |b| {
        b.iter(|| {
            let mut state = lab_volt.clone();
            lv5150_viz::app::load_urdf_request(&mut state, &request).unwrap();
            state
        });
    });
    group.finish();
}

criterion_group!(benches, frame, cli_render, meshes);
criterion_main!(benches);
