//! The grid kernel: one octave of 2D improved noise along a row of constant y.
//!
//! Along a row every sample shares the lattice row, so the gradient hashes depend only on the
//! lattice column. The kernel hashes each column once ([`Lattice`]), then evaluates the samples
//! from those per-column coefficients: in plain Rust, or with AVX-512 or AVX2, where a small
//! window of columns sits in registers and each lane picks its column with a permute instead of
//! a gather. Every path performs the same f32 operations in the same order as
//! [`ImprovedNoise::noise2`], without fused multiply-adds, so all of them agree bit for bit.

use crate::simd::Kernel;

use super::improved::{fade32, lerp32, split_coordinate, wrap_cell, ImprovedNoise, GRAD_X, GRAD_Y};

/// Room left after the last lattice column so that a SIMD window load never reads past the end.
const PAD: usize = 32;

/// Per-column gradient coefficients of one lattice row pair, reused across rows by
/// [`RowScratch`] so that no row allocates.
#[derive(Debug, Default)]
pub(super) struct Lattice {
    /// `GRAD_X` of the corner hash on lattice row `yi` (used at `dx = fx` or `fx - 1`).
    pub gx0: Vec<f32>,
    /// `GRAD_Y` on lattice row `yi` (used at `dy = fy`).
    pub gy0: Vec<f32>,
    /// `GRAD_X` on lattice row `yi + 1`.
    pub gx1: Vec<f32>,
    /// `GRAD_Y` on lattice row `yi + 1` (used at `dy = fy - 1`).
    pub gy1: Vec<f32>,
}

impl Lattice {
    /// The coefficients of lattice columns `first_cell .. first_cell + columns` on lattice rows
    /// `yi` and `yi + 1`. They depend on the lattice row alone, so every row of a grid inside
    /// one lattice row can share them.
    pub fn fill(
        &mut self,
        noise: &ImprovedNoise,
        first_cell: f64,
        columns: usize,
        yi: usize,
        vbmi: bool,
    ) {
        // Whole blocks of 64 for the byte-permute path, then room for a SIMD window past the end.
        let len = columns.next_multiple_of(64) + PAD;
        for v in [&mut self.gx0, &mut self.gy0, &mut self.gx1, &mut self.gy1] {
            // Only grow: entries past `columns` may hold an earlier row's values, which the
            // SIMD window loads read but no lane ever selects.
            if v.len() < len {
                v.resize(len, 0.0);
            }
        }
        self.hash(noise, first_cell, columns, yi, true, vbmi);
    }

    /// [`Self::fill`] for a lattice that holds lattice row `yi - 1` (mod 256) of the same
    /// columns: its upper row is lattice row `yi`'s lower row, so only the new upper row is
    /// hashed.
    pub fn advance(
        &mut self,
        noise: &ImprovedNoise,
        first_cell: f64,
        columns: usize,
        yi: usize,
        vbmi: bool,
    ) {
        std::mem::swap(&mut self.gx0, &mut self.gx1);
        std::mem::swap(&mut self.gy0, &mut self.gy1);
        self.hash(noise, first_cell, columns, yi, false, vbmi);
    }

    /// Hashes the upper row of lattice row `yi`, and the lower one if `lower`.
    fn hash(
        &mut self,
        noise: &ImprovedNoise,
        first_cell: f64,
        columns: usize,
        yi: usize,
        lower: bool,
        vbmi: bool,
    ) {
        let first = wrap_cell(first_cell);
        #[cfg(target_arch = "x86_64")]
        if vbmi {
            // SAFETY: `vbmi` is only set when the CPU reports AVX-512 F, BW and VBMI.
            unsafe { self.fill_vbmi(noise, first, columns, yi, lower) };
            return;
        }
        let _ = vbmi;
        let hash_row = |row: usize, gx: &mut [f32], gy: &mut [f32]| {
            for (k, (x, y)) in gx[..columns].iter_mut().zip(&mut gy[..columns]).enumerate() {
                (*x, *y) = noise.corner(noise.column_hash(first + k, yi) + row);
            }
        };
        if lower {
            hash_row(0, &mut self.gx0, &mut self.gy0);
        }
        hash_row(1, &mut self.gx1, &mut self.gy1);
    }

