//! The IK target: as a person enters it ([`TargetInput`]), moved by a drag or a Table 2
//! case, and solved into the eight candidates ([`IkView`]).

use std::f64::consts::TAU;

use lv5150_kin::{
    Arm, CandidateStatus, Candidates, IkError, Joints, Xyzpr, joints_from_deg, paper,
};
use nalgebra::{Isometry3, Vector3};

use super::{AppState, Mode};

/// A target as a person enters it: millimetres and degrees, 5-DOF task space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetInput {
    /// Tool point (mm), root frame.
    pub xyz_mm: [f64; 3],
    /// Approach pitch above the horizontal (deg).
    pub pitch_deg: f64,
    /// Roll about the approach (deg).
    pub roll_deg: f64,
}

impl TargetInput {
    /// As the kinematics' type.
    #[must_use]
    pub fn to_xyzpr(&self) -> Xyzpr {
        Xyzpr::from_mm_deg(self.xyz_mm, self.pitch_deg, self.roll_deg)
    }

    /// From the kinematics' type.
    #[must_use]
    pub fn from_xyzpr(x: &Xyzpr) -> Self {
        Self {
            xyz_mm: [x.position.x * 1e3, x.position.y * 1e3, x.position.z * 1e3],
            pitch_deg: x.pitch.to_degrees(),
            roll_deg: x.roll.to_degrees(),
        }
    }
}

/// The result of solving the current target.
#[derive(Clone, Debug)]
pub struct IkView {
    /// The target pose solved for (after any projection).
    pub pose: Isometry3<f64>,
    /// All eight candidates.
    pub candidates: Candidates,
    /// The paper's choice, if any candidate is a solution.
    pub chosen: Option<usize>,
    /// Why there is no solution (or `None`).
    pub failure: Option<String>,
    /// How far the orientation was turned to make it reachable (rad); 0 when not projected.
    pub projected_rad: f64,
}

impl AppState {
    /// Solves the current target from the current configuration, updating [`AppState::ik`].
    pub fn solve(&mut self) {
        let current = self.q();
        match self.solve_inner(&current) {
            Ok(view) => self.ik = Some(view),
            Err(e) => {
                // Only invalid input ends up here (non-finite numbers).
                self.ik = None;
                self.post_error(format!("Cannot solve the target: {e}"));
            }
        }
        self.replan();
    }

    /// Sets the target and solves it.
    pub fn set_target(&mut self, target: TargetInput) {
        self.target = target;
        self.picked = None;
        self.solve();
    }

    /// Picks candidate `i` instead of the paper's choice (`None` returns to the choice).
    pub fn pick(&mut self, i: Option<usize>) {
        self.picked = i;
        self.replan();
    }

    fn solve_inner(&self, current: &Joints) -> Result<IkView, IkError> {
        let (pose, projected_rad) = match (&self.fixed_target_pose, self.keep_world_orientation) {
            (Some(fixed), true) => {
                let mut wanted = *fixed;
                wanted.translation.vector = self.target.to_xyzpr().position;
                self.arm.nearest_reachable(&wanted)?
            }
            _ => (
                self.arm.pose_from_xyzpr(&self.target.to_xyzpr(), current)?,
                0.0,
            ),
        };
        let candidates = self.arm.ik_candidates(&pose, current)?;
        let best = candidates.best();
        let failure = match best {
            Some(_) => None,
            None => Some(candidates.failure().to_string()),
        };
        Ok(IkView {
            pose,
            chosen: best.map(|b| b.index),
            failure,
            candidates,
            projected_rad,
        })
    }

    /// Loads a Table 2 case (1 to 4): its joints in FK mode, its pose as the IK target.
    pub fn load_table2(&mut self, case: usize) {
        let Some(c) = paper::TABLE_2.get(case.wrapping_sub(1)) else {
            return;
        };
        if !self.is_lab_volt {
            self.status = "Table 2 is the Lab-Volt 5150's; this arm has other kinematics".into();
            return;
        }
        let q = joints_from_deg(c.joints_deg);
        self.animation = None;
        self.picked = None;
        self.target = TargetInput::from_xyzpr(&self.arm.fk_xyzpr(&q));
        if self.mode == Mode::Fk {
            self.joints_deg = c.joints_deg;
        }
        if self.mode == Mode::Teleop {
            // The arm follows to the case at its joint speeds.
            self.teleop.target = self.arm.fk(&q);
        }
        self.solve();
        self.status = format!("Table 2, case {}", c.case);
    }

    /// Where the target being dragged is (root frame, m): the Teleop target in Teleop mode,
    /// else the IK target.
    #[must_use]
    pub fn drag_handle(&self) -> Vector3<f64> {
        if self.mode == Mode::Teleop {
            self.teleop.target.translation.vector
        } else {
            self.target.to_xyzpr().position
        }
    }

    /// Moves the target (the IK target, or in Teleop mode the Teleop target) so that it lies
    /// on the ray from the camera through a pixel, at the depth it had (the drag plane faces
    /// the camera). `width`/`height` are the view's size.
    pub fn drag_target_to_pixel(&mut self, pixel: nalgebra::Point2<f64>, width: u32, height: u32) {
        let old = self.drag_handle();
        let forward = self.camera.basis_in_world().forward_in_world.into_inner();
        let (origin, direction) = self.camera.ray_through_pixel(&pixel, width, height);
        let denom = direction.dot(&forward);
        if denom.abs() < 1e-9 {
            return;
        }
        let t = (old - origin.coords).dot(&forward) / denom;
        if !(t.is_finite() && t > 0.0) {
            return;
        }
        let p = origin + direction.into_inner() * t;
        if self.mode == Mode::Teleop {
            self.set_teleop_position(&p.coords); // the tracker follows at the next frame
            return;
        }
        let mut target = self.target;
        target.xyz_mm = [p.x * 1e3, p.y * 1e3, p.z * 1e3];
        self.target = target;
        self.picked = None;
        self.solve();
    }

    /// The status of candidate `i` as a short text with details.
    #[must_use]
    pub fn describe_status(status: &CandidateStatus) -> String {
        match status {
            CandidateStatus::OutOfReach { distance } => {
                format!("out of reach by {:.1} mm", distance * 1e3)
            }
            CandidateStatus::OutsideLimits { joints } => {
                let list: Vec<String> = joints.iter().map(|j| format!("q{}", j + 1)).collect();
                format!("outside limits ({})", list.join(", "))
            }
            other => other.name().replace('_', " "),
        }
    }
}

/// `q` with each joint turned by whole turns into its limits where that is possible, else to
/// the turn nearest them: the same pose, with the values a person expects to read (not
/// q3 = 211.28° for a joint whose range is −180°…180°).
#[must_use]
pub fn within_limits_representative(arm: &Arm, q: &Joints) -> Joints {
    let mut out = *q;
    for (k, joint) in arm.joints().iter().enumerate() {
        let v = q[k];
        if !v.is_finite() || joint.within_limits(v) {
            continue;
        }
        let distance = |x: f64| (joint.lower - x).max(x - joint.upper).max(0.0);
        let middle = 0.5 * (joint.lower + joint.upper);
        let turns = ((middle - v) / TAU).round();
        out[k] = [turns - 1.0, turns, turns + 1.0]
            .into_iter()
            .map(|t| v + t * TAU)
            .min_by(|a, b| distance(*a).total_cmp(&distance(*b)))
            .unwrap_or(v);
    }
    out
}
