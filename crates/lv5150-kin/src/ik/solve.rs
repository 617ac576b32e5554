//! The entry points: the eight candidates, the choice, and the collision marks; the one
//! dispatch (`candidates_mode`) to the closed form or the refinement on a file's chain.

use nalgebra::IsometryMatrix3;

use super::{
    Candidates, IkOptions, Mode, PLANE_TOLERANCE, ROTATION_TOLERANCE, Seeding, Solution,
    check_current,
};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::IkError;
use crate::pose::Target;

impl Arm {
    /// The paper's eight candidates for `target` (`base_from_tool`), each classified, with
    /// joint values reduced to the limits nearest `current`.
    ///
    /// The order is fixed (see [`Branch::of_index`](crate::vocabulary::Branch::of_index)): shoulder θ1 then θ1 + π (eqs. 28–29);
    /// within each, the two signs of S234 (eq. 35); within each, the two signs of S3
    /// (eq. 40). θ234 comes from the approach vector (`S234 = ±|a_xy|`, `C234 = −a_z`), never
    /// by dividing by C5 (eq. 34 fails at θ5 = ±90°); θ2 follows uniquely from eqs. (37)–(38).
    /// For a reachable pose at most four candidates are solutions; the others are recognised
    /// by FK and marked.
    ///
    /// ```
    /// use lv5150_kin::{Arm, CandidateStatus, joints_from_deg};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let q = joints_from_deg([64.65, 25.09, -103.5, 78.4, 0.0]); // Table 2, case 2
    /// let all = arm.ik_candidates(&arm.fk(&q), &arm.home())?;
    /// assert_eq!(all.candidates.len(), 8);
    /// assert!(all.solutions().any(|c| (c.q.unwrap() - q).amax() < 1e-9));
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] or [`IkError::InvalidCurrent`] for input that is not finite,
    /// not a rigid transform, or absurdly large. A pose that cannot be reached is no error
    /// here: its candidates say why.
    pub fn ik_candidates(
        &self,
        target: &impl Target,
        current: &Joints,
    ) -> Result<Candidates, IkError> {
        self.ik_candidates_with(target, current, IkOptions::default())
    }

    /// [`Arm::ik_candidates`] with options: with a collision model attached and
    /// `check_collisions`, every solution is checked and those that collide get the status
    /// [`CandidateStatus::Collision`](super::CandidateStatus::Collision).
    ///
    /// # Errors
    /// As [`Arm::ik_candidates`].
    pub fn ik_candidates_with(
        &self,
        target: &impl Target,
        current: &Joints,
        options: IkOptions,
    ) -> Result<Candidates, IkError> {
        let target = target.to_frame()?;
        check_current(current)?;
        let mut all = self.candidates_checked(&target, current);
        if options.check_collisions {
            self.mark_collisions(&mut all, false);
        }
        Ok(all)
    }

    /// Without the `collision` feature there is no collision model: nothing to mark.
    #[cfg(not(feature = "collision"))]
    #[allow(clippy::unused_self)] // no collision model without the feature: nothing to mark
    pub(crate) fn mark_collisions(&self, _all: &mut Candidates, _until_free: bool) {}

    /// Checks the solutions against the attached collision model, nearest first; with
    /// `until_free`, stops at the first that is free (enough for the choice).
    #[cfg(feature = "collision")]
    pub(crate) fn mark_collisions(&self, all: &mut Candidates, until_free: bool) {
        let Some(model) = self.collision.as_deref() else {
            return;
        };
        let mut order: Vec<usize> = all.solutions().map(|c| c.index).collect();
        order.sort_by(|&a, &b| {
            all.candidates[a]
                .displacement
                .total_cmp(&all.candidates[b].displacement)
                .then(a.cmp(&b))
        });
        for index in order {
            let Some(q) = all.candidates[index].q else {
                continue;
            };
            let report = model.check(self, &q);
            if report.is_colliding() {
                all.candidates[index].status = super::CandidateStatus::Collision {
                    pairs: report.colliding.len(),
                };
                all.collisions[index] = report.colliding;
            } else if until_free {
                return;
            }
        }
    }

    /// [`Arm::ik_candidates`] on a validated target.
    pub(crate) fn candidates_checked(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
    ) -> Candidates {
        self.candidates_mode(target, current, Mode::Classify)
    }

    /// Inverse kinematics, the paper's choice (Fig. 3): among the eight candidates, the
    /// solution within the joint limits with the least weighted sum of absolute joint
    /// displacements from `current`; ties go to the earlier candidate.
    ///
    /// ```
    /// use lv5150_kin::{Arm, joints_from_deg};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let target = arm.fk(&joints_from_deg([45.0, 19.12, -81.12, 62.01, 0.0]));
    /// let solution = arm.ik(&target, &arm.home())?;
    /// assert!((arm.fk(&solution.q).translation.vector - target.translation.vector).norm() < 1e-12);
    /// # Ok::<(), lv5150_kin::IkError>(())
    /// ```
    ///
    /// # Errors
    /// [`IkError::InvalidPose`] / [`IkError::InvalidCurrent`] for bad input;
    /// [`IkError::OutOfReach`] (by how much), [`IkError::OrientationUnreachable`] (the angle
    /// out of the arm's plane), or [`IkError::OutsideLimits`] (which joints of which solution)
    /// when nothing qualifies.
    pub fn ik(&self, target: &impl Target, current: &Joints) -> Result<Solution, IkError> {
        self.ik_with(target, current, IkOptions::default())
    }

    /// [`Arm::ik`] with options, for example without the collision check.
    ///
    /// # Errors
    /// As [`Arm::ik`], and [`IkError::Collision`] when every solution within the limits
    /// collides (with the pairs that block each).
    pub fn ik_with(
        &self,
        target: &impl Target,
        current: &Joints,
        options: IkOptions,
    ) -> Result<Solution, IkError> {
        let target = target.to_frame()?;
        check_current(current)?;
        self.choose(&target, current, options)
    }

    /// Candidates, the collision check as far as the choice needs it, and the choice.
    pub(crate) fn choose(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        options: IkOptions,
    ) -> Result<Solution, IkError> {
        let mut all = self.candidates_mode(target, current, Mode::Choose);
        if options.check_collisions {
            self.mark_collisions(&mut all, true);
        }
        all.best().ok_or_else(|| all.failure())
    }

    /// The candidates, all eight classified (`Classify`) or only those that can be chosen
    /// (`Choose`: the spurious wrist branches stay `NotASolution` without `q`). For an arm
    /// the family fits only within a tolerance, the closed form seeds a refinement on the
    /// file's chain.
    pub(crate) fn candidates_mode(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
    ) -> Candidates {
        if let Some(chain) = self.refined() {
            return self.candidates_refined(chain, target, current, mode);
        }
        let all = self.closed_form(target, current, mode, Seeding::Exact, None);
        if all.plane_angle > ROTATION_TOLERANCE && all.plane_angle <= PLANE_TOLERANCE {
            // Off the plane by no more than rounding at the door allows: solve the pose
            // turned into it, and report by how much.
            let (projected, angle) = self.nearest_reachable_dh(target);
            let mut again = self.closed_form(&projected, current, mode, Seeding::Exact, None);
            again.plane_angle = angle;
            return again;
        }
        all
    }
}