    /// The same table lookups for 64 columns at a time: the 256-byte permutation sits in four
    /// registers and each lookup is two byte permutes and a blend on the index's top bit; byte
    /// arithmetic wraps modulo 256 exactly as the reference's doubled table does.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw,avx512vbmi")]
    unsafe fn fill_vbmi(
        &mut self,
        noise: &ImprovedNoise,
        first: usize,
        columns: usize,
        yi: usize,
        lower: bool,
    ) {
        use std::arch::x86_64::*;
        let perm = noise.permutation();
        // SAFETY: `perm` has 256 bytes: four loads of 64.
        let t =
            unsafe { [0, 64, 128, 192].map(|o| _mm512_loadu_si512(perm.as_ptr().add(o).cast())) };
        let lookup = |idx: __m512i| {
            let lo = _mm512_permutex2var_epi8(t[0], idx, t[1]);
            let hi = _mm512_permutex2var_epi8(t[2], idx, t[3]);
            _mm512_mask_blend_epi8(_mm512_movepi8_mask(idx), lo, hi)
        };
        let iota: [u8; 64] = std::array::from_fn(|i| i as u8);
        // SAFETY: 64 bytes.
        let iota = unsafe { _mm512_loadu_si512(iota.as_ptr().cast()) };
        let y = _mm512_set1_epi8(yi as u8 as i8);
        let one = _mm512_set1_epi8(1);
        // SAFETY: 16 f32 each.
        let (grad_x, grad_y) = unsafe {
            (
                _mm512_loadu_ps(GRAD_X.as_ptr()),
                _mm512_loadu_ps(GRAD_Y.as_ptr()),
            )
        };
        let mut k = 0;
        while k < columns {
            let xi = _mm512_add_epi8(_mm512_set1_epi8((first + k) as u8 as i8), iota);
            let a = _mm512_add_epi8(lookup(xi), y);
            let h0 = lookup(lookup(a));
            let h1 = lookup(lookup(_mm512_add_epi8(a, one)));
            let mut h0b = [0u8; 64];
            let mut h1b = [0u8; 64];
            // SAFETY: 64-byte buffers.
            unsafe {
                _mm512_storeu_si512(h0b.as_mut_ptr().cast(), h0);
                _mm512_storeu_si512(h1b.as_mut_ptr().cast(), h1);
            }
            for q in 0..4 {
                // SAFETY: 16 bytes from a 64-byte buffer; k + 16 * q + 16 <= len (len is a
                // multiple of 64 above columns).
                unsafe {
                    let i0 = _mm512_cvtepu8_epi32(_mm_loadu_si128(h0b.as_ptr().add(16 * q).cast()));
                    let i1 = _mm512_cvtepu8_epi32(_mm_loadu_si128(h1b.as_ptr().add(16 * q).cast()));
                    // permutexvar reads the low 4 bits of each index: `hash & 15`.
                    let at = k + 16 * q;
                    let store = |gx: &mut [f32], gy: &mut [f32], hash: __m512i| {
                        _mm512_storeu_ps(
                            gx.as_mut_ptr().add(at),
                            _mm512_permutexvar_ps(hash, grad_x),
                        );
                        _mm512_storeu_ps(
                            gy.as_mut_ptr().add(at),
                            _mm512_permutexvar_ps(hash, grad_y),
                        );
                    };
                    if lower {
                        store(&mut self.gx0, &mut self.gy0, i0);
                    }
                    store(&mut self.gx1, &mut self.gy1, i1);
                }
            }
            k += 64;
        }
    }
}

/// Reusable buffers for row evaluation; one per thread.
#[derive(Debug)]
pub struct RowScratch {
    lattice: Lattice,
    kernel: Kernel,
    /// Whether the AVX-512 kernel may hash lattice columns with byte permutes (VBMI).
    vbmi: bool,
}

impl Default for RowScratch {
    fn default() -> Self {
        Self::new(Kernel::detect())
    }
}

impl RowScratch {
    /// Scratch space that evaluates rows with `kernel`. A kernel the CPU lacks falls back to
    /// the best it has.
    #[must_use]
    pub fn new(kernel: Kernel) -> Self {
        let kernel = kernel.supported();
        Self {
            lattice: Lattice::default(),
            kernel,
            vbmi: kernel.has_vbmi(),
        }
    }

    /// The kernel in use.
    #[must_use]
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }
}

/// The affine map from a world coordinate to a lattice coordinate: `(w + offset) * frequency + shift`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    pub offset: f64,
    pub frequency: f64,
    pub shift: f64,
}

impl Axis {
    #[inline]
    pub fn lattice(&self, w: f64) -> f64 {
        (w + self.offset) * self.frequency + self.shift
    }
}

