//! A serial chain of five revolute joints with fixed transforms between them: the general
//! form of every arm of the family, and the exact kinematics of a URDF whose geometry the
//! family only approximates.
//!
//! `root_from_tool(q) = F0 · R(a0, q0) · F1 · R(a1, q1) · F2 · R(a2, q2) · F3 · R(a3, q3) · F4 ·
//! R(a4, q4) · F5`, with `R(a, q)` the rotation by `q` about the unit axis `a`.

use nalgebra::{Isometry3, Matrix5, Matrix6x5, Unit, UnitQuaternion, Vector3, Vector5, Vector6};

use crate::arm::Arm;
use crate::arm::Joints;

/// Five revolute joints with fixed transforms between them.
///
/// ```
/// use lv5150_kin::Arm;
///
/// // Every arm has one; for the DH preset it is built from the DH table.
/// let arm = Arm::lab_volt_5150();
/// let q = lv5150_kin::joints_from_deg([45.0, 24.0, -128.0, 104.0, 10.0]);
/// let d = arm.chain().fk(&q).translation.vector - arm.fk(&q).translation.vector;
/// assert!(d.norm() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SerialChain {
    /// The fixed transforms: `frames[0]` is `root_from_joint0` (joint 0 at zero), `frames[k]`
    /// for k = 1..=4 is `joint{k-1}_from_joint{k}`, `frames[5]` is `joint4_from_tool`.
    pub frames: [Isometry3<f64>; 6],
    /// The unit axis of each joint in its own joint frame.
    pub axes: [Unit<Vector3<f64>>; 5],
}

impl SerialChain {
    /// `root_from_joint_k` after joint k's rotation, for k = 0..=4, then `root_from_tool`.
    #[must_use]
    pub fn joint_frames(&self, q: &Joints) -> [Isometry3<f64>; 6] {
        let mut out = [Isometry3::identity(); 6];
        let mut t = Isometry3::identity();
        for k in 0..5 {
            t = t * self.frames[k] * UnitQuaternion::from_axis_angle(&self.axes[k], q[k]);
            out[k] = t;
        }
        out[5] = t * self.frames[5];
        out
    }

    /// `root_from_tool` at `q` (rad).
    #[must_use]
    pub fn fk(&self, q: &Joints) -> Isometry3<f64> {
        self.joint_frames(q)[5]
    }

    /// The geometric Jacobian (6×5) of the tool point in the root frame: linear rows first.
    #[must_use]
    pub fn jacobian(&self, q: &Joints) -> Matrix6x5<f64> {
        jacobian_of(&self.axes, &self.joint_frames(q))
    }

