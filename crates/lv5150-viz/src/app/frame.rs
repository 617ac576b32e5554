//! One frame of the viewer, the same for the desktop window ([`super::window`]) and the page
//! (`web/entry.rs`): advance a move by the clock, run the egui panels over the state, let the
//! front end act on what they asked, render the 3D view into its texture, draw egui on top,
//! present. Each front end keeps only what differs: where input comes from, what it does
//! with egui's platform output and the UI's requests, and when to draw the next frame.

use std::time::Duration;

use super::state::AppState;
use super::ui::{self, UiRequests, UiState, VIEW_FORMAT, ViewTexture};
use crate::context::RenderContext;
use crate::error::VizError;
use crate::renderer::{RenderTarget, Renderer};

/// The GPU side of the viewer: the surface it presents to, the 3D renderer, egui and the
/// 3D view's texture.
pub struct FrameGpu {
    /// The window's or canvas's surface.
    pub surface: wgpu::Surface<'static>,
    /// How `surface` is configured (its size follows the window or canvas).
    pub config: wgpu::SurfaceConfiguration,
    /// Device and queue.
    pub context: RenderContext,
    /// The 3D view's renderer.
    pub renderer: Renderer,
    /// egui, with the UI font installed.
    pub egui_ctx: egui::Context,
    /// egui's wgpu painter.
    pub egui_renderer: egui_wgpu::Renderer,
    /// The 3D view's texture and its egui id, once the UI asked for one.
    pub view: Option<(wgpu::Texture, ViewTexture)>,
}

/// A configuration for `surface` of `size_px` (each side at least 1): the first non-sRGB
/// format the adapter offers (the renderer and egui encode sRGB themselves), FIFO.
/// `None` when the adapter cannot present to it at all.
#[must_use]
pub fn surface_config(
    surface: &wgpu::Surface<'_>,
    context: &RenderContext,
    size_px: [u32; 2],
) -> Option<wgpu::SurfaceConfiguration> {
    let caps = surface.get_capabilities(context.adapter());
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| !f.is_srgb())
        .or_else(|| caps.formats.first().copied())?;
    Some(wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        color_space: wgpu::SurfaceColorSpace::Auto,
        width: size_px[0].max(1),
        height: size_px[1].max(1),
        present_mode: wgpu::PresentMode::Fifo,
        desired_maximum_frame_latency: 2,
        alpha_mode: caps
            .alpha_modes
            .first()
            .copied()
            .unwrap_or(wgpu::CompositeAlphaMode::Auto),
        view_formats: vec![],
    })
}

/// How a frame ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presented {
    /// The frame was presented; `view_shown` when it showed a 3D view drawn this frame (not
    /// a texture the UI had not seen yet).
    Shown {
        /// The 3D view on screen is this frame's.
        view_shown: bool,
    },
    /// The surface was outdated or lost and is configured again: draw again at once.
    Reconfigured,
    /// No surface texture this time (timeout, occluded): draw again soon.
    Skipped,
}

/// What a frame tells its front end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameOutcome {
    /// A move is under way, or in Teleop mode a key is held or the arm is on its way (draw
    /// the next frame at once).
    pub moving: bool,
    /// Whether and how the frame reached the screen.
    pub presented: Presented,
    /// How long egui may wait before its next pass ([`Duration::MAX`]: only on input).
    pub repaint_delay: Duration,
}

impl FrameGpu {
    /// The viewer's GPU side on `surface` configured as `config`, egui with `font` as its
    /// proportional and monospace font and the light theme.
    #[must_use]
    pub fn new(
        context: RenderContext,
        surface: wgpu::Surface<'static>,
        config: wgpu::SurfaceConfiguration,
        font: egui::FontData,
    ) -> Self {
        surface.configure(context.device(), &config);
        let renderer = Renderer::new(&context);
        let egui_ctx = egui::Context::default();
        super::fonts::install_font(&egui_ctx, font);
        egui_ctx.set_visuals(egui::Visuals::light());
        let egui_renderer = egui_wgpu::Renderer::new(
            context.device(),
            config.format,
            egui_wgpu::RendererOptions::default(),
        );
        Self {
            surface,
            config,
            context,
            renderer,
            egui_ctx,
            egui_renderer,
            view: None,
        }
    }

