//! The closed form of the paper, eqs. (28)–(40), one helper per group of equations: the
//! facing direction θ1 (28), the roll θ5 (30–32), the approach pitch θ234 (34–35), the wrist
//! point and the elbow θ3 (37–40), the shoulder θ2; run over the eight [`Branch`]es, each
//! candidate checked by FK and its joints reduced to the limits nearest `current`, with the
//! refits of [`super::limits`] when an exact candidate leaves the limits.

use std::f64::consts::PI;

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};

use super::kernel::{Mode, Reduced, Seeding};
use super::{Candidate, CandidateStatus, Candidates, POSITION_TOLERANCE, ROTATION_TOLERANCE};
use crate::arm::Joints;
use crate::arm::{Arm, DhParams};
use crate::fk::{Trig, flange_from_trig};
use crate::math::lanes::atan2;
use crate::math::{len2, rotation_angle};
use crate::vocabulary::JointSet;
use crate::vocabulary::{Branch, Shoulder, Sign};

/// The FK residual of a candidate's angles against the target.
#[derive(Debug, Clone, Copy)]
struct Residual {
    /// Position error (m).
    position: f64,
    /// Rotation error (rad).
    rotation: f64,
}

/// What every branch of one target shares: the flange pose in the DH base frame and the
/// configuration the candidates are reduced towards.
struct Shared<'a> {
    arm: &'a Arm,
    /// Rotation and position of the flange in the DH base frame.
    r: Matrix3<f64>,
    p: Vector3<f64>,
    current: &'a Joints,
    /// `current` as DH angles.
    current_thetas: [f64; 5],
    /// The tool offset in the flange frame and the tool point, for an arm with a tool frame.
    tool: Option<(Vector3<f64>, Vector3<f64>)>,
    /// What a candidate just out of reach carries.
    seeding: Seeding,
    /// Whether θ1 was found from the target (so that turning it may bring the roll in),
    /// not given.
    theta1_free: bool,
}

impl Shared<'_> {
    /// FK residual of a candidate's angles against the target: position (m), rotation (rad).
    #[inline]
    fn errors(&self, trig: &Trig) -> Residual {
        let (rc, pc) = flange_from_trig(self.arm, trig);
        let position_error = match self.tool {
            Some((t, pt)) => (pc + rc * t - pt).norm(),
            None => (pc - self.p).norm(),
        };
        Residual {
            position: position_error,
            rotation: rotation_angle(&rc, &self.r),
        }
    }

    fn is_exact(residual: Residual) -> bool {
        residual.position <= POSITION_TOLERANCE && residual.rotation <= ROTATION_TOLERANCE
    }

    /// DH angles to joint values reduced to the limits nearest `current`.
    #[inline]
    fn to_joints(&self, thetas: &[f64; 5]) -> Reduced {
        let joints = self.arm.joints();
        let q = Joints::from_fn(|i, _| joints[i].q_of_theta(thetas[i]));
        self.arm.reduce_to_limits(&q, self.current)
    }

    /// Other DH angles for the same target, kept when they are exact and within the limits.
    fn exact_within(&self, th: &[f64; 5]) -> Option<(Reduced, Residual)> {
        let reduced = self.to_joints(th);
        let errors = self.errors(&Trig::from_thetas(th));
        (reduced.outside.is_empty() && Self::is_exact(errors)).then_some((reduced, errors))
    }
}

/// θ1 (eq. 28) and θ5 (eqs. 30–32) of one shoulder, with their cosines and sines.
struct ShoulderAngles {
    c1: f64,
    s1: f64,
    theta1: f64,
    c5: f64,
    s5: f64,
    theta5: f64,
}

/// The same angle half a turn away, within (−π, π].
fn opposite(theta: f64) -> f64 {
    if theta > 0.0 { theta - PI } else { theta + PI }
}

impl ShoulderAngles {
    /// The front shoulder's angles from the facing direction `(c1, s1)` and the flange's `n`
    /// and `o` axes (eqs. 30–32), the back shoulder's half a turn away.
    fn front(c1: f64, s1: f64, theta1: f64, r: &Matrix3<f64>) -> ShoulderAngles {
        let (n, o) = (r.column(0), r.column(1));
        let s5 = n.x * s1 - n.y * c1;
        let c5 = o.x * s1 - o.y * c1;
        let h5 = len2(s5, c5);
        let (c5, s5) = if h5 > 0.0 {
            (c5 / h5, s5 / h5)
        } else {
            (1.0, 0.0)
        };
        ShoulderAngles {
            c1,
            s1,
            theta1,
            c5,
            s5,
            theta5: atan2(s5, c5),
        }
    }

