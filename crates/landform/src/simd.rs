//! The one place where Landform chooses an instruction set.
//!
//! Every kernel with a SIMD path asks this module which [`Kernel`] to use and runs through
//! `with_kernel` (plain loops the compiler vectorises, compiled once more with AVX2) or matches
//! on the kernel for hand-written intrinsics (the noise rows). All paths perform the same IEEE
//! operations in the same order, so every path gives the same bits: nothing is contracted into
//! a fused multiply-add, and the few written as `mul_add` are fused on every path (an FMA
//! instruction with AVX2 and above, the C library's `fma` in portable code). The tests compare
//! each available path with the portable one.
//!
//! The environment variable `LANDFORM_SIMD` caps the choice for the whole process: `portable`
//! (or `scalar`) forces the portable path, `avx2` stops below AVX-512. CI runs the library tests
//! once with `LANDFORM_SIMD=portable`, so the portable bodies are tested on machines that never
//! pick them.

use std::sync::OnceLock;

/// An instruction set a kernel can run with, slowest first. All give identical bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kernel {
    /// Portable Rust, one sample at a time.
    Scalar,
    /// 8 lanes of AVX2 with FMA (x86-64).
    Avx2,
    /// 16 lanes of AVX-512F with DQ (x86-64).
    Avx512,
}

impl Kernel {
    /// The fastest kernel this CPU supports, capped by `LANDFORM_SIMD` (read once).
    #[must_use]
    pub fn detect() -> Self {
        static ACTIVE: OnceLock<Kernel> = OnceLock::new();
        *ACTIVE.get_or_init(|| {
            let cap = std::env::var("LANDFORM_SIMD")
                .ok()
                .and_then(|v| Self::from_name(&v))
                .unwrap_or(Self::Avx512);
            Self::cpu_best().min(cap)
        })
    }

    /// The fastest kernel the CPU supports, ignoring `LANDFORM_SIMD`: asked of the CPU once
    /// and kept (every kernel call checks it, some ninety times a row of a chunk; the feature
    /// tests it took cost about 3 % of a chunk's instructions).
    #[must_use]
    #[inline]
    pub fn cpu_best() -> Self {
        static BEST: OnceLock<Kernel> = OnceLock::new();
        *BEST.get_or_init(Self::ask_cpu)
    }

    /// [`Self::cpu_best`], asked of the CPU.
    fn ask_cpu() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                return Self::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Self::Avx2;
            }
        }
        Self::Scalar
    }

    /// Every kernel this CPU can run (ignoring `LANDFORM_SIMD`, so tests can compare them all),
    /// slowest first.
    #[must_use]
    pub fn available() -> Vec<Self> {
        let best = Self::cpu_best();
        [Self::Scalar, Self::Avx2, Self::Avx512]
            .into_iter()
            .filter(|k| *k <= best)
            .collect()
    }

    /// `self` if the CPU supports it, else the best kernel it does.
    #[must_use]
    pub fn supported(self) -> Self {
        self.min(Self::cpu_best())
    }

    /// A short lower-case name: `scalar`, `avx2` or `avx512`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Scalar => "scalar",
            Self::Avx2 => "avx2",
            Self::Avx512 => "avx512",
        }
    }

    /// The kernel named `name` (`scalar` or `portable`, `avx2`, `avx512`).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "scalar" | "portable" => Some(Self::Scalar),
            "avx2" => Some(Self::Avx2),
            "avx512" => Some(Self::Avx512),
            _ => None,
        }
    }

    /// Whether the AVX-512 noise kernel may hash lattice columns with byte permutes (VBMI).
    #[must_use]
    pub(crate) fn has_vbmi(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self.supported() == Self::Avx512
                && std::arch::is_x86_feature_detected!("avx512bw")
                && std::arch::is_x86_feature_detected!("avx512vbmi")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }
}

/// Runs `body` compiled for `kernel`: with AVX2 and FMA enabled when `kernel` is AVX2 or above
/// and the CPU has them, else as portable code. `body` should be plain element-wise loops over
/// slices (marked `#[inline(always)]` where it calls helpers) so that the compiler can vectorise
/// them in the AVX2 copy; the result is the same either way.
#[inline(always)]
pub(crate) fn with_kernel<R>(kernel: Kernel, body: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if kernel.supported() >= Kernel::Avx2 {
            // SAFETY: `supported` caps the kernel at what the CPU reports, so AVX2 is present.
            return unsafe { run_avx2(body) };
        }
    }
    let _ = kernel;
    body()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn run_avx2<R>(body: impl FnOnce() -> R) -> R {
    body()
}

/// [`with_kernel`] that also compiles `body` with AVX-512 (F and DQ) when `kernel` is AVX-512:
/// for loops that gain from the wider lanes. The result is the same on every path.
#[inline(always)]
pub(crate) fn with_wide_kernel<R>(kernel: Kernel, body: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if kernel.supported() == Kernel::Avx512 {
            // SAFETY: `supported` caps the kernel at what the CPU reports (AVX-512 F and DQ).
            return unsafe { run_avx512(body) };
        }
    }
    with_kernel(kernel, body)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
#[inline]
unsafe fn run_avx512<R>(body: impl FnOnce() -> R) -> R {
    body()
}