    /// The surface is now `size_px` (each side clamped to 1 and the device's largest).
    pub fn resize(&mut self, size_px: [u32; 2]) {
        let max = self.context.max_image_side_px();
        let (w, h) = (size_px[0].clamp(1, max), size_px[1].clamp(1, max));
        if (w, h) != (self.config.width, self.config.height) {
            self.config.width = w;
            self.config.height = h;
            self.surface.configure(self.context.device(), &self.config);
        }
    }

    /// One frame: advances a move by `dt_s` seconds, runs the panels over `raw_input` (in
    /// as many egui passes as its focus changes need, see [`split_at_focus_changes`]), calls
    /// `act` with the state, the UI's requests and egui's platform output, then renders
    /// the 3D view and egui and presents (`before_present` runs just before).
    ///
    /// # Errors
    /// [`VizError`] when the 3D view cannot be rendered.
    pub fn frame(
        &mut self,
        state: &mut AppState,
        ui_state: &mut UiState,
        dt_s: f64,
        raw_input: egui::RawInput,
        act: impl FnOnce(&mut AppState, &mut UiRequests, egui::PlatformOutput),
        before_present: impl FnOnce(),
    ) -> Result<FrameOutcome, VizError> {
        let moving = state.advance(dt_s);
        let computing = state.reach.tick(&state.arm); // the reachability map's next block
        let view = self.view.as_ref().map(|(_, v)| *v);
        let (mut requests, mut output) = self.run_ui(state, ui_state, view, raw_input);
        // A key held down in Teleop mode this frame moves the target from the next one.
        let moving = moving || state.teleop_wants_frames();
        let textures_to_free = ui::apply_texture_deltas(
            &self.context,
            &mut self.egui_renderer,
            &mut output.textures_delta,
        );
        act(
            state,
            &mut requests,
            std::mem::take(&mut output.platform_output),
        );
        let repaint_delay = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(Duration::MAX, |v| v.repaint_delay)
            .min(computing.unwrap_or(Duration::MAX));

        let resized = self.ensure_view_size(requests.view_size_px);
        let frame = match self.acquire_frame() {
            Ok(frame) => frame,
            Err(presented) => {
                return Ok(FrameOutcome {
                    moving,
                    presented,
                    repaint_delay,
                });
            }
        };
        let surface_view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder =
            self.context
                .device()
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("viewer frame"),
                });
        // Only a texture the UI showed is worth drawing into.
        let view_shown = view.is_some() && self.encode_view(&mut encoder, state)? && !resized;
        let user_buffers = ui::encode_egui(
            &self.context,
            &self.egui_ctx,
            &mut self.egui_renderer,
            &mut encoder,
            output.shapes,
            output.pixels_per_point,
            [self.config.width, self.config.height],
            &surface_view,
        );
        self.context
            .queue()
            .submit(user_buffers.into_iter().chain([encoder.finish()]));
        before_present();
        self.context.queue().present(frame);
        for id in &textures_to_free {
            self.egui_renderer.free_texture(id);
        }
        Ok(FrameOutcome {
            moving,
            presented: Presented::Shown { view_shown },
            repaint_delay,
        })
    }

    /// Makes the 3D view's texture the size the UI asked for (each side clamped to 1 and the
    /// device's largest); returns whether it was made anew (its first image is not yet drawn).
    fn ensure_view_size(&mut self, requested_px: [u32; 2]) -> bool {
        let max = self.context.max_image_side_px();
        let [w, h] = requested_px;
        let size = [w.clamp(1, max), h.clamp(1, max)];
        let resized = self.view.as_ref().is_none_or(|(_, v)| v.size_px != size);
        ui::ensure_view_texture(
            self.context.device(),
            &mut self.egui_renderer,
            &mut self.view,
            size,
        );
        resized
    }

    /// The surface's next texture, or what became of the frame without one: the surface
    /// reconfigured (outdated or lost), or the frame skipped (timeout, occluded, validation).
    fn acquire_frame(&mut self) -> Result<wgpu::SurfaceTexture, Presented> {
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => Ok(frame),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(self.context.device(), &self.config);
                Err(Presented::Reconfigured)
            }
            // Timeout, occluded, validation: skip this frame.
            _ => Err(Presented::Skipped),
        }
    }

    /// Records the draw of the state's scene into the 3D view's texture; `false` when there
    /// is no texture yet.
    fn encode_view(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        state: &AppState,
    ) -> Result<bool, VizError> {
        let Some((texture, v)) = &self.view else {
            return Ok(false);
        };
        let target = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let scene = state.scene();
        let target = RenderTarget {
            view: &target,
            format: VIEW_FORMAT,
            size_px: v.size_px,
        };
        self.renderer
            .encode(encoder, &scene, &state.camera, &target)?;
        Ok(true)
    }

    /// The egui passes of one frame: one per run of events between focus changes, the
    /// outputs appended (the last pass's shapes are drawn), the requests merged.
    fn run_ui(
        &self,
        state: &mut AppState,
        ui_state: &mut UiState,
        view: Option<ViewTexture>,
        raw_input: egui::RawInput,
    ) -> (UiRequests, egui::FullOutput) {
        let mut merged: Option<(UiRequests, egui::FullOutput)> = None;
        for input in split_at_focus_changes(raw_input) {
            let mut requests = UiRequests::default();
            let output = self.egui_ctx.run_ui(input, |ui| {
                requests = ui::show(ui, state, ui_state, view);
            });
            merged = Some(match merged {
                None => (requests, output),
                Some((earlier, mut all)) => {
                    all.append(output);
                    (merge_requests(earlier, requests), all)
                }
            });
        }
        merged.unwrap_or_default()
    }
}

