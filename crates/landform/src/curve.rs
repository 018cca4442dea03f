//! Remap curves: the first document's AnimationCurve, as a monotone cubic through key points.
//!
//! Between keys the curve is a cubic Hermite segment whose tangents follow Fritsch and Carlson
//! (1980): where the keys do not rise or fall, the curve does not either, so a flat run of keys
//! gives a true plateau and a steep run exaggerates peaks without overshooting. Outside the keys
//! the curve holds the end values.

use crate::limits::{MAX_CURVE_VALUE, MIN_CURVE_STEP};
use crate::simd::{self, Kernel};

/// A monotone cubic remap curve. Build one with [`Curve::new`]; the keys are validated there.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Key inputs, in f32 as evaluated.
    xs: Vec<f32>,
    /// The last key's output, held beyond the last key.
    end: f32,
    /// Per segment, the cubic `c0 + d * (c1 + d * (c2 + d * c3))` in `d = x - xs[i]`, computed
    /// in f64 from the keys and stored in f32.
    segments: Vec<[f32; 4]>,
    /// For curves of at most [`TABLE`] segments: each segment's first key and its four
    /// coefficients laid across one register each (a lane a segment), so that the SIMD kernels
    /// pick a value's segment with one permute per table instead of a select per key (AVX2
    /// for curves of at most [`LANES`] segments, AVX-512 for up to [`TABLE`]).
    tables: Option<[[f32; TABLE]; 5]>,
}

/// Values evaluated together by [`Curve::remap_slice`]: one AVX2 register of f32.
const LANES: usize = 8;

/// Segments an AVX-512 register holds: the most a curve may have for the permuted kernels.
const TABLE: usize = 16;

/// A permuted kernel's constants, each broadcast to a register `V`: the first and last keys,
/// the inner keys (the first `inner` of `keys`, room for `K`: as many as the kernel takes, so
/// that the AVX2 kernel keeps its seven), the tables, the end value and the bounds.
struct Splats<V, const K: usize> {
    first: V,
    last: V,
    keys: [V; K],
    inner: usize,
    tables: [V; 5],
    end: V,
    lo: V,
    hi: V,
}

/// Why a list of keys is not a curve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CurveError {
    /// Fewer than two keys.
    #[error("a curve needs at least 2 keys, got {0}")]
    TooFewKeys(usize),
    /// A key is NaN or infinite.
    #[error("key {index} is not finite")]
    NotFinite {
        /// Index of the key.
        index: usize,
    },
    /// A key's input or output lies beyond ±[`MAX_CURVE_VALUE`].
    #[error("key {index} has a value beyond ±{MAX_CURVE_VALUE:e}")]
    OutOfRange {
        /// Index of the key.
        index: usize,
    },
    /// Key inputs must increase by at least [`MIN_CURVE_STEP`] (in f32, as evaluated).
    #[error(
        "key inputs must increase by at least {MIN_CURVE_STEP:e}, but key {index} ({x}) is not \
         that far above the one before it"
    )]
    NotIncreasing {
        /// Index of the offending key.
        index: usize,
        /// Its input value.
        x: f64,
    },
}

