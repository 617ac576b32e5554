//! The desktop viewer: a winit window with a wgpu surface, egui on top, and the 3D view
//! rendered by [`crate::Renderer`] into a texture that egui shows.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use super::cli::ViewArgs;
use super::state::AppState;
use super::ui::{self, UiState, VIEW_FORMAT, ViewTexture};
use super::{AppError, fonts};
use crate::{RenderContext, Renderer};

/// Opens the viewer and runs it until the window closes (or `--exit-after-frames`).
///
/// # Errors
/// [`AppError::NoDisplay`] when no window can be opened (the message points to
/// `lv5150 render`), [`AppError::Window`] / [`AppError::Viz`] when the GPU or surface fails.
pub fn run_viewer(args: &ViewArgs) -> Result<(), AppError> {
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(AppError::NoDisplay {
            reason: "neither DISPLAY nor WAYLAND_DISPLAY is set".into(),
        });
    }
    let event_loop = EventLoop::new().map_err(|e| AppError::NoDisplay {
        reason: format!("the window system is not available ({e})"),
    })?;
    let state = args.robot.state()?;
    let mut app = ViewerApp {
        state,
        ui_state: UiState::default(),
        exit_after_frames: args.exit_after_frames,
        screenshot: args.screenshot.clone(),
        gpu: None,
        error: None,
        frames: 0,
        last_frame: Instant::now(),
        started: Instant::now(),
        next_repaint: None,
    };
    event_loop.run_app(&mut app).map_err(|e| AppError::Window {
        reason: e.to_string(),
    })?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Gpu {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    context: RenderContext,
    renderer: Renderer,
    egui_ctx: egui::Context,
    egui_winit: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    view: Option<(wgpu::Texture, ViewTexture)>,
}

struct ViewerApp {
    state: AppState,
    ui_state: UiState,
    exit_after_frames: Option<u64>,
    screenshot: Option<PathBuf>,
    gpu: Option<Gpu>,
    error: Option<AppError>,
    frames: u64,
    last_frame: Instant,
    started: Instant,
    /// When egui asked to be repainted after a delay (a tooltip about to show, an
    /// animation): the event loop wakes up then.
    next_repaint: Option<Instant>,
}

/// When to repaint for egui's `repaint_delay` requested at `now`: `None` for "at once"
/// (zero) and for "never" (`Duration::MAX`, or any time beyond a day).
#[must_use]
pub fn repaint_deadline(now: Instant, delay: Duration) -> Option<Instant> {
    if delay.is_zero() || delay > Duration::from_secs(86_400) {
        return None;
    }
    now.checked_add(delay)
}

