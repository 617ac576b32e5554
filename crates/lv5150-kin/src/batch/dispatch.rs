//! The batch kernels' instructions chosen at run time: on x86-64 a CPU with AVX2 and FMA
//! runs them compiled for those features (the lanes of [`crate::math::f64x4::F64x4`] in 256-bit
//! registers, three-operand VEX code), any other CPU the baseline (SSE2) build. The detection
//! is `std::is_x86_feature_detected!`, which caches its answer. Elsewhere (aarch64, wasm32)
//! there is one build, the target's own.
//!
//! The results are the same to the bit either way: the kernels are the same source, with no
//! fused multiply-add (Rust never contracts `a * b + c` into one; the FMA feature only lets
//! LLVM use the VEX encodings that come with it), and every operation is IEEE-exact.

use std::sync::atomic::{AtomicBool, Ordering};

/// The instructions the batch kernels run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimdLevel {
    /// The target's baseline build (SSE2 on x86-64; NEON on aarch64; simd128 on wasm32 when
    /// the build enables it; scalar code elsewhere).
    Baseline,
    /// x86-64 with AVX2 and FMA, detected at run time.
    Avx2Fma,
}

/// Set by [`force_baseline_simd`]: the baseline build even on an AVX2 CPU.
static FORCE_BASELINE: AtomicBool = AtomicBool::new(false);

/// The instructions the batch kernels ([`crate::Arm::fk_batch`], [`crate::Arm::ik_batch`], the
/// reachability map) run on, on this CPU.
#[must_use]
pub fn simd_level() -> SimdLevel {
    #[cfg(target_arch = "x86_64")]
    if !FORCE_BASELINE.load(Ordering::Relaxed)
        && std::is_x86_feature_detected!("avx2")
        && std::is_x86_feature_detected!("fma")
    {
        return SimdLevel::Avx2Fma;
    }
    SimdLevel::Baseline
}

/// Runs the batch kernels on the baseline build even where AVX2 is detected (`true`), or
/// lets the detection choose again (`false`): for benchmarks and tests that compare the two
/// in one process. Not part of the stable API.
#[doc(hidden)]
pub fn force_baseline_simd(on: bool) {
    FORCE_BASELINE.store(on, Ordering::Relaxed);
}

/// A kernel call to be compiled once for each [`SimdLevel`]: its `run` must be
/// `#[inline(always)]`, as must everything it calls on the lanes, so that the code lands in
/// the feature-enabled wrapper.
pub(crate) trait Kernel {
    /// What the call returns.
    type Output;
    /// The call.
    fn run(self) -> Self::Output;
}

/// `kernel.run()` on the instructions of [`simd_level`].
#[inline]
pub(crate) fn run<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if simd_level() == SimdLevel::Avx2Fma {
        // SAFETY: `run_avx2_fma` needs the CPU to have AVX2 and FMA, and `simd_level` says
        // `Avx2Fma` only when `is_x86_feature_detected!` found both on this CPU.
        #[allow(unsafe_code)]
        return unsafe { run_avx2_fma(kernel) };
    }
    kernel.run()
}

/// `kernel.run()` compiled for AVX2 and FMA (the kernel inlined into it).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2_fma<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}