    /// Refines `seed` by Gauss–Newton steps on this chain towards `target` (`root_from_tool`).
    ///
    /// Returns the joints and the final position (m) and rotation (rad) errors. Stops when
    /// both are below `1e-13`, when no step improves, or after a few steps; the caller judges
    /// convergence by the errors.
    #[must_use]
    pub fn refine(&self, target: &Isometry3<f64>, seed: &Joints) -> (Joints, f64, f64) {
        let mut q = *seed;
        let mut frames = self.joint_frames(&q);
        let (mut e, mut cost) = pose_error(target, &frames[5]);
        // Levenberg–Marquardt: Gauss–Newton steps (tiny damping) while they improve, more
        // damping when one does not (near singular sets, where full steps overshoot).
        let mut lambda = 1e-12;
        for step in 0..MAX_STEPS {
            // Converging from a seed within the fit takes a few steps; far off after several,
            // the target is not this branch's (or not the chain's) to reach.
            if step >= 6 && cost > 1e-8 {
                break;
            }
            // Well within any tolerance a caller asks (one more step from 1e-7 gets here).
            if e.fixed_rows::<3>(0).norm() < 1e-13 && e.fixed_rows::<3>(3).norm() < 1e-13 {
                break;
            }
            let j = jacobian_of(&self.axes, &frames);
            let jt = j.transpose();
            let jtj: Matrix5<f64> = jt * j;
            let g = jt * e;
            let mut improved = false;
            while lambda < 1e3 {
                let mut a = jtj;
                let damping = lambda * (1.0 + jtj.trace());
                for i in 0..5 {
                    a[(i, i)] += damping;
                }
                let Some(chol) = a.cholesky() else {
                    lambda *= 100.0;
                    continue;
                };
                let next = q + chol.solve(&g);
                let next_frames = self.joint_frames(&next);
                let (next_e, next_cost) = pose_error(target, &next_frames[5]);
                if next_cost < cost {
                    (q, frames, e, cost) = (next, next_frames, next_e, next_cost);
                    lambda = (lambda * 0.01).max(1e-12);
                    improved = true;
                    break;
                }
                if cost < 1e-22 {
                    // At rounding already: no step can improve, none needs to.
                    break;
                }
                lambda *= 100.0;
            }
            if !improved {
                break;
            }
        }
        (q, e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
    }

    /// Refines `seed` towards the pose nearest `target` that the chain reaches with the
    /// target's position exactly: Gauss–Newton steps on the rotation error, constrained to
    /// keep the position (a 5-DOF arm can take a position and two of the three rotations).
    ///
    /// Returns the joints and the final position (m) and rotation (rad) errors; the rotation
    /// error is what the arm cannot take.
    #[must_use]
    pub fn refine_position_first(
        &self,
        target: &Isometry3<f64>,
        seed: &Joints,
    ) -> (Joints, f64, f64) {
        let mut q = *seed;
        let mut secant = Secant::default();
        let mut last_step = f64::INFINITY;
        for step in 0..MAX_CONSTRAINED_STEPS {
            let frames = self.joint_frames(&q);
            let (e, _) = pose_error(target, &frames[5]);
            if step >= 8 && e.fixed_rows::<3>(0).norm() > 1e-6 {
                break; // the position is not this seed's to reach
            }
            let j = jacobian_of(&self.axes, &frames);
            let jp = j.fixed_rows::<3>(0).into_owned();
            let jr = j.fixed_rows::<3>(3).into_owned();
            // The KKT system of: least ‖Jr·dq − er‖² subject to Jp·dq = ep.
            let mut kkt = nalgebra::SMatrix::<f64, 8, 8>::zeros();
            let h: Matrix5<f64> = jr.transpose() * jr;
            let damping = 1e-12 * (1.0 + h.trace());
            kkt.fixed_view_mut::<5, 5>(0, 0).copy_from(&h);
            for i in 0..5 {
                kkt[(i, i)] += damping;
            }
            kkt.fixed_view_mut::<5, 3>(0, 5).copy_from(&jp.transpose());
            kkt.fixed_view_mut::<3, 5>(5, 0).copy_from(&jp);
            let mut rhs = nalgebra::SVector::<f64, 8>::zeros();
            rhs.fixed_rows_mut::<5>(0)
                .copy_from(&(jr.transpose() * e.fixed_rows::<3>(3)));
            rhs.fixed_rows_mut::<3>(5).copy_from(&e.fixed_rows::<3>(0));
            let Some(x) = kkt.lu().solve(&rhs) else { break };
            let dq: Vector5<f64> = x.fixed_rows::<5>(0).into_owned();
            if !dq.iter().all(|v| v.is_finite()) {
                break;
            }
            let size = dq.amax();
            if size < CONVERGED_STEP {
                q += dq;
                break;
            }
            // Far from the solution, or converging fast (the position's part, quadratic), the
            // plain step; contracting slowly (by the rotation the arm cannot take), the step
            // extrapolated from the last ones.
            let slow = size > SLOW_CONTRACTION * last_step && size < SECANT_FROM;
            last_step = size;
            secant.push(&q, &dq);
            q = slow
                .then(|| secant.extrapolated())
                .flatten()
                .unwrap_or(q + dq);
        }
        let (e, _) = pose_error(target, &self.fk(&q));
        (q, e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
    }
}

/// Constrained steps at most: the plain step converges linearly in the rotation the arm
/// cannot take (by 0.5–0.85 a step at a turn of 1 rad); extrapolated, within 20.
const MAX_CONSTRAINED_STEPS: usize = 30;

/// A constrained step this small (rad) ends the refinement: the joints are then that close
/// to where the steps lead (the rotation's optimum is flat there, and the position is kept
/// to the step's square).
const CONVERGED_STEP: f64 = 1e-11;

/// A step larger than this fraction of the last one is slow: linear contraction, which the
/// secant extrapolation removes.
const SLOW_CONTRACTION: f64 = 0.1;

/// Steps are extrapolated only once they are this small (rad): near the solution, where the
/// contraction is linear.
const SECANT_FROM: f64 = 0.05;

/// Anderson acceleration of the constrained steps with two differences. Near the solution
/// each step `f(q)` is nearly linear in `q`, and the position leaves two directions free, so
/// two differences of the last steps give where they lead: the point the least-squares
/// combination of the last iterates cancels the step at.
#[derive(Default)]
struct Secant {
    /// The last three iterates and their steps, oldest first.
    history: Vec<(Joints, Vector5<f64>)>,
}

impl Secant {
    fn push(&mut self, q: &Joints, f: &Vector5<f64>) {
        if self.history.len() == 3 {
            self.history.remove(0);
        }
        self.history.push((*q, *f));
    }

    /// The extrapolated next iterate; `None` when there is too little history or the
    /// differences are degenerate (then the plain step is the next).
    fn extrapolated(&mut self) -> Option<Joints> {
        let &(q, f) = self.history.last()?;
        let differences = self.history.len() - 1;
        if differences == 0 {
            return None;
        }
        let mut df = nalgebra::Matrix5x2::<f64>::zeros();
        let mut dx = nalgebra::Matrix5x2::<f64>::zeros();
        for (c, pair) in self.history.windows(2).enumerate() {
            df.set_column(c, &(pair[1].1 - pair[0].1));
            dx.set_column(c, &(pair[1].0 - pair[0].0));
        }
        let mut normal = df.transpose() * df;
        if differences == 1 {
            normal[(1, 1)] = 1.0; // one difference: the second coefficient is 0
        }
        let ridge = 1e-14 * normal.trace();
        normal[(0, 0)] += ridge;
        normal[(1, 1)] += ridge;
        let gamma = normal.cholesky().map(|c| c.solve(&(df.transpose() * f)));
        match gamma {
            Some(g) if g.iter().all(|v| v.is_finite()) => Some(q + f - (dx + df) * g),
            _ => {
                self.history.clear();
                None
            }
        }
    }
}

/// How far the DH model of an arm is from the chain of the file it was derived from: the
/// largest differences of the tool pose over the joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UrdfFit {
    /// Largest distance between the two tool points (m).
    pub position_m: f64,
    /// Largest angle between the two tool orientations (rad).
    pub rotation_rad: f64,
}

impl UrdfFit {
    /// Below this (m and rad) the DH model is the file, to rounding: IK stays on the pure
    /// closed form.
    pub const EXACT: f64 = 1e-12;

