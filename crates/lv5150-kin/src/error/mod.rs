//! The crate's error types, one file each.
//!
//! [`ModelError`] says why an arm description was refused; [`IkError`] says why a pose could
//! not be solved; [`PlanError`] why a motion could not be planned. Each is
//! `#[non_exhaustive]` and carries the offending joint, value and limit. Messages number the
//! joints as people read them, q1 to q5 from the base (the `joint` fields count from 0).

mod ik;
mod model;
mod plan;
mod urdf;

pub use ik::{IkError, LimitViolation};
pub use model::ModelError;
pub use plan::PlanError;
pub use urdf::UrdfError;

/// A joint index (0 to 4) as a person reads it: `q1` to `q5`.
pub(crate) struct Q(pub usize);

impl std::fmt::Display for Q {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "q{}", self.0 + 1)
    }
}

/// A number as a person reads it in a message: up to six significant digits, in scientific
/// notation when very large or very small (1e308 is not printed as 309 digits, 1e-7 mm not
/// as "0.000").
pub(crate) struct Sig(pub f64);

impl std::fmt::Display for Sig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
            // Plain notation, six significant digits, trailing zeros dropped.
            let digits = if v == 0.0 || !v.is_finite() {
                0
            } else {
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let d = (5 - v.abs().log10().floor() as i32).max(0) as usize;
                d
            };
            let text = format!("{v:.digits$}");
            let text = if text.contains('.') {
                text.trim_end_matches('0').trim_end_matches('.').to_owned()
            } else {
                text
            };
            f.write_str(&text)
        } else {
            write!(f, "{v:.5e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Sig;

    #[test]
    fn numbers_read_as_a_person_reads_them() {
        assert_eq!(Sig(1e308).to_string(), "1.00000e308");
        assert_eq!(Sig(0.5).to_string(), "0.5");
        assert_eq!(Sig(12.345_678_9).to_string(), "12.3457");
        assert_eq!(Sig(1.2e-7).to_string(), "1.20000e-7");
        assert_eq!(Sig(0.0).to_string(), "0");
        assert_eq!(Sig(f64::NAN).to_string(), "NaN");
        assert_eq!(Sig(-250.0).to_string(), "-250");
    }
}
