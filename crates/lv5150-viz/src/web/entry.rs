//! The wasm-bindgen entry point: [`WebViewer`], which `web/main.js` creates on a canvas,
//! feeds with DOM input, calls once per animation frame, and wraps as `window.lv5150`.
//!
//! Nothing a page, a link or a script hands in can panic here: every argument is checked and
//! a bad one is a JS `Error` with a sentence, or a message in the viewer's status line.

use std::sync::{Arc, Mutex, PoisonError};

use lv5150_kin::{Arm, joints_to_deg};
use nalgebra::Point3;
use serde_json::json;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::config::{Backend, WebConfig};
use super::input::InputQueue;
use super::robot_files::{RobotFiles, load_robot_files};
use super::urdf_visuals::load_urdf_text;
use crate::app::parse_view;
use crate::app::report::branch_labels;
use crate::app::state::{AppState, Mode, TargetInput};
use crate::app::ui::{self, UiRequests, UiState, VIEW_FORMAT, ViewTexture};
use crate::{RenderContext, Renderer};

/// Largest joint angle or target coordinate the JS API takes (deg, mm): beyond any arm.
const MAX_API_MAGNITUDE: f64 = 1.0e5;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(message: &str);
    #[wasm_bindgen(js_namespace = console, js_name = warn)]
    fn console_warn(message: &str);
    #[wasm_bindgen(js_namespace = console, js_name = info)]
    fn console_info(message: &str);
}

/// The mesh and texture references of a URDF text, as a JSON array of strings (for the page
/// to fetch them next to a URDF it loads by URL).
#[wasm_bindgen]
#[must_use]
pub fn urdf_file_references(xml: &str) -> String {
    serde_json::to_string(&super::robot_files::file_references(xml)).unwrap_or_else(|_| "[]".into())
}

/// Runs when the module is instantiated: panics go to the console with their message.
#[wasm_bindgen(start)]
pub fn on_load() {
    console_error_panic_hook::set_once();
}

fn js_error(message: impl AsRef<str>) -> JsValue {
    js_sys::Error::new(message.as_ref()).into()
}

struct Gpu {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    context: RenderContext,
    renderer: Renderer,
    egui_ctx: egui::Context,
    egui_renderer: egui_wgpu::Renderer,
    view: Option<(wgpu::Texture, ViewTexture)>,
}

/// The viewer on one canvas: the desktop app's state and egui panels, drawn by wgpu.
#[wasm_bindgen]
pub struct WebViewer {
    state: AppState,
    ui_state: UiState,
    input: InputQueue,
    gpu: Gpu,
    backend: &'static str,
    pixels_per_point: f32,
    lost: Arc<Mutex<Option<String>>>,
    frames: u64,
    first_view_frame_s: Option<f64>,
    last_time_s: Option<f64>,
    /// Top-left corner of the 3D view in the canvas (CSS pixels), and its size in pixels.
    view_origin_css: [f32; 2],
    view_size_px: [u32; 2],
    cursor: &'static str,
    copied: Option<String>,
    screenshot_requested: bool,
    pending_files: Option<RobotFiles>,
}

/// Whether `bytes` start like a TrueType or OpenType font (egui cannot run without one).
fn looks_like_font(bytes: &[u8]) -> bool {
    matches!(
        bytes.get(..4),
        Some([0, 1, 0, 0] | b"true" | b"OTTO" | b"typ1")
    )
}

fn install_font(ctx: &egui::Context, bytes: Vec<u8>) {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "DejaVuSans".to_owned(),
        Arc::new(egui::FontData::from_owned(bytes)),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["DejaVuSans".to_owned()]);
    }
    ctx.set_fonts(fonts);
}

