//! Numbers as a person reads them in a message, one way for the crate and its front ends
//! (the CLI, the viewer, the bindings): [`Sig`] for any quantity, [`Deg`] for an angle.

use std::fmt;

/// A number as a person reads it in a message: up to six significant digits, in scientific
/// notation when very large or very small (1e308 is not printed as 309 digits, 5e-324 not as
/// 324, 1e-7 mm not as "0.000").
///
/// ```
/// use lv5150_kin::format::Sig;
/// assert_eq!(Sig(12.345_678_9).to_string(), "12.3457");
/// assert_eq!(Sig(5e-324).to_string(), "4.94066e-324");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sig(pub f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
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
            f.write_str(no_negative_zero(&text))
        } else {
            write!(f, "{v:.5e}")
        }
    }
}

/// An angle given in radians, printed in degrees with a `°`: two decimals unless the format
/// asks for others (`{:.3}`), never "-0.00°"; not finite, as [`Sig`] prints it.
///
/// ```
/// use lv5150_kin::format::Deg;
/// assert_eq!(Deg(std::f64::consts::FRAC_PI_2).to_string(), "90.00°");
/// assert_eq!(format!("{:.1}", Deg(-1e-9)), "0.0°");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deg(pub f64);

impl fmt::Display for Deg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let deg = self.0.to_degrees();
        if !deg.is_finite() {
            return write!(f, "{}°", Sig(deg));
        }
        let decimals = f.precision().unwrap_or(2);
        let text = format!("{deg:.decimals$}");
        write!(f, "{}°", no_negative_zero(&text))
    }
}

/// `text` without the minus sign of a number that printed as zero ("-0.00").
fn no_negative_zero(text: &str) -> &str {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest,
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::{Deg, Sig};

    #[test]
    fn numbers_read_as_a_person_reads_them() {
        assert_eq!(Sig(1e308).to_string(), "1.00000e308");
        assert_eq!(Sig(0.5).to_string(), "0.5");
        assert_eq!(Sig(12.345_678_9).to_string(), "12.3457");
        assert_eq!(Sig(1.2e-7).to_string(), "1.20000e-7");
        assert_eq!(Sig(0.0).to_string(), "0");
        assert_eq!(Sig(-0.0).to_string(), "0");
        assert_eq!(Sig(f64::NAN).to_string(), "NaN");
        assert_eq!(Sig(-250.0).to_string(), "-250");
        assert_eq!(Sig(5e-324).to_string(), "4.94066e-324");
    }

    #[test]
    fn angles_read_in_degrees_without_a_negative_zero() {
        assert_eq!(Deg(std::f64::consts::PI).to_string(), "180.00°");
        assert_eq!(format!("{:.3}", Deg(-0.5_f64.to_radians())), "-0.500°");
        assert_eq!(Deg(-1e-6).to_string(), "0.00°");
        assert_eq!(Deg(f64::INFINITY).to_string(), "inf°");
    }
}
