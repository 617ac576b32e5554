//! The desktop viewer: a winit window with a wgpu surface; each frame is
//! [`super::frame`]'s (egui on top, the 3D view rendered into a texture that egui shows).
//! What is the window's own: winit's input and platform output, the title, a URDF typed or
//! dropped, screenshots, Teleop recordings saved, `--exit-after-frames`.

use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use clap::Args;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use super::args::RobotArgs;
use super::error::AppError;
use super::fonts;
use super::frame::{FrameGpu, Presented, surface_config};
use super::state::{AppState, Mode};
use super::ui::UiState;
use crate::context::RenderContext;

/// `lv5150 view`.
#[derive(Debug, Default, Args)]
pub struct ViewArgs {
    /// The arm.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Closes the window after this many frames (for tests and benchmarks).
    #[arg(long, value_name = "N")]
    pub exit_after_frames: Option<u64>,
    /// Saves the 3D view to this PNG before closing (with --exit-after-frames: at the last
    /// frame).
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// A reachability map to overlay, as `lv5150 reach --out MAP.npz` writes it.
    #[arg(long, value_name = "MAP.npz")]
    pub reach: Option<PathBuf>,
    /// Starts in Teleop mode: the arm follows a target moved by a drag, keys or a gamepad.
    #[arg(long)]
    pub teleop: bool,
}

/// Opens the viewer and runs it until the window closes (or `--exit-after-frames`). Writes
/// to `log` the adapter it draws with, when the first frame came and the screenshots saved
/// (the command line passes its standard error).
///
/// # Errors
/// [`AppError::NoDisplay`] when no window can be opened (the message points to
/// `lv5150 render`), [`AppError::Window`] / [`AppError::Viz`] when the GPU or surface fails.
pub fn run_viewer(args: &ViewArgs, log: &mut dyn Write) -> Result<(), AppError> {
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(AppError::NoDisplay {
            reason: "neither DISPLAY nor WAYLAND_DISPLAY is set".into(),
        });
    }
    let event_loop = EventLoop::new().map_err(|e| AppError::NoDisplay {
        reason: format!("the window system is not available ({e})"),
    })?;
    let mut state = args.robot.state()?;
    if args.teleop {
        state.set_mode(Mode::Teleop);
    }
    if let Some(path) = &args.reach {
        // The reachability overlay: a map computed for another arm is refused.
        let map = super::reach::npz::load_npz(path)?
            .for_arm(state.arm.name())
            .map_err(|reason| AppError::ReachMap {
                path: path.clone(),
                reason,
            })?;
        state.reach.set_map(map, path.display().to_string());
    }
    let mut app = ViewerApp {
        state,
        ui_state: UiState::default(),
        exit_after_frames: args.exit_after_frames,
        screenshot: args.screenshot.clone(),
        log,
        gpu: None,
        error: None,
        frames: 0,
        last_frame: Instant::now(),
        started: Instant::now(),
        next_repaint: None,
        #[cfg(feature = "gamepad")]
        gamepads: None,
    };
    #[cfg(feature = "gamepad")]
    match super::gamepad::Gamepads::new() {
        Ok(pads) => app.gamepads = Some(pads),
        Err(e) => app.note(&e),
    }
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
    frame: FrameGpu,
    egui_winit: egui_winit::State,
}

struct ViewerApp<'a> {
    state: AppState,
    ui_state: UiState,
    exit_after_frames: Option<u64>,
    screenshot: Option<PathBuf>,
    log: &'a mut dyn Write,
    gpu: Option<Gpu>,
    error: Option<AppError>,
    frames: u64,
    last_frame: Instant,
    started: Instant,
    /// When egui asked to be repainted after a delay (a tooltip about to show, an
    /// animation): the event loop wakes up then.
    next_repaint: Option<Instant>,
    /// The system's gamepads (feature `gamepad`), read in Teleop mode.
    #[cfg(feature = "gamepad")]
    gamepads: Option<super::gamepad::Gamepads>,
}

/// When to repaint for egui's `repaint_delay` requested at `now`: `None` for "at once"
/// (zero) and for "never" (`Duration::MAX`, or any time beyond a day).
#[must_use]
pub fn repaint_deadline(now: Instant, delay: Duration) -> Option<Instant> {
    if delay.is_zero() || delay > Duration::from_hours(24) {
        return None;
    }
    now.checked_add(delay)
}