    fn of(&self, shoulder: Shoulder) -> ShoulderAngles {
        match shoulder {
            Shoulder::Front => ShoulderAngles { ..*self },
            Shoulder::Back => ShoulderAngles {
                c1: -self.c1,
                s1: -self.s1,
                theta1: opposite(self.theta1),
                c5: -self.c5,
                s5: -self.s5,
                theta5: opposite(self.theta5),
            },
        }
    }
}

/// θ234 of the approach vector (eq. 35 without the division of eq. 34): `(C234, |S234|,
/// |θ234|)`.
fn approach_pitch(a: &Vector3<f64>) -> (f64, f64, f64) {
    let h234 = len2(a.x, a.y);
    let norm234 = len2(h234, a.z);
    let (c234, s234_abs) = (-a.z / norm234, h234 / norm234);
    (c234, s234_abs, atan2(s234_abs, c234))
}

/// The approach pitch of one wrist sign: `S234 = ±|S234|`, `θ234 = ±|θ234|`.
#[derive(Clone, Copy)]
struct Pitch {
    c234: f64,
    s234: f64,
    phi: f64,
}

/// The wrist point in the arm's plane (eqs. 37–39) and the elbow angle θ3 by the law of
/// cosines, in the form `tan²(θ3/2) = A / B`, exact at both boundaries (eq. 40).
struct WristPoint {
    /// The wrist point (on the pitch axis) in the arm's plane, and its distance from the
    /// shoulder axis (m).
    x: f64,
    z: f64,
    rw: f64,
    /// How far the point is out of reach (m); 0 within it.
    gap: f64,
    /// `A < 0`: the point is beyond the stretched arm (not within the folded one).
    stretched: bool,
    c3: f64,
    s3_abs: f64,
    theta3_abs: f64,
}

impl WristPoint {
    #[inline]
    fn solve(dh: &DhParams, radial: f64, height: f64, pitch: Pitch) -> WristPoint {
        let Pitch { c234, s234, .. } = pitch;
        let x = radial - dh.d5 * s234 - dh.a4 * c234;
        let z = height + dh.d5 * c234 - dh.a4 * s234;
        let rw = len2(x, z);
        let (l_sum, l_diff) = (dh.a2 + dh.a3, (dh.a2 - dh.a3).abs());
        let big_a = (l_sum - rw) * (l_sum + rw);
        let big_b = (rw - l_diff) * (rw + l_diff);
        let gap = if big_a < 0.0 {
            rw - l_sum
        } else if big_b < 0.0 {
            l_diff - rw
        } else {
            0.0
        };
        let stretched = big_a <= 0.0;
        let (big_a, big_b) = (big_a.max(0.0), big_b.max(0.0));
        let sum = big_a + big_b;
        let (ra, rb) = (big_a.sqrt(), big_b.sqrt());
        WristPoint {
            x,
            z,
            rw,
            gap,
            stretched,
            c3: (big_b - big_a) / sum,
            s3_abs: 2.0 * ra * rb / sum,
            theta3_abs: 2.0 * atan2(ra, rb),
        }
    }

    /// θ2 that puts the elbow of `(c3, s3)` on the line to the wrist point: `(c2, s2, θ2)`.
    /// With the wrist on the shoulder axis (a folded elbow with a2 = a3) θ2 is free, and
    /// `current_theta2` is kept.
    fn shoulder(
        &self,
        dh: &DhParams,
        c3: f64,
        s3: f64,
        free_r: f64,
        current_theta2: f64,
    ) -> (f64, f64, f64) {
        if self.rw < free_r {
            let (s, c) = current_theta2.sin_cos();
            return (c, s, current_theta2);
        }
        let (bx, bz) = (dh.a2 + dh.a3 * c3, dh.a3 * s3);
        let hb = len2(bx, bz);
        let (ca, sa) = (self.x / self.rw, self.z / self.rw);
        let (cb, sb) = (bx / hb, bz / hb);
        let c2 = ca * cb + sa * sb;
        let s2 = sa * cb - ca * sb;
        (c2, s2, atan2(s2, c2))
    }
}

/// The sign of a [`Sign`] as a number.
fn sign(s: Sign) -> f64 {
    match s {
        Sign::Negative => -1.0,
        Sign::Positive => 1.0,
    }
}

