//! IK exact to a file that the family fits only within a tolerance (CAD-rounded axes, a roll
//! axis a fraction of a millimetre off the arm's plane): the closed form on the nearest family
//! model gives the eight branches, and each is refined on the file's own chain by a few
//! Gauss–Newton steps, so every reported solution reproduces the target by the file's FK
//! within [`REFINED_TOLERANCE`].

use std::f64::consts::PI;

use nalgebra::{Isometry3, IsometryMatrix3};

use super::{Candidates, Mode, PLANE_TOLERANCE, REFINED_TOLERANCE, Reduced, Seeding};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::chain::SerialChain;
use crate::error::IkError;
use crate::fk::to_isometry;
use crate::ik::{CandidateStatus, IkOptions, Solution};
use crate::pose::Xyzpr;
use crate::vocabulary::JointSet;

/// How much farther (weighted rad) than the best refined solution a seed may be and still be
/// refined for the choice: refinement moves a seed by about the fit (a millimetre, a
/// milliradian) divided by a lever arm, far less than this.
const CHOICE_MARGIN: f64 = 0.05;

impl Arm {
    /// The candidates of an arm whose FK is a file's chain (see the module documentation).
    /// A target that no branch reaches, but whose nearest pose the chain reaches (the
    /// position kept) is within [`PLANE_TOLERANCE`] of it (a pose rounded to float32, turned
    /// by 1e-8 rad), is solved as that pose, the angle reported in
    /// [`Candidates::plane_angle`]: the door of the exact family's closed form.
    pub(crate) fn candidates_refined(
        &self,
        chain: &SerialChain,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
    ) -> Candidates {
        let all = self.candidates_refined_as_given(chain, target, current, mode);
        let converged = all.candidates.iter().any(|c| {
            matches!(
                c.status,
                CandidateStatus::Solution | CandidateStatus::OutsideLimits { .. }
            )
        });
        // (The family's plane angle says nothing here: near the base axis it is degrees for
        // poses the chain reaches exactly.)
        if converged {
            return all;
        }
        let Some(reached) = self.nearest_reachable_refined(chain, target, current) else {
            return all;
        };
        let turned = reached.rotation.angle_to(&target.rotation);
        let moved = (reached.translation.vector - target.translation.vector).norm();
        if !(turned <= PLANE_TOLERANCE && moved <= REFINED_TOLERANCE) {
            return all;
        }
        let mut again = self.candidates_refined_as_given(chain, &reached, current, mode);
        again.plane_angle = turned;
        again
    }

    /// [`Arm::candidates_refined`] of the target as given.
    fn candidates_refined_as_given(
        &self,
        chain: &SerialChain,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
    ) -> Candidates {
        // The closed form needs a pose of the family model: the target turned into its plane.
        let (seed_target, angle) = self.nearest_reachable_dh(target);
        let mut all = self.refine_pass(chain, target, &seed_target, current, mode, None);
        // Near the base axis the facing direction from the tool point is off by about the
        // fit over the distance: seed again from the wrist point and the approach.
        for hint in self.theta1_hints(target) {
            let (hinted, _) = self.approach_into_plane(target, hint);
            let other = self.refine_pass(chain, target, &hinted, current, mode, Some(hint));
            for (mine, theirs) in all.candidates.iter_mut().zip(other.candidates) {
                let exact = |c: &crate::ik::Candidate| {
                    matches!(
                        c.status,
                        CandidateStatus::Solution | CandidateStatus::OutsideLimits { .. }
                    )
                };
                let better = match (exact(mine), exact(&theirs)) {
                    (false, true) => true,
                    (true, true) => {
                        matches!(theirs.status, CandidateStatus::Solution)
                            && (!matches!(mine.status, CandidateStatus::Solution)
                                || theirs.displacement < mine.displacement)
                    }
                    _ => false,
                };
                if better {
                    *mine = theirs;
                }
            }
        }
        let converged = all.candidates.iter().any(|c| {
            matches!(
                c.status,
                CandidateStatus::Solution | CandidateStatus::OutsideLimits { .. }
            )
        });
        all.plane_angle = if converged { 0.0 } else { angle };
        all
    }

