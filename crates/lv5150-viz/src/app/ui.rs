//! The egui panels over [`AppState`]: FK and IK controls, the candidates table, warnings,
//! view switches, and the 3D view's mouse and touch handling. No window code: the
//! integration (desktop or browser) hands in the 3D view's texture and acts on the returned
//! [`UiRequests`].

use std::fmt::Write as _;

use egui::{Color32, RichText};
use lv5150_kin::{joints_to_deg, paper};
use nalgebra::Point2;

use super::arm_scene::ShownCandidates;
use super::report::{FkReport, branch_labels};
use super::state::{AppState, Mode, MoveKind};
use super::wording::{count, fixed};
use crate::ViewPreset;

/// The 3D view's texture as egui knows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewTexture {
    /// egui's id of the texture.
    pub id: egui::TextureId,
    /// Its size in pixels.
    pub size_px: [u32; 2],
}

/// Colour format of the 3D view's texture: what egui samples (gamma-encoded bytes; the
/// renderer encodes sRGB itself).
pub const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Makes `view` a texture of `size_px` that egui can show (reusing its egui id when there was
/// one), unless it already is. Shared by the window and the browser integrations.
pub fn ensure_view_texture(
    device: &wgpu::Device,
    egui_renderer: &mut egui_wgpu::Renderer,
    view: &mut Option<(wgpu::Texture, ViewTexture)>,
    size_px: [u32; 2],
) {
    if view.as_ref().is_some_and(|(_, v)| v.size_px == size_px) {
        return;
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("3D view"),
        size: wgpu::Extent3d {
            width: size_px[0],
            height: size_px[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: VIEW_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let texture_view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let id = match view.as_ref() {
        Some((_, old)) => {
            egui_renderer.update_egui_texture_from_wgpu_texture(
                device,
                &texture_view,
                wgpu::FilterMode::Linear,
                old.id,
            );
            old.id
        }
        None => {
            egui_renderer.register_native_texture(device, &texture_view, wgpu::FilterMode::Linear)
        }
    };
    *view = Some((texture, ViewTexture { id, size_px }));
}

/// Applies egui's new and changed textures to `egui_renderer` now (whatever happens to the
/// frame later) and returns the ids to free once the frame is submitted.
pub fn apply_texture_deltas(
    context: &crate::RenderContext,
    egui_renderer: &mut egui_wgpu::Renderer,
    textures_delta: &mut egui::TexturesDelta,
) -> Vec<egui::TextureId> {
    for (id, deltas) in &textures_delta.set {
        for delta in deltas {
            egui_renderer.update_texture(context.device(), context.queue(), *id, delta);
        }
    }
    let free = std::mem::take(&mut textures_delta.free)
        .into_iter()
        .collect();
    textures_delta.clear();
    free
}

/// Tessellates egui's output and records its pass onto `target` (cleared to white) in
/// `encoder`; returns the command buffers egui's callbacks made, to submit before `encoder`.
/// Shared by the window and the browser integrations.
#[allow(clippy::too_many_arguments, reason = "the pieces of one egui frame")]
pub fn encode_egui(
    context: &crate::RenderContext,
    egui_ctx: &egui::Context,
    egui_renderer: &mut egui_wgpu::Renderer,
    encoder: &mut wgpu::CommandEncoder,
    shapes: Vec<egui::epaint::ClippedShape>,
    pixels_per_point: f32,
    size_in_pixels: [u32; 2],
    target: &wgpu::TextureView,
) -> Vec<wgpu::CommandBuffer> {
    let paint_jobs = egui_ctx.tessellate(shapes, pixels_per_point);
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels,
        pixels_per_point,
    };
    let user_buffers = egui_renderer.update_buffers(
        context.device(),
        context.queue(),
        encoder,
        &paint_jobs,
        &screen,
    );
    let mut pass = encoder
        .begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
        .forget_lifetime();
    egui_renderer.render(&mut pass, &paint_jobs, &screen);
    user_buffers
}

/// What the UI asks the integration to do after a frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UiRequests {
    /// The size in pixels the 3D view should be rendered at.
    pub view_size_px: [u32; 2],
    /// Save a screenshot of the 3D view.
    pub screenshot: bool,
    /// Open this robot description.
    pub open_urdf: Option<std::path::PathBuf>,
    /// Frame the arm in the view (the fit button, a view preset, a double-click); done by
    /// [`show`] itself, reported for the integration's information.
    pub fit: bool,
}

/// UI-only state that is not part of the arm's state.
#[derive(Clone, Debug, Default)]
pub struct UiState {
    /// The path typed into the "Open URDF" field.
    pub urdf_path: String,
    /// A drag in the 3D view is moving the target (not the camera).
    pub dragging_target: bool,
    /// The side panel is collapsed (the 3D view takes the whole width).
    pub panel_hidden: bool,
}

/// The side panel's width when it opens (points).
pub const PANEL_DEFAULT_WIDTH: f32 = 380.0;
/// The narrowest the side panel may be dragged (points).
pub const PANEL_MIN_WIDTH: f32 = 240.0;
/// The widest the side panel may be, as a fraction of the window: the 3D view keeps the rest.
pub const PANEL_MAX_FRACTION: f32 = 0.45;

/// Pixels around the target marker within which a drag grabs the target.
const GRAB_RADIUS_PX: f64 = 18.0;

/// Draws the whole UI into `ui` (the root of the frame).
pub fn show(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    view: Option<ViewTexture>,
) -> UiRequests {
    let mut requests = UiRequests::default();
    let dropped: Vec<std::path::PathBuf> = ui.input(|i| {
        i.raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_path_buf())
            .collect()
    });
    if let Some(path) = dropped.into_iter().next() {
        ui_state.urdf_path = path.display().to_string();
        requests.open_urdf = Some(path);
    }
    let mut open = !ui_state.panel_hidden;
    // A narrow screen (a phone upright) has the panel below the view, which keeps the width.
    let panel = if super::layout::is_narrow(ui.available_width()) {
        super::layout::panel_below_view(ui.max_rect())
    } else {
        let max_width = (ui.available_width() * PANEL_MAX_FRACTION).max(PANEL_MIN_WIDTH);
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(PANEL_DEFAULT_WIDTH.min(max_width))
            .size_range(PANEL_MIN_WIDTH.min(max_width)..=max_width)
    };
    panel.show_collapsible(ui, &mut open, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            controls(ui, state, ui_state, &mut requests);
        });
    });
    ui_state.panel_hidden = !open;
    egui::CentralPanel::no_frame().show(ui, |ui| {
        view_3d(ui, state, ui_state, view, &mut requests);
    });
    if requests.fit || state.fit_pending {
        state.fit_pending = false;
        let [w, h] = requests.view_size_px;
        state.fit_camera(f64::from(w.max(1)) / f64::from(h.max(1)));
    }
    requests
}

