//! The wasm-bindgen entry point: [`WebViewer`], which `web/main.js` creates on a canvas,
//! feeds with DOM input, calls once per animation frame, and wraps as `window.lv5150`.
//! Each frame is [`crate::app::frame`]'s, as the desktop window's; what is the page's own is
//! here: the canvas and its size, DOM input ([`super::input`]), the cursor and clipboard,
//! when the next frame is due. The script API is in [`super::api`] and [`super::files`],
//! the state the page reads in [`super::state_json`].
//!
//! Nothing a page, a link or a script hands in can panic here: every argument is checked and
//! a bad one is a JS `Error` with a sentence, or a message in the viewer's status line.

use std::sync::{Arc, Mutex, PoisonError};

use lv5150_kin::Arm;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::config::{Backend, WebConfig};
use super::input::InputQueue;
use super::js::{console_error, console_info, js_error};
use super::robot_files::RobotFiles;
use crate::app::fonts::looks_like_font;
use crate::app::frame::{FrameGpu, Presented, surface_config};
use crate::app::state::AppState;
use crate::app::ui::UiState;
use crate::context::RenderContext;

/// Runs when the module is instantiated: panics go to the console with their message.
#[wasm_bindgen(start)]
pub fn on_load() {
    console_error_panic_hook::set_once();
}

/// The viewer on one canvas: the desktop app's state and egui panels, drawn by wgpu.
#[wasm_bindgen]
pub struct WebViewer {
    pub(super) state: AppState,
    pub(super) ui_state: UiState,
    pub(super) input: InputQueue,
    pub(super) gpu: FrameGpu,
    pub(super) backend: &'static str,
    /// The adapter as the status line names it (the page may name a WebGPU adapter better).
    pub(super) adapter: String,
    pub(super) pixels_per_point: f32,
    lost: Arc<Mutex<Option<String>>>,
    pub(super) frames: u64,
    pub(super) first_view_frame_s: Option<f64>,
    last_time_s: Option<f64>,
    /// Top-left corner of the 3D view in the canvas (CSS pixels), and its size in pixels.
    pub(super) view_origin_css: [f32; 2],
    pub(super) view_size_px: [u32; 2],
    cursor: &'static str,
    copied: Option<String>,
    screenshot_requested: bool,
    /// The panel's "save CSV" was pressed (the page downloads Teleop's recording).
    pub(super) recording_requested: bool,
    /// A URDF path typed into the panel's field, for the page to fetch (same origin).
    urdf_requested: Option<String>,
    pub(super) pending_files: Option<RobotFiles>,
    /// What the link asked for (applied again once the robot it names is open).
    pub(super) config: WebConfig,
}

/// Opens a wgpu instance on `canvas`: WebGPU where offered (unless `webgl_only`), else GL.
async fn open_gpu(
    canvas: HtmlCanvasElement,
    webgl_only: bool,
) -> Result<(RenderContext, wgpu::Surface<'static>, [u32; 2]), JsValue> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = if webgl_only {
        wgpu::Backends::GL
    } else {
        wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL
    };
    let instance = wgpu::util::new_instance_with_webgpu_detection(descriptor).await;
    let size = [canvas.width().max(1), canvas.height().max(1)];
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
        .map_err(|e| js_error(format!("cannot draw into the canvas: {e}")))?;
    let context = RenderContext::new_async(instance, Some(&surface))
        .await
        .map_err(|e| js_error(e.to_string()))?;
    Ok((context, surface, size))
}