/// Adds `amplitude * noise2(axis_x(x), y)` to `acc[i]` for each `x = xs[i]`.
///
/// `xs` must be non-decreasing (a grid row); `y` is the row's lattice coordinate.
pub(crate) fn accumulate_octave(
    noise: &ImprovedNoise,
    xs: &[f64],
    axis_x: Axis,
    y: f64,
    amplitude: f32,
    acc: &mut [f32],
    scratch: &mut RowScratch,
) {
    assert_eq!(xs.len(), acc.len(), "one accumulator per sample");
    let (Some(&first), Some(&last)) = (xs.first(), xs.last()) else {
        return;
    };
    debug_assert!(xs.windows(2).all(|w| w[0] <= w[1]), "row must be sorted");
    let first_cell = axis_x.lattice(first).floor();
    let last_cell = axis_x.lattice(last).floor();
    // Column k is lattice cell first_cell + k; a sample in column j also needs column j + 1.
    let span = last_cell - first_cell;
    if span > 2.0 * xs.len() as f64 {
        // Far more lattice columns than samples (the noise aliases at this spacing anyway):
        // hashing every column would cost more than sampling each point on its own.
        for (a, &x) in acc.iter_mut().zip(xs) {
            *a += amplitude * noise.noise2(axis_x.lattice(x), y);
        }
        return;
    }
    let columns = span as usize + 2;
    let (yi, fy) = split_coordinate(y);
    scratch
        .lattice
        .fill(noise, first_cell, columns, yi, scratch.vbmi);
    accumulate_on_lattice(
        &scratch.lattice,
        first_cell,
        xs,
        axis_x,
        fy,
        amplitude,
        acc,
        scratch.kernel,
    );
}

