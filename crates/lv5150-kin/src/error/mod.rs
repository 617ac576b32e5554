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

pub(crate) use crate::format::Sig;

/// A joint index (0 to 4) as a person reads it: `q1` to `q5`.
pub(crate) struct Q(pub usize);

impl std::fmt::Display for Q {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "q{}", self.0 + 1)
    }
}

/// The number of decimals that shows `value` apart from the bound of `[lower, upper]` it
/// lies outside of, printed in the same unit with `{:.d$}`: at least `min`, at most 12. A
/// message printing a limit with it never reads "−180.00° not in [−180.00°, 180.00°]".
///
/// ```
/// let (v, hi) = (180.0_f64, 3.14158_f64.to_degrees());
/// let d = lv5150_kin::decimals_apart(v, -hi, hi, 2);
/// assert_eq!(d, 3);
/// assert_eq!(format!("{v:.d$} not in [{:.d$}, {:.d$}]", -hi, hi), "180.000 not in [-179.999, 179.999]");
/// ```
#[must_use]
pub fn decimals_apart(value: f64, lower: f64, upper: f64, min: usize) -> usize {
    let bound = if value < lower {
        lower
    } else if value > upper {
        upper
    } else {
        return min;
    };
    if !(value.is_finite() && bound.is_finite() && value.abs().max(bound.abs()) < 1e12) {
        return min;
    }
    // Compared as numbers: "-0.00" and "0.00" do not tell a value from its bound either.
    let printed = |x: f64, d: usize| format!("{x:.d$}").parse::<f64>().unwrap_or(x);
    let mut d = min;
    while d < 12 && (printed(value, d) - printed(bound, d)).abs() < f64::MIN_POSITIVE {
        d += 1;
    }
    d
}

/// How far outside `[lower, upper]` `value` is, as a clause: `1.2e-4 rad beyond the upper
/// limit`; empty within.
pub(crate) fn beyond(value: f64, lower: f64, upper: f64) -> String {
    let (by, which) = if value < lower {
        (lower - value, "lower")
    } else if value > upper {
        (value - upper, "upper")
    } else {
        return String::new();
    };
    format!("{} rad beyond the {which} limit", Sig(by))
}

/// `value rad is outside [lower, upper] rad (… beyond the … limit)`, with the decimals that
/// show why (at least `min`).
pub(crate) fn rad_outside(value: f64, lower: f64, upper: f64, min: usize) -> String {
    let by = beyond(value, lower, upper);
    let by = if by.is_empty() {
        by
    } else {
        format!(" ({by})")
    };
    let (v, l, u) = (Sig(value).to_string(), Sig(lower), Sig(upper));
    // Six significant digits where they tell the value from its bound, else the decimals
    // that do.
    if v != l.to_string() && v != u.to_string() {
        return format!("{v} rad is outside [{l}, {u}] rad{by}");
    }
    let d = decimals_apart(value, lower, upper, min);
    format!("{value:.d$} rad is outside [{lower:.d$}, {upper:.d$}] rad{by}")
}