fn controls(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    requests: &mut UiRequests,
) {
    ui.heading(format!("lv5150 — {}", state.robot_name));
    ui.horizontal(|ui| {
        let mut mode = state.mode;
        ui.selectable_value(&mut mode, Mode::Fk, "FK: set joints");
        ui.selectable_value(&mut mode, Mode::Ik, "IK: set a target")
            .on_hover_text("The target starts at the arm's current pose");
        state.set_mode(mode);
    });
    ui.horizontal_wrapped(|ui| {
        if state.is_lab_volt {
            ui.label("Table 2:");
            for case in paper::TABLE_2 {
                if ui.button(format!("case {}", case.case)).clicked() {
                    state.load_table2(usize::from(case.case));
                }
            }
        }
        if ui.button("home").clicked() {
            state.animation = None;
            state.joints_deg = joints_to_deg(&state.arm.home());
            state.solve();
        }
    });
    ui.separator();
    match state.mode {
        Mode::Fk => fk_controls(ui, state),
        Mode::Ik => ik_controls(ui, state),
    }
    ui.separator();
    egui::CollapsingHeader::new(RichText::new("Joint torques").strong())
        .default_open(true)
        .show(ui, |ui| super::torque_view::show(ui, state));
    ui.separator();
    super::reach_view::section(ui, state); // the reachability overlay's panel
    ui.separator();
    warnings(ui, state);
    ui.separator();
    view_controls(ui, state, ui_state, requests);
    if !state.status.is_empty() {
        ui.separator();
        ui.label(&state.status);
    }
}

