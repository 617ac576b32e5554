//! The whole viewer (panels and 3D view) drawn offscreen as the window draws it, without a
//! window: egui's output through egui-wgpu into a texture, read back into an image. The
//! torque bars must be on it in their load colours.

use lv5150_kin::Arm;
use lv5150_viz::app::state::{AppState, Mode};
use lv5150_viz::app::torque::view::Load;
use lv5150_viz::app::ui::{self, UiState, VIEW_FORMAT, ViewTexture};
use lv5150_viz::{RenderContext, Renderer};

use crate::common::scratch;

/// Draws `frames` frames of the UI at `width` × `height` and returns the last as an image.
fn draw_ui(state: &mut AppState, width: u32, height: u32, frames: usize) -> image::RgbaImage {
    let context = match RenderContext::headless() {
        Ok(c) => c,
        Err(e) if std::env::var("LV5150_SKIP_GPU").is_ok_and(|v| v == "1") => {
            eprintln!("skipping: {e}");
            return image::RgbaImage::new(1, 1);
        }
        Err(e) => panic!("this test needs a graphics adapter: {e}"),
    };
    let device = context.device();
    let mut renderer = Renderer::new(&context);
    let ctx = egui::Context::default();
    lv5150_viz::app::fonts::install(&ctx);
    ctx.set_visuals(egui::Visuals::light());
    let mut egui_renderer =
        egui_wgpu::Renderer::new(device, VIEW_FORMAT, egui_wgpu::RendererOptions::default());
    let mut view: Option<(wgpu::Texture, ViewTexture)> = None;
    let mut ui_state = UiState::default();
    let (target, readback, padded) = target_and_readback(device, width, height);
    let target_view = target.create_view(&wgpu::TextureViewDescriptor::default());
    #[allow(clippy::cast_precision_loss, reason = "small sizes")]
    let screen = egui::vec2(width as f32, height as f32);
    for frame in 0..frames {
        #[allow(clippy::cast_precision_loss, reason = "a few frames")]
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, screen)),
            time: Some(frame as f64 * 0.1),
            ..egui::RawInput::default()
        };
        let shown = view.as_ref().map(|(_, v)| *v);
        let mut requests = ui::UiRequests::default();
        let mut output = ctx.run_ui(input, |ui| {
            requests = ui::show(ui, state, &mut ui_state, shown);
        });
        let to_free =
            ui::apply_texture_deltas(&context, &mut egui_renderer, &mut output.textures_delta);
        ui::ensure_view_texture(device, &mut egui_renderer, &mut view, requests.view_size_px);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("ui frame"),
        });
        if let Some((texture, v)) = &view {
            let t = texture.create_view(&wgpu::TextureViewDescriptor::default());
            renderer
                .encode(
                    &mut encoder,
                    &state.scene(),
                    &state.camera,
                    &lv5150_viz::RenderTarget {
                        view: &t,
                        format: VIEW_FORMAT,
                        size_px: v.size_px,
                    },
                )
                .unwrap();
        }
        let user = ui::encode_egui(
            &context,
            &ctx,
            &mut egui_renderer,
            &mut encoder,
            output.shapes,
            output.pixels_per_point,
            [width, height],
            &target_view,
        );
        if frame + 1 == frames {
            copy_to(&mut encoder, &target, &readback, padded, width, height);
        }
        context
            .queue()
            .submit(user.into_iter().chain([encoder.finish()]));
        for id in &to_free {
            egui_renderer.free_texture(id);
        }
    }
    read_image(device, &readback, padded, width, height)
}

