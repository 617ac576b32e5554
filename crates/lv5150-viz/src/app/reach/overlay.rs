//! The reachability overlay's state and logic, GUI-free: the map of the loaded arm (computed
//! or loaded from an `.npz`), its computation without freezing the viewer
//! ([`super::compute`]: on a background thread on the desktop, a block a frame on the
//! page), the slice shown, and what it adds to the scene. The panel is [`super::view`]; the
//! geometry and colours are [`super::slice`].

use std::sync::Arc;
use std::time::Duration;

use lv5150_kin::{Arm, ReachGrid, ReachabilityMap};
use nalgebra::{Point2, Point3, Vector3};

use super::compute::Incremental;
#[cfg(not(target_arch = "wasm32"))]
use super::compute::job;
use super::slice::{self, Picked};
use crate::camera::OrbitCamera;
use crate::color::Rgba;
use crate::scene::Scene;

/// The voxel edge offered first (mm): a map of the Lab-Volt in a few seconds.
#[cfg(not(target_arch = "wasm32"))]
pub const DEFAULT_RESOLUTION_MM: f64 = 20.0;
/// The voxel edge offered first on the page (mm): one thread, so coarser.
#[cfg(target_arch = "wasm32")]
pub const DEFAULT_RESOLUTION_MM: f64 = 25.0;
/// The approach angles offered first.
pub const DEFAULT_PITCHES: usize = 12;
/// IK solves (voxels × pitches) of one step on the page (whole rows, at least one): about
/// 1.5 ms natively on one loaded core for the Lab-Volt (its slowest rows).
pub const SOLVES_PER_STEP: usize = 1_000;
/// The time a frame spends on the map on the page (ms): steps are taken until it is used
/// up, so that the page keeps drawing while it computes, at any speed of the machine.
pub const FRAME_BUDGET_MS: f64 = 8.0;

/// Milliseconds from an arbitrary origin: `performance.now()` on the page (or the page's
/// `lv5150Clock()` where a test defines one), a monotonic clock elsewhere.
#[must_use]
pub fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        use wasm_bindgen::JsCast as _;
        let global = js_sys::global();
        let get = |o: &wasm_bindgen::JsValue, k: &str| js_sys::Reflect::get(o, &k.into()).ok();
        let call = |this: &wasm_bindgen::JsValue, f: Option<wasm_bindgen::JsValue>| {
            f.and_then(|f| f.dyn_into::<js_sys::Function>().ok())
                .and_then(|f| f.call0(this).ok())
                .and_then(|v| v.as_f64())
        };
        let hook = call(&global, get(&global, "lv5150Clock"));
        hook.or_else(|| {
            let perf = get(&global, "performance")?;
            call(&perf, get(&perf, "now"))
        })
        .unwrap_or(0.0)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
        START
            .get_or_init(std::time::Instant::now)
            .elapsed()
            .as_secs_f64()
            * 1e3
    }
}

/// A map being computed.
#[derive(Clone, Debug)]
enum Computing {
    /// On a thread (the desktop); shared so that the state stays cheap to clone.
    #[cfg(not(target_arch = "wasm32"))]
    Thread(Arc<job::Job>),
    /// A block a frame (the page; anywhere through [`ReachOverlay::start_in_frames`]).
    Frames(Box<Incremental>),
}

/// Which slice of the map is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SliceView {
    /// The plane normal to an axis (0 = x, 1 = y, 2 = z).
    Plane(usize),
    /// No plane: every reached voxel (thinned to [`slice::MAX_CLOUD_POINTS`]) as a point.
    Cloud,
}

