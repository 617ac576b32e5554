//! The goals one tick chooses from: the current branch's (exact, moved onto its workspace,
//! or held at a joint limit), and the nearest exact solution on any branch.

use std::f64::consts::PI;

use nalgebra::{IsometryMatrix3, Matrix5, Translation3, Vector3, Vector6};

use crate::arm::Arm;
use crate::arm::Joints;
use crate::fk::to_isometry;
use crate::ik::{
    Candidate, CandidateStatus, Candidates, Mode, PLANE_TOLERANCE, REFINED_TOLERANCE, Seeding,
};
use crate::vocabulary::JointSet;
use crate::vocabulary::{Branch, Shoulder};

/// Damped least-squares steps that bring the free joints as close as they can get when others
/// are held at a limit: a fixed number, so that a tick's work does not depend on the target.
const POLISH_STEPS: usize = 3;

/// How far inside the reachable annulus a clamped wrist point is put, relative to the reach:
/// enough for the closed form to solve it exactly, and it keeps the elbow's bend on its side
/// (about 1e-4 rad).
const REACH_INSET: f64 = 1e-9;

/// A goal for this tick.
#[derive(Debug, Clone, Copy)]
pub(super) struct Offer {
    pub q: Joints,
    pub branch: Branch,
    /// How far the target was moved onto the workspace (m).
    pub clamped: f64,
    /// Joints held at a limit.
    pub at_limits: JointSet,
    /// Weighted joint displacement from the last command (rad).
    pub displacement: f64,
}

/// The tracker's notion of a branch: the shoulder and the elbow's sign. The wrist sign is not
/// a choice: for a shoulder only one agrees with the target's approach.
pub(super) fn same_arm(a: Branch, b: Branch) -> bool {
    a.shoulder == b.shoulder && a.elbow_sign == b.elbow_sign
}

/// What the offers of one tick are computed from.
pub(super) struct Context<'a> {
    pub arm: &'a Arm,
    /// The target as given (for a refined arm's chain).
    pub original: &'a IsometryMatrix3<f64>,
    /// The angle the target's orientation was turned by into the family's plane (rad).
    pub turned: f64,
    /// The orientation is free: only the position counts.
    pub position_only: bool,
    /// The last command.
    pub prev: &'a Joints,
    /// The branch the tracker is on.
    pub branch: Branch,
    /// On the way to a branch just chosen: its solutions within the limits are followed as
    /// they are, not held at a limit on the near side.
    pub transition: bool,
}