/// A texture to draw the UI into and a buffer to read it back, with its padded row size.
fn target_and_readback(
    device: &wgpu::Device,
    width: u32,
    height: u32,
) -> (wgpu::Texture, wgpu::Buffer, u32) {
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("ui image"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: VIEW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let padded = (width * 4).div_ceil(256) * 256;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("ui readback"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    (target, readback, padded)
}

fn copy_to(
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    buffer: &wgpu::Buffer,
    padded: u32,
    width: u32,
    height: u32,
) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
}

fn read_image(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    padded: u32,
    width: u32,
    height: u32,
) -> image::RgbaImage {
    buffer.map_async(wgpu::MapMode::Read, .., |r| r.unwrap());
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .unwrap();
    let pixels: Vec<u8> = buffer
        .get_mapped_range(..)
        .unwrap()
        .chunks(padded as usize)
        .flat_map(|row| row[..(width * 4) as usize].to_vec())
        .collect();
    image::RgbaImage::from_raw(width, height, pixels).unwrap()
}

fn count_near(image: &image::RgbaImage, rgb: [u8; 3]) -> usize {
    image
        .pixels()
        .filter(|p| (0..3).all(|c| p.0[c].abs_diff(rgb[c]) <= 6))
        .count()
}

#[test]
fn the_torque_bars_are_drawn_in_their_load_colours() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots/wx250/wx250.urdf");
    if !path.is_file() {
        assert!(std::env::var("LV5150_SKIP_ROBOTS").is_ok_and(|v| v == "1"));
        return;
    }
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    lv5150_viz::app::load_urdf(&mut state, &path).unwrap();
    state.joints_deg = [0.0, 30.0, -30.0, 20.0, 0.0];
    let fk = draw_ui(&mut state, 1280, 800, 4);
    if fk.width() == 1 {
        return;
    }
    fk.save(scratch("ui_image").join("wx250_fk.png")).unwrap();
    let green = Load::Low.color();
    let n = count_near(&fk, [green.r(), green.g(), green.b()]);
    assert!(n > 200, "only {n} pixels of the bars' green");
    // In IK mode with a move planned: the plot's curves in the joints' colours.
    state.set_mode(Mode::Ik);
    let mut target = state.target;
    target.xyz_mm[2] -= 80.0;
    target.xyz_mm[0] -= 60.0;
    state.set_target(target);
    state.start_move();
    let half = state.animation.as_ref().unwrap().duration_s() / 2.0;
    state.advance(half);
    let ik = draw_ui(&mut state, 1280, 1100, 4);
    ik.save(scratch("ui_image").join("wx250_ik_move.png"))
        .unwrap();
    let q2 = lv5150_viz::app::torque::view::joint_color(1);
    let n = count_near(&ik, [q2.r(), q2.g(), q2.b()]);
    assert!(n > 40, "only {n} pixels of q2's curve");
}

#[test]
fn teleop_draws_the_trails_of_the_target_and_the_tool() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Teleop);
    let start = state.teleop.target.translation.vector;
    // The target swept sideways faster than the arm follows: two trails apart.
    for k in 0..60 {
        let s = f64::from(k) / 60.0;
        let offset = nalgebra::Vector3::new(0.08 * s, 0.1 * s, -0.2 * s);
        state.set_teleop_position(&(start + offset));
        state.advance(1.0 / 60.0);
    }
    assert!(state.teleop.last.as_ref().unwrap().status.rate_limited);
    let with = draw_ui(&mut state, 1280, 800, 4);
    if with.width() == 1 {
        return;
    }
    with.save(scratch("ui_image").join("lab_volt_teleop.png"))
        .unwrap();
    state.options.trail = false;
    let without = draw_ui(&mut state, 1280, 800, 4);
    let differ = with
        .pixels()
        .zip(without.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(differ > 100, "the trails changed only {differ} pixels");
}

#[test]
fn the_error_banner_is_drawn_over_the_view_at_1280_by_800() {
    let mut state = AppState::new(Arm::lab_volt_5150()).unwrap();
    state.set_mode(Mode::Ik);
    state.load_table2(1);
    state.post_load_error("cannot use the robot description `arm.urdf`: not a well-formed URDF");
    let image = draw_ui(&mut state, 1280, 800, 4);
    if image.width() == 1 {
        return;
    }
    image
        .save(scratch("ui_image").join("lab_volt_banner.png"))
        .unwrap();
    // The banner's red, in the top quarter of the image right of the panel (≥ 380 pt).
    let top_right = image::imageops::crop_imm(&image, 380, 0, 900, 200).to_image();
    let red = count_near(&top_right, [176, 32, 24]);
    assert!(red > 2000, "{red} pixels of the banner's red");
}
