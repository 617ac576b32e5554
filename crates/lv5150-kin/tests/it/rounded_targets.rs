//! Targets rounded as data pipelines round them (float32, six decimals) are solved: the
//! plane test follows the tolerance accepted at the door (`PLANE_TOLERANCE`).

use lv5150_kin::limits::PLANE_TOLERANCE;
use lv5150_kin::{Arm, IkError, Joints};
use nalgebra::Matrix4;

fn configs(arm: &Arm, n: usize) -> Vec<Joints> {
    let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    (0..n)
        .map(|_| {
            Joints::from_fn(|i, _| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                // Keep clear of the limits: rounding may push a solution just past one.
                lo[i] + (0.02 + 0.96 * u) * (hi[i] - lo[i])
            })
        })
        .collect()
}

fn solve_rounded(round: impl Fn(f64) -> f64) -> (usize, usize) {
    let arm = Arm::lab_volt_5150();
    let (mut solved, mut total) = (0, 0);
    for q in configs(&arm, 2000) {
        let m: Matrix4<f64> = arm.fk_matrix(&q).map(&round);
        total += 1;
        match arm.ik(&m, &q) {
            Ok(s) => {
                let d = arm.fk_matrix(&s.q) - m;
                // The solution reaches the pose turned into the plane, within the tolerance.
                assert!(d.amax() <= 2.0 * PLANE_TOLERANCE, "{d}");
                solved += 1;
            }
            Err(IkError::OrientationUnreachable { angle }) => {
                assert!(
                    angle > PLANE_TOLERANCE,
                    "{angle:e} refused within the tolerance"
                );
            }
            Err(e) => {
                if total - solved < 4 {
                    eprintln!("{e}");
                }
            }
        }
    }
    (solved, total)
}

#[test]
fn float32_poses_solve() {
    #[allow(clippy::cast_possible_truncation)]
    let (solved, total) = solve_rounded(|x| f64::from(x as f32));
    assert!(solved * 1000 >= total * 998, "{solved} of {total}");
}

#[test]
fn poses_rounded_to_six_decimals_solve() {
    let (solved, total) = solve_rounded(|x| (x * 1e6).round() / 1e6);
    assert!(solved * 1000 >= total * 990, "{solved} of {total}");
}

#[test]
fn a_real_tilt_is_still_refused() {
    let arm = Arm::lab_volt_5150();
    let q = arm.home();
    let tilt = nalgebra::Isometry3::rotation(nalgebra::Vector3::x() * 1e-3);
    let target = arm.fk(&q) * tilt;
    assert!(matches!(
        arm.ik(&target, &q),
        Err(IkError::OrientationUnreachable { .. })
    ));
}
