//! Forward kinematics in closed form, link frames, and the geometric Jacobian.

use nalgebra::{
    Isometry3, IsometryMatrix3, Matrix3, Matrix4, Matrix5, Matrix6x5, Rotation3, Translation3,
    UnitQuaternion, Vector3,
};

use crate::arm::Arm;
use crate::arm::Joints;

/// Cosine and sine of the angles the closed form needs: θ1, θ2, θ2+θ3, θ2+θ3+θ4, θ5.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trig {
    pub c1: f64,
    pub s1: f64,
    pub c2: f64,
    pub s2: f64,
    pub c23: f64,
    pub s23: f64,
    pub c234: f64,
    pub s234: f64,
    pub c5: f64,
    pub s5: f64,
}

impl Trig {
    #[inline]
    pub(crate) fn from_thetas(t: &[f64; 5]) -> Trig {
        // The branch-free polynomial of the batch kernels (within two ulps of libm's), so
        // that a batch row equals the one-pose FK to the bit.
        let sc = crate::math::lanes::sin_cos;
        let (s1, c1) = sc(t[0]);
        let (s2, c2) = sc(t[1]);
        let (s3, c3) = sc(t[2]);
        let (s4, c4) = sc(t[3]);
        let (s5, c5) = sc(t[4]);
        let c23 = c2 * c3 - s2 * s3;
        let s23 = s2 * c3 + c2 * s3;
        Trig {
            c1,
            s1,
            c2,
            s2,
            c23,
            s23,
            c234: c23 * c4 - s23 * s4,
            s234: s23 * c4 + c23 * s4,
            c5,
            s5,
        }
    }
}

/// Rotation matrix (columns n, o, a) and tool point of DH frame 5 in the DH base frame:
/// equations (8)–(18) of the paper, extended by `d1`, `a1` and `a4`.
#[inline]
pub(crate) fn flange_from_trig(arm: &Arm, t: &Trig) -> (Matrix3<f64>, Vector3<f64>) {
    let dh = arm.dh();
    let Trig {
        c1,
        s1,
        c2,
        s2,
        c23,
        s23,
        c234,
        s234,
        c5,
        s5,
    } = *t;
    let radial = dh.a1 + dh.a2 * c2 + dh.a3 * c23 + dh.a4 * c234 + dh.d5 * s234;
    let height = dh.d1 + dh.a2 * s2 + dh.a3 * s23 + dh.a4 * s234 - dh.d5 * c234;
    #[rustfmt::skip]
    let r = Matrix3::new(
        c1 * c5 * c234 + s1 * s5, s1 * c5 - c1 * s5 * c234, c1 * s234,
        s1 * c5 * c234 - c1 * s5, -s1 * s5 * c234 - c1 * c5, s1 * s234,
        c5 * s234,                -s5 * s234,                -c234,
    );
    (r, Vector3::new(c1 * radial, s1 * radial, height))
}

/// The DH transform `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` with `cos α`, `sin α` given.
fn dh_frame(theta: f64, d: f64, a: f64, ca: f64, sa: f64) -> IsometryMatrix3<f64> {
    let (s, c) = theta.sin_cos();
    #[rustfmt::skip]
    let r = Matrix3::new(
        c, -s * ca, s * sa,
        s, c * ca, -c * sa,
        0.0, sa, ca,
    );
    IsometryMatrix3::from_parts(
        Translation3::new(a * c, a * s, d),
        Rotation3::from_matrix_unchecked(r),
    )
}

pub(crate) fn to_isometry(m: &IsometryMatrix3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        m.translation,
        UnitQuaternion::from_rotation_matrix(&m.rotation),
    )
}

/// `base_from_link` for every frame of the arm, for rendering and collision checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkFrames {
    /// The DH base frame (frame 0) in the root frame: the arm's mount.
    pub base: Isometry3<f64>,
    /// DH frames 1 to 5 in the root frame: `links[i]` moves with joint `i`
    /// (turntable, upper arm, forearm, wrist, gripper).
    pub links: [Isometry3<f64>; 5],
    /// The tool frame in the root frame (`links[4]` times the tool transform).
    pub tool: Isometry3<f64>,
}

impl Arm {
    /// `root_from_flange` (DH frame 5) in the root frame, as a rotation matrix isometry.
    #[inline]
    pub(crate) fn flange_frame(&self, q: &Joints) -> IsometryMatrix3<f64> {
        let (r, p) = flange_from_trig(self, &Trig::from_thetas(&self.thetas(q)));
        self.in_root(IsometryMatrix3::from_parts(
            p.into(),
            Rotation3::from_matrix_unchecked(r),
        ))
    }

    /// `base_from_tool` with a rotation matrix: the closed-form FK, before any conversion.
    #[inline]
    #[must_use]
    pub fn fk_frame(&self, q: &Joints) -> IsometryMatrix3<f64> {
        if let Some(chain) = self.refined() {
            let t = chain.fk(q);
            return IsometryMatrix3::from_parts(t.translation, t.rotation.to_rotation_matrix());
        }
        self.fk_dh_frame(q)
    }

    /// The closed-form FK of the DH model, also for an arm whose FK is a file's chain.
    #[inline]
    pub(crate) fn fk_dh_frame(&self, q: &Joints) -> IsometryMatrix3<f64> {
        self.at_tool(self.flange_frame(q))
    }

    /// The closed-form FK of the DH model as an isometry (the file's chain may differ by the
    /// [fit](Arm::urdf_fit)).
    #[cfg(feature = "urdf")]
    pub(crate) fn fk_dh(&self, q: &Joints) -> Isometry3<f64> {
        to_isometry(&self.fk_dh_frame(q))
    }