fn fk_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let mut changed = false;
    let joints = state.arm.joints().clone();
    egui::Grid::new("joints").num_columns(3).show(ui, |ui| {
        for (i, joint) in joints.iter().enumerate() {
            let range = joint.lower.to_degrees()..=joint.upper.to_degrees();
            ui.label(format!("q{} {}", i + 1, joint.name));
            changed |= ui
                .add(egui::Slider::new(&mut state.joints_deg[i], range.clone()).show_value(false))
                .changed();
            changed |= ui
                .add(
                    egui::DragValue::new(&mut state.joints_deg[i])
                        .speed(0.5)
                        .range(range)
                        .suffix("°")
                        .max_decimals(3)
                        .custom_formatter(|v, _| fixed(v, 3)),
                )
                .changed();
            ui.end_row();
        }
        gripper_control(ui, state);
    });
    if changed {
        state.animation = None;
    }
    let report = FkReport::new(&state.arm, &state.shown_q());
    ui.label(RichText::new("Tool pose").strong());
    let [x, y, z] = report.xyz_mm.map(|v| fixed(v, 3));
    let (pitch, roll) = (fixed(report.pitch_deg, 3), fixed(report.roll_deg, 3));
    ui.monospace(format!(
        "x = {x:>9} mm   pitch = {pitch:>8}°\ny = {y:>9} mm   roll  = {roll:>8}°\nz = {z:>9} mm"
    ));
    ui.label("base_from_tool (translation in m):");
    let mut matrix = String::new();
    for row in &report.base_from_tool {
        let [a, b, c, d] = row.map(|v| fixed(v, 5));
        _ = writeln!(matrix, "[{a:>9} {b:>9} {c:>9} {d:>9}]");
    }
    ui.monospace(matrix.trim_end());
}

/// The gripper row: the primitive fingers' opening in mm, or the file's gripper joints by
/// a fraction of their range (the first joint's value shown); nothing when there is none.
fn gripper_control(ui: &mut egui::Ui, state: &mut AppState) {
    let visuals = state.shown_visuals();
    if visuals.has_primitive_fingers() {
        ui.label("gripper");
        ui.add(egui::Slider::new(&mut state.gripper_mm, 0.0..=50.0).show_value(false));
        ui.add(
            egui::DragValue::new(&mut state.gripper_mm)
                .range(0.0..=50.0)
                .suffix(" mm"),
        );
        ui.end_row();
    } else if let Some(first) = visuals.gripper_joints.first().cloned() {
        let names: Vec<&str> = visuals
            .gripper_joints
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        let value = first.value_at(state.gripper_fraction);
        let shown = if first.prismatic {
            format!("{:.1} mm", value * 1e3)
        } else {
            format!("{:.1}°", value.to_degrees())
        };
        ui.label("gripper")
            .on_hover_text(format!("drives {}", names.join(", ")));
        ui.add(egui::Slider::new(&mut state.gripper_fraction, 0.0..=1.0).show_value(false));
        ui.label(format!("{:.0} % ({shown})", state.gripper_fraction * 100.0));
        ui.end_row();
    }
}