impl ViewerApp {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: AppError) {
        self.error = Some(error);
        event_loop.exit();
    }

    fn create_gpu(event_loop: &ActiveEventLoop) -> Result<Gpu, AppError> {
        let attributes = Window::default_attributes()
            .with_title("lv5150")
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 800.0));
        let window =
            Arc::new(
                event_loop
                    .create_window(attributes)
                    .map_err(|e| AppError::NoDisplay {
                        reason: format!("cannot create a window ({e})"),
                    })?,
            );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface =
            instance
                .create_surface(Arc::clone(&window))
                .map_err(|e| AppError::NoDisplay {
                    reason: format!("cannot draw into the window ({e})"),
                })?;
        let context = pollster::block_on(RenderContext::new_async(instance, Some(&surface)))?;
        let size = window.inner_size();
        let caps = surface.get_capabilities(context.adapter());
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| AppError::NoDisplay {
                reason: format!(
                    "the adapter {} cannot present to this window",
                    context.adapter_description()
                ),
            })?;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        surface.configure(context.device(), &config);
        let mut renderer = Renderer::new(&context);
        if renderer.is_software() {
            // Interactive frames on a software rasteriser: no MSAA (a quarter of the fill).
            renderer.set_max_samples(1);
        }
        let egui_ctx = egui::Context::default();
        fonts::install(&egui_ctx);
        egui_ctx.set_visuals(egui::Visuals::light());
        let max_side = usize::try_from(context.max_image_side_px()).ok();
        let egui_winit = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            #[allow(clippy::cast_possible_truncation, reason = "a scale factor is small")]
            Some(window.scale_factor() as f32),
            None,
            max_side,
        );
        let egui_renderer = egui_wgpu::Renderer::new(
            context.device(),
            format,
            egui_wgpu::RendererOptions::default(),
        );
        eprintln!("lv5150 viewer on {}", context.adapter_description());
        Ok(Gpu {
            window,
            surface,
            config,
            context,
            renderer,
            egui_ctx,
            egui_winit,
            egui_renderer,
            view: None,
        })
    }

    /// One frame: UI, 3D view, egui, present. Returns whether to keep redrawing.
    #[allow(
        clippy::too_many_lines,
        reason = "the steps of one frame, in order; splitting them would scatter the borrows"
    )]
    fn frame(&mut self) -> Result<bool, AppError> {
        let Some(gpu) = self.gpu.as_mut() else {
            return Ok(false);
        };
        let now = Instant::now();
        let dt = now.duration_since(self.last_frame).as_secs_f64();
        self.last_frame = now;
        let moving = self.state.advance(dt);

        let raw_input = gpu.egui_winit.take_egui_input(&gpu.window);
        let view = gpu.view.as_ref().map(|(_, v)| *v);
        let state = &mut self.state;
        let ui_state = &mut self.ui_state;
        let mut requests = ui::UiRequests::default();
        let mut full_output = gpu.egui_ctx.run_ui(raw_input, |ui| {
            requests = ui::show(ui, state, ui_state, view);
        });
        let textures_to_free = ui::apply_texture_deltas(
            &gpu.context,
            &mut gpu.egui_renderer,
            &mut full_output.textures_delta,
        );
        gpu.egui_winit
            .handle_platform_output(&gpu.window, full_output.platform_output);

        let title = format!("lv5150 — {}", self.state.robot_name);
        if gpu.window.title() != title {
            gpu.window.set_title(&title);
        }
        if let Some(path) = requests.open_urdf.take() {
            match super::load_urdf(&mut self.state, &path) {
                Ok(()) => self.state.status = format!("opened {}", path.display()),
                Err(e) => self.state.status = e.to_string(),
            }
        }

        // The 3D view texture, at the size the UI asked for.
        let [w, h] = requests.view_size_px;
        let max = gpu.context.max_image_side_px();
        let (w, h) = (w.clamp(1, max), h.clamp(1, max));
        ui::ensure_view_texture(
            gpu.context.device(),
            &mut gpu.egui_renderer,
            &mut gpu.view,
            [w, h],
        );

        let scene = self.state.scene();
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gpu.surface.configure(gpu.context.device(), &gpu.config);
                return Ok(true);
            }
            other => {
                // Timeout, occluded, validation: skip this frame.
                let _ = other;
                return Ok(true);
            }
        };
        let surface_view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder =
            gpu.context
                .device()
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("viewer frame"),
                });
        if let Some((texture, view)) = &gpu.view {
            let target = texture.create_view(&wgpu::TextureViewDescriptor::default());
            gpu.renderer.encode(
                &mut encoder,
                &scene,
                &self.state.camera,
                &target,
                VIEW_FORMAT,
                view.size_px[0],
                view.size_px[1],
            )?;
        }
        let user_buffers = ui::encode_egui(
            &gpu.context,
            &gpu.egui_ctx,
            &mut gpu.egui_renderer,
            &mut encoder,
            full_output.shapes,
            full_output.pixels_per_point,
            [gpu.config.width, gpu.config.height],
            &surface_view,
        );
        gpu.context
            .queue()
            .submit(user_buffers.into_iter().chain([encoder.finish()]));
        gpu.window.pre_present_notify();
        gpu.context.queue().present(frame);
        for id in &textures_to_free {
            gpu.egui_renderer.free_texture(id);
        }
        self.frames += 1;
        if self.frames == 1 {
            eprintln!(
                "first frame after {:.0} ms",
                self.started.elapsed().as_secs_f64() * 1e3
            );
        }

        let last_frame = self.exit_after_frames.is_some_and(|n| self.frames >= n);
        if requests.screenshot || (last_frame && self.screenshot.is_some()) {
            let path = self
                .screenshot
                .clone()
                .unwrap_or_else(|| PathBuf::from(format!("lv5150-{}.png", self.frames)));
            let [w, h] = gpu.view.as_ref().map_or([1280, 720], |(_, v)| v.size_px);
            let image = gpu
                .renderer
                .render_to_image(&scene, &self.state.camera, w, h)?;
            super::cli::save_png(&image, &path)?;
            self.state.status = format!("saved {}", path.display());
            eprintln!("saved screenshot {}", path.display());
        }
        let delay = full_output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(Duration::MAX, |v| v.repaint_delay);
        let repaint_now = delay.is_zero();
        self.next_repaint = repaint_deadline(Instant::now(), delay);
        Ok(moving || repaint_now || self.exit_after_frames.is_some())
    }
}

impl ApplicationHandler for ViewerApp {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        match Self::create_gpu(event_loop) {
            Ok(gpu) => {
                gpu.window.request_redraw();
                self.gpu = Some(gpu);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(
        &mut self,
        event_loop: &ActiveEventLoop,
        _window_id: WindowId,
        event: WindowEvent,
    ) {
        let Some(gpu) = self.gpu.as_mut() else {
            return;
        };
        let response = gpu.egui_winit.on_window_event(&gpu.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gpu.config.width = size.width.max(1);
                gpu.config.height = size.height.max(1);
                gpu.surface.configure(gpu.context.device(), &gpu.config);
                gpu.window.request_redraw();
            }
            WindowEvent::RedrawRequested => match self.frame() {
                Ok(again) => {
                    if self.exit_after_frames.is_some_and(|n| self.frames >= n) {
                        event_loop.exit();
                    } else if let (true, Some(gpu)) = (again, self.gpu.as_ref()) {
                        gpu.window.request_redraw();
                    }
                }
                Err(e) => self.fail(event_loop, e),
            },
            _ => {
                if response.repaint {
                    gpu.window.request_redraw();
                }
            }
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        match self.next_repaint {
            Some(at) if Instant::now() >= at => {
                self.next_repaint = None;
                if let Some(gpu) = self.gpu.as_ref() {
                    gpu.window.request_redraw();
                }
                event_loop.set_control_flow(ControlFlow::Wait);
            }
            Some(at) => event_loop.set_control_flow(ControlFlow::WaitUntil(at)),
            None => event_loop.set_control_flow(ControlFlow::Wait),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_delayed_repaint_is_scheduled_and_never_is_not() {
        let now = Instant::now();
        let later = repaint_deadline(now, Duration::from_millis(500));
        assert_eq!(later, now.checked_add(Duration::from_millis(500)));
        assert_eq!(repaint_deadline(now, Duration::ZERO), None);
        assert_eq!(repaint_deadline(now, Duration::MAX), None);
    }
}