impl Context<'_> {
    /// The current branch's offer for `target` (a pose of the family model's reach, its
    /// approach in the arm's plane) and the nearest exact solution within the limits of all.
    pub fn gather(&self, target: &IsometryMatrix3<f64>) -> (Option<Offer>, Option<Offer>) {
        let all = self.candidates(target, None);
        let nearest = all
            .candidates
            .iter()
            .filter(|c| c.status == CandidateStatus::Solution)
            .filter_map(|c| self.offer_of(c, 0.0))
            .min_by(|a, b| a.displacement.total_cmp(&b.displacement));
        let mine = match self.usable(&all).and_then(|c| self.follow(c, target, 0.0)) {
            Some(offer) => Some(offer),
            None if self.out_of_reach(&all) => self.clamped(target),
            None => None,
        };
        (mine, nearest)
    }

    /// The closed form of the family model; for a refined arm, candidates just out of its
    /// reach keep the joints of the nearest pose, as seeds for the file's chain.
    fn candidates(&self, target: &IsometryMatrix3<f64>, theta1: Option<f64>) -> Candidates {
        let seeding = if self.arm.refined().is_some() {
            Seeding::Seeds
        } else {
            Seeding::Exact
        };
        self.arm
            .closed_form(target, self.prev, Mode::Choose, seeding, theta1)
    }

    /// The current branch's candidate with joints: exact, within the limits or not; for a
    /// refined arm also one out of the family's reach by no more than twice the fit.
    fn usable<'c>(&self, all: &'c Candidates) -> Option<&'c Candidate> {
        let fit = self.arm.urdf_fit().map_or(0.0, |f| f.position_m);
        all.candidates.iter().find(|c| {
            same_arm(c.branch, self.branch)
                && c.q.is_some()
                && match c.status {
                    CandidateStatus::Solution | CandidateStatus::OutsideLimits { .. } => true,
                    CandidateStatus::OutOfReach { distance } => {
                        self.arm.refined().is_some() && distance <= 2.0 * fit + 1e-9
                    }
                    _ => false,
                }
        })
    }

    /// For a refined arm, `q` made exact on the file's chain: the target itself, or (when
    /// the chain cannot take its orientation, or it is free) its position with the nearest
    /// orientation. `None` when the chain does not reach it from `q`.
    ///
    /// The last command is tried first as the seed (a slow stream's target is a step away,
    /// on the same branch; near the base axis the family's facing can be off by degrees and
    /// its seed converge to another solution), then the family's joints.
    fn on_chain(&self, q: &Joints) -> Option<Joints> {
        let chain = self.arm.refined()?;
        let goal = to_isometry(self.original);
        let exact_only = !(self.position_only || self.turned > PLANE_TOLERANCE);
        let solve = |seed: &Joints| {
            let (q, dp, dr) = if exact_only {
                chain.refine(&goal, seed)
            } else {
                chain.refine_position_first(&goal, seed)
            };
            let converged = dp <= REFINED_TOLERANCE && (!exact_only || dr <= REFINED_TOLERANCE);
            converged.then(|| continuous(self.arm, &q, self.prev))
        };
        let near = |found: &Joints| (found - self.prev).amax() <= (q - self.prev).amax() + 1e-6;
        if !self.transition
            && let Some(found) = solve(self.prev).filter(near)
        {
            return Some(found);
        }
        solve(q).or_else(|| {
            // The chain cannot take the target's orientation: its position, nearest orientation.
            if exact_only {
                let (found, dp, _) = chain.refine_position_first(&goal, q);
                (dp <= REFINED_TOLERANCE).then(|| continuous(self.arm, &found, self.prev))
            } else {
                None
            }
        })
    }

    fn out_of_reach(&self, all: &Candidates) -> bool {
        all.candidates.iter().any(|c| {
            same_arm(c.branch, self.branch)
                && matches!(c.status, CandidateStatus::OutOfReach { .. })
        })
    }

    /// A solution within the limits as an offer, its joints as the closed form reduced them.
    fn offer_of(&self, c: &Candidate, clamped: f64) -> Option<Offer> {
        let q = c.q?;
        Some(Offer {
            q,
            branch: c.branch,
            clamped,
            at_limits: JointSet::EMPTY,
            displacement: self.displacement(&q),
        })
    }

    fn displacement(&self, q: &Joints) -> f64 {
        self.arm
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| j.weight * (q[i] - self.prev[i]).abs())
            .sum()
    }

    /// The current branch's candidate, each joint the turn nearest the last command (a roll
    /// past its limit is held there, not wrapped to the far side), held at the limits it
    /// passes.
    fn follow(&self, c: &Candidate, target: &IsometryMatrix3<f64>, clamped: f64) -> Option<Offer> {
        let q = c.q?;
        let q = if self.transition && c.status == CandidateStatus::Solution {
            q
        } else {
            continuous(self.arm, &q, self.prev)
        };
        // A refined arm's chain from the family's joints; where it does not converge, the
        // family's joints (a fit away) serve, unless they were only a seed out of its reach.
        let q = match (self.arm.refined(), clamped > 0.0) {
            (Some(_), false) => match self.on_chain(&q) {
                Some(exact) => exact,
                None if matches!(c.status, CandidateStatus::OutOfReach { .. }) => return None,
                None => q,
            },
            _ => q,
        };
        let outside = self.arm.limit_violations(&q);
        let (q, at_limits) = if outside.is_empty() {
            (q, outside)
        } else {
            hold_at_limits(self.arm, q, target)
        };
        Some(Offer {
            q,
            branch: c.branch,
            clamped,
            at_limits,
            displacement: self.displacement(&q),
        })
    }

    /// The target moved onto the current branch's workspace at its pitch: the wrist point
    /// put on the nearest point of the annulus the upper arm and forearm reach, the
    /// orientation kept, the facing direction of the target kept.
    fn clamped(&self, target: &IsometryMatrix3<f64>) -> Option<Offer> {
        let arm = self.arm;
        let f = arm.flange_in_base(target);
        let (r, p) = (*f.rotation.matrix(), f.translation.vector);
        let (c1f, s1f, _) = arm.facing(&r, &p, arm.thetas(self.prev)[0]);
        let (c1, s1) = match self.branch.shoulder {
            Shoulder::Front => (c1f, s1f),
            Shoulder::Back => (-c1f, -s1f),
        };
        let dh = arm.dh();
        let a = r.column(2);
        let (s234, c234) = (a.x * c1 + a.y * s1, -a.z);
        let radial = p.x * c1 + p.y * s1 - dh.a1;
        let height = p.z - dh.d1;
        let x = radial - dh.d5 * s234 - dh.a4 * c234;
        let z = height + dh.d5 * c234 - dh.a4 * s234;
        let (l_sum, l_diff) = (dh.a2 + dh.a3, (dh.a2 - dh.a3).abs());
        let rw = x.hypot(z);
        let inset = REACH_INSET * l_sum;
        let wanted = rw.clamp(l_diff + inset, l_sum - inset);
        let (ux, uz) = if rw > 1e-12 * l_sum {
            (x / rw, z / rw)
        } else {
            let th = arm.thetas(self.prev);
            (th[1].cos(), th[1].sin())
        };
        let (dx, dz) = (ux * wanted - x, uz * wanted - z);
        let moved = Vector3::new(c1 * dx, s1 * dx, dz);
        let flange = IsometryMatrix3::from_parts(Translation3::from(p + moved), f.rotation);
        let clamped_target = arm.in_root(arm.at_tool(flange));
        let all = self.candidates(&clamped_target, Some(s1f.atan2(c1f)));
        let c = self.usable(&all)?;
        self.follow(c, &clamped_target, moved.norm())
    }
}