/// The overlay: settings, the map, the computation, the slice.
#[derive(Clone, Debug)]
pub struct ReachOverlay {
    /// The voxel edge asked for (mm).
    pub resolution_mm: f64,
    /// The approach angles asked for.
    pub pitches: usize,
    /// The map drawn, if any.
    pub map: Option<Arc<ReachabilityMap>>,
    /// Where the map came from ("computed", a file name).
    pub source: String,
    /// Drawn in the 3D view.
    pub visible: bool,
    /// The slice drawn.
    pub view: SliceView,
    /// The slice plane's position along its axis (m, root frame).
    pub position_m: f64,
    /// The last failure (a file that is not a map, a grid refused).
    pub error: Option<String>,
    /// The path typed for loading an `.npz`.
    pub npz_path: String,
    /// The slice's voxel under the cursor this frame.
    pub hovered: Option<Picked>,
    /// The shoulder (on the base axis, at shoulder height): where a new slice starts.
    shoulder_m: Vector3<f64>,
    computing: Option<Computing>,
    /// The clock the frames' budget is measured on ([`now_ms`]; a test's own).
    pub clock: fn() -> f64,
    /// IK solves the last [`ReachOverlay::tick`] computed on the page.
    pub last_tick_solves: usize,
}

impl ReachOverlay {
    /// No map yet, for `arm`: the default settings, the slice the vertical plane y through
    /// the base axis.
    #[must_use]
    pub fn new(arm: &Arm) -> Self {
        let (lower, upper) = arm.reach_bounds();
        let shoulder_m = (lower + upper) / 2.0;
        Self {
            resolution_mm: DEFAULT_RESOLUTION_MM,
            pitches: DEFAULT_PITCHES,
            map: None,
            source: String::new(),
            visible: true,
            view: SliceView::Plane(1),
            position_m: shoulder_m.y,
            error: None,
            npz_path: String::new(),
            hovered: None,
            shoulder_m,
            computing: None,
            clock: now_ms,
            last_tick_solves: 0,
        }
    }

