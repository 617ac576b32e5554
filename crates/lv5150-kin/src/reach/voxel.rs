//! What one voxel answers: whether IK of a pitch solves ([`Arm::xyzpr_solves`]), the fraction
//! of the pitches at a voxel, a column of voxels on the IK lanes, and the out-of-reach
//! shortcuts that skip a voxel or a pitch without a solve.

use nalgebra::{IsometryMatrix3, Vector3};

use super::ReachGrid;
use crate::arm::Arm;
use crate::arm::Joints;
use crate::batch::ik_simd::{IkKernel, Lane};
use crate::batch::simd::LANES;
use crate::ik::IkOptions;
use crate::ik::Mode;
use crate::pose::Xyzpr;

impl Arm {
    /// Whether `ik_xyzpr` of `xyzpr` from `current` succeeds (`check_collisions` off: as on
    /// the arm without its collision model). Without the collision check, the candidates
    /// `ik_xyzpr` chooses from are enough: no error is built.
    pub(crate) fn xyzpr_solves(&self, xyzpr: &Xyzpr, current: &Joints, check: bool) -> bool {
        let Ok(t) = self.frame_from_xyzpr(xyzpr, current) else {
            return false;
        };
        let t = if self.refined().is_some() {
            self.nearest_reachable_any(&t, current).0
        } else {
            t
        };
        if check {
            let options = IkOptions {
                check_collisions: true,
            };
            return self.choose(&t, current, options).is_ok();
        }
        self.candidates_mode(&t, current, Mode::Choose)
            .solutions()
            .next()
            .is_some()
    }

    /// The fraction of `grid`'s pitches that solve at `centre`.
    pub(super) fn voxel_fraction(
        &self,
        grid: &ReachGrid,
        centre: Vector3<f64>,
        home: &Joints,
    ) -> f32 {
        let Some(plane) = self.reach_plane(&centre) else {
            return 0.0;
        };
        // The per-pitch shortcut needs the approach exactly at the pitch asked: not so for a
        // file's chain, whose IK turns the orientation to the nearest it reaches.
        let exact = self.refined().is_none();
        let solved = (0..grid.pitches)
            .filter(|&k| {
                let pitch = grid.pitch(k);
                if exact && plane.surely_out_of_reach(self, pitch) {
                    return false;
                }
                let x = Xyzpr::new(centre, pitch, 0.0);
                self.xyzpr_solves(&x, home, grid.check_collisions)
            })
            .count();
        fraction(solved, grid.pitches)
    }

    /// The fractions of a column of voxels (`centre(k)` for `k` in `0..col.len()`), as
    /// [`Arm::voxel_fraction`] of each without the collision check, for a closed-form arm:
    /// the pitches the shortcuts leave, of all the column's voxels, four at a time on the IK
    /// lanes; a lane the lanes leave undecided goes to the scalar [`Arm::xyzpr_solves`].
    pub(super) fn column_on_lanes(
        &self,
        grid: &ReachGrid,
        kernel: &IkKernel<'_>,
        centre: impl Fn(usize) -> Vector3<f64>,
        home: &Joints,
        col: &mut [f32],
    ) {
        let mut solved = vec![0usize; col.len()];
        // The voxel, the task pose and its flange in the DH base frame, of each pending lane.
        let mut pending: Vec<(usize, Xyzpr, IsometryMatrix3<f64>)> = Vec::with_capacity(LANES);
        let flush = |pending: &mut Vec<(usize, Xyzpr, IsometryMatrix3<f64>)>,
                     solved: &mut [usize]| {
            let Some(last) = pending.len().checked_sub(1) else {
                return;
            };
            let lanes: [Option<Lane>; LANES] = std::array::from_fn(|l| {
                Some(Lane {
                    flange: pending[l.min(last)].2,
                    current: *home,
                })
            });
            let found = kernel.solvable(&lanes);
            for (l, (k, x, _)) in pending.drain(..).enumerate() {
                let ok = found[l].unwrap_or_else(|| self.xyzpr_solves(&x, home, false));
                solved[k] += usize::from(ok);
            }
        };
        for k in 0..col.len() {
            let c = centre(k);
            let Some(plane) = self.reach_plane(&c) else {
                continue;
            };
            for p in 0..grid.pitches {
                let pitch = grid.pitch(p);
                if plane.surely_out_of_reach(self, pitch) {
                    continue;
                }
                let x = Xyzpr::new(c, pitch, 0.0);
                // As `xyzpr_solves`: a pose that cannot be built does not solve.
                let Ok(t) = self.frame_from_xyzpr(&x, home) else {
                    continue;
                };
                pending.push((k, x, self.flange_in_base(&t)));
                if pending.len() == LANES {
                    flush(&mut pending, &mut solved);
                }
            }
        }
        flush(&mut pending, &mut solved);
        for (f, &n) in col.iter_mut().zip(&solved) {
            *f = fraction(n, grid.pitches);
        }
    }