/// The requests of two passes of one frame: the later size, either's screenshot, fit and
/// recording to save, the later file.
fn merge_requests(earlier: UiRequests, later: UiRequests) -> UiRequests {
    UiRequests {
        view_size_px: later.view_size_px,
        screenshot: earlier.screenshot || later.screenshot,
        open_urdf: later.open_urdf.or(earlier.open_urdf),
        fit: earlier.fit || later.fit,
        save_recording: earlier.save_recording || later.save_recording,
    }
}

/// Whether egui may move the keyboard focus on `event` (Tab, the vertical arrows, Enter,
/// Escape, a click): what follows it belongs to another widget.
fn moves_focus(event: &egui::Event) -> bool {
    use egui::Key;
    match event {
        egui::Event::Key {
            key, pressed: true, ..
        } => matches!(
            key,
            Key::Tab | Key::Enter | Key::Escape | Key::ArrowUp | Key::ArrowDown
        ),
        egui::Event::PointerButton { .. } => true,
        _ => false,
    }
}

/// Splits one frame's input into the inputs of successive egui passes, each event that may
/// move the focus in a pass of its own. egui moves the focus during a pass, so a Tab and the
/// text typed before and after it in one pass would all land in the next field (and the
/// field left would lose its edit); split, a burst gives what the same keys give one frame
/// each: typing does not depend on how many frames the machine draws. Always at least one input; each keeps
/// the frame's screen, time and focus, the files dropped go with the first.
#[must_use]
pub fn split_at_focus_changes(mut raw_input: egui::RawInput) -> Vec<egui::RawInput> {
    let events = std::mem::take(&mut raw_input.events);
    let mut inputs = Vec::new();
    let mut current = Vec::new();
    for event in events {
        if moves_focus(&event) {
            if !current.is_empty() {
                inputs.push(std::mem::take(&mut current));
            }
            inputs.push(vec![event]);
        } else {
            current.push(event);
        }
    }
    if !current.is_empty() || inputs.is_empty() {
        inputs.push(current);
    }
    let mut out = Vec::with_capacity(inputs.len());
    for (i, events) in inputs.into_iter().enumerate() {
        let mut input = raw_input.clone();
        if i > 0 {
            input.dropped_files.clear();
            input.hovered_files.clear();
        }
        input.events = events;
        out.push(input);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(s: &str) -> egui::Event {
        egui::Event::Text(s.into())
    }

    fn tab() -> egui::Event {
        egui::Event::Key {
            key: egui::Key::Tab,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        }
    }

    #[test]
    fn a_tab_starts_a_new_pass_and_nothing_is_lost() {
        let input = egui::RawInput {
            events: vec![text("2"), text("6"), text("0"), tab(), text("3"), text("0")],
            time: Some(1.5),
            ..egui::RawInput::default()
        };
        let passes = split_at_focus_changes(input);
        assert_eq!(passes.len(), 3);
        assert_eq!(passes[0].events, vec![text("2"), text("6"), text("0")]);
        assert_eq!(passes[1].events, vec![tab()]);
        assert_eq!(passes[2].events, vec![text("3"), text("0")]);
        assert!(passes.iter().all(|p| p.time == Some(1.5)));
        let none = split_at_focus_changes(egui::RawInput::default());
        assert_eq!(none.len(), 1);
        assert!(none[0].events.is_empty());
        let leading = split_at_focus_changes(egui::RawInput {
            events: vec![tab(), tab(), text("1")],
            ..egui::RawInput::default()
        });
        assert_eq!(leading.len(), 3, "no empty pass between two Tabs");
    }

    /// Two fields after typing `events` with `passes` splitting them into egui passes.
    fn type_into_two_fields(
        events: &[egui::Event],
        passes: impl Fn(egui::RawInput) -> Vec<egui::RawInput>,
    ) -> [f64; 2] {
        let ctx = egui::Context::default();
        let mut values = [250.0_f64, 26.0];
        let base = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(400.0, 300.0),
            )),
            ..egui::RawInput::default()
        };
        let mut pass = |input: egui::RawInput| {
            let mut output = ctx.run_ui(input, |ui| {
                for v in &mut values {
                    ui.add(egui::DragValue::new(v));
                }
            });
            output.textures_delta.clear();
        };
        pass(base.clone());
        // Tab into the first field, then the burst as one frame's input.
        for input in split_at_focus_changes(egui::RawInput {
            events: vec![tab()],
            ..base.clone()
        }) {
            pass(input);
        }
        for input in passes(egui::RawInput {
            events: events.to_vec(),
            ..base.clone()
        }) {
            pass(input);
        }
        // Leave the second field (which commits it) and let a frame pass.
        pass(egui::RawInput {
            events: vec![tab()],
            ..base.clone()
        });
        pass(base);
        values
    }

    /// The bug this fixes, through egui itself: "260", Tab, "30" typed within one frame
    /// gives what the same keys give one frame each (before: the first field kept 250 and
    /// the second got every digit).
    #[test]
    fn fast_typing_in_one_frame_is_typing_one_key_a_frame() {
        let keys = [text("2"), text("6"), text("0"), tab(), text("3"), text("0")];
        let one_a_frame = type_into_two_fields(&keys, |input| {
            input
                .events
                .iter()
                .map(|e| egui::RawInput {
                    events: vec![e.clone()],
                    ..input.clone()
                })
                .collect()
        });
        let burst = type_into_two_fields(&keys, split_at_focus_changes);
        assert!((one_a_frame[0] - 260.0).abs() < 1e-9, "{one_a_frame:?}");
        assert_eq!(burst.map(f64::to_bits), one_a_frame.map(f64::to_bits));
        let unsplit = type_into_two_fields(&keys, |input| vec![input]);
        assert_ne!(
            unsplit.map(f64::to_bits),
            one_a_frame.map(f64::to_bits),
            "one pass for the burst loses the first field's edit: {unsplit:?}"
        );
    }
}