    /// Starts computing the map of `arm` over [`Arm::reach_bounds`] at the settings
    /// (replacing a computation under way): on a thread on the desktop, a block a frame on
    /// the page. A grid refused is kept in [`ReachOverlay::error`].
    pub fn start(&mut self, arm: &Arm) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(grid) = self.grid(arm) {
            let job = job::Job::start(arm.clone(), grid);
            self.computing = Some(Computing::Thread(Arc::new(job)));
        }
        #[cfg(target_arch = "wasm32")]
        self.start_in_frames(arm);
    }

    /// Starts computing as the page does: [`SOLVES_PER_STEP`] a step, steps for [`FRAME_BUDGET_MS`] a [`ReachOverlay::tick`].
    pub fn start_in_frames(&mut self, arm: &Arm) {
        if let Some(grid) = self.grid(arm) {
            self.computing = Some(Computing::Frames(Box::new(Incremental::new(grid))));
        }
    }

    /// The grid of the settings (a computation under way stopped), or `None` with the reason
    /// in [`ReachOverlay::error`].
    fn grid(&mut self, arm: &Arm) -> Option<ReachGrid> {
        self.computing = None;
        let (lower, upper) = arm.reach_bounds();
        let grid = ReachGrid::new(lower, upper, self.resolution_mm * 1e-3, self.pitches, false);
        self.error = grid.as_ref().err().map(ToString::to_string);
        grid.ok()
    }

    /// Stops a computation under way (its voxels are lost).
    pub fn cancel(&mut self) {
        self.computing = None;
    }

    /// The voxels done and the total while a map is computed.
    #[must_use]
    pub fn progress(&self) -> Option<(usize, usize)> {
        match self.computing.as_ref()? {
            #[cfg(not(target_arch = "wasm32"))]
            Computing::Thread(job) => Some(job.progress()),
            Computing::Frames(run) => Some(run.progress()),
        }
    }

    /// Shows `map` (from `source`), the slice back through the shoulder.
    pub fn set_map(&mut self, map: ReachabilityMap, source: String) {
        self.computing = None;
        self.error = None;
        self.map = Some(Arc::new(map));
        self.source = source;
        self.visible = true;
        self.reset_position();
    }

    /// The slice plane back through the shoulder along its axis.
    pub fn reset_position(&mut self) {
        if let SliceView::Plane(axis) = self.view {
            self.position_m = self.shoulder_m[axis];
        }
    }

    /// Advances a computation: on the page a frame's block, on the desktop a look at the
    /// thread. Returns how soon the next frame should come while it runs (`None`: idle).
    pub fn tick(&mut self, arm: &Arm) -> Option<Duration> {
        let finished: Result<ReachabilityMap, String> = match self.computing.as_mut()? {
            #[cfg(not(target_arch = "wasm32"))]
            Computing::Thread(job) => match job.take() {
                None => return Some(Duration::from_millis(100)),
                Some(outcome) => outcome,
            },
            Computing::Frames(run) => {
                let pitches = run.grid().pitches.max(1);
                let (start, before) = ((self.clock)(), run.progress().0);
                let stepped = loop {
                    match run.step(arm, SOLVES_PER_STEP / pitches) {
                        Ok(false) if (self.clock)() - start < FRAME_BUDGET_MS => {}
                        other => break other,
                    }
                };
                self.last_tick_solves = (run.progress().0 - before) * pitches;
                match stepped {
                    Ok(false) => return Some(Duration::ZERO),
                    Ok(true) => match self.computing.take() {
                        Some(Computing::Frames(run)) => Ok(run.finish()),
                        _ => return None,
                    },
                    Err(e) => Err(e.to_string()),
                }
            }
        };
        match finished {
            Ok(map) => self.set_map(map, "computed".into()),
            Err(e) => {
                self.computing = None;
                self.error = Some(e);
            }
        }
        None
    }

    /// The slice layer drawn (along the plane's axis), when a plane of a map is drawn.
    #[must_use]
    pub fn layer(&self) -> Option<(usize, usize)> {
        match (self.map.as_deref(), self.view) {
            (Some(map), SliceView::Plane(axis)) => {
                Some((axis, slice::layer_at(map, axis, self.position_m)))
            }
            _ => None,
        }
    }

    /// Adds the visible overlay to `scene`: the slice's squares and its outline, or the
    /// cloud facing `camera`.
    pub fn add_to_scene(&self, scene: &mut Scene, camera: &OrbitCamera) {
        let (Some(map), true) = (self.map.as_deref(), self.visible) else {
            return;
        };
        let Some((axis, layer)) = self.layer() else {
            scene
                .squares
                .extend(slice::cloud_squares(map, &camera.basis_in_world()));
            return;
        };
        scene.squares.extend(slice::slice_squares(map, axis, layer));
        // The plane's outline over the whole map, so that an empty slice shows where it is.
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let corner = |a: usize, b: usize| {
            let mut p = map.origin;
            p[axis] = slice::layer_centre_m(map, axis, layer);
            p[u] += (a * map.shape[u]) as f64 * map.resolution;
            p[v] += (b * map.shape[v]) as f64 * map.resolution;
            Point3::from(p)
        };
        let outline = [
            corner(0, 0),
            corner(1, 0),
            corner(1, 1),
            corner(0, 1),
            corner(0, 0),
        ];
        scene.add_polyline(&outline, Rgba::opaque(0.55, 0.2, 0.35));
    }

    /// The voxel under a pixel of a view of `size_px` (the slice plane met by the pixel's
    /// ray), when a plane of a map is drawn.
    #[must_use]
    pub fn pick(
        &self,
        camera: &OrbitCamera,
        pixel: &Point2<f64>,
        size_px: [u32; 2],
    ) -> Option<Picked> {
        let map = self.map.as_deref().filter(|_| self.visible)?;
        let (axis, layer) = self.layer()?;
        let (origin, direction) = camera.ray_through_pixel(pixel, size_px[0], size_px[1]);
        slice::pick(map, axis, layer, &origin, &direction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_thread_computes_the_map_and_the_slice_draws_it() {
        let arm = Arm::lab_volt_5150();
        let mut overlay = ReachOverlay::new(&arm);
        overlay.resolution_mm = 60.0;
        overlay.pitches = 6;
        overlay.start(&arm);
        assert!(overlay.progress().is_some());
        let started = std::time::Instant::now();
        while overlay.tick(&arm).is_some() {
            assert!(started.elapsed().as_secs() < 60, "the map never came");
            std::thread::sleep(Duration::from_millis(5));
        }
        assert_eq!(overlay.error, None);
        let map = overlay.map.clone().unwrap();
        assert_eq!(*map, arm.reachability_map(0.06, 6, false, None).unwrap());
        // The default slice: the plane y through the shoulder; its squares are in it.
        let (axis, layer) = overlay.layer().unwrap();
        assert_eq!(axis, 1);
        let mut scene = Scene::new();
        overlay.add_to_scene(
            &mut scene,
            &OrbitCamera::preset(crate::camera::ViewPreset::Iso, Point3::origin(), 1.0),
        );
        let y = slice::layer_centre_m(&map, 1, layer);
        assert!(!scene.squares.is_empty());
        assert!(
            scene
                .squares
                .iter()
                .all(|s| (s.centre_in_world_m.y - y).abs() < 1e-12)
        );
        assert_eq!(scene.lines.len(), 4);
        overlay.visible = false;
        let mut hidden = Scene::new();
        overlay.add_to_scene(
            &mut hidden,
            &OrbitCamera::preset(crate::camera::ViewPreset::Iso, Point3::origin(), 1.0),
        );
        assert!(hidden.squares.is_empty() && hidden.lines.is_empty());
    }

    thread_local!(static FAKE_MS: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) });

    /// A clock that advances 3 ms each time it is read: a step "takes" 3 ms.
    fn fake_clock() -> f64 {
        FAKE_MS.with(|t| {
            t.set(t.get() + 3.0);
            t.get()
        })
    }

    /// The page's way, natively: steps a tick until the frame's budget is spent (three
    /// steps of 3 ms for 8 ms), the next frame asked for at once, the same map as the whole
    /// at the end.
    #[test]
    fn a_frame_computes_steps_until_its_budget_is_spent() {
        let arm = Arm::lab_volt_5150();
        let mut overlay = ReachOverlay::new(&arm);
        overlay.resolution_mm = 60.0;
        overlay.pitches = 6;
        overlay.clock = fake_clock;
        overlay.start_in_frames(&arm);
        let total = overlay.progress().map(|p| p.1);
        let (mut frames, mut done) = (0, 0);
        let step_voxels = SOLVES_PER_STEP / 6; // 166: 9 rows of 17 voxels (153)
        while let Some(delay) = overlay.tick(&arm) {
            assert_eq!(delay, Duration::ZERO);
            let (now, _) = overlay.progress().unwrap();
            assert_eq!(overlay.last_tick_solves, (now - done) * 6);
            // Three steps of whole rows within one x layer of 17 × 17 voxels: 9, 8, then
            // a layer's first 9 rows again.
            assert!(now - done <= 3 * step_voxels, "{}", now - done);
            assert!(
                now - done >= 2 * 17,
                "{} voxels: more than one step",
                now - done
            );
            done = now;
            frames += 1;
        }
        let map = overlay.map.clone().unwrap();
        assert_eq!(total, Some(map.fractions.len()));
        assert_eq!(map.shape, [17; 3]);
        // 17 layers, each two steps (9 + 8 rows); three steps a frame: ⌈34 / 3⌉ = 12 frames,
        // the last one finishing (not counted as a frame still computing).
        assert_eq!(frames, 11);
        assert_eq!(*map, arm.reachability_map(0.06, 6, false, None).unwrap());
        assert_eq!(overlay.source, "computed");
    }

    #[test]
    fn a_bad_resolution_is_explained_and_nothing_runs() {
        let arm = Arm::lab_volt_5150();
        let mut overlay = ReachOverlay::new(&arm);
        overlay.resolution_mm = 0.0;
        overlay.start(&arm);
        assert!(overlay.progress().is_none());
        assert!(
            overlay
                .error
                .as_deref()
                .is_some_and(|e| e.contains("resolution"))
        );
    }
}