fn ik_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let mut target = state.target;
    egui::Grid::new("target").num_columns(4).show(ui, |ui| {
        for (label, value) in ["x", "y", "z"].into_iter().zip(target.xyz_mm.iter_mut()) {
            ui.label(label);
            ui.add(
                egui::DragValue::new(value)
                    .speed(1.0)
                    .suffix(" mm")
                    .max_decimals(2)
                    .custom_formatter(|v, _| fixed(v, 2)),
            );
        }
        ui.end_row();
        ui.label("pitch");
        ui.add(
            egui::DragValue::new(&mut target.pitch_deg)
                .speed(0.5)
                .suffix("°")
                .max_decimals(2)
                .custom_formatter(|v, _| fixed(v, 2)),
        );
        ui.label("roll");
        ui.add(
            egui::DragValue::new(&mut target.roll_deg)
                .speed(0.5)
                .suffix("°")
                .max_decimals(2)
                .custom_formatter(|v, _| fixed(v, 2)),
        );
        ui.end_row();
    });
    let mut keep = state.keep_world_orientation;
    ui.checkbox(
        &mut keep,
        "Keep the orientation fixed in the world (may need projecting)",
    )
    .on_hover_text("Drag the cyan target marker in the 3D view to move the target.");
    if keep != state.keep_world_orientation {
        state.keep_world_orientation = keep;
        state.fixed_target_pose = state.ik.as_ref().map(|ik| ik.pose);
        state.solve();
    }
    if target != state.target {
        state.set_target(target);
    }
    candidates_table(ui, state);
    ui.horizontal(|ui| {
        let can_move = matches!(state.plan, Some(Ok(_))) && state.animation.is_none();
        if ui
            .add_enabled(can_move, egui::Button::new("Move"))
            .clicked()
        {
            state.start_move();
        }
        if state.animation.is_some()
            && ui.button("Stop").clicked()
            && let Some(a) = state.animation.take()
        {
            state.joints_deg = joints_to_deg(&a.current());
            state.solve();
        }
        let before = state.move_kind;
        ui.radio_value(&mut state.move_kind, MoveKind::Joint, "joint");
        ui.radio_value(&mut state.move_kind, MoveKind::Line, "straight line");
        if before != state.move_kind {
            state.replan();
        }
    });
    ui.add(
        egui::Slider::new(&mut state.speed_factor, 0.1..=4.0)
            .logarithmic(true)
            .text("speed (× motion limits)"),
    );
    if let Some(Ok(plan)) = &state.plan {
        ui.label(format!(
            "planned move: {:.2} s at 1×, {}",
            plan.duration_s(),
            count(plan.samples.len(), "sample", "samples")
        ));
    }
}

/// The candidates table's columns and their tooltips.
const CANDIDATE_HEADERS: [(&str, &str); 11] = [
    (
        "#",
        "Candidate index (★ = the paper's choice); click a row to move there instead",
    ),
    ("status", "Hover for the FK residual of the candidate"),
    ("q1", "Waist (°)"),
    ("q2", "Shoulder (°)"),
    ("q3", "Elbow (°)"),
    ("q4", "Wrist pitch (°)"),
    ("q5", "Wrist roll (°)"),
    (
        "Δq (rad)",
        "Weighted joint displacement from the current configuration (rad); the choice is \
         the solution with the least",
    ),
    (
        "shoulder",
        "Shoulder branch: the arm in front of or behind the base axis",
    ),
    ("S234", "Sign of sin(θ2 + θ3 + θ4), the wrist branch"),
    ("elbow", "Elbow up or down"),
];

fn candidates_table(ui: &mut egui::Ui, state: &mut AppState) {
    let Some(ik) = &state.ik else {
        ui.label("no target");
        return;
    };
    let selected = state.selected();
    let chosen = ik.chosen;
    let mut pick = None;
    ui.label(RichText::new("The eight candidates").strong())
        .on_hover_text("Click anywhere in a row to move to that candidate");
    egui::ScrollArea::horizontal()
        .id_salt("candidates scroll")
        .show(ui, |ui| {
            egui::Grid::new("candidates")
                .striped(true)
                .num_columns(CANDIDATE_HEADERS.len())
                .show(ui, |ui| {
                    for (h, tip) in CANDIDATE_HEADERS {
                        ui.label(RichText::new(h).small().strong())
                            .on_hover_text(tip);
                    }
                    ui.end_row();
                    for c in &ik.candidates.candidates {
                        if candidate_row(ui, c, chosen, selected) {
                            pick = Some(c.index);
                        }
                        ui.end_row();
                    }
                });
        });
    if let Some(i) = pick {
        state.pick(if Some(i) == chosen { None } else { Some(i) });
    }
}

/// One row of the candidates table; returns whether it was clicked (anywhere in the row,
/// for a candidate with joint values).
fn candidate_row(
    ui: &mut egui::Ui,
    c: &lv5150_kin::Candidate,
    chosen: Option<usize>,
    selected: Option<usize>,
) -> bool {
    let enabled = c.q.is_some();
    let sense = if enabled {
        egui::Sense::click()
    } else {
        egui::Sense::hover()
    };
    let cell = |ui: &mut egui::Ui, text: RichText| {
        ui.add(egui::Label::new(text).sense(sense).selectable(false))
            .clicked()
    };
    let (shoulder, wrist, elbow) = branch_labels(&c.branch);
    let mark = if Some(c.index) == chosen { "★" } else { "" };
    let mut clicked = ui
        .add_enabled(
            enabled,
            egui::Button::selectable(Some(c.index) == selected, format!("{}{mark}", c.index)),
        )
        .on_hover_text("Click to move to this candidate instead (★ = the choice)")
        .clicked();
    clicked |= status_cell(ui, c, sense);
    match &c.q {
        Some(q) => {
            for d in joints_to_deg(q) {
                clicked |= cell(ui, RichText::new(format!("{:>7}", fixed(d, 2))).monospace());
            }
            clicked |= cell(ui, RichText::new(fixed(c.displacement, 3)).monospace());
        }
        None => {
            for _ in 0..6 {
                ui.label("–");
            }
        }
    }
    for text in [shoulder, wrist, elbow] {
        clicked |= cell(ui, RichText::new(text));
    }
    clicked
}