fn apply_config(state: &mut AppState, config: &WebConfig) {
    if let Some(view) = config.view {
        state.camera.set_view(view);
    }
    if let Some(mm) = config.gripper_mm {
        state.gripper_mm = mm;
    }
    if let Some(q) = config.joints_deg {
        state.joints_deg = q;
        state.mode = Mode::Fk;
        state.solve();
    }
    if let Some([x, y, z, pitch, roll]) = config.target {
        state.mode = Mode::Ik;
        state.set_target(TargetInput {
            xyz_mm: [x, y, z],
            pitch_deg: pitch,
            roll_deg: roll,
        });
    }
    if !config.problems.is_empty() {
        for problem in &config.problems {
            console_warn(&format!("lv5150: ignored in the link: {problem}"));
        }
        state.status = format!("Ignored in the link: {}", config.problems.join("; "));
    }
}

#[wasm_bindgen]
impl WebViewer {
    /// Opens the viewer on `canvas` (sized in device pixels by the page), with the UI font's
    /// bytes and the page's query string. WebGPU is used where the browser offers an
    /// adapter, else WebGL2; `force_webgl` (or `?backend=webgl`) skips WebGPU.
    ///
    /// # Errors
    /// A JS `Error` saying why when neither API gives a device, or the font is not a font.
    #[allow(
        clippy::too_many_lines,
        reason = "the start-up steps in order: instance, surface, device, egui, state"
    )]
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
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
        descriptor.backends = if webgl_only {
            wgpu::Backends::GL
        } else {
            wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL
        };
        let instance = wgpu::util::new_instance_with_webgpu_detection(descriptor).await;
        let (width, height) = (canvas.width().max(1), canvas.height().max(1));
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| js_error(format!("cannot draw into the canvas: {e}")))?;
        let context = RenderContext::new_async(instance, Some(&surface))
            .await
            .map_err(|e| js_error(e.to_string()))?;
        let info = context.adapter().get_info();
        let backend = match info.backend {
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
        let caps = surface.get_capabilities(context.adapter());
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| {
                js_error(format!(
                    "the adapter {} cannot draw into this canvas",
                    context.adapter_description()
                ))
            })?;
        let max = context.max_image_side_px();
        let config_surface = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: width.min(max),
            height: height.min(max),
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        surface.configure(context.device(), &config_surface);
        let renderer = Renderer::new(&context);
        let egui_ctx = egui::Context::default();
        install_font(&egui_ctx, font);
        egui_ctx.set_visuals(egui::Visuals::light());
        let egui_renderer = egui_wgpu::Renderer::new(
            context.device(),
            format,
            egui_wgpu::RendererOptions::default(),
        );
        let mut state = AppState::new(Arm::lab_volt_5150()).map_err(|e| js_error(e.to_string()))?;
        apply_config(&mut state, &config);
        console_info(&format!(
            "lv5150 web viewer on {backend}: {}",
            context.adapter_description()
        ));
        Ok(WebViewer {
            state,
            ui_state: UiState::default(),
            input: InputQueue {
                focused: true,
                ..InputQueue::default()
            },
            gpu: Gpu {
                surface,
                config: config_surface,
                context,
                renderer,
                egui_ctx,
                egui_renderer,
                view: None,
            },
            backend,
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
            pending_files: None,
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

    /// The canvas now has `width` × `height` device pixels, `pixels_per_point` of them per
    /// CSS pixel (`devicePixelRatio`).
    pub fn resize(&mut self, width: u32, height: u32, pixels_per_point: f32) {
        let max = self.gpu.context.max_image_side_px();
        self.pixels_per_point = if pixels_per_point.is_finite() && pixels_per_point > 0.0 {
            pixels_per_point.clamp(0.25, 8.0)
        } else {
            1.0
        };
        let (w, h) = (width.clamp(1, max), height.clamp(1, max));
        if (w, h) != (self.gpu.config.width, self.gpu.config.height) {
            self.gpu.config.width = w;
            self.gpu.config.height = h;
            self.gpu
                .surface
                .configure(self.gpu.context.device(), &self.gpu.config);
        }
    }

    /// The pointer moved to (`x`, `y`) CSS pixels in the canvas.
    pub fn pointer_move(&mut self, x: f32, y: f32) {
        self.input.pointer_moved(x, y);
    }

    /// A button went down or up (`button` as in DOM events).
    pub fn pointer_button(&mut self, x: f32, y: f32, button: u16, pressed: bool) {
        self.input.pointer_button(x, y, button, pressed);
    }

    /// The pointer left the canvas.
    pub fn pointer_leave(&mut self) {
        self.input.pointer_gone();
    }

    /// A finger: `phase` 0 start, 1 move, 2 end, 3 cancel.
    pub fn touch(&mut self, id: u32, phase: u8, x: f32, y: f32) {
        self.input.touch(id, phase, x, y);
    }

    /// A wheel turn (`mode` as `WheelEvent.deltaMode`).
    pub fn wheel(&mut self, dx: f32, dy: f32, mode: u32) {
        self.input.wheel(dx, dy, mode);
    }

    /// The modifier keys now: 1 shift, 2 ctrl, 4 alt, 8 meta.
    pub fn modifiers(&mut self, bits: u8) {
        self.input.set_modifiers(bits);
    }

    /// A key by its DOM name; returns whether the viewer uses it (then the page prevents the
    /// browser's default).
    pub fn key(&mut self, name: &str, pressed: bool, repeat: bool) -> bool {
        self.input.key(name, pressed, repeat)
    }

    /// Text pasted from the clipboard.
    pub fn paste(&mut self, text: &str) {
        self.input.paste(text);
    }

    /// The page gained or lost the focus.
    pub fn focus(&mut self, focused: bool) {
        self.input.focus(focused);
    }

    /// Draws one frame at `time_s` (seconds since navigation). Returns how many milliseconds
    /// may pass before the next frame is needed (0: at once; infinite: only on input).
    ///
    /// # Errors
    /// A JS `Error` when the GPU device was lost or the surface cannot be drawn; the page
    /// shows it instead of the canvas.
    #[allow(
        clippy::too_many_lines,
        reason = "one frame's steps in order, as the desktop window's frame"
    )]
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
        let dt = self.last_time_s.map_or(0.0, |t| (time_s - t).max(0.0));
        self.last_time_s = Some(time_s);
        let moving = self.state.advance(dt);
        let raw_input = self.raw_input(time_s);
        let gpu = &mut self.gpu;
        let view = gpu.view.as_ref().map(|(_, v)| *v);
        let state = &mut self.state;
        let ui_state = &mut self.ui_state;
        let mut requests = UiRequests::default();
        let mut full_output = gpu.egui_ctx.run_ui(raw_input, |ui| {
            requests = ui::show(ui, state, ui_state, view);
        });
        let textures_to_free = ui::apply_texture_deltas(
            &gpu.context,
            &mut gpu.egui_renderer,
            &mut full_output.textures_delta,
        );
        self.cursor = css_cursor(full_output.platform_output.cursor_icon);
        for command in &full_output.platform_output.commands {
            if let egui::OutputCommand::CopyText(text) = command {
                self.copied = Some(text.clone());
            }
        }
        if requests.open_urdf.take().is_some() {
            self.state.status = "In the browser, open a URDF with the “Open URDF…” button at \
                                 the bottom right, or drop the file on the page."
                .into();
        }
        self.screenshot_requested |= requests.screenshot;

        // The 3D view's texture, at the size the UI asked for.
        let max = gpu.context.max_image_side_px();
        let [w, h] = requests.view_size_px;
        let (w, h) = (w.clamp(1, max), h.clamp(1, max));
        let resized = gpu.view.as_ref().is_none_or(|(_, v)| v.size_px != [w, h]);
        if resized {
            Self::make_view_texture(gpu, w, h);
        }
        #[allow(
            clippy::cast_precision_loss,
            reason = "canvas sizes are far below 2^24 pixels"
        )]
        let origin_x = gpu.config.width.saturating_sub(w) as f32 / self.pixels_per_point;
        self.view_origin_css = [origin_x, 0.0];
        self.view_size_px = [w, h];

        let scene = self.state.scene();
        let frame = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gpu.surface.configure(gpu.context.device(), &gpu.config);
                return Ok(0.0);
            }
            _ => return Ok(16.0),
        };
        let surface_view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder =
            gpu.context
                .device()
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("web frame"),
                });
        let drew_view = if let (Some((texture, v)), Some(_)) = (&gpu.view, view) {
            let target = texture.create_view(&wgpu::TextureViewDescriptor::default());
            gpu.renderer
                .encode(
                    &mut encoder,
                    &scene,
                    &self.state.camera,
                    &target,
                    VIEW_FORMAT,
                    v.size_px[0],
                    v.size_px[1],
                )
                .map_err(|e| js_error(format!("cannot draw the 3D view: {e}")))?;
            !resized
        } else {
            false
        };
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
        gpu.context.queue().present(frame);
        for id in &textures_to_free {
            gpu.egui_renderer.free_texture(id);
        }
        for error in gpu.context.take_gpu_errors() {
            console_error(&format!("lv5150: GPU error: {error}"));
        }
        self.frames += 1;
        if drew_view && self.first_view_frame_s.is_none() {
            self.first_view_frame_s = Some(time_s);
        }
        let delay_ms = full_output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(f64::INFINITY, |v| v.repaint_delay.as_secs_f64() * 1e3);
        Ok(if moving || !drew_view { 0.0 } else { delay_ms })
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

    /// FK mode at these five joint angles (deg).
    ///
    /// # Errors
    /// Unless there are five finite angles within ±100 000°.
    pub fn set_joints(&mut self, joints_deg: &[f64]) -> Result<(), JsValue> {
        let q: [f64; 5] = joints_deg.try_into().map_err(|_| {
            js_error(format!(
                "setJoints: expected 5 angles (deg), got {}",
                joints_deg.len()
            ))
        })?;
        if let Some(bad) = q
            .iter()
            .find(|v| !(v.is_finite() && v.abs() <= MAX_API_MAGNITUDE))
        {
            return Err(js_error(format!(
                "setJoints: {bad} is not a usable angle (deg)"
            )));
        }
        self.state.animation = None;
        self.state.mode = Mode::Fk;
        self.state.joints_deg = q;
        self.state.picked = None;
        self.state.solve();
        Ok(())
    }

    /// IK mode with this target: tool point (mm), pitch and roll (deg).
    ///
    /// # Errors
    /// Unless all five are finite and within ±100 000.
    pub fn set_target(
        &mut self,
        x_mm: f64,
        y_mm: f64,
        z_mm: f64,
        pitch_deg: f64,
        roll_deg: f64,
    ) -> Result<(), JsValue> {
        let values = [x_mm, y_mm, z_mm, pitch_deg, roll_deg];
        if let Some(bad) = values
            .iter()
            .find(|v| !(v.is_finite() && v.abs() <= MAX_API_MAGNITUDE))
        {
            return Err(js_error(format!(
                "setTarget: {bad} is not a usable coordinate (mm, deg)"
            )));
        }
        self.state.animation = None;
        self.state.mode = Mode::Ik;
        self.state.set_target(TargetInput {
            xyz_mm: [x_mm, y_mm, z_mm],
            pitch_deg,
            roll_deg,
        });
        Ok(())
    }

    /// The gripper opening (mm, 0 to 50).
    ///
    /// # Errors
    /// Outside 0 to 50 or not a number.
    pub fn set_gripper(&mut self, mm: f64) -> Result<(), JsValue> {
        if !(0.0..=50.0).contains(&mm) {
            return Err(js_error(format!(
                "setGripper: {mm} mm is not within 0 to 50"
            )));
        }
        self.state.gripper_mm = mm;
        Ok(())
    }

    /// `fk` or `ik`.
    ///
    /// # Errors
    /// For another name.
    pub fn set_mode(&mut self, mode: &str) -> Result<(), JsValue> {
        let mode = match mode.to_ascii_lowercase().as_str() {
            "fk" => Mode::Fk,
            "ik" => Mode::Ik,
            other => return Err(js_error(format!("setMode: `{other}`: expected fk or ik"))),
        };
        self.state.animation = None;
        self.state.mode = mode;
        self.state.solve();
        Ok(())
    }

    /// `front`, `side`, `top` or `iso`.
    ///
    /// # Errors
    /// For another name.
    pub fn set_view(&mut self, view: &str) -> Result<(), JsValue> {
        let view = parse_view(view).map_err(|e| js_error(format!("setView: {e}")))?;
        self.state.camera.set_view(view);
        self.state.fit_pending = true;
        Ok(())
    }

    /// Frames the arm in the view (as the fit button and a double-click).
    pub fn fit(&mut self) {
        self.state.fit_pending = true;
    }

    /// Shows the collision geometry instead of the visuals (for an arm from a file).
    pub fn set_collision(&mut self, on: bool) {
        self.state.show_collision = on;
    }

    /// Loads the paper's Table 2 case 1 to 4.
    ///
    /// # Errors
    /// For another number.
    pub fn table2(&mut self, case: u32) -> Result<(), JsValue> {
        let Some(case) = usize::try_from(case).ok().filter(|c| (1..=4).contains(c)) else {
            return Err(js_error(format!("table2: case {case}: expected 1 to 4")));
        };
        self.state.load_table2(case);
        Ok(())
    }

    /// Starts the move to the selected candidate (IK mode); returns whether it started.
    pub fn start_move(&mut self) -> bool {
        self.state.start_move();
        self.state.animation.is_some()
    }

    /// Replaces the arm by the one a URDF text describes (`name`: the file's name). Returns
    /// a summary.
    ///
    /// # Errors
    /// The loader's reason (malformed, not an arm of the family, meshes); the arm stays.
    pub fn load_urdf(&mut self, name: &str, text: &str) -> Result<String, JsValue> {
        match load_urdf_text(
            &mut self.state,
            name,
            text,
            &mut super::urdf_visuals::NoMeshes,
        ) {
            Ok(summary) => {
                self.state.status = format!("opened {name}: {summary}");
                Ok(summary.to_string())
            }
            Err(e) => {
                self.state.status = e.to_string();
                Err(js_error(e.to_string()))
            }
        }
    }

    /// Starts a new set of robot files (a folder, or a URDF and the meshes fetched next to
    /// it), dropping any set begun before.
    pub fn begin_files(&mut self) {
        self.pending_files = Some(RobotFiles::new());
    }

    /// Adds a file (`path` relative to the folder's root) to the set begun.
    ///
    /// # Errors
    /// No set begun, or a bound of the set broken (too large, too many files).
    pub fn add_file(&mut self, path: &str, bytes: Vec<u8>) -> Result<(), JsValue> {
        let files = self
            .pending_files
            .as_mut()
            .ok_or_else(|| js_error("add_file: call begin_files first"))?;
        files.add(path, bytes).map_err(js_error)
    }

    /// Replaces the arm by the robot of the set begun (its `.urdf` and meshes). Returns a
    /// summary: what was drawn, what could not be resolved.
    ///
    /// # Errors
    /// No set begun, no URDF in it, or the loader's reason; the arm stays.
    pub fn finish_files(&mut self) -> Result<String, JsValue> {
        let files = self
            .pending_files
            .take()
            .ok_or_else(|| js_error("finish_files: call begin_files first"))?;
        self.open_files(&files)
    }

    /// Replaces the arm by the robot a `.zip` holds (its `.urdf` and meshes).
    ///
    /// # Errors
    /// Not a readable zip, a bound broken, no URDF, or the loader's reason; the arm stays.
    pub fn load_zip(&mut self, name: &str, bytes: &[u8]) -> Result<String, JsValue> {
        match RobotFiles::from_zip(bytes) {
            Ok(files) => self.open_files(&files),
            Err(why) => {
                self.state.status = format!("cannot open {name}: {why}");
                Err(js_error(format!("{name}: {why}")))
            }
        }
    }

    fn open_files(&mut self, files: &RobotFiles) -> Result<String, JsValue> {
        match load_robot_files(&mut self.state, files) {
            Ok(summary) => {
                self.state.status = format!("opened {summary}");
                Ok(summary.to_string())
            }
            Err(e) => {
                self.state.status = e.to_string();
                Err(js_error(e.to_string()))
            }
        }
    }

    /// Shows a message in the viewer's status line (the page's file errors).
    pub fn set_status(&mut self, message: &str) {
        self.state.status = message.chars().take(500).collect();
    }

    /// The state as JSON: backend, mode, joints, tool pose, target, candidates, choice,
    /// warnings, and where the 3D view and the tool point are on the canvas.
    #[must_use]
    pub fn state_json(&self) -> String {
        let state = &self.state;
        let shown = state.shown_q();
        let tool = state.arm.fk(&shown);
        let xyzpr = state.arm.fk_xyzpr(&shown);
        let [w, h] = self.view_size_px;
        let ppp = f64::from(self.pixels_per_point);
        let to_css = |p: nalgebra::Point2<f64>| {
            [
                f64::from(self.view_origin_css[0]) + p.x / ppp,
                f64::from(self.view_origin_css[1]) + p.y / ppp,
            ]
        };
        let project = |p: &Point3<f64>| state.camera.project(p, w, h).map(to_css);
        // A millimetre or two inside the closed fingers' tips, as the native pixel tests.
        let tip = tool * Point3::new(0.0, 0.0, -0.002);
        let base = Point3::origin();
        let candidates: Vec<serde_json::Value> = state
            .ik
            .as_ref()
            .map(|ik| {
                ik.candidates
                    .candidates
                    .iter()
                    .map(|c| {
                        let (shoulder, s234, elbow) = branch_labels(&c.branch);
                        json!({
                            "index": c.index,
                            "shoulder": shoulder,
                            "s234": s234,
                            "elbow": elbow,
                            "q_deg": c.q.as_ref().map(joints_to_deg),
                            "status": c.status.name(),
                            "detail": AppState::describe_status(&c.status),
                            "displacement": finite_or_null(c.displacement),
                        })
                    })
                    .collect()
            })
            .unwrap_or_default();
        let background = crate::Scene::new().background;
        let srgb8 = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round();
        json!({
            "backend": self.backend,
            "adapter": self.gpu.context.adapter_description(),
            "mode": match state.mode { Mode::Fk => "fk", Mode::Ik => "ik" },
            "model": state.model_source,
            "robot": state.robot_name,
            "is_lab_volt": state.is_lab_volt,
            "show_collision": state.show_collision,
            "mesh_instances": self.state.scene().instances.len(),
            "joints_deg": state.joints_deg,
            "shown_joints_deg": joints_to_deg(&shown),
            "gripper_mm": state.gripper_mm,
            "tool_mm": [xyzpr.position.x * 1e3, xyzpr.position.y * 1e3, xyzpr.position.z * 1e3],
            "tool_pitch_deg": xyzpr.pitch.to_degrees(),
            "tool_roll_deg": xyzpr.roll.to_degrees(),
            "target": {
                "xyz_mm": state.target.xyz_mm,
                "pitch_deg": state.target.pitch_deg,
                "roll_deg": state.target.roll_deg,
            },
            "candidates": candidates,
            "chosen": state.ik.as_ref().and_then(|ik| ik.chosen),
            "selected": state.selected(),
            "failure": state.ik.as_ref().and_then(|ik| ik.failure.clone()),
            "warnings": state.warnings(),
            "status": state.status,
            "animating": state.animation.is_some(),
            "view_css": {
                "x": self.view_origin_css[0],
                "y": self.view_origin_css[1],
                "width": f64::from(w) / ppp,
                "height": f64::from(h) / ppp,
            },
            "tool_tip_css": project(&tip),
            "base_css": project(&base),
            "background_srgb8": [srgb8(f64::from(background.r)), srgb8(f64::from(background.g)), srgb8(f64::from(background.b))],
            "frames": self.frames,
            "first_frame_s": self.first_view_frame_s,
        })
        .to_string()
    }
}

fn finite_or_null(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl WebViewer {
    fn raw_input(&mut self, time_s: f64) -> egui::RawInput {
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
            events: std::mem::take(&mut self.input.events),
            ..egui::RawInput::default()
        };
        raw.viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(ppp);
        raw
    }

    fn make_view_texture(gpu: &mut Gpu, w: u32, h: u32) {
        ui::ensure_view_texture(
            gpu.context.device(),
            &mut gpu.egui_renderer,
            &mut gpu.view,
            [w, h],
        );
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
