//! The viewer's UI run headless (an egui context, no window, no GPU), frame by frame, with
//! what each frame drew; and the WidowX-250 of `../shared/robots/` to run it on.

use std::path::PathBuf;

use lv5150_kin::Arm;
use lv5150_viz::app::state::AppState;
use lv5150_viz::app::ui::{self, UiRequests, UiState};

/// The WidowX-250 of `../shared/robots/`, or `None` when absent and `LV5150_SKIP_ROBOTS=1`.
pub(crate) fn wx250_path() -> Option<PathBuf> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/robots/wx250/wx250.urdf");
    if path.is_file() {
        return Some(path);
    }
    assert!(
        std::env::var("LV5150_SKIP_ROBOTS").is_ok_and(|v| v == "1"),
        "{} is absent (set LV5150_SKIP_ROBOTS=1 to skip)",
        path.display()
    );
    None
}

pub(crate) fn wx250_state() -> Option<AppState> {
    let path = wx250_path()?;
    let arm = Arm::from_urdf_file(&path, &lv5150_kin::urdf::UrdfOptions::default()).unwrap();
    Some(AppState::new(arm).unwrap())
}

/// The `<limit effort>` of each of the arm's joints, read from the file with urdf-rs (not
/// through the core's loader).
pub(crate) fn efforts_in_file(path: &std::path::Path, arm: &Arm) -> [f64; 5] {
    let robot = urdf_rs::read_file(path).unwrap();
    std::array::from_fn(|k| {
        let name = &arm.joints()[k].name;
        robot
            .joints
            .iter()
            .find(|j| &j.name == name)
            .map(|j| j.limit.effort)
            .unwrap()
    })
}

/// Runs the viewer's UI headless, frame by frame.
pub(crate) struct Harness {
    pub(crate) ctx: egui::Context,
    pub(crate) state: AppState,
    pub(crate) ui_state: UiState,
    pub(crate) time_s: f64,
    pub(crate) size: egui::Vec2,
}

/// What one frame drew and asked for.
pub(crate) struct Frame {
    pub(crate) texts: Vec<(String, egui::Rect)>,
    pub(crate) requests: UiRequests,
    pub(crate) repaint_delay: std::time::Duration,
}

impl Frame {
    pub(crate) fn all_text(&self) -> String {
        self.texts
            .iter()
            .map(|(t, _)| t.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }

    pub(crate) fn find(&self, needle: &str) -> Option<egui::Rect> {
        self.texts
            .iter()
            .find(|(t, _)| t.contains(needle))
            .map(|(_, r)| *r)
    }
}

pub(crate) fn collect_texts(shape: &egui::Shape, out: &mut Vec<(String, egui::Rect)>) {
    match shape {
        egui::Shape::Text(t) => {
            let rect = t.galley.rect.translate(t.pos.to_vec2());
            out.push((t.galley.text().to_owned(), rect));
        }
        egui::Shape::Vec(shapes) => {
            for s in shapes {
                collect_texts(s, out);
            }
        }
        _ => {}
    }
}

impl Harness {
    pub(crate) fn new(state: AppState, width: f32, height: f32) -> Self {
        let ctx = egui::Context::default();
        lv5150_viz::app::fonts::install(&ctx);
        Self {
            ctx,
            state,
            ui_state: UiState::default(),
            time_s: 0.0,
            size: egui::vec2(width, height),
        }
    }

    pub(crate) fn frame(&mut self, dt_s: f64, events: Vec<egui::Event>) -> Frame {
        self.time_s += dt_s;
        self.state.advance(dt_s);
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, self.size)),
            time: Some(self.time_s),
            events,
            ..egui::RawInput::default()
        };
        let mut requests = UiRequests::default();
        let (state, ui_state) = (&mut self.state, &mut self.ui_state);
        let mut output = self.ctx.run_ui(input, |ui| {
            requests = ui::show(ui, state, ui_state, None);
        });
        output.textures_delta.clear();
        let mut texts = Vec::new();
        for clipped in &output.shapes {
            collect_texts(&clipped.shape, &mut texts);
        }
        let repaint_delay = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(std::time::Duration::MAX, |v| v.repaint_delay);
        Frame {
            texts,
            requests,
            repaint_delay,
        }
    }

    /// A few frames so that egui's layout settles (first frames measure, later ones draw).
    pub(crate) fn settle(&mut self) -> Frame {
        for _ in 0..3 {
            self.frame(0.0, Vec::new());
        }
        self.frame(0.0, Vec::new())
    }

    pub(crate) fn click(&mut self, at: egui::Pos2) -> Frame {
        self.frame(0.0, vec![egui::Event::PointerMoved(at)]);
        let button = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        self.frame(0.0, vec![button(true)]);
        self.frame(0.05, vec![button(false)]);
        self.settle()
    }
}

pub(crate) const WX250_POSE_DEG: [f64; 5] = [0.0, 30.0, -30.0, 20.0, 0.0];