impl Arm {
    /// The closed form: the eight candidates of the DH model. `seeding` says what candidates
    /// just out of reach carry; `theta1` replaces the facing direction found from the target
    /// (a seed's).
    pub(crate) fn closed_form(
        &self,
        target: &IsometryMatrix3<f64>,
        current: &Joints,
        mode: Mode,
        seeding: Seeding,
        theta1: Option<f64>,
    ) -> Candidates {
        let f = self.flange_in_base(target);
        let (r, p) = (*f.rotation.matrix(), f.translation.vector);
        let current_thetas = self.thetas(current);
        let (c1, s1, theta1_free) = match theta1 {
            Some(t) => {
                let (s, c) = libm::sincos(t);
                (c, s, false)
            }
            None => self.facing(&r, &p, current_thetas[0]),
        };
        let shared = Shared {
            arm: self,
            r,
            p,
            current,
            current_thetas,
            tool: self
                .flange_from_tool
                .map(|t| (t.translation.vector, p + r * t.translation.vector)),
            seeding,
            theta1_free,
        };
        let a = r.column(2).into_owned();
        let front = ShoulderAngles::front(c1, s1, atan2(s1, c1), &r);
        let (c234, s234_abs, phi_abs) = approach_pitch(&a);
        // S234 of the approach in the front shoulder's plane: the wrist sign that agrees with
        // it (eq. 35 has two; only one reproduces the approach).
        let s234_front = a.x * c1 + a.y * s1;
        let dh = *self.dh();
        let mut out: [Candidate; 8] = std::array::from_fn(unsolved);
        for shoulder in [Shoulder::Front, Shoulder::Back] {
            let angles = front.of(shoulder);
            let radial = p.x * angles.c1 + p.y * angles.s1 - dh.a1;
            let height = p.z - dh.d1;
            let sigma = match shoulder {
                Shoulder::Front => 1.0,
                Shoulder::Back => -1.0,
            };
            for wrist in [Sign::Negative, Sign::Positive] {
                let omega = sign(wrist);
                if mode == Mode::Choose && omega * sigma * s234_front < -ROTATION_TOLERANCE {
                    // The spurious sign of S234: its approach is the target's mirrored about
                    // the vertical, more than the rotation tolerance away, so it can never be
                    // chosen. Skipped when only the choice is wanted; classified otherwise.
                    continue;
                }
                let pitch = Pitch {
                    c234,
                    s234: omega * s234_abs,
                    phi: omega * phi_abs,
                };
                let wp = WristPoint::solve(&dh, radial, height, pitch);
                for elbow_sign in [Sign::Negative, Sign::Positive] {
                    let branch = Branch {
                        shoulder,
                        wrist,
                        elbow_sign,
                    };
                    let cand = &mut out[branch.index()];
                    shared.candidate(cand, &angles, pitch, &wp, sign(elbow_sign));
                }
            }
        }
        let joints = self.joints();
        Candidates {
            candidates: out,
            plane_angle: plane_angle(&p, &a),
            collisions: Default::default(),
            lower: std::array::from_fn(|i| joints[i].lower),
            upper: std::array::from_fn(|i| joints[i].upper),
        }
    }
}

/// Candidate `index` before it is solved: no joints, not a solution.
fn unsolved(index: usize) -> Candidate {
    Candidate {
        index,
        branch: Branch::of_index(index),
        q: None,
        status: CandidateStatus::NotASolution,
        position_error: f64::NAN,
        rotation_error: f64::NAN,
        displacement: f64::NAN,
        roll_flipped: false,
        clamped: JointSet::EMPTY,
    }
}

/// The angle between the approach and the plane through the base axis and the tool point.
fn plane_angle(p: &Vector3<f64>, a: &Vector3<f64>) -> f64 {
    let ph = len2(p.x, p.y);
    if ph > POSITION_TOLERANCE {
        libm::asin(((a.y * p.x - a.x * p.y) / ph).abs().min(1.0))
    } else {
        0.0
    }
}