impl ViewerApp<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: AppError) {
        self.error = Some(error);
        event_loop.exit();
    }

    /// A line for the log (the command line's standard error). A log that cannot be
    /// written is no reason to stop the viewer.
    fn note(&mut self, line: &str) {
        let _ = writeln!(self.log, "{line}");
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
        let config =
            surface_config(&surface, &context, [size.width, size.height]).ok_or_else(|| {
                AppError::NoDisplay {
                    reason: format!(
                        "the adapter {} cannot present to this window",
                        context.adapter_description()
                    ),
                }
            })?;
        let mut frame = FrameGpu::new(
            context,
            surface,
            config,
            egui::FontData::from_static(fonts::DEJAVU_SANS),
        );
        if frame.renderer.is_software() {
            // Interactive frames on a software rasteriser: no MSAA (a quarter of the fill).
            frame.renderer.set_max_samples(1);
        }
        let max_side = usize::try_from(frame.context.max_image_side_px()).ok();
        let egui_winit = egui_winit::State::new(
            frame.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            #[allow(clippy::cast_possible_truncation, reason = "a scale factor is small")]
            Some(window.scale_factor() as f32),
            None,
            max_side,
        );
        Ok(Gpu {
            window,
            frame,
            egui_winit,
        })
    }

    /// One frame (see [`FrameGpu::frame`]), then the window's own steps: its title, a URDF
    /// to open, a screenshot. Returns whether to keep redrawing.
    fn frame(&mut self) -> Result<bool, AppError> {
        let Some(gpu) = self.gpu.as_mut() else {
            return Ok(false);
        };
        let now = Instant::now();
        let dt = now.duration_since(self.last_frame).as_secs_f64();
        self.last_frame = now;
        let raw_input = gpu.egui_winit.take_egui_input(&gpu.window);
        #[cfg(feature = "gamepad")]
        let pad_connected = read_gamepad(self.gamepads.as_mut(), &mut self.state);
        #[cfg(not(feature = "gamepad"))]
        let pad_connected = false;
        let mut screenshot_asked = false;
        let (window, egui_winit) = (&gpu.window, &mut gpu.egui_winit);
        let outcome = gpu.frame.frame(
            &mut self.state,
            &mut self.ui_state,
            dt,
            raw_input,
            |state, requests, platform_output| {
                egui_winit.handle_platform_output(window, platform_output);
                let title = format!("lv5150 — {}", state.robot_name);
                if window.title() != title {
                    window.set_title(&title);
                }
                if let Some(path) = requests.open_urdf.take() {
                    match super::load_urdf(state, &path) {
                        Ok(()) => state.status = format!("opened {}", path.display()),
                        Err(e) => state.post_load_error(&e.to_string()),
                    }
                }
                screenshot_asked = requests.screenshot;
                if requests.save_recording {
                    state.status = save_recording(state);
                }
            },
            || window.pre_present_notify(),
        )?;
        if !matches!(outcome.presented, Presented::Shown { .. }) {
            return Ok(true);
        }
        self.frames += 1;
        if self.frames == 1 {
            let ms = self.started.elapsed().as_secs_f64() * 1e3;
            self.note(&format!("first frame after {ms:.0} ms"));
        }
        let last_frame = self.exit_after_frames.is_some_and(|n| self.frames >= n);
        if screenshot_asked || (last_frame && self.screenshot.is_some()) {
            self.save_screenshot()?;
        }
        self.next_repaint = repaint_deadline(Instant::now(), outcome.repaint_delay);
        // A connected gamepad is read once a frame, so frames keep coming in Teleop mode.
        Ok(outcome.moving
            || outcome.repaint_delay.is_zero()
            || self.exit_after_frames.is_some()
            || pad_connected)
    }

    /// Renders the 3D view again at its size into a PNG (`--screenshot`, or named by the time).
    fn save_screenshot(&mut self) -> Result<(), AppError> {
        let Some(gpu) = self.gpu.as_mut() else {
            return Ok(());
        };
        // Asked for by name (`--screenshot`), or named by the time, never over an earlier one.
        let path = self.screenshot.clone().unwrap_or_else(|| {
            let stamp = super::state::utc_stamp(unix_now_s());
            super::state::unused_path(&PathBuf::from(format!("lv5150-{stamp}.png")))
        });
        let [w, h] = gpu
            .frame
            .view
            .as_ref()
            .map_or([1280, 720], |(_, v)| v.size_px);
        let image =
            gpu.frame
                .renderer
                .render_to_image(&self.state.scene(), &self.state.camera, w, h)?;
        super::output::write_png(&image, &path, &mut std::io::stdout())?;
        self.state.status = format!("saved {}", path.display());
        let line = self.state.status.clone();
        self.note(&line);
        Ok(())
    }
}

/// Reads the first connected gamepad into the Teleop jog (in Teleop mode only); returns
/// whether one is connected there.
#[cfg(feature = "gamepad")]
fn read_gamepad(pads: Option<&mut super::gamepad::Gamepads>, state: &mut AppState) -> bool {
    let reading = pads.and_then(super::gamepad::Gamepads::poll);
    let teleop = state.mode == Mode::Teleop;
    state.teleop.jog_pad = reading
        .filter(|_| teleop)
        .map(|r| r.jog())
        .unwrap_or_default();
    teleop && reading.is_some()
}

/// Seconds since 1970 (UTC), 0 if the clock is before it.
fn unix_now_s() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// Saves Teleop mode's recording as CSV in the folder the screenshots go to (the working
/// folder), named by the UTC time; returns the status line saying where, or why not.
fn save_recording(state: &AppState) -> String {
    let path = super::state::unused_path(&super::output::recording_file_name(unix_now_s()));
    let rows = state.teleop.recording.rows().len();
    match super::output::write_text(&path, &state.teleop.recording.to_csv()) {
        Ok(()) => format!("saved {} ({rows} rows)", path.display()),
        Err(e) => format!("cannot save the recording: {e}"),
    }
}

impl ApplicationHandler for ViewerApp<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        match Self::create_gpu(event_loop) {
            Ok(gpu) => {
                if self.state.status.is_empty() {
                    self.state.status =
                        format!("drawn by {}", gpu.frame.context.adapter_description());
                }
                let line = format!(
                    "lv5150 viewer on {}",
                    gpu.frame.context.adapter_description()
                );
                self.note(&line);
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
                gpu.frame.resize([size.width, size.height]);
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