#[wasm_bindgen]
impl WebViewer {
    /// Opens the viewer on `canvas` (sized in device pixels by the page), with the UI font's
    /// bytes and the page's query string. WebGPU is used where the browser offers an
    /// adapter, else WebGL2; `force_webgl` (or `?backend=webgl`) skips WebGPU.
    ///
    /// # Errors
    /// A JS `Error` saying why when neither API gives a device, or the font is not a font.
    pub async fn create(
        canvas: HtmlCanvasElement,
        font: Vec<u8>,
        query: String,
        force_webgl: bool,
    ) -> Result<WebViewer, JsValue> {
        let config = WebConfig::from_query(&query);
        if !looks_like_font(&font) {
            return Err(js_error(
                "the UI font could not be loaded (not a TrueType font)",
            ));
        }
        let webgl_only = force_webgl || config.backend == Backend::WebGl;
        let (context, surface, [width, height]) = open_gpu(canvas, webgl_only).await?;
        let backend = match context.adapter().get_info().backend {
            wgpu::Backend::BrowserWebGpu => "webgpu",
            wgpu::Backend::Gl => "webgl2",
            _ => "other",
        };
        let lost = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&lost);
        context
            .device()
            .set_device_lost_callback(move |reason, message| {
                *sink.lock().unwrap_or_else(PoisonError::into_inner) =
                    Some(format!("{reason:?}: {message}"));
                // Wake the page's frame loop, which then shows the message.
                let wake = js_sys::Reflect::get(&js_sys::global(), &"lv5150DeviceLost".into());
                if let Ok(Some(f)) = wake.map(|v| v.dyn_into::<js_sys::Function>().ok()) {
                    let _ = f.call0(&JsValue::NULL);
                }
            });
        let max = context.max_image_side_px();
        let surface_config = surface_config(&surface, &context, [width.min(max), height.min(max)])
            .ok_or_else(|| {
                js_error(format!(
                    "the adapter {} cannot draw into this canvas",
                    context.adapter_description()
                ))
            })?;
        let adapter = context.adapter_description();
        let gpu = FrameGpu::new(
            context,
            surface,
            surface_config,
            egui::FontData::from_owned(font),
        );
        // Ctrl +, Ctrl − and Ctrl 0 are the browser's zoom, which the page follows.
        gpu.egui_ctx.options_mut(|o| o.zoom_with_keyboard = false);
        let mut state = AppState::new(Arm::lab_volt_5150()).map_err(|e| js_error(e.to_string()))?;
        if config.urdf.is_none() {
            super::link::apply_config(&mut state, &config);
        }
        if state.status.is_empty() {
            state.status = format!("drawn by {adapter} ({backend})");
        }
        console_info(&format!("lv5150 web viewer on {backend}: {adapter}"));
        Ok(WebViewer {
            state,
            ui_state: UiState::default(),
            input: InputQueue {
                focused: true,
                ..InputQueue::default()
            },
            gpu,
            backend,
            adapter,
            pixels_per_point: 1.0,
            lost,
            frames: 0,
            first_view_frame_s: None,
            last_time_s: None,
            view_origin_css: [0.0, 0.0],
            view_size_px: [0, 0],
            cursor: "default",
            copied: None,
            screenshot_requested: false,
            recording_requested: false,
            urdf_requested: None,
            pending_files: None,
            config,
        })
    }

    /// The robot's name (the page's title shows it).
    #[must_use]
    pub fn robot_name(&self) -> String {
        self.state.robot_name.clone()
    }

    /// `webgpu` or `webgl2`.
    #[must_use]
    pub fn backend(&self) -> String {
        self.backend.to_owned()
    }

    /// Names the adapter where wgpu left its name blank (a browser's WebGPU adapter gives
    /// its vendor and architecture to the page, not to wgpu); the status line follows.
    pub fn set_adapter_name(&mut self, name: &str) {
        let name: String = name.trim().chars().take(200).collect();
        if name.is_empty() {
            return;
        }
        let old_status = format!("drawn by {} ({})", self.adapter, self.backend);
        self.adapter = if self.adapter.starts_with(' ') || self.adapter.starts_with('(') {
            format!("{name} {}", self.adapter.trim_start())
        } else {
            self.adapter.clone()
        };
        if self.state.status == old_status {
            self.state.status = format!("drawn by {} ({})", self.adapter, self.backend);
        }
    }

    /// The canvas now has `width` × `height` device pixels, `pixels_per_point` of them per
    /// CSS pixel (`devicePixelRatio`).
    pub fn resize(&mut self, width: u32, height: u32, pixels_per_point: f32) {
        self.pixels_per_point = if pixels_per_point.is_finite() && pixels_per_point > 0.0 {
            pixels_per_point.clamp(0.25, 8.0)
        } else {
            1.0
        };
        self.gpu.resize([width, height]);
    }

    /// Draws one frame at `time_s` (seconds since navigation). Returns how many milliseconds
    /// may pass before the next frame is needed (0: at once; infinite: only on input).
    ///
    /// # Errors
    /// A JS `Error` when the GPU device was lost or the 3D view cannot be drawn; the page
    /// shows it instead of the canvas.
    pub fn frame(&mut self, time_s: f64) -> Result<f64, JsValue> {
        if let Some(why) = self
            .lost
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
        {
            return Err(js_error(format!(
                "The graphics device was lost ({why}). Reload the page to start again."
            )));
        }
        let time_s = if time_s.is_finite() { time_s } else { 0.0 };
        let (events, event_time_s) = self.input.take_frame();
        // A frame with a button event is at that event's time (see `take_frame`), never
        // before the previous frame nor after this one.
        let last = self.last_time_s.unwrap_or(f64::NEG_INFINITY);
        let time_s = event_time_s.map_or(time_s, |t| t.min(time_s).max(last));
        let dt = self.last_time_s.map_or(0.0, |t| (time_s - t).max(0.0));
        self.last_time_s = Some(time_s);
        let raw_input = self.raw_input(time_s, events);
        let gamepad = super::teleop_api::poll_gamepad(&mut self.state);
        let (cursor, copied) = (&mut self.cursor, &mut self.copied);
        let (screenshot, urdf) = (&mut self.screenshot_requested, &mut self.urdf_requested);
        let recording = &mut self.recording_requested;
        let outcome = self
            .gpu
            .frame(
                &mut self.state,
                &mut self.ui_state,
                dt,
                raw_input,
                |state, requests, platform_output| {
                    *cursor = css_cursor(platform_output.cursor_icon);
                    for command in &platform_output.commands {
                        if let egui::OutputCommand::CopyText(text) = command {
                            *copied = Some(text.clone());
                        }
                    }
                    if let Some(path) = requests.open_urdf.take() {
                        // The panel's field names a URDF on this site: the page fetches it
                        // and its meshes, as for `?urdf=`.
                        let path = path.display().to_string();
                        state.status = format!("loading {path}…");
                        *urdf = Some(path);
                    }
                    *screenshot |= requests.screenshot;
                    *recording |= requests.save_recording;
                },
                || {},
            )
            .map_err(|e| js_error(format!("cannot draw the 3D view: {e}")))?;
        if let Some((_, view)) = &self.gpu.view {
            let [w, h] = view.size_px;
            #[allow(
                clippy::cast_precision_loss,
                reason = "canvas sizes are far below 2^24 pixels"
            )]
            let origin_x = self.gpu.config.width.saturating_sub(w) as f32 / self.pixels_per_point;
            self.view_origin_css = [origin_x, 0.0];
            self.view_size_px = [w, h];
        }
        for error in self.gpu.context.take_gpu_errors() {
            console_error(&format!("lv5150: GPU error: {error}"));
        }
        let view_shown = match outcome.presented {
            Presented::Shown { view_shown } => view_shown,
            Presented::Reconfigured => return Ok(0.0),
            Presented::Skipped => return Ok(16.0),
        };
        self.frames += 1;
        if view_shown && self.first_view_frame_s.is_none() {
            self.first_view_frame_s = Some(time_s);
        }
        let delay_ms = outcome.repaint_delay.as_secs_f64() * 1e3;
        Ok(if outcome.moving || !view_shown || self.input.pending() {
            0.0
        } else if gamepad {
            delay_ms.min(16.0) // a connected gamepad is read once a frame
        } else {
            delay_ms
        })
    }

    /// Seconds from navigation to the first frame that showed the 3D view, once there was
    /// one.
    #[must_use]
    pub fn first_frame_s(&self) -> Option<f64> {
        self.first_view_frame_s
    }

    /// Frames drawn so far.
    #[must_use]
    pub fn frames(&self) -> f64 {
        #[allow(clippy::cast_precision_loss, reason = "a frame count")]
        let n = self.frames as f64;
        n
    }

    /// The CSS cursor egui wants over the canvas.
    #[must_use]
    pub fn cursor(&self) -> String {
        self.cursor.to_owned()
    }

    /// Text egui copied (for the page to put on the clipboard), once.
    pub fn take_copied_text(&mut self) -> Option<String> {
        self.copied.take()
    }

    /// Whether the Screenshot button was pressed since the last call (the page saves the
    /// canvas right after the frame, while its content is still there).
    pub fn take_screenshot_request(&mut self) -> bool {
        std::mem::take(&mut self.screenshot_requested)
    }

    /// The URDF path typed into the panel's field since the last call, once (the page
    /// fetches it from this site with its meshes).
    pub fn take_urdf_request(&mut self) -> Option<String> {
        self.urdf_requested.take()
    }
}