    /// Other facing directions to seed from when the family's flange point is within a few
    /// few tens of fits of the base axis: those of the wrist point and of the approach.
    fn theta1_hints(&self, target: &IsometryMatrix3<f64>) -> Vec<f64> {
        let fit = self.urdf_fit().map_or(0.0, |f| f.position_m);
        let f = self.flange_in_base(target);
        let p = f.translation.vector;
        if p.xy().norm() > 30.0 * fit {
            return Vec::new();
        }
        let a = f.rotation.matrix().column(2).into_owned();
        let w = p - a * self.dh().d5;
        let mut hints = Vec::new();
        for v in [w, a] {
            if v.xy().norm() > 1e-6 {
                let t = libm::atan2(v.y, v.x);
                hints.push(t);
                hints.push(if t > 0.0 { t - PI } else { t + PI });
            }
        }
        hints
    }

    /// One pass of the closed form (facing `theta1` when given) and the refinement.
    fn refine_pass(
        &self,
        chain: &SerialChain,
        target: &IsometryMatrix3<f64>,
        seed_target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
        theta1: Option<f64>,
    ) -> Candidates {
        let mut all = self.closed_form(seed_target, current, mode, Seeding::Seeds, theta1);
        let fit = self.urdf_fit().map_or(0.0, |f| f.position_m);
        let goal = to_isometry(target);
        // Nearest seeds first. For the choice alone, a seed farther than the best refined
        // solution by more than refinement can move it (the fit bounds that) is not refined.
        let mut order: [usize; 8] = std::array::from_fn(|i| i);
        order.sort_unstable_by(|&a, &b| {
            let key = |i: usize| {
                let c = &all.candidates[i];
                if c.q.is_some() {
                    c.displacement
                } else {
                    f64::INFINITY
                }
            };
            key(a).total_cmp(&key(b)).then(a.cmp(&b))
        });
        let mut best = f64::INFINITY;
        for index in order {
            let cand = &mut all.candidates[index];
            let Some(seed) = cand.q else { continue };
            match cand.status {
                CandidateStatus::Solution | CandidateStatus::OutsideLimits { .. } => {}
                CandidateStatus::OutOfReach { distance } if distance <= 2.0 * fit + 1e-9 => {}
                // A hinted facing puts the seed target a fit off the family's plane: its
                // candidates are near solutions, not exact ones.
                CandidateStatus::NotASolution
                    if theta1.is_some()
                        && cand.position_error <= 10.0 * fit + 1e-9
                        && cand.rotation_error <= 0.1 => {}
                _ => continue,
            }
            if mode == Mode::Choose && cand.displacement > best + CHOICE_MARGIN {
                cand.q = None;
                cand.status = CandidateStatus::NotASolution;
                continue;
            }
            let (refined, dp, dr) = chain.refine(&goal, &seed);
            let q = refined;
            cand.clamped = JointSet::EMPTY;
            cand.position_error = dp;
            cand.rotation_error = dr;
            if !(dp <= REFINED_TOLERANCE && dr <= REFINED_TOLERANCE) {
                if !matches!(cand.status, CandidateStatus::OutOfReach { .. }) {
                    cand.status = CandidateStatus::NotConverged;
                }
                continue;
            }
            let Reduced {
                mut q,
                mut outside,
                mut displacement,
                roll_flipped: mut flipped,
            } = self.reduce_to_limits(&q, current);
            if !outside.is_empty()
                && let Some(c) = self.clamp_onto_limits(&q, outside, current, flipped)
            {
                // The residual of the clamped joints, by the file's chain.
                let reached = chain.fk(&(refined + c.turned));
                cand.position_error = (reached.translation.vector - goal.translation.vector).norm();
                cand.rotation_error = reached.rotation.angle_to(&goal.rotation);
                cand.clamped = outside;
                (q, outside, displacement, flipped) =
                    (c.q, JointSet::EMPTY, c.displacement, c.flipped);
            }
            cand.q = Some(q);
            cand.displacement = displacement;
            cand.roll_flipped = flipped;
            cand.status = if outside.is_empty() {
                best = best.min(displacement);
                CandidateStatus::Solution
            } else {
                CandidateStatus::OutsideLimits { joints: outside }
            };
        }
        for cand in &mut all.candidates {
            if matches!(cand.status, CandidateStatus::OutOfReach { .. }) {
                cand.q = None;
            }
        }
        all
    }

