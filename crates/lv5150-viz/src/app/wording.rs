//! Numbers as a person reads them in the viewer and the CLI: joints numbered `q1`…`q5` as
//! the tables number them, no "-0.00", no "1 samples", degrees as typed. Messages are the
//! core's own (`Display` of its errors, with `lv5150_kin::format`), not re-worded here.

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
}
