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
/// IK solves (voxels × pitches) a frame computes on the page: at most 17 ms natively on one
/// loaded core for the Lab-Volt (its slowest rows), so that the page keeps drawing while it
/// computes.
pub const SOLVES_PER_FRAME: usize = 12_000;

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

    /// Starts computing as the page does, [`SOLVES_PER_FRAME`] a [`ReachOverlay::tick`].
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
                let budget = SOLVES_PER_FRAME / run.grid().pitches.max(1);
                match run.step(arm, budget) {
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

    /// The page's way, natively: a block a tick, the next frame asked for at once, the same
    /// map as the whole at the end.
    #[test]
    fn a_block_a_frame_gives_the_whole_map() {
        let arm = Arm::lab_volt_5150();
        let mut overlay = ReachOverlay::new(&arm);
        overlay.resolution_mm = 60.0;
        overlay.pitches = 6;
        overlay.start_in_frames(&arm);
        let total = overlay.progress().map(|p| p.1);
        let mut frames = 0;
        let mut done = 0;
        while let Some(delay) = overlay.tick(&arm) {
            assert_eq!(delay, Duration::ZERO);
            let (now, _) = overlay.progress().unwrap();
            assert!(now > done, "every frame computes something");
            // A frame's block: whole rows, at most SOLVES_PER_FRAME / pitches voxels.
            assert!(now - done <= SOLVES_PER_FRAME / 6 + 20, "{}", now - done);
            done = now;
            frames += 1;
        }
        assert_eq!(overlay.progress(), None);
        let map = overlay.map.clone().unwrap();
        // 17 x layers of 17 × 17 voxels: a layer a frame (within the budget of 2000).
        assert_eq!(total, Some(map.fractions.len()));
        assert_eq!((frames, map.shape), (16, [17; 3]));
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
