//! The reachability overlay's script API (`window.lv5150.reach`, `reachProgress` in
//! `web/main.js`): the panel's "compute the map" with its settings, and its progress.

use wasm_bindgen::prelude::*;

use super::entry::WebViewer;
use super::js::js_error;

#[wasm_bindgen]
impl WebViewer {
    /// Starts computing the loaded arm's reachability map a block a frame, with voxels of
    /// `resolution_mm` and `pitches` approach angles (as the panel's button does).
    ///
    /// # Errors
    /// For a resolution outside 5 to 100 mm or pitches not a whole number from 1 to 72 (the
    /// panel's ranges).
    pub fn reach(&mut self, resolution_mm: f64, pitches: f64) -> Result<(), JsValue> {
        if !(5.0..=100.0).contains(&resolution_mm) {
            return Err(js_error(format!(
                "reach: the voxel edge {resolution_mm} mm must be from 5 to 100 mm"
            )));
        }
        let Some(pitches) = (1..=72_usize).find(|&p| (p as f64 - pitches).abs() < f64::EPSILON)
        else {
            return Err(js_error(format!(
                "reach: {pitches} approach angles: expected a whole number from 1 to 72"
            )));
        };
        self.state.reach.resolution_mm = resolution_mm;
        self.state.reach.pitches = pitches;
        self.state.reach.start(&self.state.arm);
        match self.state.reach.error.clone() {
            Some(e) => Err(js_error(format!("reach: {e}"))),
            None => Ok(()),
        }
    }

    /// `[voxels done, voxels in all, voxels of the map shown, IK solves of the last frame]`
    /// (the first two 0 when nothing is being computed, the third 0 without a map). A frame
    /// takes steps of [`SOLVES_PER_STEP`] until [`FRAME_BUDGET_MS`] of `performance.now()`
    /// (or of the page's `lv5150Clock()`, a test's clock) are spent.
    ///
    /// [`SOLVES_PER_STEP`]: crate::app::reach_overlay::SOLVES_PER_STEP
    /// [`FRAME_BUDGET_MS`]: crate::app::reach_overlay::FRAME_BUDGET_MS
    #[must_use]
    pub fn reach_progress(&self) -> Vec<f64> {
        let (done, total) = self.state.reach.progress().unwrap_or((0, 0));
        let shown = self
            .state
            .reach
            .map
            .as_ref()
            .map_or(0, |m| m.fractions.len());
        let solves = self.state.reach.last_tick_solves;
        vec![done as f64, total as f64, shown as f64, solves as f64]
    }
}