impl Curve {
    /// A curve through `keys`, each `[input, output]`, inputs strictly increasing.
    ///
    /// # Errors
    /// If there are fewer than two keys, a key is not finite, or inputs do not increase.
    pub fn new(keys: &[[f64; 2]]) -> Result<Self, CurveError> {
        if keys.len() < 2 {
            return Err(CurveError::TooFewKeys(keys.len()));
        }
        for (index, k) in keys.iter().enumerate() {
            if !k[0].is_finite() || !k[1].is_finite() {
                return Err(CurveError::NotFinite { index });
            }
            if k[0].abs() > MAX_CURVE_VALUE || k[1].abs() > MAX_CURVE_VALUE {
                return Err(CurveError::OutOfRange { index });
            }
            // The curve runs in f32: keys distinct in f64 may be one in f32.
            if index > 0
                && f64::from(k[0] as f32) - f64::from(keys[index - 1][0] as f32) < MIN_CURVE_STEP
            {
                return Err(CurveError::NotIncreasing { index, x: k[0] });
            }
        }
        let xs: Vec<f64> = keys.iter().map(|k| k[0]).collect();
        let ys: Vec<f64> = keys.iter().map(|k| k[1]).collect();
        let n = xs.len();
        let secants: Vec<f64> = (0..n - 1)
            .map(|i| (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]))
            .collect();
        let mut tangents = vec![0.0; n];
        tangents[0] = secants[0];
        tangents[n - 1] = secants[n - 2];
        for i in 1..n - 1 {
            tangents[i] = if secants[i - 1] * secants[i] <= 0.0 {
                0.0
            } else {
                (secants[i - 1] + secants[i]) / 2.0
            };
        }
        // Fritsch-Carlson: limit the tangents so each segment stays monotone.
        for i in 0..n - 1 {
            if secants[i] == 0.0 {
                tangents[i] = 0.0;
                tangents[i + 1] = 0.0;
                continue;
            }
            let a = tangents[i] / secants[i];
            let b = tangents[i + 1] / secants[i];
            let r = a * a + b * b;
            if r > 9.0 {
                let t = 3.0 / r.sqrt();
                tangents[i] = t * a * secants[i];
                tangents[i + 1] = t * b * secants[i];
            }
        }
        // The Hermite segment between keys i and i+1, expanded into powers of (x - xs[i]).
        let segments: Vec<[f32; 4]> = (0..n - 1)
            .map(|i| {
                let h = xs[i + 1] - xs[i];
                let (m0, m1, s) = (tangents[i], tangents[i + 1], secants[i]);
                [
                    ys[i],
                    m0,
                    (3.0 * s - 2.0 * m0 - m1) / h,
                    (m0 + m1 - 2.0 * s) / (h * h),
                ]
                .map(|c| c as f32)
            })
            .collect();
        let xs: Vec<f32> = xs.iter().map(|&x| x as f32).collect();
        let tables = (segments.len() <= TABLE).then(|| {
            let mut t = [[0.0; TABLE]; 5];
            for (i, seg) in segments.iter().enumerate() {
                t[0][i] = xs[i];
                for (j, &c) in seg.iter().enumerate() {
                    t[j + 1][i] = c;
                }
            }
            t
        });
        Ok(Self {
            xs,
            end: ys[n - 1] as f32,
            segments,
            tables,
        })
    }

    /// The identity on [0, 1].
    #[must_use]
    pub fn identity() -> Self {
        Self::new(&[[0.0, 0.0], [1.0, 1.0]]).expect("two increasing finite keys")
    }

    /// The curve's value at `x`; the end values outside the keys. The same operations as
    /// [`Curve::remap_slice`], one lane of them.
    #[must_use]
    pub fn eval(&self, x: f32) -> f32 {
        self.eval_lanes([x; LANES])[0]
    }

    /// Replaces each value `v` with `eval(v)` clamped to `[lo, hi]`, bit for bit; vectorised
    /// with the kernel [`Kernel::detect`] picks.
    pub fn remap_slice(&self, values: &mut [f32], lo: f32, hi: f32) {
        self.remap_slice_with(Kernel::detect(), values, lo, hi);
    }

    /// [`Self::remap_slice`] compiled for `kernel` (every kernel gives the same bits).
    pub fn remap_slice_with(&self, kernel: Kernel, values: &mut [f32], lo: f32, hi: f32) {
        assert!(lo <= hi, "a remap's bounds are ordered");
        #[cfg(target_arch = "x86_64")]
        if let Some(tables) = &self.tables {
            if kernel.supported() == Kernel::Avx512 {
                // SAFETY: `supported` caps the kernel at what the CPU reports (AVX-512 F).
                unsafe { self.remap_permuted_avx512(tables, values, lo, hi) };
                return;
            }
            if kernel.supported() >= Kernel::Avx2 && self.segments.len() <= LANES {
                // SAFETY: `supported` caps the kernel at what the CPU reports, so AVX2 is
                // present.
                unsafe { self.remap_permuted(tables, values, lo, hi) };
                return;
            }
        }
        simd::with_kernel(
            kernel,
            #[inline(always)]
            || self.remap_slice_body(values, lo, hi),
        );
    }

    #[inline(always)]
    fn remap_slice_body(&self, values: &mut [f32], lo: f32, hi: f32) {
        let mut chunks = values.chunks_exact_mut(LANES);
        for chunk in &mut chunks {
            let y = self.eval_lanes(chunk.try_into().expect("LANES values"));
            for (v, y) in chunk.iter_mut().zip(y) {
                *v = y.clamp(lo, hi);
            }
        }
        let rest = chunks.into_remainder();
        if !rest.is_empty() {
            let mut lanes = [self.xs[0]; LANES];
            lanes[..rest.len()].copy_from_slice(rest);
            let y = self.eval_lanes(lanes);
            for (v, y) in rest.iter_mut().zip(y) {
                *v = y.clamp(lo, hi);
            }
        }
    }

    /// What the permuted kernels keep in registers of type `V` (`set1` broadcasts a value,
    /// `load` loads a table), made once per call.
    #[inline(always)]
    fn splats<V: Copy, const K: usize>(
        &self,
        tables: &[[f32; TABLE]; 5],
        (lo, hi): (f32, f32),
        set1: impl Fn(f32) -> V,
        load: impl Fn(&[f32; TABLE]) -> V,
    ) -> Splats<V, K> {
        let n = self.xs.len();
        debug_assert!(n - 2 <= K, "room for every inner key");
        let mut keys = [set1(0.0); K];
        for (k, &x) in keys.iter_mut().zip(&self.xs[1..n - 1]) {
            *k = set1(x);
        }
        Splats {
            first: set1(self.xs[0]),
            last: set1(self.xs[n - 1]),
            keys,
            inner: n - 2,
            tables: tables.each_ref().map(load),
            end: set1(self.end),
            lo: set1(lo),
            hi: set1(hi),
        }
    }

    /// [`Self::remap_slice_body`] with each value's segment picked by its index: the number of
    /// inner keys at or below it, which is the segment the select cascade of
    /// [`Self::eval_lanes`] ends on, and each table permuted by it. Selecting is moving bits,
    /// the clamps are the same comparisons (a NaN passes through both), and the cubic is the
    /// same operations without fused multiply-adds, so the bits are `eval`'s.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn remap_permuted(
        &self,
        tables: &[[f32; TABLE]; 5],
        values: &mut [f32],
        lo: f32,
        hi: f32,
    ) {
        use std::arch::x86_64::*;
        debug_assert!(
            self.segments.len() <= LANES,
            "at most eight segments in AVX2's tables"
        );
        // SAFETY: each table is `TABLE` f32, at least the eight loaded.
        let load = |t: &[f32; TABLE]| unsafe { _mm256_loadu_ps(t.as_ptr()) };
        let s: Splats<_, { LANES - 1 }> =
            self.splats(tables, (lo, hi), |v| _mm256_set1_ps(v), load);
        let (inner, [start, c0, c1, c2, c3]) = (&s.keys[..s.inner], s.tables);
        let (first, last, end, lo, hi) = (s.first, s.last, s.end, s.lo, s.hi);
        let eval = |x: __m256| -> __m256 {
            // `x.clamp(first, last)`: below `first` takes `first`, above `last` takes `last`.
            let x = _mm256_blendv_ps(x, first, _mm256_cmp_ps::<_CMP_LT_OQ>(x, first));
            let x = _mm256_blendv_ps(x, last, _mm256_cmp_ps::<_CMP_GT_OQ>(x, last));
            let mut index = _mm256_setzero_si256();
            for &k in inner {
                // A true comparison is all ones, -1: subtracting it counts the key.
                let at_or_above = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_GE_OQ>(x, k));
                index = _mm256_sub_epi32(index, at_or_above);
            }
            let pick = |t: __m256| _mm256_permutevar8x32_ps(t, index);
            let d = _mm256_sub_ps(x, pick(start));
            let v = _mm256_add_ps(pick(c2), _mm256_mul_ps(d, pick(c3)));
            let v = _mm256_add_ps(pick(c1), _mm256_mul_ps(d, v));
            let v = _mm256_add_ps(pick(c0), _mm256_mul_ps(d, v));
            let y = _mm256_blendv_ps(v, end, _mm256_cmp_ps::<_CMP_GE_OQ>(x, last));
            // `y.clamp(lo, hi)`.
            let y = _mm256_blendv_ps(y, lo, _mm256_cmp_ps::<_CMP_LT_OQ>(y, lo));
            _mm256_blendv_ps(y, hi, _mm256_cmp_ps::<_CMP_GT_OQ>(y, hi))
        };
        let mut chunks = values.chunks_exact_mut(LANES);
        for chunk in &mut chunks {
            // SAFETY: `chunk` is `LANES` f32.
            unsafe { _mm256_storeu_ps(chunk.as_mut_ptr(), eval(_mm256_loadu_ps(chunk.as_ptr()))) };
        }
        let rest = chunks.into_remainder();
        if !rest.is_empty() {
            let mut lanes = [self.xs[0]; LANES];
            lanes[..rest.len()].copy_from_slice(rest);
            // SAFETY: `lanes` is `LANES` f32.
            unsafe { _mm256_storeu_ps(lanes.as_mut_ptr(), eval(_mm256_loadu_ps(lanes.as_ptr()))) };
            rest.copy_from_slice(&lanes[..rest.len()]);
        }
    }

    /// [`Self::remap_permuted`] in AVX-512: sixteen values an operation, the comparisons as
    /// masks, and the row's last values through masked loads and stores.
    ///
    /// # Safety
    /// The CPU must support AVX-512 F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn remap_permuted_avx512(
        &self,
        tables: &[[f32; TABLE]; 5],
        values: &mut [f32],
        lo: f32,
        hi: f32,
    ) {
        use std::arch::x86_64::*;
        // SAFETY: each table is `TABLE` f32.
        let load = |t: &[f32; TABLE]| unsafe { _mm512_loadu_ps(t.as_ptr()) };
        let s: Splats<_, { TABLE - 1 }> =
            self.splats(tables, (lo, hi), |v| _mm512_set1_ps(v), load);
        let (inner, [start, c0, c1, c2, c3]) = (&s.keys[..s.inner], s.tables);
        let (first, last, end, lo, hi) = (s.first, s.last, s.end, s.lo, s.hi);
        let one = _mm512_set1_epi32(1);
        let eval = |x: __m512| -> __m512 {
            let x = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(x, first), x, first);
            let x = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_GT_OQ>(x, last), x, last);
            let mut index = _mm512_setzero_si512();
            for &k in inner {
                let at_or_above = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(x, k);
                index = _mm512_mask_add_epi32(index, at_or_above, index, one);
            }
            let pick = |t: __m512| _mm512_permutexvar_ps(index, t);
            let d = _mm512_sub_ps(x, pick(start));
            let v = _mm512_add_ps(pick(c2), _mm512_mul_ps(d, pick(c3)));
            let v = _mm512_add_ps(pick(c1), _mm512_mul_ps(d, v));
            let v = _mm512_add_ps(pick(c0), _mm512_mul_ps(d, v));
            let y = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_GE_OQ>(x, last), v, end);
            let y = _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(y, lo), y, lo);
            _mm512_mask_blend_ps(_mm512_cmp_ps_mask::<_CMP_GT_OQ>(y, hi), y, hi)
        };
        let mut chunks = values.chunks_exact_mut(TABLE);
        for chunk in &mut chunks {
            // SAFETY: `chunk` is `TABLE` f32.
            unsafe { _mm512_storeu_ps(chunk.as_mut_ptr(), eval(_mm512_loadu_ps(chunk.as_ptr()))) };
        }
        let rest = chunks.into_remainder();
        if !rest.is_empty() {
            let live: __mmask16 = (1 << rest.len()) - 1;
            // SAFETY: the mask covers the `rest.len()` values there are; the lanes past them
            // are neither read nor written.
            unsafe {
                let x = _mm512_maskz_loadu_ps(live, rest.as_ptr());
                _mm512_mask_storeu_ps(rest.as_mut_ptr(), live, eval(x));
            }
        }
    }

    /// The curve at `LANES` points: clamp to the keys, pick each lane's segment with compares
    /// and bitwise selects (no data-dependent branch), evaluate the cubic. Fixed-width lane
    /// arrays that the compiler keeps in vector registers.
    #[inline(always)]
    fn eval_lanes(&self, x: [f32; LANES]) -> [f32; LANES] {
        let n = self.xs.len();
        let (first, last) = (self.xs[0], self.xs[n - 1]);
        let mut xc = x;
        for v in &mut xc {
            *v = v.clamp(first, last);
        }
        let mut start = [first; LANES];
        let mut coef = self.segments[0].map(|c| [c; LANES]);
        for (&k, segment) in self.xs[1..n - 1].iter().zip(&self.segments[1..]) {
            let mut inside = [0u32; LANES];
            for (m, &v) in inside.iter_mut().zip(&xc) {
                *m = lane_mask(v >= k);
            }
            for l in 0..LANES {
                start[l] = select(inside[l], k, start[l]);
            }
            for (c, &s) in coef.iter_mut().zip(segment) {
                for l in 0..LANES {
                    c[l] = select(inside[l], s, c[l]);
                }
            }
        }
        let mut y = [0.0; LANES];
        for l in 0..LANES {
            let d = xc[l] - start[l];
            let v = coef[0][l] + d * (coef[1][l] + d * (coef[2][l] + d * coef[3][l]));
            y[l] = select(lane_mask(xc[l] >= last), self.end, v);
        }
        y
    }
}

