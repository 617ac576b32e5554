//! Normalised time laws: the position `s` in [0, 1] of a move along its path over time,
//! as fast as a speed and an acceleration bound allow.

use super::Profile;

/// A normalised time law: position `s` in [0, 1] over duration `T`.
#[derive(Debug, Clone, Copy)]
pub(super) struct TimeLaw {
    profile: Profile,
    /// Total duration (s).
    pub duration: f64,
    /// For the trapezoid: peak speed (1/s) and acceleration (1/s²).
    v: f64,
    a: f64,
}

impl TimeLaw {
    /// The fastest law for a unit distance under speed `v` and acceleration `a`.
    pub(super) fn fastest(profile: Profile, v: f64, a: f64) -> TimeLaw {
        match profile {
            Profile::Trapezoidal => {
                if v * v / a <= 1.0 {
                    TimeLaw {
                        profile,
                        duration: 1.0 / v + v / a,
                        v,
                        a,
                    }
                } else {
                    // Triangle: never reaches v.
                    let vp = a.sqrt();
                    TimeLaw {
                        profile,
                        duration: 2.0 / vp,
                        v: vp,
                        a,
                    }
                }
            }
            Profile::Quintic => {
                // Peak speed 15/(8T), peak acceleration 10/(√3·T²).
                let t = (15.0 / (8.0 * v)).max((10.0 / (3f64.sqrt() * a)).sqrt());
                TimeLaw {
                    profile,
                    duration: t,
                    v: 15.0 / (8.0 * t),
                    a: 10.0 / (3f64.sqrt() * t * t),
                }
            }
        }
    }

    /// `(s, ṡ, s̈)` at time `t`.
    pub(super) fn eval(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.duration);
        match self.profile {
            Profile::Trapezoidal => {
                let (v, a, big_t) = (self.v, self.a, self.duration);
                let ta = v / a;
                if t < ta {
                    (0.5 * a * t * t, a * t, a)
                } else if t <= big_t - ta {
                    (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
                } else {
                    let r = big_t - t;
                    (1.0 - 0.5 * a * r * r, a * r, -a)
                }
            }
            Profile::Quintic => {
                let big_t = self.duration;
                let tau = t / big_t;
                let (t2, t3) = (tau * tau, tau * tau * tau);
                let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
                let sd = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / big_t;
                let sdd = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (big_t * big_t);
                (s, sd, sdd)
            }
        }
    }

    /// The time at which the law reaches `s` (for the quintic, by bisection).
    pub(super) fn time_at_fraction(&self, s: f64) -> f64 {
        match self.profile {
            Profile::Trapezoidal => self.time_at(s),
            Profile::Quintic => {
                let (mut lo, mut hi) = (0.0, self.duration);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if self.eval(mid).0 < s {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                hi
            }
        }
    }

    /// The time at which the trapezoid reaches `s` (inverse of `eval`).
    pub(super) fn time_at(&self, s: f64) -> f64 {
        let (v, a, big_t) = (self.v, self.a, self.duration);
        let sa = 0.5 * v * v / a;
        let s = s.clamp(0.0, 1.0);
        if s <= sa {
            (2.0 * s / a).sqrt()
        } else if s <= 1.0 - sa {
            v / a + (s - sa) / v
        } else {
            big_t - (2.0 * (1.0 - s) / a).sqrt()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Profile, TimeLaw};

    fn laws() -> Vec<TimeLaw> {
        let mut out = Vec::new();
        for profile in [Profile::Trapezoidal, Profile::Quintic] {
            // A cruise phase (v²/a < 1), a triangle (v²/a > 1), and tiny/huge bounds.
            for (v, a) in [(0.5, 1.0), (3.0, 1.0), (1e-3, 1e-3), (1e6, 1e6)] {
                out.push(TimeLaw::fastest(profile, v, a));
            }
        }
        out
    }

    #[test]
    fn every_law_goes_from_rest_at_zero_to_rest_at_one() {
        for law in laws() {
            let (s0, v0, _) = law.eval(0.0);
            let (s1, v1, _) = law.eval(law.duration);
            assert!(s0.abs() < 1e-12 && v0.abs() < 1e-12, "{law:?}");
            assert!(
                (s1 - 1.0).abs() < 1e-12 && v1.abs() * law.duration < 1e-9,
                "{law:?}"
            );
        }
    }

    #[test]
    fn laws_respect_their_bounds_and_never_go_back() {
        for (v, a) in [(0.5, 1.0), (3.0, 1.0)] {
            for profile in [Profile::Trapezoidal, Profile::Quintic] {
                let law = TimeLaw::fastest(profile, v, a);
                let mut last = 0.0;
                for k in 0..=1000 {
                    let t = law.duration * f64::from(k) / 1000.0;
                    let (s, sd, sdd) = law.eval(t);
                    assert!(s >= last - 1e-12, "{profile:?} goes back at t = {t}");
                    assert!(sd <= v * (1.0 + 1e-9) && sdd.abs() <= a * (1.0 + 1e-9));
                    last = s;
                }
            }
        }
    }

    #[test]
    fn time_at_inverts_eval() {
        for law in laws() {
            for k in 1..100 {
                let t = law.duration * f64::from(k) / 100.0;
                let s = law.eval(t).0;
                let back = law.time_at_fraction(s);
                assert!(
                    (back - t).abs() <= 1e-6 * law.duration,
                    "{law:?}: {t} vs {back}"
                );
            }
        }
    }

    #[test]
    fn the_trapezoid_takes_the_textbook_time() {
        // Unit distance, v = 0.5, a = 1: 1/v + v/a = 2.5 s; as a triangle (v = 3): 2/√a = 2 s.
        assert!((TimeLaw::fastest(Profile::Trapezoidal, 0.5, 1.0).duration - 2.5).abs() < 1e-12);
        assert!((TimeLaw::fastest(Profile::Trapezoidal, 3.0, 1.0).duration - 2.0).abs() < 1e-12);
    }
}