impl Shared<'_> {
    /// One candidate: θ3 of the elbow sign `eps`, θ2, θ4 = θ234 − θ2 − θ3; checked by FK,
    /// reduced to the limits, refitted when exact but outside them.
    #[inline]
    fn candidate(
        &self,
        cand: &mut Candidate,
        angles: &ShoulderAngles,
        pitch: Pitch,
        wp: &WristPoint,
        eps: f64,
    ) {
        let dh = self.arm.dh();
        let (s3, theta3) = (eps * wp.s3_abs, eps * wp.theta3_abs);
        let free_r = 1e-12 * self.arm.scale;
        let (c2, s2, theta2) = wp.shoulder(dh, wp.c3, s3, free_r, self.current_thetas[1]);
        let theta4 = pitch.phi - theta2 - theta3;
        let c3 = wp.c3;
        let trig = Trig {
            c1: angles.c1,
            s1: angles.s1,
            c2,
            s2,
            c23: c2 * c3 - s2 * s3,
            s23: s2 * c3 + c2 * s3,
            c234: pitch.c234,
            s234: pitch.s234,
            c5: angles.c5,
            s5: angles.s5,
        };
        let errors = self.errors(&trig);
        let exact = Shared::is_exact(errors);
        let thetas = [angles.theta1, theta2, theta3, theta4, angles.theta5];
        if wp.gap > 0.0 && !exact {
            cand.status = CandidateStatus::OutOfReach { distance: wp.gap };
            if self.seeding == Seeding::Seeds {
                // Just out of reach of the family model: the elbow stretched or folded. Each
                // elbow branch seeds from its own side of it, so that both reach the file's
                // solutions when the file reaches the pose.
                let bent = if wp.stretched { 0.02 } else { PI - 0.02 };
                let mut th = thetas;
                th[2] = eps * bent;
                th[3] = pitch.phi - th[1] - th[2];
                cand.q = Some(self.to_joints(&th).q);
            }
            return;
        }
        let mut reduced = self.to_joints(&thetas);
        let mut errors = errors;
        if exact && !reduced.outside.is_empty() {
            (reduced, errors) = self.refit(&thetas, reduced, errors, pitch, wp);
        }
        if exact
            && !reduced.outside.is_empty()
            && let Some(found) = self.clamped(&thetas, &reduced)
        {
            cand.clamped = reduced.outside;
            (reduced, errors) = found;
        }
        let Reduced {
            q,
            outside,
            displacement,
            roll_flipped,
        } = reduced;
        cand.roll_flipped = roll_flipped;
        cand.q = Some(q);
        (cand.position_error, cand.rotation_error) = (errors.position, errors.rotation);
        cand.displacement = displacement;
        cand.status = if !exact {
            CandidateStatus::NotASolution
        } else if outside.is_empty() {
            CandidateStatus::Solution
        } else {
            CandidateStatus::OutsideLimits { joints: outside }
        };
    }

    /// An exact candidate outside the limits, refitted where the arm allows: other DH angles
    /// with a joint on its bound (the limit refit), a free θ2 on the shoulder axis moved to
    /// the nearest bound that frees the joints, a free θ1 turned to bring the roll in.
    fn refit(
        &self,
        thetas: &[f64; 5],
        mut reduced: Reduced,
        mut errors: Residual,
        pitch: Pitch,
        wp: &WristPoint,
    ) -> (Reduced, Residual) {
        let arm = self.arm;
        if let Some(th) =
            arm.refit_at_limit(thetas, &reduced.q, reduced.outside, wp.x, wp.z, pitch.phi)
            && let Some(found) = self.exact_within(&th)
        {
            (reduced, errors) = found;
        }
        if !reduced.outside.is_empty()
            && wp.rw < 1e-12 * arm.scale
            && let Some(found) = self.free_shoulder(thetas, pitch.phi)
        {
            (reduced, errors) = found;
        }
        if self.theta1_free
            && reduced.outside.contains(4)
            && let Some(th) = arm.turn_roll_into_limits(thetas, &reduced.q, pitch.c234)
            && let Some(found) = self.exact_within(&th)
        {
            (reduced, errors) = found;
        }
        (reduced, errors)
    }

    /// An exact candidate still outside the limits by at most
    /// [`LIMIT_CLAMP_TOLERANCE`](super::LIMIT_CLAMP_TOLERANCE): its joints clamped onto them,
    /// with the residual of the clamped joints.
    fn clamped(&self, thetas: &[f64; 5], reduced: &Reduced) -> Option<(Reduced, Residual)> {
        let c = self.arm.clamp_onto_limits(
            &reduced.q,
            reduced.outside,
            self.current,
            reduced.roll_flipped,
        )?;
        let joints = self.arm.joints();
        let th: [f64; 5] =
            std::array::from_fn(|i| thetas[i] + joints[i].direction.sign() * c.turned[i]);
        let errors = self.errors(&Trig::from_thetas(&th));
        let reduced = Reduced {
            q: c.q,
            outside: JointSet::EMPTY,
            displacement: c.displacement,
            roll_flipped: c.flipped,
        };
        Some((reduced, errors))
    }

    /// The wrist on the shoulder axis: θ2 is free and was taken from `current`. When that
    /// puts joint 2 or 4 outside its limits, the nearest θ2 that does not is on a bound of
    /// one of them.
    fn free_shoulder(&self, thetas: &[f64; 5], phi: f64) -> Option<(Reduced, Residual)> {
        let joints = self.arm.joints();
        let mut best: Option<(Reduced, Residual)> = None;
        for (i, bound) in [
            (1, joints[1].lower),
            (1, joints[1].upper),
            (3, joints[3].lower),
            (3, joints[3].upper),
        ] {
            if !bound.is_finite() {
                continue;
            }
            let at = joints[i].theta(bound);
            let mut th = *thetas;
            th[1] = if i == 1 { at } else { phi - thetas[2] - at };
            th[3] = phi - th[1] - thetas[2];
            if let Some(found) = self.exact_within(&th)
                && best
                    .as_ref()
                    .is_none_or(|b| found.0.displacement < b.0.displacement)
            {
                best = Some(found);
            }
        }
        best
    }
}