/// The status cell, coloured, with the FK residual on hover; whether it was clicked.
fn status_cell(ui: &mut egui::Ui, c: &lv5150_kin::Candidate, sense: egui::Sense) -> bool {
    let color = match c.status {
        lv5150_kin::CandidateStatus::Solution => Color32::from_rgb(20, 140, 50),
        lv5150_kin::CandidateStatus::OutsideLimits { .. } => Color32::from_rgb(200, 110, 0),
        _ => Color32::from_rgb(190, 30, 30),
    };
    let residual = if c.position_error.is_finite() {
        format!(
            "FK residual {:.2e} mm, {:.2e}°",
            c.position_error * 1e3,
            c.rotation_error.to_degrees()
        )
    } else {
        "no joint values".into()
    };
    let status = ui
        .add(
            egui::Label::new(RichText::new(AppState::describe_status(&c.status)).color(color))
                .sense(sense)
                .selectable(false),
        )
        .on_hover_text(residual);
    status.clicked()
}

fn warnings(ui: &mut egui::Ui, state: &AppState) {
    let (w, ratio) = state.manipulability();
    ui.label(format!(
        "manipulability {w:.3e} ({:.0} % of home)",
        ratio * 100.0
    ));
    for warning in state.warnings() {
        ui.colored_label(Color32::from_rgb(200, 40, 20), format!("⚠ {warning}"));
    }
}

fn view_controls(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    requests: &mut UiRequests,
) {
    ui.horizontal(|ui| {
        ui.label("view:");
        for (preset, name) in [
            (ViewPreset::Front, "front"),
            (ViewPreset::Side, "side"),
            (ViewPreset::Top, "top"),
            (ViewPreset::Iso, "iso"),
        ] {
            if ui.button(name).clicked() {
                state.camera.set_view(preset);
                requests.fit = true;
            }
        }
        if ui
            .button("fit")
            .on_hover_text("Frame the arm (or double-click the view)")
            .clicked()
        {
            requests.fit = true;
        }
    });
    ui.label("Drag: orbit · right/middle drag or two fingers: pan · wheel or pinch: zoom");
    ui.horizontal(|ui| {
        let o = &mut state.options;
        ui.label("ghosts:").on_hover_text(
            "Which IK candidates are drawn besides the chosen one: green solutions, orange \
             outside the joint limits, red not a solution",
        );
        for shown in [
            ShownCandidates::Chosen,
            ShownCandidates::Solutions,
            ShownCandidates::All,
        ] {
            ui.selectable_value(&mut o.candidates, shown, shown.name());
        }
    });
    ui.horizontal_wrapped(|ui| {
        let o = &mut state.options;
        ui.checkbox(&mut o.floor_grid, "floor");
        ui.checkbox(&mut o.base_axes, "base axes");
        ui.checkbox(&mut o.tool_axes, "tool axes");
        ui.checkbox(&mut o.trail, "trail");
        ui.checkbox(&mut o.target_marker, "target");
        ui.checkbox(&mut o.workspace, "workspace (this pitch)");
        if state.collision_visuals.is_some() {
            ui.checkbox(&mut state.show_collision, "collision geometry");
        }
    });
    ui.horizontal(|ui| {
        if ui.button("Screenshot").clicked() {
            requests.screenshot = true;
        }
    });
    ui.label(format!("model: {}", state.model_source));
    ui.horizontal(|ui| {
        ui.label("URDF:");
        ui.text_edit_singleline(&mut ui_state.urdf_path)
            .on_hover_text("A path, or drop a file on the window");
        if ui.button("Open").clicked() && !ui_state.urdf_path.trim().is_empty() {
            requests.open_urdf = Some(ui_state.urdf_path.trim().into());
        }
    });
}