    /// The nearest pose the file's chain reaches with the target's position, from the
    /// family's nearest reachable pose; `None` when no branch reaches the position.
    fn nearest_reachable_refined(
        &self,
        chain: &SerialChain,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
    ) -> Option<IsometryMatrix3<f64>> {
        let (seed_target, _) = self.nearest_reachable_dh(target);
        let seeds = self.closed_form(&seed_target, current, Mode::Choose, Seeding::Seeds, None);
        let goal = to_isometry(target);
        let fit = self.urdf_fit().map_or(0.0, |f| f.position_m);
        // Within the limits first, then the least rotation, then the least displacement.
        let mut best: Option<(bool, f64, f64, Joints)> = None;
        for cand in &seeds.candidates {
            let Some(seed) = cand.q else { continue };
            match cand.status {
                CandidateStatus::Solution | CandidateStatus::OutsideLimits { .. } => {}
                CandidateStatus::OutOfReach { distance } if distance <= 2.0 * fit + 1e-9 => {}
                _ => continue,
            }
            let (q, dp, dr) = chain.refine_position_first(&goal, &seed);
            if dp > REFINED_TOLERANCE {
                continue;
            }
            let reduced = self.reduce_to_limits(&q, current);
            let key = (!reduced.outside.is_empty(), dr, reduced.displacement);
            let better = best.is_none_or(|(o, r, d, _)| (key.0, key.1 + 1e-12, key.2) < (o, r, d));
            if better {
                best = Some((key.0, key.1, key.2, q));
            }
        }
        best.map(|(_, _, _, q)| self.fk_frame(&q))
    }

    /// [`Arm::nearest_reachable`] for any arm: the family's projection, or for a file's chain
    /// the nearest pose it reaches with the target's position.
    pub(crate) fn nearest_reachable_any(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
    ) -> (IsometryMatrix3<f64>, f64) {
        let (dh, angle) = self.nearest_reachable_dh(target);
        let Some(chain) = self.refined() else {
            return (dh, angle);
        };
        match self.nearest_reachable_refined(chain, target, current) {
            Some(reached) => {
                let turned = reached.rotation.angle_to(&target.rotation);
                (reached, turned)
            }
            None => (dh, angle),
        }
    }

    /// Solves the nearest reachable pose of `target` (the position kept).
    pub(crate) fn ik_nearest_frame(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
    ) -> Result<(Solution, Isometry3<f64>, f64), IkError> {
        let (reachable, angle) = self.nearest_reachable_any(target, current);
        let moved = (reachable.translation.vector - target.translation.vector).norm();
        if self.refined().is_some() && moved > REFINED_TOLERANCE {
            // The file's chain reaches no pose at the target's position from any seed: the
            // family's projection (about the flange) would move the tool point.
            return Err(IkError::NoExactSolution {
                position_error: moved,
                rotation_error: angle,
            });
        }
        let solution = self.choose(&reachable, current, IkOptions::default())?;
        Ok((solution, to_isometry(&reachable), angle))
    }

    /// [`Arm::ik_xyzpr`]: for a file's chain, the position exactly and the orientation
    /// nearest the pitch and roll asked (the file's roll axis need not lie in the plane the
    /// pitch is measured in).
    pub(crate) fn ik_xyzpr_any(
        &self,
        xyzpr: &Xyzpr,
        current: &Joints,
    ) -> Result<Solution, IkError> {
        let t = self.frame_from_xyzpr(xyzpr, current)?;
        if self.refined().is_some() {
            return self.ik_nearest_frame(&t, current).map(|(s, _, _)| s);
        }
        self.choose(&t, current, IkOptions::default())
    }
}