    /// Slack (m) of the out-of-reach shortcuts, whose point is the tool point of `ik_xyzpr`:
    /// a micron, the distance from the tool point to the flange (the flange is within it),
    /// and for a file's chain its fit (position, and rotation over the arm's size).
    pub(super) fn reach_margin(&self) -> f64 {
        let tool = self.spec().tool.translation.vector.norm();
        let fit = match (self.refined(), self.urdf_fit()) {
            (Some(_), Some(f)) => 2.0 * (f.position_m + f.rotation_rad * (self.scale() + tool)),
            _ => 0.0,
        };
        1e-6 + tool + fit
    }

    /// The flange point (root frame) in the arm's plane, or `None` when every IK candidate
    /// is out of reach by more than [`Arm::reach_margin`], whatever the approach and the
    /// facing direction.
    fn reach_plane(&self, centre: &Vector3<f64>) -> Option<PlanePoint> {
        let dh = self.dh();
        let p = self.spec().mount.inverse_transform_point(&(*centre).into());
        let plane = PlanePoint {
            ph: p.x.hypot(p.y),
            h: p.z - dh.d1,
            margin: self.reach_margin(),
        };
        let wrist = dh.a4.hypot(dh.d5);
        let (nearest, farthest) = plane.radial_range(dh.a1);
        let (l_sum, l_diff) = (dh.a2 + dh.a3, (dh.a2 - dh.a3).abs());
        let out = nearest.hypot(plane.h) - wrist > l_sum + plane.margin
            || farthest.hypot(plane.h) + wrist < l_diff - plane.margin;
        (!out).then_some(plane)
    }
}

/// `solved / pitches` as the map stores it.
fn fraction(solved: usize, pitches: usize) -> f32 {
    #[allow(clippy::cast_possible_truncation)] // a fraction from 0 to 1
    {
        (solved as f64 / pitches as f64) as f32
    }
}

/// A flange point in the arm's plane: its distance from the base axis and its height above
/// the shoulder (m), and the slack of the shortcuts.
#[derive(Debug, Clone, Copy)]
struct PlanePoint {
    ph: f64,
    h: f64,
    margin: f64,
}

impl PlanePoint {
    /// The smallest and largest |x| of a point whose radial coordinate of the closed form,
    /// in [−ph, ph] whichever way the arm faces, less `shift`, is x.
    fn radial_range(&self, shift: f64) -> (f64, f64) {
        let (lo, hi) = (-self.ph - shift, self.ph - shift);
        let nearest = if lo <= 0.0 && hi >= 0.0 {
            0.0
        } else {
            lo.abs().min(hi.abs())
        };
        (nearest, lo.abs().max(hi.abs()))
    }

    /// Whether every candidate of the approach at `pitch` (in the plane) has its wrist point
    /// out of the reach of the upper arm and forearm by more than the margin (eqs. 37–39,
    /// for both signs of S234 and any facing).
    fn surely_out_of_reach(&self, arm: &Arm, pitch: f64) -> bool {
        let dh = arm.dh();
        let (sp, cp) = pitch.sin_cos();
        let (c234, s234_abs) = (-sp, cp.abs());
        let (l_sum, l_diff) = (dh.a2 + dh.a3, (dh.a2 - dh.a3).abs());
        [-1.0, 1.0].iter().all(|omega| {
            let s234 = omega * s234_abs;
            let ox = dh.d5 * s234 + dh.a4 * c234;
            let oz = -dh.d5 * c234 + dh.a4 * s234;
            let (nearest, farthest) = self.radial_range(dh.a1 + ox);
            let z = self.h - oz;
            nearest.hypot(z) > l_sum + self.margin || farthest.hypot(z) < l_diff - self.margin
        })
    }
}
