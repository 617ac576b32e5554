//! Batch FK and IK over flat, row-major `f64` buffers the caller owns.
//!
//! The layout is numpy's C order, so that a binding can pass an array's memory without a
//! copy: joint rows are `5` values (rad), poses are `16` values, a 4 × 4 homogeneous
//! `base_from_tool` matrix row by row (the last row `0 0 0 1`). Nothing is allocated per pose.
//! With the default cargo feature `parallel` the rows are computed on rayon's current pool
//! (the caller's, inside [`rayon::ThreadPool::install`]) in chunks of [`BATCH_CHUNK`] rows.
//! A buffer of the wrong length is an error ([`ModelError::BufferLength`]), never a panic.
//! FK and IK of closed-form arms run on SIMD lanes across rows (`batch/simd.rs`,
//! `batch/ik_simd.rs`), compiled twice on x86-64 and chosen at run time (`batch/dispatch.rs`).

use nalgebra::Matrix4;

use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::ModelError;
use crate::ik::IkOptions;

pub use dispatch::{SimdLevel, force_baseline_simd, simd_level};

mod dispatch;
pub(crate) mod ik_simd;
pub(crate) mod simd;

/// Values of a joint row in the batch buffers.
pub const JOINTS_LEN: usize = 5;
/// Values of a pose row: a 4 × 4 matrix, row-major.
pub const POSE_LEN: usize = 16;
/// Rows per parallel task: large enough that scheduling costs nothing next to the rows,
/// small enough to balance two to a few dozen cores.
pub const BATCH_CHUNK: usize = 512;

/// The number of rows of a buffer of `len` values, `width` a row, or the error naming it.
fn rows_of(buffer: &'static str, len: usize, width: usize) -> Result<usize, ModelError> {
    if len.is_multiple_of(width) {
        Ok(len / width)
    } else {
        Err(ModelError::BufferLength {
            buffer,
            len,
            expected: (len / width + 1) * width,
        })
    }
}

/// `Ok` when `buffer` has `expected` values.
fn check_len(buffer: &'static str, len: usize, expected: usize) -> Result<(), ModelError> {
    if len == expected {
        Ok(())
    } else {
        Err(ModelError::BufferLength {
            buffer,
            len,
            expected,
        })
    }
}

/// Runs `chunk(first_row, out_chunk, flags_chunk)` over chunks of [`BATCH_CHUNK`] rows of
/// `out` (`width` values a row) and `flags`: in parallel with the feature `parallel` when
/// there is more than one chunk, on the calling thread otherwise (no pool round trip for a
/// small batch).
fn for_chunks<T, F>(out: &mut [f64], flags: &mut [T], width: usize, chunk: F)
where
    T: Send,
    F: Fn(usize, &mut [f64], &mut [T]) + Sync,
{
    #[cfg(feature = "parallel")]
    if flags.len() > BATCH_CHUNK {
        use rayon::prelude::*;
        out.par_chunks_mut(BATCH_CHUNK * width)
            .zip(flags.par_chunks_mut(BATCH_CHUNK))
            .enumerate()
            .for_each(|(c, (out, flags))| chunk(c * BATCH_CHUNK, out, flags));
        return;
    }
    for (c, (out, flags)) in out
        .chunks_mut(BATCH_CHUNK * width)
        .zip(flags.chunks_mut(BATCH_CHUNK))
        .enumerate()
    {
        chunk(c * BATCH_CHUNK, out, flags);
    }
}

/// Runs `row(i, out_row, flag)` for every row of `out` (`width` values a row) and `flags`,
/// in chunks as [`for_chunks`].
fn for_rows<T, F>(out: &mut [f64], flags: &mut [T], width: usize, row: F)
where
    T: Send,
    F: Fn(usize, &mut [f64], &mut T) + Sync,
{
    for_chunks(out, flags, width, |first, out, flags| {
        for (k, (o, f)) in out.chunks_exact_mut(width).zip(flags).enumerate() {
            row(first + k, o, f);
        }
    });
}