/// All ones where `b`, else zero: a lane mask for [`select`].
#[inline(always)]
fn lane_mask(b: bool) -> u32 {
    0u32.wrapping_sub(u32::from(b))
}

/// `a` where `mask` is all ones, `b` where it is zero, bit for bit: written with integer bit
/// operations so that the compiler keeps it a vector blend rather than a branch per lane.
#[inline(always)]
fn select(mask: u32, a: f32, b: f32) -> f32 {
    f32::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_keys_and_holds_ends() {
        let c = Curve::new(&[[0.0, 0.0], [0.4, 0.1], [1.0, 1.0]]).unwrap();
        assert_eq!(c.eval(0.0), 0.0);
        assert!((c.eval(0.4) - 0.1).abs() < 1e-7);
        assert_eq!(c.eval(1.0), 1.0);
        assert_eq!(c.eval(-3.0), 0.0);
        assert_eq!(c.eval(7.0), 1.0);
    }

    #[test]
    fn flat_keys_give_a_plateau() {
        let c = Curve::new(&[[0.0, 0.0], [0.3, 0.2], [0.7, 0.2], [1.0, 1.0]]).unwrap();
        for i in 0..=100 {
            let x = 0.3 + 0.4 * i as f32 / 100.0;
            assert!((c.eval(x) - 0.2).abs() < 1e-7, "plateau broken at {x}");
        }
    }

    #[test]
    fn monotone_keys_give_a_monotone_curve() {
        let c = Curve::new(&[[0.0, 0.0], [0.1, 0.8], [0.2, 0.81], [1.0, 1.0]]).unwrap();
        let mut last = f32::NEG_INFINITY;
        for i in 0..=10_000 {
            let y = c.eval(i as f32 / 10_000.0);
            assert!(y >= last, "curve fell at step {i}");
            last = y;
        }
    }

    #[test]
    fn remap_slice_matches_eval_bit_for_bit() {
        let c =
            Curve::new(&[[0.0, 0.0], [0.3, 0.05], [0.5, 0.5], [0.7, 0.95], [1.0, 1.0]]).unwrap();
        let mut values: Vec<f32> = (0..1000).map(|i| i as f32 / 800.0 - 0.1).collect();
        let expected: Vec<f32> = values.iter().map(|&v| c.eval(v)).collect();
        c.remap_slice(&mut values, f32::MIN, f32::MAX);
        assert_eq!(values, expected);
    }

    #[test]
    fn every_kernel_remaps_with_evals_bits() {
        // 2 to 20 keys: both permuted kernels' tables (up to 8 and up to 16 segments) and the
        // select cascade past them; rows of every length up to 40 for the masked and padded
        // last values; inputs below, at and above every key, -0, NaN and both infinities.
        let mut rng = crate::seed::SplitMix64::new(7);
        for keys in 2..=20usize {
            let mut x = -0.3;
            let points: Vec<[f64; 2]> = (0..keys)
                .map(|_| {
                    x += 0.05 + 0.2 * rng.next_f64();
                    [x, 2.0 * rng.next_f64() - 0.5]
                })
                .collect();
            let c = Curve::new(&points).unwrap();
            let mut inputs: Vec<f32> = vec![-0.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
            for p in &points {
                let k = p[0] as f32;
                inputs.extend([k, k.next_down(), k.next_up(), k - 0.01, k + 0.01]);
            }
            inputs.extend((0..40).map(|_| (5.0 * rng.next_f64() - 2.0) as f32));
            for (lo, hi) in [(f32::MIN, f32::MAX), (0.0, 1.0), (0.25, 0.25)] {
                let expected: Vec<u32> = inputs
                    .iter()
                    .map(|&v| c.eval(v).clamp(lo, hi).to_bits())
                    .collect();
                for kernel in Kernel::available() {
                    for len in 0..=inputs.len().min(40) {
                        let mut got = inputs[..len].to_vec();
                        c.remap_slice_with(kernel, &mut got, lo, hi);
                        let bits: Vec<u32> = got.iter().map(|v| v.to_bits()).collect();
                        assert_eq!(
                            bits,
                            expected[..len],
                            "{keys} keys, {kernel:?}, {len} values"
                        );
                    }
                    let mut got = inputs.clone();
                    c.remap_slice_with(kernel, &mut got, lo, hi);
                    let bits: Vec<u32> = got.iter().map(|v| v.to_bits()).collect();
                    assert_eq!(bits, expected, "{keys} keys, {kernel:?}");
                }
            }
        }
    }

    #[test]
    fn bad_keys_are_refused() {
        assert_eq!(Curve::new(&[[0.0, 0.0]]), Err(CurveError::TooFewKeys(1)));
        assert_eq!(
            Curve::new(&[[0.0, 0.0], [0.0, 1.0]]),
            Err(CurveError::NotIncreasing { index: 1, x: 0.0 })
        );
        assert_eq!(
            Curve::new(&[[0.0, f64::NAN], [1.0, 1.0]]),
            Err(CurveError::NotFinite { index: 0 })
        );
    }
}