/// Adds `amplitude * noise2` to `acc[i]` for each `x = xs[i]` on a lattice row already hashed
/// into `lattice` from lattice column `first_cell` on: `fy` is the row's offset inside the
/// lattice row, and `lattice` holds every column the samples read.
#[allow(clippy::too_many_arguments)]
pub(super) fn accumulate_on_lattice(
    lattice: &Lattice,
    first_cell: f64,
    xs: &[f64],
    axis_x: Axis,
    fy: f32,
    amplitude: f32,
    acc: &mut [f32],
    kernel: Kernel,
) {
    let row = Row {
        lattice,
        axis_x,
        first_cell,
        fy,
        fy1: fy - 1.0,
        v: fade32(fy),
        amplitude,
    };
    match kernel {
        Kernel::Scalar => row.scalar(xs, acc),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `RowScratch::new` only keeps a SIMD kernel the CPU reports (`supported`).
        Kernel::Avx512 => unsafe { row.avx512(xs, acc) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Kernel::Avx2 => unsafe { row.avx2(xs, acc) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => row.scalar(xs, acc),
    }
}

struct Row<'a> {
    lattice: &'a Lattice,
    axis_x: Axis,
    first_cell: f64,
    fy: f32,
    fy1: f32,
    v: f32,
    amplitude: f32,
}

impl Row<'_> {
    /// One sample: the operations of `ImprovedNoise::noise2`, from the cached columns.
    #[inline(always)]
    fn sample(&self, x: f64) -> f32 {
        let t = self.axis_x.lattice(x);
        let cell = t.floor();
        let fx = (t - cell) as f32;
        let j = (cell - self.first_cell) as usize;
        let l = self.lattice;
        let g00 = l.gx0[j] * fx + l.gy0[j] * self.fy;
        let g10 = l.gx0[j + 1] * (fx - 1.0) + l.gy0[j + 1] * self.fy;
        let g01 = l.gx1[j] * fx + l.gy1[j] * self.fy1;
        let g11 = l.gx1[j + 1] * (fx - 1.0) + l.gy1[j + 1] * self.fy1;
        let u = fade32(fx);
        lerp32(self.v, lerp32(u, g00, g10), lerp32(u, g01, g11))
    }

    fn scalar(&self, xs: &[f64], acc: &mut [f32]) {
        for (a, &x) in acc.iter_mut().zip(xs) {
            *a += self.amplitude * self.sample(x);
        }
    }

    /// 16 samples at a time. Each lane's column lies in a 32-column window starting at the first
    /// lane's column, fetched with one two-table permute per coefficient. Where the row's
    /// frequency is so high that 16 samples span more than 30 columns, those lanes go scalar.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512dq")]
    unsafe fn avx512(&self, xs: &[f64], acc: &mut [f32]) {
        use std::arch::x86_64::*;
        const LANES: usize = 16;
        let l = self.lattice;
        let columns = l.gx0.len();
        let offset = _mm512_set1_pd(self.axis_x.offset);
        let frequency = _mm512_set1_pd(self.axis_x.frequency);
        let shift = _mm512_set1_pd(self.axis_x.shift);
        let first_cell = _mm512_set1_pd(self.first_cell);
        let one = _mm512_set1_ps(1.0);
        let six = _mm512_set1_ps(6.0);
        let fifteen = _mm512_set1_ps(15.0);
        let ten = _mm512_set1_ps(10.0);
        let v = _mm512_set1_ps(self.v);
        let (fy, fy1) = (_mm512_set1_ps(self.fy), _mm512_set1_ps(self.fy1));
        let amplitude = _mm512_set1_ps(self.amplitude);
        let max_rel = _mm512_set1_epi32(30);
        let n = xs.len() / LANES * LANES;
        let mut i = 0;
        while i < n {
            // Lattice coordinates in f64, two halves of eight lanes.
            let half = |k: usize| {
                // SAFETY: i + k + 8 <= n <= xs.len().
                let x = unsafe { _mm512_loadu_pd(xs.as_ptr().add(i + k)) };
                let t = _mm512_add_pd(_mm512_mul_pd(_mm512_add_pd(x, offset), frequency), shift);
                let cell = _mm512_roundscale_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(t);
                let fx = _mm512_cvtpd_ps(_mm512_sub_pd(t, cell));
                let j = _mm512_cvttpd_epi32(_mm512_sub_pd(cell, first_cell));
                (fx, j)
            };
            let (fx_lo, j_lo) = half(0);
            let (fx_hi, j_hi) = half(8);
            let fx = _mm512_insertf32x8::<1>(_mm512_castps256_ps512(fx_lo), fx_hi);
            let j = _mm512_inserti32x8::<1>(_mm512_castsi256_si512(j_lo), j_hi);
            let j0 = _mm_cvtsi128_si32(_mm512_castsi512_si128(j));
            let rel = _mm512_sub_epi32(j, _mm512_set1_epi32(j0));
            let fits = _mm512_cmpgt_epi32_mask(rel, max_rel) == 0
                && j0 >= 0
                && (j0 as usize) + 2 * LANES <= columns;
            if !fits {
                for k in i..i + LANES {
                    acc[k] += self.amplitude * self.sample(xs[k]);
                }
                i += LANES;
                continue;
            }
            let rel1 = _mm512_add_epi32(rel, _mm512_set1_epi32(1));
            let base = j0 as usize;
            let pick = |table: &[f32], idx: __m512i| {
                // SAFETY: base + 32 <= columns == table.len(), checked by `fits`.
                unsafe {
                    let lo = _mm512_loadu_ps(table.as_ptr().add(base));
                    let hi = _mm512_loadu_ps(table.as_ptr().add(base + LANES));
                    _mm512_permutex2var_ps(lo, idx, hi)
                }
            };
            let fx1 = _mm512_sub_ps(fx, one);
            let corner = |gx: &[f32], gy: &[f32], idx, dx, dy| {
                _mm512_add_ps(
                    _mm512_mul_ps(pick(gx, idx), dx),
                    _mm512_mul_ps(pick(gy, idx), dy),
                )
            };
            let g00 = corner(&l.gx0, &l.gy0, rel, fx, fy);
            let g10 = corner(&l.gx0, &l.gy0, rel1, fx1, fy);
            let g01 = corner(&l.gx1, &l.gy1, rel, fx, fy1);
            let g11 = corner(&l.gx1, &l.gy1, rel1, fx1, fy1);
            // fade(fx) = fx * fx * fx * (fx * (fx * 6 - 15) + 10), in that order.
            let inner = _mm512_add_ps(
                _mm512_mul_ps(fx, _mm512_sub_ps(_mm512_mul_ps(fx, six), fifteen)),
                ten,
            );
            let u = _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(fx, fx), fx), inner);
            let lerp = |t: __m512, a: __m512, b: __m512| {
                _mm512_add_ps(a, _mm512_mul_ps(t, _mm512_sub_ps(b, a)))
            };
            let value = lerp(v, lerp(u, g00, g10), lerp(u, g01, g11));
            // SAFETY: i + LANES <= n <= acc.len() (the lengths are asserted equal).
            unsafe {
                let dst = acc.as_mut_ptr().add(i);
                _mm512_storeu_ps(
                    dst,
                    _mm512_add_ps(_mm512_loadu_ps(dst), _mm512_mul_ps(amplitude, value)),
                );
            }
            i += LANES;
        }
        self.scalar(&xs[n..], &mut acc[n..]);
    }

    /// 8 samples at a time: a 16-column window from two in-lane permutes and a blend.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn avx2(&self, xs: &[f64], acc: &mut [f32]) {
        use std::arch::x86_64::*;
        const LANES: usize = 8;
        let l = self.lattice;
        let columns = l.gx0.len();
        let offset = _mm256_set1_pd(self.axis_x.offset);
        let frequency = _mm256_set1_pd(self.axis_x.frequency);
        let shift = _mm256_set1_pd(self.axis_x.shift);
        let first_cell = _mm256_set1_pd(self.first_cell);
        let one = _mm256_set1_ps(1.0);
        let six = _mm256_set1_ps(6.0);
        let fifteen = _mm256_set1_ps(15.0);
        let ten = _mm256_set1_ps(10.0);
        let v = _mm256_set1_ps(self.v);
        let (fy, fy1) = (_mm256_set1_ps(self.fy), _mm256_set1_ps(self.fy1));
        let amplitude = _mm256_set1_ps(self.amplitude);
        let seven = _mm256_set1_epi32(7);
        let n = xs.len() / LANES * LANES;
        let mut i = 0;
        while i < n {
            let half = |k: usize| {
                // SAFETY: i + k + 4 <= n <= xs.len().
                let x = unsafe { _mm256_loadu_pd(xs.as_ptr().add(i + k)) };
                let t = _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(x, offset), frequency), shift);
                let cell = _mm256_floor_pd(t);
                let fx = _mm256_cvtpd_ps(_mm256_sub_pd(t, cell));
                let j = _mm256_cvttpd_epi32(_mm256_sub_pd(cell, first_cell));
                (fx, j)
            };
            let (fx_lo, j_lo) = half(0);
            let (fx_hi, j_hi) = half(4);
            let fx = _mm256_set_m128(fx_hi, fx_lo);
            let j = _mm256_set_m128i(j_hi, j_lo);
            let j0 = _mm_cvtsi128_si32(j_lo);
            let rel = _mm256_sub_epi32(j, _mm256_set1_epi32(j0));
            let too_far = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(
                rel,
                _mm256_set1_epi32(14),
            )));
            if too_far != 0 || j0 < 0 || (j0 as usize) + 2 * LANES > columns {
                for k in i..i + LANES {
                    acc[k] += self.amplitude * self.sample(xs[k]);
                }
                i += LANES;
                continue;
            }
            let rel1 = _mm256_add_epi32(rel, _mm256_set1_epi32(1));
            let base = j0 as usize;
            let pick = |table: &[f32], idx: __m256i| {
                // SAFETY: base + 16 <= columns == table.len(), checked above.
                unsafe {
                    let lo = _mm256_loadu_ps(table.as_ptr().add(base));
                    let hi = _mm256_loadu_ps(table.as_ptr().add(base + LANES));
                    let from_lo = _mm256_permutevar8x32_ps(lo, idx);
                    let from_hi = _mm256_permutevar8x32_ps(hi, idx);
                    let use_hi = _mm256_castsi256_ps(_mm256_cmpgt_epi32(idx, seven));
                    _mm256_blendv_ps(from_lo, from_hi, use_hi)
                }
            };
            let fx1 = _mm256_sub_ps(fx, one);
            let corner = |gx: &[f32], gy: &[f32], idx, dx, dy| {
                _mm256_add_ps(
                    _mm256_mul_ps(pick(gx, idx), dx),
                    _mm256_mul_ps(pick(gy, idx), dy),
                )
            };
            let g00 = corner(&l.gx0, &l.gy0, rel, fx, fy);
            let g10 = corner(&l.gx0, &l.gy0, rel1, fx1, fy);
            let g01 = corner(&l.gx1, &l.gy1, rel, fx, fy1);
            let g11 = corner(&l.gx1, &l.gy1, rel1, fx1, fy1);
            let inner = _mm256_add_ps(
                _mm256_mul_ps(fx, _mm256_sub_ps(_mm256_mul_ps(fx, six), fifteen)),
                ten,
            );
            let u = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(fx, fx), fx), inner);
            let lerp = |t: __m256, a: __m256, b: __m256| {
                _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)))
            };
            let value = lerp(v, lerp(u, g00, g10), lerp(u, g01, g11));
            // SAFETY: i + LANES <= n <= acc.len() (the lengths are asserted equal).
            unsafe {
                let dst = acc.as_mut_ptr().add(i);
                _mm256_storeu_ps(
                    dst,
                    _mm256_add_ps(_mm256_loadu_ps(dst), _mm256_mul_ps(amplitude, value)),
                );
            }
            i += LANES;
        }
        self.scalar(&xs[n..], &mut acc[n..]);
    }
}