/// The scalar FK of one joint row into one pose row: [`Arm::fk_matrix`], or NaN everywhere
/// for a row with a value that is not finite.
#[inline]
fn fk_row(arm: &Arm, q: &[f64], out: &mut [f64]) {
    if !q.iter().all(|v| v.is_finite()) {
        out.fill(f64::NAN);
        return;
    }
    let m = arm.fk_frame(&Joints::from_column_slice(q)).to_homogeneous();
    for r in 0..4 {
        for c in 0..4 {
            out[4 * r + c] = m[(r, c)];
        }
    }
}

/// The scalar IK of one pose row from one joint row: [`Arm::ik_with`]'s joints and `true`, or
/// NaN joints and `false`.
#[inline]
fn ik_row(
    arm: &Arm,
    target: &[f64],
    current: &[f64],
    options: IkOptions,
    out: &mut [f64],
    ok: &mut bool,
) {
    let t = Matrix4::from_row_slice(target);
    let cur = Joints::from_column_slice(current);
    if let Ok(s) = arm.ik_with(&t, &cur, options) {
        out.copy_from_slice(s.q.as_slice());
        *ok = true;
    } else {
        out.fill(f64::NAN);
        *ok = false;
    }
}

/// Joint row `i` of a flat buffer.
#[cfg(test)]
#[inline]
fn joints_at(q: &[f64], i: usize) -> Joints {
    Joints::from_column_slice(&q[i * JOINTS_LEN..(i + 1) * JOINTS_LEN])
}

impl Arm {
    /// FK of every joint row of `q` (`n × 5`, rad) into `out` (`n × 16`, row-major 4 × 4
    /// `base_from_tool` matrices): [`Arm::fk_matrix`] of every row, and NaN everywhere for a
    /// row with a value that is not finite.
    ///
    /// The closed form runs four rows at a time on SIMD lanes (256-bit AVX2 when the CPU has
    /// it, see [`simd_level`]; the same formulas and the same `sin_cos`, so every value equals
    /// [`Arm::fk_matrix`]'s to the bit); an arm whose FK is a file's chain (a fitted URDF) runs
    /// row by row.
    ///
    /// ```
    /// use lv5150_kin::Arm;
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let q: Vec<f64> = [arm.home(), arm.home()].iter().flat_map(|q| q.iter().copied()).collect();
    /// let mut out = vec![0.0; 2 * 16];
    /// arm.fk_batch(&q, &mut out)?;
    /// assert_eq!(out[15], 1.0);
    /// assert_eq!(out[..16], out[16..]);
    /// # Ok::<(), lv5150_kin::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// [`ModelError::BufferLength`] when `q` is not whole rows or `out` is not 16 values for
    /// every row of `q`.
    pub fn fk_batch(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        let n = rows_of("q", q.len(), JOINTS_LEN)?;
        check_len("out", out.len(), n * POSE_LEN)?;
        let mut unit = vec![(); n];
        if self.refined().is_some() {
            for_rows(out, &mut unit, POSE_LEN, |i, o, ()| {
                fk_row(self, &q[i * JOINTS_LEN..(i + 1) * JOINTS_LEN], o);
            });
        } else {
            let kernel = simd::FkKernel::new(self);
            for_chunks(out, &mut unit, POSE_LEN, |first, o, rows| {
                let q = &q[first * JOINTS_LEN..(first + rows.len()) * JOINTS_LEN];
                kernel.rows(q, o);
            });
        }
        Ok(())
    }