    /// Whether the DH model reproduces the file to rounding.
    #[must_use]
    pub fn is_exact(&self) -> bool {
        self.position_m <= Self::EXACT && self.rotation_rad <= Self::EXACT
    }
}

/// The chain of the file an arm was derived from, and how well the DH model fits it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ChainFit {
    /// The file's own kinematics.
    pub chain: SerialChain,
    /// The DH model's distance from it.
    pub fit: UrdfFit,
    /// The roll (rad) the family's task space reads at the file's zero pose: the task
    /// space ([`Arm::fk_xyzpr`], [`Arm::ik_xyzpr`], [`Arm::pose_from_xyzpr`]) measures roll
    /// from it, so that the wrist as the file's maker put it at zero reads roll 0 (an
    /// Interbotix arm's would read −90°, an SO-100's −180°). Kept with the chain, beside the
    /// mount and the tool it follows from; 0 where absent (older serialised arms).
    #[cfg_attr(feature = "serde", serde(default))]
    pub roll_zero: f64,
}

/// Gauss–Newton steps at most: from a seed within a millimetre the error is squared at each
/// step, so three or four reach rounding (more near singular sets, where it is linear).
const MAX_STEPS: usize = 24;

/// The 6-vector error (position, then rotation vector) that takes `actual` to `target`, in
/// the root frame, and its squared norm.
fn pose_error(target: &Isometry3<f64>, actual: &Isometry3<f64>) -> (Vector6<f64>, f64) {
    let dp = target.translation.vector - actual.translation.vector;
    let dr = (target.rotation * actual.rotation.inverse()).scaled_axis();
    let e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
    (e, e.norm_squared())
}