#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "view sizes are small positive pixel counts"
)]
fn view_3d(
    ui: &mut egui::Ui,
    state: &mut AppState,
    ui_state: &mut UiState,
    view: Option<ViewTexture>,
    requests: &mut UiRequests,
) {
    let size = ui.available_size();
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    requests.view_size_px = [
        (rect.width() * ppp).round().max(1.0) as u32,
        (rect.height() * ppp).round().max(1.0) as u32,
    ];
    if let Some(view) = view {
        ui.painter().image(
            view.id,
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            Color32::WHITE,
        );
    }
    let [w, h] = requests.view_size_px;
    let to_pixel = |p: egui::Pos2| {
        Point2::new(
            f64::from((p.x - rect.min.x) * ppp),
            f64::from((p.y - rect.min.y) * ppp),
        )
    };
    if response.drag_started_by(egui::PointerButton::Primary) {
        ui_state.dragging_target = false;
        if state.mode == Mode::Ik {
            let target = nalgebra::Point3::from(state.target.to_xyzpr().position);
            if let (Some(pointer), Some(marker)) = (
                response.interact_pointer_pos(),
                state.camera.project(&target, w, h),
            ) {
                let shift = ui.input(|i| i.modifiers.shift);
                ui_state.dragging_target =
                    shift || (to_pixel(pointer) - marker).norm() < GRAB_RADIUS_PX;
            }
        }
    }
    if response.double_clicked() {
        requests.fit = true;
    }
    let multi_touch = ui.input(egui::InputState::multi_touch);
    if let Some(touch) = multi_touch {
        // Two fingers: pan and pinch.
        let d = touch.translation_delta;
        let scale = state.camera.distance_m * 0.0015;
        state
            .camera
            .pan(-f64::from(d.x) * scale, f64::from(d.y) * scale);
        if touch.zoom_delta > 0.0 {
            state.zoom_view(1.0 / f64::from(touch.zoom_delta));
        }
    } else if response.dragged_by(egui::PointerButton::Primary) {
        if ui_state.dragging_target {
            if let Some(pointer) = response.interact_pointer_pos() {
                state.drag_target_to_pixel(to_pixel(pointer), w, h);
            }
        } else {
            let d = response.drag_delta();
            state
                .camera
                .orbit(-f64::from(d.x) * 0.01, f64::from(d.y) * 0.01);
        }
    } else if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
    {
        let d = response.drag_delta();
        let scale = state.camera.distance_m * 0.0015;
        state
            .camera
            .pan(-f64::from(d.x) * scale, f64::from(d.y) * scale);
    }
    if response.hovered() && multi_touch.is_none() {
        let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        if scroll != 0.0 {
            state.zoom_view((-f64::from(scroll) * 0.002).exp());
        }
        if (zoom - 1.0).abs() > 1e-6 && zoom > 0.0 {
            state.zoom_view(1.0 / f64::from(zoom));
        }
    }
    super::reach_view::hover(ui, &response, rect, ppp, [w, h], state); // reachability value
    panel_toggle(ui, rect, ui_state);
    if state.mode == Mode::Ik {
        ui.painter().text(
            rect.left_top() + egui::vec2(8.0, 34.0),
            egui::Align2::LEFT_TOP,
            "Drag the cyan target marker (or shift-drag) to move the target",
            egui::FontId::proportional(13.0),
            Color32::from_gray(60),
        );
    }
}

/// The button at the 3D view's top left that hides or shows the side panel.
fn panel_toggle(ui: &mut egui::Ui, rect: egui::Rect, ui_state: &mut UiState) {
    let toggle = if ui_state.panel_hidden {
        "» panel"
    } else {
        "« panel"
    };
    let toggle_rect = egui::Rect::from_min_size(
        rect.left_top() + egui::vec2(6.0, 6.0),
        egui::vec2(72.0, 22.0),
    );
    if ui
        .put(toggle_rect, egui::Button::new(toggle))
        .on_hover_text("Show or hide the side panel (or drag its edge)")
        .clicked()
    {
        ui_state.panel_hidden = !ui_state.panel_hidden;
    }
}