    /// [`Arm::ik_with`] of every pose of `targets` (`n × 16`, row-major 4 × 4 matrices) from
    /// `current` (one joint row for all, or `n × 5`): the solution's joints into `q_out`
    /// (`n × 5`) and `true` into `ok`, or NaN joints and `false` for a pose with no solution or
    /// that is not a valid rigid transform. Returns how many poses solved.
    ///
    /// ```
    /// use lv5150_kin::{Arm, IkOptions};
    ///
    /// let arm = Arm::lab_volt_5150();
    /// let mut targets = vec![0.0; 32];
    /// arm.fk_batch(arm.home().as_slice(), &mut targets[..16])?;
    /// targets[16 + 3] = 5.0; // the second pose 5 m away: out of reach
    /// let (mut q, mut ok) = (vec![0.0; 10], vec![false; 2]);
    /// let solved = arm.ik_batch(&targets, arm.home().as_slice(), IkOptions::default(), &mut q, &mut ok)?;
    /// assert_eq!((solved, ok), (1, vec![true, false]));
    /// assert!(q[5].is_nan());
    /// # Ok::<(), lv5150_kin::ModelError>(())
    /// ```
    ///
    /// # Errors
    /// [`ModelError::BufferLength`] when a buffer does not fit the number of poses.
    pub fn ik_batch(
        &self,
        targets: &[f64],
        current: &[f64],
        options: IkOptions,
        q_out: &mut [f64],
        ok: &mut [bool],
    ) -> Result<usize, ModelError> {
        let n = rows_of("targets", targets.len(), POSE_LEN)?;
        if current.len() != JOINTS_LEN {
            check_len("current", current.len(), n * JOINTS_LEN)?;
        }
        check_len("q_out", q_out.len(), n * JOINTS_LEN)?;
        check_len("ok", ok.len(), n)?;
        let shared = current.len() == JOINTS_LEN;
        let cur = |i: usize| {
            if shared {
                current
            } else {
                &current[i * JOINTS_LEN..(i + 1) * JOINTS_LEN]
            }
        };
        match ik_simd::IkKernel::new(self, options) {
            Some(kernel) => for_chunks(q_out, ok, JOINTS_LEN, |first, o, flags| {
                let rows = first..first + flags.len();
                let targets = &targets[rows.start * POSE_LEN..rows.end * POSE_LEN];
                let current = if shared {
                    current
                } else {
                    &current[rows.start * JOINTS_LEN..rows.end * JOINTS_LEN]
                };
                kernel.rows(targets, current, shared, o, flags);
            }),
            None => for_rows(q_out, ok, JOINTS_LEN, |i, o, flag| {
                ik_row(
                    self,
                    &targets[i * POSE_LEN..(i + 1) * POSE_LEN],
                    cur(i),
                    options,
                    o,
                    flag,
                );
            }),
        }
        Ok(ok.iter().filter(|&&b| b).count())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrong_lengths_are_errors() {
        let arm = Arm::lab_volt_5150();
        let mut out = vec![0.0; 16];
        assert!(matches!(
            arm.fk_batch(&[0.0; 6], &mut out),
            Err(ModelError::BufferLength { buffer: "q", .. })
        ));
        assert!(matches!(
            arm.fk_batch(&[0.0; 10], &mut out),
            Err(ModelError::BufferLength {
                buffer: "out",
                len: 16,
                expected: 32
            })
        ));
        let (mut q, mut ok) = (vec![0.0; 5], vec![false; 1]);
        let opts = IkOptions::default();
        assert!(
            arm.ik_batch(&out, &[0.0; 4], opts, &mut q, &mut ok)
                .is_err()
        );
        assert!(
            arm.ik_batch(&out, &[0.0; 5], opts, &mut q, &mut [])
                .is_err()
        );
    }

    #[test]
    fn batch_equals_a_loop_across_chunks() {
        let arm = Arm::lab_volt_5150();
        let n = 2 * BATCH_CHUNK + 7;
        let q: Vec<f64> = (0..n)
            .flat_map(|i| {
                let t = i as f64 * 0.01;
                [t.sin(), 1.2 + 0.3 * t.cos(), -1.0 + 0.2 * t.sin(), 0.5, t]
            })
            .collect();
        let mut poses = vec![0.0; n * POSE_LEN];
        arm.fk_batch(&q, &mut poses).unwrap();
        let (mut back, mut ok) = (vec![0.0; n * JOINTS_LEN], vec![false; n]);
        let solved = arm
            .ik_batch(&poses, &q, IkOptions::default(), &mut back, &mut ok)
            .unwrap();
        for i in 0..n {
            let qi = joints_at(&q, i);
            let m = arm.fk_matrix(&qi);
            let row = Matrix4::from_row_slice(&poses[i * POSE_LEN..(i + 1) * POSE_LEN]);
            assert_eq!(row, m, "row {i}");
            let expected = arm.ik(&m, &qi).ok().map(|s| s.q);
            assert_eq!(ok[i], expected.is_some(), "row {i}");
            if let Some(e) = expected {
                assert_eq!(joints_at(&back, i), e, "row {i}");
            }
        }
        assert_eq!(solved, ok.iter().filter(|&&b| b).count());
        assert!(solved > n / 2);
    }
}
