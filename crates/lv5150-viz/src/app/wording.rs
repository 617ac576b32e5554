//! Messages and numbers as a person reads them in the viewer and the CLI: joints numbered
//! `q1`…`q5` as the tables number them (the core's errors count joints from 0), degrees
//! instead of radians, no "-0.00", no "1 samples".

use lv5150_kin::{IkError, PlanError};

/// The joint `index` (0 to 4) as the tables name it: `q1`…`q5`.
#[must_use]
pub fn joint_label(index: usize) -> String {
    format!("q{}", index + 1)
}

/// `value` with `decimals` decimals, without a minus sign on a value that rounds to zero.
#[must_use]
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
    }
}

/// An angle in degrees from radians, rounded to 12 significant digits: degrees a person
/// typed come back as typed (30° through radians is 29.999999999999996° otherwise), which
/// is what a report that echoes them prints.
#[must_use]
pub fn degrees(rad: f64) -> f64 {
    let deg = rad.to_degrees();
    if deg.is_finite() {
        format!("{deg:.11e}").parse().unwrap_or(deg)
    } else {
        deg
    }
}

/// `count` and the noun, in the singular for one: "1 sample", "61 samples".
#[must_use]
pub fn count(count: usize, singular: &str, plural: &str) -> String {
    if count == 1 {
        format!("1 {singular}")
    } else {
        format!("{count} {plural}")
    }
}

/// A planning error with the joints named `q1`…`q5` and angles in degrees.
#[must_use]
pub fn plan_error(error: &PlanError) -> String {
    match error {
        PlanError::EffortExceeded {
            time,
            joint,
            name,
            torque,
            limit,
            ..
        } => format!(
            "at t = {time:.2} s {} ({name}) needs {} N·m, more than its effort limit of {} N·m",
            joint_label(*joint),
            fixed(*torque, 2),
            fixed(*limit, 2)
        ),
        PlanError::OutsideLimits {
            which,
            joint,
            value,
            lower,
            upper,
        } => format!(
            "the {which} configuration has {} = {}° outside [{}°, {}°]",
            joint_label(*joint),
            fixed(value.to_degrees(), 2),
            fixed(lower.to_degrees(), 2),
            fixed(upper.to_degrees(), 2)
        ),
        PlanError::JointJump {
            time,
            joint,
            step,
            limit,
            ..
        } => format!(
            "at t = {time:.2} s {} jumps by {}° (at most {}° per sample)",
            joint_label(*joint),
            fixed(step.to_degrees(), 2),
            fixed(limit.to_degrees(), 2)
        ),
        PlanError::JointVelocity {
            time,
            joint,
            velocity,
            limit,
            ..
        } => format!(
            "at t = {time:.2} s {} would turn at {}°/s, over its limit of {}°/s",
            joint_label(*joint),
            fixed(velocity.to_degrees(), 1),
            fixed(limit.to_degrees(), 1)
        ),
        other => other.to_string(),
    }
}

/// An IK error with the joints named `q1`…`q5`.
#[must_use]
pub fn ik_error(error: &IkError) -> String {
    match error {
        IkError::OutsideLimits { violations } => {
            let each: Vec<String> = violations
                .iter()
                .map(|v| {
                    let joints: Vec<String> = v
                        .joints
                        .iter()
                        .map(|j| {
                            format!(
                                "{} = {}° not in [{}°, {}°]",
                                joint_label(j),
                                fixed(v.q[j].to_degrees(), 2),
                                fixed(v.lower[j].to_degrees(), 2),
                                fixed(v.upper[j].to_degrees(), 2)
                            )
                        })
                        .collect();
                    format!("candidate {}: {}", v.candidate, joints.join(", "))
                })
                .collect();
            format!(
                "{} outside the joint limits: {}",
                count(violations.len(), "exact solution", "exact solutions, all"),
                each.join("; ")
            )
        }
        IkError::InvalidCurrent { joint, value, .. } => format!(
            "invalid current configuration: {} is {value} rad",
            joint_label(*joint)
        ),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_loses_its_sign() {
        assert_eq!(fixed(-0.001, 2), "0.00");
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(fixed(-0.01, 2), "-0.01");
        assert_eq!(fixed(-12.0, 0), "-12");
        assert_eq!(fixed(1.23456, 2), "1.23");
    }

    #[test]
    #[allow(clippy::float_cmp, reason = "the exact value is the point")]
    fn degrees_come_back_as_typed() {
        assert_eq!(30.0_f64.to_radians().to_degrees(), 29.999_999_999_999_996);
        assert_eq!(degrees(30.0_f64.to_radians()), 30.0);
        assert_eq!(degrees(-128.5_f64.to_radians()), -128.5);
        assert_eq!(degrees(1e-9_f64.to_radians()), 1e-9);
        assert!(degrees(f64::NAN).is_nan());
    }

    #[test]
    fn counts_agree_with_their_noun() {
        assert_eq!(count(1, "sample", "samples"), "1 sample");
        assert_eq!(count(0, "sample", "samples"), "0 samples");
        assert_eq!(count(61, "sample", "samples"), "61 samples");
    }

    #[test]
    fn plan_errors_number_joints_as_the_table() {
        let e = PlanError::OutsideLimits {
            which: "goal",
            joint: 2,
            value: 3.0,
            lower: -1.0,
            upper: 1.0,
        };
        let text = plan_error(&e);
        assert!(text.contains("q3"), "{text}");
        assert!(!text.contains("joint 2"), "{text}");
        assert!(text.contains("171.89°"), "{text}");
    }
}
