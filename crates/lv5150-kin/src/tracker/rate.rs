//! One tick's step from the last command towards the goal, within the speed and
//! acceleration limits.

use super::TrackerOptions;
use crate::arm::Arm;
use crate::arm::Joints;

/// The command after one tick of `dt` seconds: the step from `prev` towards `goal`, all joints
/// scaled by one factor so that none exceeds its speed; with an acceleration limit, each
/// joint's speed then changes by at most `max_acceleration · dt` and brakes in time to stop at
/// the goal. Returns the command, its joint velocity, and whether a limit shortened the step.
pub(super) fn step_towards(
    arm: &Arm,
    options: &TrackerOptions,
    prev: &Joints,
    prev_velocity: &Joints,
    goal: &Joints,
    dt: f64,
) -> (Joints, Joints, bool) {
    let delta = goal - prev;
    let mut scale: f64 = 1.0;
    for i in 0..5 {
        let cap = options.max_velocity[i] * dt;
        if delta[i].abs() > cap {
            scale = scale.min(cap / delta[i].abs());
        }
    }
    let mut step = delta * scale;
    let mut limited = scale < 1.0;
    if let Some(accel) = &options.max_acceleration {
        for i in 0..5 {
            let (vmax, amax) = (options.max_velocity[i], accel[i]);
            let brake = (2.0 * amax * delta[i].abs()).sqrt();
            let wanted = (step[i] / dt).clamp(-brake, brake);
            let v = wanted
                .clamp(prev_velocity[i] - amax * dt, prev_velocity[i] + amax * dt)
                .clamp(-vmax, vmax);
            if (v * dt - delta[i]).abs() > 1e-15 {
                limited = true;
            }
            step[i] = v * dt;
        }
    }
    // Within the limits (a joint that starts outside them only moves inwards); the goal
    // always is, so only an acceleration overshoot is cut here.
    let mut q = prev + step;
    for (i, j) in arm.joints().iter().enumerate() {
        q[i] = q[i].clamp(j.lower.min(prev[i]), j.upper.max(prev[i]));
    }
    let velocity = (q - prev) / dt;
    (q, velocity, limited)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_all_joints_by_one_factor() {
        let arm = Arm::lab_volt_5150();
        let mut o = TrackerOptions::for_arm(&arm);
        o.max_velocity = [1.0; 5];
        let prev = Joints::zeros();
        let goal = Joints::new(0.5, 0.25, 0.0, -0.1, 0.0);
        let (q, v, limited) = step_towards(&arm, &o, &prev, &Joints::zeros(), &goal, 0.1);
        assert!(limited);
        assert!((q[0] - 0.1).abs() < 1e-15);
        assert!((q[1] - 0.05).abs() < 1e-15);
        assert!((q[3] + 0.02).abs() < 1e-15);
        assert!((v[0] - 1.0).abs() < 1e-12);
        let (q, _, limited) = step_towards(&arm, &o, &prev, &Joints::zeros(), &goal, 1.0);
        assert!(!limited);
        assert_eq!(q, goal);
    }

    #[test]
    fn acceleration_ramps_the_speed() {
        let arm = Arm::lab_volt_5150();
        let mut o = TrackerOptions::for_arm(&arm);
        o.max_velocity = [1.0; 5];
        o.max_acceleration = Some([2.0; 5]);
        let goal = Joints::new(1.0, 0.0, 0.0, 0.0, 0.0);
        let (q, v, limited) =
            step_towards(&arm, &o, &Joints::zeros(), &Joints::zeros(), &goal, 0.1);
        assert!(limited);
        assert!((v[0] - 0.2).abs() < 1e-12, "{v}");
        assert!((q[0] - 0.02).abs() < 1e-12);
    }
}