fn jacobian_of(axes: &[Unit<Vector3<f64>>; 5], frames: &[Isometry3<f64>; 6]) -> Matrix6x5<f64> {
    let p = frames[5].translation.vector;
    let mut j = Matrix6x5::zeros();
    for k in 0..5 {
        let w = frames[k].rotation * axes[k].into_inner();
        let v = w.cross(&(p - frames[k].translation.vector));
        j.fixed_view_mut::<3, 1>(0, k).copy_from(&v);
        j.fixed_view_mut::<3, 1>(3, k).copy_from(&w);
    }
    j
}

impl Arm {
    /// How far the DH model is from the chain of the URDF the arm was loaded from (`None`
    /// for an arm not loaded from a file). When it is not [exact](UrdfFit::is_exact), FK is
    /// the file's chain and IK refines every candidate on it.
    #[must_use]
    pub fn urdf_fit(&self) -> Option<UrdfFit> {
        self.spec().chain.as_ref().map(|c| c.fit)
    }

    /// The roll (rad) that task-space poses are measured from: [`ChainFit::roll_zero`] for an
    /// arm loaded from a URDF, 0 otherwise (the Lab-Volt preset and DH arms read the DH
    /// roll θ5 itself).
    #[must_use]
    #[inline]
    pub fn roll_zero(&self) -> f64 {
        self.spec().chain.as_ref().map_or(0.0, |c| c.roll_zero)
    }

    /// Whether FK and IK go through the file's chain (a fit that is not exact).
    #[must_use]
    #[inline]
    pub(crate) fn refined(&self) -> Option<&SerialChain> {
        match &self.spec().chain {
            Some(c) if !c.fit.is_exact() => Some(&c.chain),
            _ => None,
        }
    }

    /// The arm as a [`SerialChain`]: the file's own chain for an arm loaded from a URDF that
    /// the family fits only within a tolerance, else the chain of its DH table (mount, joint
    /// offsets and directions, tool included).
    #[must_use]
    pub fn chain(&self) -> SerialChain {
        if let Some(c) = &self.spec().chain {
            return c.chain.clone();
        }
        let dh = self.dh();
        let rz = |angle: f64| Isometry3::rotation(Vector3::z() * angle);
        let step = |d: f64, a: f64, alpha: f64| {
            Isometry3::translation(0.0, 0.0, d)
                * Isometry3::translation(a, 0.0, 0.0)
                * Isometry3::rotation(Vector3::x() * alpha)
        };
        let half = std::f64::consts::FRAC_PI_2;
        let rows = [
            (dh.d1, dh.a1, half),
            (0.0, dh.a2, 0.0),
            (0.0, dh.a3, 0.0),
            (0.0, dh.a4, half),
        ];
        let mut frames = [Isometry3::identity(); 6];
        frames[0] = self.spec().mount * rz(self.offsets[0]);
        for (k, &(d, a, alpha)) in rows.iter().enumerate() {
            frames[k + 1] = step(d, a, alpha) * rz(self.offsets[k + 1]);
        }
        frames[5] = step(dh.d5, 0.0, 0.0) * self.spec().tool;
        let axes = self.signs.map(|s| Unit::new_unchecked(Vector3::z() * s));
        SerialChain { frames, axes }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn configs() -> impl Iterator<Item = Joints> {
        (0..50).map(|c| Joints::from_fn(|i, _| 2.0 * (0.9 * f64::from(c) + 1.7 * i as f64).sin()))
    }

    #[test]
    fn the_dh_chain_is_the_closed_form() {
        let arm = Arm::lab_volt_5150();
        let chain = arm.chain();
        for q in configs() {
            let a = arm.fk(&q);
            let b = chain.fk(&q);
            assert!((a.translation.vector - b.translation.vector).norm() < 1e-12);
            assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
            let ja = arm.jacobian(&q);
            let jb = chain.jacobian(&q);
            assert!((ja - jb).amax() < 1e-12, "{ja} {jb}");
        }
    }

    #[test]
    fn refinement_recovers_a_configuration_from_a_nearby_seed() {
        let chain = Arm::lab_volt_5150().chain();
        for q in configs() {
            let target = chain.fk(&q);
            let seed = q + Joints::repeat(1e-4);
            let (r, dp, dr) = chain.refine(&target, &seed);
            assert!(dp < 1e-12 && dr < 1e-12, "{dp} {dr}");
            let back = chain.fk(&r);
            assert!((back.translation.vector - target.translation.vector).norm() < 1e-12);
        }
    }
}