    /// Forward kinematics: `base_from_tool` for joint values `q` (rad), in closed form (for
    /// an arm that the family fits only within a tolerance, the URDF's own chain).
    ///
    /// "Base" is the arm's root frame: for the Lab-Volt the table top under the base axis
    /// (the frame of the paper's Table 2), x forward, z up.
    ///
    /// ```
    /// use lv5150_kin::Arm;
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let base_from_tool = arm.fk(&arm.home());
    /// // Home: upper arm upright, forearm forward, gripper down.
    /// let p = base_from_tool.translation.vector;
    /// assert!((p.x - 0.19025).abs() < 1e-12);
    /// assert!((p.z - (0.2554 + 0.19025 - 0.115)).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn fk(&self, q: &Joints) -> Isometry3<f64> {
        to_isometry(&self.fk_frame(q))
    }

    /// Forward kinematics as a homogeneous 4×4 matrix.
    #[must_use]
    pub fn fk_matrix(&self, q: &Joints) -> Matrix4<f64> {
        self.fk_frame(q).to_homogeneous()
    }

    /// `root_from_link` for the base, every DH frame and the tool, by a product of DH
    /// transforms (each frame is needed, so the closed form would not save work here).
    #[must_use]
    pub fn link_frames(&self, q: &Joints) -> LinkFrames {
        let frames = self.root_from_links(q);
        LinkFrames {
            base: to_isometry(&frames[0]),
            links: std::array::from_fn(|i| to_isometry(&frames[i + 1])),
            tool: to_isometry(&frames[6]),
        }
    }

    /// Base, frames 1–5 and tool, with rotation matrices.
    pub(crate) fn root_from_links(&self, q: &Joints) -> [IsometryMatrix3<f64>; 7] {
        let th = self.thetas(q);
        let dh = self.dh();
        let rows = [
            (th[0], dh.d1, dh.a1, 0.0, 1.0),
            (th[1], 0.0, dh.a2, 1.0, 0.0),
            (th[2], 0.0, dh.a3, 1.0, 0.0),
            (th[3], 0.0, dh.a4, 0.0, 1.0),
            (th[4], dh.d5, 0.0, 1.0, 0.0),
        ];
        let mut out = [IsometryMatrix3::identity(); 7];
        out[0] = self
            .root_from_base
            .unwrap_or_else(IsometryMatrix3::identity);
        for (i, &(t, d, a, ca, sa)) in rows.iter().enumerate() {
            out[i + 1] = out[i] * dh_frame(t, d, a, ca, sa);
        }
        out[6] = self.at_tool(out[5]);
        out
    }

    /// The geometric Jacobian (6×5) of the tool point in the root frame: rows 0–2 map joint
    /// rates (rad/s) to the tool point's linear velocity (m/s), rows 3–5 to the tool's angular
    /// velocity (rad/s).
    ///
    /// ```
    /// use lv5150_kin::Arm;
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let j = arm.jacobian(&arm.home());
    /// // The waist turns about the vertical axis.
    /// assert!((j[(5, 0)] - 1.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn jacobian(&self, q: &Joints) -> Matrix6x5<f64> {
        if let Some(chain) = self.refined() {
            return chain.jacobian(q);
        }
        let f = self.root_from_links(q);
        let p = f[6].translation.vector;
        let mut j = Matrix6x5::zeros();
        for (i, frame) in f.iter().take(5).enumerate() {
            let z = frame.rotation.matrix().column(2) * self.signs[i];
            let v = z.cross(&(p - frame.translation.vector));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// Manipulability `sqrt(det(JᵀJ))` of the Jacobian (units m³·rad² mixed, so compare it
    /// only with itself): zero on the singular sets (stretched or folded elbow, tool point
    /// and approach both on the base axis), small near them.
    #[must_use]
    pub fn manipulability(&self, q: &Joints) -> f64 {
        let j = self.jacobian(q);
        let jtj: Matrix5<f64> = j.transpose() * j;
        jtj.determinant().max(0.0).sqrt()
    }
}

/// Reference implementations, kept simple and obviously right: the baselines that the closed
/// forms are tested and benchmarked against.
pub mod reference {
    use nalgebra::Matrix4;

    use crate::arm::Arm;
    use crate::arm::Joints;

    /// The standard DH matrix `Rz(θ)·Tz(d)·Tx(a)·Rx(α)`.
    #[must_use]
    pub fn dh_matrix(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        #[rustfmt::skip]
        let m = Matrix4::new(
            ct, -st * ca, st * sa, a * ct,
            st, ct * ca, -ct * sa, a * st,
            0.0, sa, ca, d,
            0.0, 0.0, 0.0, 1.0,
        );
        m
    }

    /// FK as the plain product of the five DH matrices of the arm's table (plus mount and
    /// tool): the paper's equation (6).
    #[must_use]
    pub fn fk_dh_product(arm: &Arm, q: &Joints) -> Matrix4<f64> {
        let th = arm.thetas(q);
        let dh = arm.dh();
        let half_pi = std::f64::consts::FRAC_PI_2;
        let t = arm.spec().mount.to_homogeneous()
            * dh_matrix(th[0], dh.d1, dh.a1, half_pi)
            * dh_matrix(th[1], 0.0, dh.a2, 0.0)
            * dh_matrix(th[2], 0.0, dh.a3, 0.0)
            * dh_matrix(th[3], 0.0, dh.a4, half_pi)
            * dh_matrix(th[4], dh.d5, 0.0, 0.0);
        t * arm.spec().tool.to_homogeneous()
    }
}
