//! Values of the fuzz inputs: edge cases mixed with raw bit patterns, joint picks within
//! the limits, and "current" configurations.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use arbitrary::Arbitrary;
use lv5150_kin::{Arm, Joints};

/// Values the solver and the validators treat specially.
pub const NICE: [f64; 28] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    0.19025,
    0.115,
    0.2554,
    PI,
    -PI,
    FRAC_PI_2,
    -FRAC_PI_2,
    TAU,
    1e-9,
    -1e-9,
    1e-12,
    1e-15,
    1e-300,
    5e-324,
    1e3,
    1_000.000_000_000_1,
    1e4,
    1e6,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN_POSITIVE,
];

/// A number: an edge case, a small decimal, or any bit pattern.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Num {
    /// One of [`NICE`].
    Nice(u8),
    /// `i / 1000`.
    Small(i16),
    /// Any f64.
    Raw(u64),
}

impl Num {
    /// The value.
    #[must_use]
    pub fn get(self) -> f64 {
        match self {
            Num::Nice(i) => NICE[usize::from(i) % NICE.len()],
            Num::Small(i) => f64::from(i) / 1000.0,
            Num::Raw(b) => f64::from_bits(b),
        }
    }
}

/// How to pick one joint value of a configuration within the limits.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum JointPick {
    /// Exactly at the lower limit.
    Lower,
    /// Exactly at the upper limit.
    Upper,
    /// One of 0, ±π/2, ±π (a singular or wrap-around value), when within the limits.
    Special(u8),
    /// A special value moved by `10^-(6 + k % 7)` (1e-6 to 1e-12), signed.
    NearSpecial(u8, u8, bool),
    /// Uniform within the limits (wide limits clipped to ±3π).
    Uniform(u64),
}

const SPECIAL: [f64; 5] = [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI];

/// The limits of joint `i`, infinite ones replaced so that the range spans at most 3 turns
/// (and always lies within the limits, however far from zero they are).
fn clip(arm: &Arm, i: usize) -> (f64, f64) {
    let j = &arm.joints()[i];
    let lo = if j.lower.is_finite() {
        j.lower
    } else {
        (-3.0 * PI).min(j.upper - 2.0 * PI)
    };
    (lo, j.upper.min(lo + 6.0 * PI))
}

/// A configuration within the limits of `arm`.
#[must_use]
pub fn config_within(arm: &Arm, picks: &[JointPick; 5]) -> Joints {
    Joints::from_fn(|i, _| {
        let (lo, hi) = clip(arm, i);
        let v = match picks[i] {
            JointPick::Lower => lo,
            JointPick::Upper => hi,
            JointPick::Special(k) => SPECIAL[usize::from(k) % SPECIAL.len()],
            JointPick::NearSpecial(k, e, neg) => {
                let d = 10f64.powi(-(6 + i32::from(e % 7)));
                SPECIAL[usize::from(k) % SPECIAL.len()] + if neg { -d } else { d }
            }
            #[allow(clippy::cast_precision_loss)]
            JointPick::Uniform(b) => lo + (hi - lo) * (b as f64 / u64::MAX as f64),
        };
        if v >= lo && v <= hi {
            v
        } else {
            lo + 0.5 * (hi - lo)
        }
    })
}

/// A "current" configuration: any bit pattern (raw), or one within the limits.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Current {
    /// Any five f64 (most are refused as invalid; that path is fuzzed too).
    Raw([u64; 5]),
    /// Within the limits.
    Within([JointPick; 5]),
}

impl Current {
    /// The configuration.
    #[must_use]
    pub fn get(&self, arm: &Arm) -> Joints {
        match self {
            Current::Raw(b) => Joints::from_fn(|i, _| f64::from_bits(b[i])),
            Current::Within(p) => config_within(arm, p),
        }
    }
}