/// Each joint of `q` moved by whole periods (a turn; a half turn of roll for a symmetric
/// tool) to the value nearest `prev`, limits or not.
pub(super) fn continuous(arm: &Arm, q: &Joints, prev: &Joints) -> Joints {
    let roll_period = if arm.spec().symmetric_tool {
        PI
    } else {
        2.0 * PI
    };
    Joints::from_fn(|i, _| {
        let period = if i == 4 { roll_period } else { 2.0 * PI };
        let d = prev[i] - q[i];
        if d.abs() <= 0.5 * period {
            q[i]
        } else {
            q[i] + (d / period).round() * period
        }
    })
}

/// `q` clamped to the limits, the other joints then brought as close to `target` as they
/// can get by a few damped least-squares steps (the position first: a radian of rotation
/// weighs a tenth of the arm's scale).
/// Returns the joints and those held at a limit.
pub(super) fn hold_at_limits(
    arm: &Arm,
    q: Joints,
    target: &IsometryMatrix3<f64>,
) -> (Joints, JointSet) {
    let (mut q, mut held) = clamp_to_limits(arm, &q);
    if held.iter().all(|i| i == 4) {
        // The roll turns about the approach only: held at its limit, the position and the
        // approach stay exact, and no other joint can make up for it.
        return (q, held);
    }
    // Position first: rotation errors weigh a tenth of the arm's scale per radian.
    let scale = 0.1 * arm.scale();
    let damping = (1e-3 * arm.scale()).powi(2);
    for _ in 0..POLISH_STEPS {
        let e = pose_error(target, &arm.fk_frame(&q), scale);
        let mut j = arm.jacobian(&q);
        for row in 3..6 {
            for col in 0..5 {
                j[(row, col)] *= scale;
            }
        }
        for col in held.iter() {
            j.column_mut(col).fill(0.0);
        }
        let jt = j.transpose();
        let a: Matrix5<f64> = jt * j + Matrix5::identity() * damping;
        let Some(chol) = a.cholesky() else { break };
        let dq = chol.solve(&(jt * e));
        if !dq.iter().all(|v| v.is_finite()) {
            break;
        }
        // A joint held once stays held for the tick (its column stays out).
        let (next, newly) = clamp_to_limits(arm, &(q + dq));
        q = next;
        for i in newly.iter() {
            held.insert(i);
        }
    }
    (q, held)
}

/// `q` within the limits, and the joints that had to be moved onto one.
pub(super) fn clamp_to_limits(arm: &Arm, q: &Joints) -> (Joints, JointSet) {
    let mut held = JointSet::EMPTY;
    let mut out = *q;
    for (i, j) in arm.joints().iter().enumerate() {
        if q[i] < j.lower {
            out[i] = j.lower;
            held.insert(i);
        } else if q[i] > j.upper {
            out[i] = j.upper;
            held.insert(i);
        }
    }
    (out, held)
}

/// The 6-vector from `at` to `target`: the position difference (m), then the rotation vector
/// (rad) times `scale` (m), both in the root frame.
pub(super) fn pose_error(
    target: &IsometryMatrix3<f64>,
    at: &IsometryMatrix3<f64>,
    scale: f64,
) -> Vector6<f64> {
    let dp = target.translation.vector - at.translation.vector;
    let dr = (target.rotation * at.rotation.inverse()).scaled_axis() * scale;
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}
