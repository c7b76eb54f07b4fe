//! Which instruction set the batch runs with: AVX-512 or AVX2 where the processor has it
//! (detected once), else the portable build; each entry point compiles the same generic
//! loop for its target.

use super::*;

/// The instruction set a batch's kernel was compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512 (F, DQ, VL): 8 f64 per register.
    Avx512,
    /// AVX2 with FMA: 4 f64 per register.
    Avx2,
    /// The target's baseline (SSE2 on x86-64: 2 f64 per register).
    Baseline,
}

impl Isa {
    /// The best the CPU running this has.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// Whether this CPU can run code compiled for `self`.
    pub fn available(self) -> bool {
        matches!(
            (self, Isa::detect()),
            (Isa::Baseline, _) | (Isa::Avx2, Isa::Avx2 | Isa::Avx512) | (Isa::Avx512, Isa::Avx512)
        )
    }

    /// Its name, as printed by the benchmarks.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Baseline => "baseline",
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
pub(super) fn run_avx512<const W: usize, F: FnMut(&[[f64; 4]]) -> bool>(
    b: &mut Batch,
    n: usize,
    each: F,
    first: &mut Option<LaneError>,
    steady: bool,
    fast: bool,
) {
    if fast && W == 8 {
        run_any::<W, F, true>(b, n, each, first, steady)
    } else {
        run_any::<W, F, false>(b, n, each, first, steady)
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) fn run_avx2<const W: usize, F: FnMut(&[[f64; 4]]) -> bool>(
    b: &mut Batch,
    n: usize,
    each: F,
    first: &mut Option<LaneError>,
    steady: bool,
) {
    run_any::<W, F, false>(b, n, each, first, steady)
}

#[inline(always)]
pub(super) fn run_any<const W: usize, F: FnMut(&[[f64; 4]]) -> bool, const FAST: bool>(
    b: &mut Batch,
    n: usize,
    each: F,
    first: &mut Option<LaneError>,
    steady: bool,
) {
    if steady {
        run_steady::<W, F, FAST>(b, n, each, first)
    } else {
        run_lanes::<W, F, FAST>(b, n, each, first)
    }
}