impl WebViewer {
    fn raw_input(&mut self, time_s: f64, events: Vec<egui::Event>) -> egui::RawInput {
        let ppp = self.pixels_per_point;
        #[allow(
            clippy::cast_precision_loss,
            reason = "canvas sizes are far below 2^24 pixels"
        )]
        let size_points = egui::vec2(
            self.gpu.config.width as f32 / ppp,
            self.gpu.config.height as f32 / ppp,
        );
        let mut raw = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, size_points)),
            max_texture_side: usize::try_from(self.gpu.context.max_image_side_px()).ok(),
            time: Some(time_s),
            focused: self.input.focused,
            events,
            ..egui::RawInput::default()
        };
        raw.viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(ppp);
        raw
    }
}

fn css_cursor(icon: egui::CursorIcon) -> &'static str {
    use egui::CursorIcon as C;
    match icon {
        C::PointingHand => "pointer",
        C::Text | C::VerticalText => "text",
        C::Grab => "grab",
        C::Grabbing => "grabbing",
        C::Move | C::AllScroll => "move",
        C::ResizeHorizontal | C::ResizeColumn | C::ResizeEast | C::ResizeWest => "ew-resize",
        C::ResizeVertical | C::ResizeRow | C::ResizeNorth | C::ResizeSouth => "ns-resize",
        C::NotAllowed | C::NoDrop => "not-allowed",
        C::Crosshair => "crosshair",
        C::Wait => "wait",
        C::Progress => "progress",
        C::Help => "help",
        C::None => "none",
        _ => "default",
    }
}
