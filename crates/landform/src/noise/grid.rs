//! The grid kernel: one fBm on row after row of a grid whose columns stay the same.
//!
//! On a grid, what a sample's noise needs splits three ways: what depends on its column alone
//! (its lattice column, the offset `fx` inside it and the fade of `fx`), what depends on the
//! lattice row alone (the corners' hashes, the same for every row until the rows cross into the
//! next lattice row) and what depends on the row (`fy`). [`FbmGrid`] computes the first once per
//! grid and the second once per lattice row. A row then walks the lattice columns: each
//! column's four corner coefficients (and their `fy` terms) are held in registers while its
//! run of samples is evaluated from `fx` and the fade alone, in plain loops the compiler
//! vectorises. The operations are those of [`ImprovedNoise::noise2`], in its order and without
//! fused multiply-adds; the ones moved out of the sample loop are the same operations on the
//! same inputs. So a grid gives the bits of [`Fbm::sample`] at every point.
//!
//! A lattice column's run must be long for this to pay: octaves with a few samples per lattice
//! cell are spread out instead ([`Spread`]): once per lattice row, every sample's four corner
//! gradients and `fx` terms are laid out per sample (moving on to the next lattice row, only
//! the new upper row is hashed and spread), and each row is one plain loop over samples.
//! Octaves with about one sample per lattice cell go through the row kernel ([`super::row`]),
//! and octaves whose lattice is finer than the grid are sampled point by point. Which path an
//! octave takes changes its speed, never a bit.

use std::ops::Range;

use super::fbm::{Fbm, Octave};
use super::improved::{fade32, lerp32, split_coordinate, ImprovedNoise};
use super::row::{accumulate_on_lattice, Lattice};
use crate::simd::{self, Kernel};
use crate::slot::{filled, Slot};

/// Octaves with fewer samples than this per lattice cell are laid out per sample
/// ([`Spread`]): the loop over a lattice column's run costs more to start than a short run
/// repays. (On the bench's grid, an AVX2 machine: runs of 32 samples are faster spread, runs
/// of 64 faster as runs.)
const MIN_RUN: f64 = 48.0;

/// Octaves with fewer samples than this per lattice cell (but no more than two lattice cells a
/// sample) go through the row kernel: a lattice row spread out per sample would serve too few
/// rows to repay spreading it.
const MIN_SPREAD: f64 = 1.5;

/// An [`Fbm`] prepared for the columns `xs` of a grid: [`FbmGrid::sample_row`] fills any run of
/// columns on any row with the values of [`Fbm::sample`], bit for bit. Rows are cheapest in
/// order of `z` (each lattice row is hashed once while the rows stay in it), but any order
/// gives the same values.
#[derive(Debug)]
pub struct FbmGrid<'a> {
    fbm: &'a Fbm,
    xs: &'a [f64],
    kernel: Kernel,
    vbmi: bool,
    octaves: Vec<OctaveGrid>,
}

#[derive(Debug)]
enum OctaveGrid {
    /// Octaves finer than the grid: each sample on its own.
    Points,
    /// Octaves on a lattice row at a time.
    Lattice(Box<OctaveLattice>),
}

/// One octave's lattice row over the grid's columns, kept while the rows stay in it.
#[derive(Debug)]
struct OctaveLattice {
    /// The lattice cell of the leftmost column.
    first_cell: f64,
    /// Lattice columns from `first_cell` that some sample reads (its cell and the next).
    columns: usize,
    /// The lattice row `lattice` holds, if any.
    yi: Option<usize>,
    /// Counts the lattice rows hashed into `lattice`, so that what was made from one can tell.
    generation: u64,
    /// Whether the lattice row of `generation` follows the one of `generation - 1`.
    advanced: bool,
    lattice: Lattice,
    path: Path,
}

/// How an octave on a lattice row evaluates its samples, by how many share a lattice cell.
#[derive(Debug)]
enum Path {
    /// Long runs of samples in each lattice cell.
    Runs(Runs),
    /// A few samples in each lattice cell.
    Spread(Box<Spread>),
    /// About one sample a lattice cell or fewer: the row kernel.
    Row,
}

impl OctaveLattice {
    fn new(octave: &Octave, xs: &[f64], per_cell: f64, kernel: Kernel) -> Self {
        let first_cell = octave.x.lattice(xs[0]).floor();
        let last_cell = octave.x.lattice(xs[xs.len() - 1]).floor();
        let path = if per_cell >= MIN_RUN {
            Path::Runs(Runs::new(octave, xs, first_cell, kernel))
        } else if per_cell >= MIN_SPREAD {
            Path::Spread(Box::new(Spread::new(octave, xs, first_cell, kernel)))
        } else {
            Path::Row
        };
        Self {
            first_cell,
            columns: (last_cell - first_cell) as usize + 2,
            yi: None,
            generation: 0,
            advanced: false,
            lattice: Lattice::default(),
            path,
        }
    }

    /// Makes `lattice` hold lattice row `yi`. From the lattice row just before it, only the
    /// new upper row is hashed (the old upper row becomes the lower one), and a spread octave
    /// keeps its blocks' lower halves the same way.
    fn hash_row(&mut self, noise: &ImprovedNoise, yi: usize, vbmi: bool) {
        if self.yi == Some(yi) {
            return;
        }
        let next = self.yi.is_some_and(|held| (held + 1) % 256 == yi);
        if next {
            self.lattice
                .advance(noise, self.first_cell, self.columns, yi, vbmi);
            if let Path::Spread(spread) = &mut self.path {
                spread.advance();
            }
        } else {
            self.lattice
                .fill(noise, self.first_cell, self.columns, yi, vbmi);
        }
        self.yi = Some(yi);
        self.generation += 1;
        self.advanced = next;
    }
}

/// Where each sample sits in its lattice cell, and where each lattice column's run begins.
#[derive(Debug)]
struct Runs {
    /// Each sample's lattice column, counted from the leftmost.
    col: Vec<u32>,
    /// The first sample of each lattice column, and one past the last.
    starts: Vec<u32>,
    /// Each sample's offset inside its lattice cell.
    fx: Vec<f32>,
    /// `fade32(fx)`.
    u: Vec<f32>,
}

/// Where each of the columns `xs` sits in `octave`'s lattice: its lattice column counted from
/// `first_cell`, its offset `fx` inside the cell and `fade32(fx)`. Worked out with `kernel`
/// (the floors are a library call in baseline x86-64 code, one instruction with AVX2; the same
/// values).
fn lattice_columns(
    octave: &Octave,
    xs: &[f64],
    first_cell: f64,
    kernel: Kernel,
) -> (Vec<u32>, Vec<f32>, Vec<f32>) {
    let mut col = vec![0u32; xs.len()];
    let mut fx = vec![0.0f32; xs.len()];
    simd::with_kernel(
        kernel,
        #[inline(always)]
        || {
            for ((&x, c), f) in xs.iter().zip(&mut col).zip(&mut fx) {
                let t = octave.x.lattice(x);
                let cell = t.floor();
                *c = (cell - first_cell) as u32;
                *f = (t - cell) as f32;
            }
        },
    );
    let u = fx.iter().map(|&f| fade32(f)).collect();
    (col, fx, u)
}

impl Runs {
    /// The runs of `octave` over the columns `xs` ([`lattice_columns`]).
    fn new(octave: &Octave, xs: &[f64], first_cell: f64, kernel: Kernel) -> Self {
        let (col, fx, u) = lattice_columns(octave, xs, first_cell, kernel);
        let columns = col.last().map_or(0, |&c| c as usize) + 1;
        let mut starts = vec![0u32; columns + 1];
        let mut i = 0;
        for (k, start) in starts.iter_mut().enumerate() {
            while i < col.len() && (col[i] as usize) < k {
                i += 1;
            }
            *start = i as u32;
        }
        Self { col, starts, fx, u }
    }

    /// Adds `amplitude * noise` on the lattice row `l` at offset `fy` to `acc`, the samples
    /// `range`, one lattice column's run at a time.
    #[inline(always)]
    fn accumulate(
        &self,
        l: &Lattice,
        range: Range<usize>,
        fy: f32,
        amplitude: f32,
        acc: &mut [f32],
    ) {
        let fy1 = fy - 1.0;
        let v = fade32(fy);
        let (k0, k1) = (
            self.col[range.start] as usize,
            self.col[range.end - 1] as usize,
        );
        for k in k0..=k1 {
            let lo = (self.starts[k] as usize).max(range.start);
            let hi = (self.starts[k + 1] as usize).min(range.end);
            // The corners' coefficients as noise2 forms them: `GRAD_X` times `fx` or `fx - 1`,
            // plus `GRAD_Y` times `fy` or `fy - 1`.
            let (x00, x10, x01, x11) = (l.gx0[k], l.gx0[k + 1], l.gx1[k], l.gx1[k + 1]);
            let (y00, y10, y01, y11) = (
                l.gy0[k] * fy,
                l.gy0[k + 1] * fy,
                l.gy1[k] * fy1,
                l.gy1[k + 1] * fy1,
            );
            let (fx, u) = (&self.fx[lo..hi], &self.u[lo..hi]);
            let out = &mut acc[lo - range.start..hi - range.start];
            add_in_vectors(
                out,
                #[inline(always)]
                |out: &mut [f32], at: usize| {
                    let (fx, u) = (&fx[at..at + out.len()], &u[at..at + out.len()]);
                    for i in 0..out.len() {
                        let (f, f1) = (fx[i], fx[i] - 1.0);
                        let g00 = x00 * f + y00;
                        let g10 = x10 * f1 + y10;
                        let g01 = x01 * f + y01;
                        let g11 = x11 * f1 + y11;
                        let value = lerp32(v, lerp32(u[i], g00, g10), lerp32(u[i], g01, g11));
                        out[i] += amplitude * value;
                    }
                },
            );
        }
    }
}

/// Samples a vector of [`add_in_vectors`] holds: sixteen `f32` in AVX-512.
const ADD_LANES: usize = 16;

/// `add(part, at)` (which adds each sample's term to `part`, the samples from `at` on) over all
/// of `out`, in whole vectors: a row (or a run of one lattice column) of at least
/// [`ADD_LANES`] samples adds its last vector's terms first, to a copy of the values before
/// any are added, then every whole vector from the start, then puts the copy back over the
/// samples both wrote (the same sums: each sample's is its own). So no run ends in a sample
/// at a time: a chunk's 131-sample rows spent a good part of each octave in those ends.
/// Shorter rows go a sample at a time.
#[inline(always)]
fn add_in_vectors(out: &mut [f32], add: impl Fn(&mut [f32], usize)) {
    let n = out.len();
    if n < ADD_LANES {
        add(out, 0);
        return;
    }
    let last = n - ADD_LANES;
    let mut end = [0.0f32; ADD_LANES];
    end.copy_from_slice(&out[last..]);
    add(&mut end, last);
    let whole = n - n % ADD_LANES;
    add(&mut out[..whole], 0);
    out[last..].copy_from_slice(&end);
}

/// Samples per block of [`Spread`]: a block is spread out from the lattice row at once.
const BLOCK: usize = 64;

/// For octaves with a few samples in each lattice cell: the held lattice row's corner terms
/// that do not depend on `fy`, laid out per sample once per lattice row, so that each row in
/// the lattice row is a plain loop over samples. A block of samples is spread out when a row
/// first reads it; moving on to the next lattice row, its upper half becomes the lower half.
#[derive(Debug)]
struct Spread {
    /// Each sample's lattice column, offset and fade ([`lattice_columns`]), padded to whole
    /// blocks with the last sample's.
    col: Vec<u32>,
    fx: Vec<f32>,
    u: Vec<f32>,
    /// Per sample, the corners on the lattice row's lower row (`lower`) and upper row
    /// (`upper`): `GRAD_X` of the sample's lattice column times `fx` and of the next column
    /// times `fx - 1`, as noise2 forms them, then the two columns' `GRAD_Y`.
    lower: [Vec<f32>; 4],
    upper: [Vec<f32>; 4],
    /// The lattice generation each block was spread from (0: none).
    stamp: Vec<u64>,
}

impl Spread {
    fn new(octave: &Octave, xs: &[f64], first_cell: f64, kernel: Kernel) -> Self {
        let (mut col, mut fx, mut u) = lattice_columns(octave, xs, first_cell, kernel);
        let len = col.len().next_multiple_of(BLOCK);
        let last = col.len() - 1;
        let (c, f, v) = (col[last], fx[last], u[last]);
        col.resize(len, c);
        fx.resize(len, f);
        u.resize(len, v);
        Self {
            col,
            fx,
            u,
            lower: std::array::from_fn(|_| vec![0.0; len]),
            upper: std::array::from_fn(|_| vec![0.0; len]),
            stamp: vec![0; len / BLOCK],
        }
    }

    /// The lattice moved on by one row: each block's upper half is the next lower half.
    fn advance(&mut self) {
        std::mem::swap(&mut self.lower, &mut self.upper);
    }

    /// Makes every block that `range` touches hold the lattice of `generation`, `l`; blocks
    /// of generation `generation - 1` keep their lower halves when `advanced`.
    fn spread(
        &mut self,
        l: &Lattice,
        (generation, advanced): (u64, bool),
        range: &Range<usize>,
        kernel: Kernel,
    ) {
        for b in range.start / BLOCK..range.end.div_ceil(BLOCK) {
            let was = std::mem::replace(&mut self.stamp[b], generation);
            if was == generation {
                continue;
            }
            let block = b * BLOCK..(b + 1) * BLOCK;
            let columns = (&self.col[..], &self.fx[..]);
            if !(advanced && was + 1 == generation) {
                spread_half(
                    kernel,
                    columns,
                    (&l.gx0, &l.gy0),
                    &mut self.lower,
                    block.clone(),
                );
            }
            spread_half(kernel, columns, (&l.gx1, &l.gy1), &mut self.upper, block);
        }
    }

    /// Adds `amplitude * noise` at offset `fy` inside the spread lattice row to `acc`, the
    /// samples `range` (spread already).
    #[inline(always)]
    fn accumulate(&self, range: Range<usize>, fy: f32, amplitude: f32, acc: &mut [f32]) {
        let (fy1, v) = (fy - 1.0, fade32(fy));
        let [a0, a1, a2, a3] = self.lower.each_ref().map(|t| &t[range.clone()]);
        let [b0, b1, b2, b3] = self.upper.each_ref().map(|t| &t[range.clone()]);
        let u = &self.u[range];
        add_in_vectors(
            acc,
            #[inline(always)]
            |acc: &mut [f32], at: usize| {
                let n = acc.len();
                let [a0, a1, a2, a3] = [a0, a1, a2, a3].map(|t| &t[at..at + n]);
                let [b0, b1, b2, b3] = [b0, b1, b2, b3].map(|t| &t[at..at + n]);
                let u = &u[at..at + n];
                for i in 0..n {
                    let g00 = a0[i] + a2[i] * fy;
                    let g10 = a1[i] + a3[i] * fy;
                    let g01 = b0[i] + b2[i] * fy1;
                    let g11 = b1[i] + b3[i] * fy1;
                    let value = lerp32(v, lerp32(u[i], g00, g10), lerp32(u[i], g01, g11));
                    acc[i] += amplitude * value;
                }
            },
        );
    }
}

/// One half of a [`Spread`]'s samples `samples` (`out`) from one lattice row's `gx` and `gy`,
/// the samples sitting at lattice columns `col` with offsets `fx`.
fn spread_half(
    kernel: Kernel,
    (col, fx): (&[u32], &[f32]),
    (gx, gy): (&[f32], &[f32]),
    out: &mut [Vec<f32>; 4],
    samples: Range<usize>,
) {
    #[cfg(target_arch = "x86_64")]
    if kernel >= Kernel::Avx2 {
        // SAFETY: the grid keeps only kernels the CPU reports (`supported`).
        unsafe { spread_avx2(col, fx, gx, gy, out, samples) };
        return;
    }
    let _ = kernel;
    spread_scalar(col, fx, gx, gy, out, samples);
}

fn spread_scalar(
    col: &[u32],
    fx: &[f32],
    gx: &[f32],
    gy: &[f32],
    [t0, t1, t2, t3]: &mut [Vec<f32>; 4],
    samples: Range<usize>,
) {
    for i in samples {
        let k = col[i] as usize;
        let (f, f1) = (fx[i], fx[i] - 1.0);
        t0[i] = gx[k] * f;
        t1[i] = gx[k + 1] * f1;
        t2[i] = gy[k];
        t3[i] = gy[k + 1];
    }
}

/// [`spread_scalar`] eight samples at a time: their columns lie in a window of 16 from the
/// first one's, each lane picking its own with two in-lane permutes and a blend. Eight samples
/// spanning more columns go through the scalar loop.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn spread_avx2(
    col: &[u32],
    fx: &[f32],
    gx: &[f32],
    gy: &[f32],
    out: &mut [Vec<f32>; 4],
    samples: Range<usize>,
) {
    use std::arch::x86_64::*;
    const LANES: usize = 8;
    let one = _mm256_set1_ps(1.0);
    let seven = _mm256_set1_epi32(7);
    let fourteen = _mm256_set1_epi32(14);
    for i in samples.step_by(LANES) {
        let base = col[i] as usize;
        // SAFETY: `i + LANES` lies inside the padded blocks.
        let cols = unsafe { _mm256_loadu_si256(col.as_ptr().add(i).cast()) };
        let rel = _mm256_sub_epi32(cols, _mm256_set1_epi32(base as i32));
        let too_far = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(rel, fourteen)));
        if too_far != 0 || base + 2 * LANES > gx.len().min(gy.len()) {
            spread_scalar(col, fx, gx, gy, out, i..i + LANES);
            continue;
        }
        let rel1 = _mm256_add_epi32(rel, _mm256_set1_epi32(1));
        let (hi0, hi1) = (
            _mm256_castsi256_ps(_mm256_cmpgt_epi32(rel, seven)),
            _mm256_castsi256_ps(_mm256_cmpgt_epi32(rel1, seven)),
        );
        let pick = |table: &[f32], idx: __m256i, hi: __m256| {
            // SAFETY: base + 16 <= table.len(), checked above.
            unsafe {
                let lo_half = _mm256_loadu_ps(table.as_ptr().add(base));
                let hi_half = _mm256_loadu_ps(table.as_ptr().add(base + LANES));
                _mm256_blendv_ps(
                    _mm256_permutevar8x32_ps(lo_half, idx),
                    _mm256_permutevar8x32_ps(hi_half, idx),
                    hi,
                )
            }
        };
        // SAFETY: as the column load.
        let f = unsafe { _mm256_loadu_ps(fx.as_ptr().add(i)) };
        let f1 = _mm256_sub_ps(f, one);
        let values = [
            _mm256_mul_ps(pick(gx, rel, hi0), f),
            _mm256_mul_ps(pick(gx, rel1, hi1), f1),
            pick(gy, rel, hi0),
            pick(gy, rel1, hi1),
        ];
        for (t, v) in out.iter_mut().zip(values) {
            // SAFETY: as the column load.
            unsafe { _mm256_storeu_ps(t.as_mut_ptr().add(i), v) };
        }
    }
}

impl<'a> FbmGrid<'a> {
    /// `fbm` on the grid columns `xs` (metres, in order), evaluated with `kernel` (one the CPU
    /// lacks falls back to the best it has).
    ///
    /// # Panics
    /// If `xs` is not in non-decreasing order.
    #[must_use]
    pub fn new(fbm: &'a Fbm, xs: &'a [f64], kernel: Kernel) -> Self {
        assert!(
            xs.windows(2).all(|w| w[0] <= w[1]),
            "grid columns must be in order"
        );
        let kernel = kernel.supported();
        let octaves = fbm
            .octaves()
            .iter()
            .map(|o| {
                let (Some(&lo), Some(&hi)) = (xs.first(), xs.last()) else {
                    return OctaveGrid::Points;
                };
                let cells = o.x.lattice(hi).floor() - o.x.lattice(lo).floor();
                let per_cell = (xs.len() - 1) as f64 / (o.x.lattice(hi) - o.x.lattice(lo));
                if cells > 2.0 * xs.len() as f64 {
                    OctaveGrid::Points
                } else {
                    OctaveGrid::Lattice(Box::new(OctaveLattice::new(o, xs, per_cell, kernel)))
                }
            })
            .collect();
        Self {
            fbm,
            xs,
            kernel,
            vbmi: kernel.has_vbmi(),
            octaves,
        }
    }

    /// Fills `out` with `fbm.sample(xs[c], z)` for the columns `c` in `columns`
    /// (`out.len() == columns.len()`).
    ///
    /// # Panics
    /// If `columns` reaches past the grid or `out` has another length.
    pub fn sample_row(&mut self, columns: Range<usize>, z: f64, out: &mut [f32]) {
        self.sample_row_into(columns, z, out);
    }

    /// [`Self::sample_row`] into the slots `out`, which need not hold values yet (a grid row's
    /// room): the values, as `f32`.
    ///
    /// # Panics
    /// As [`Self::sample_row`].
    pub(crate) fn sample_row_into<'o, S: Slot>(
        &mut self,
        columns: Range<usize>,
        z: f64,
        out: &'o mut [S],
    ) -> &'o mut [f32] {
        assert_eq!(out.len(), columns.len(), "one output per column");
        let out = filled(out, 0.0);
        self.accumulate_row(columns, z, out);
        out
    }

    /// Adds each octave along the row to `out` (zeros), then finishes the sums.
    fn accumulate_row(&mut self, columns: Range<usize>, z: f64, out: &mut [f32]) {
        if columns.is_empty() {
            return;
        }
        let kernel = self.kernel;
        // One kernel switch for the whole row: entering a kernel's copy costs some tens of
        // instructions, which a chunk's short rows paid for every octave.
        simd::with_wide_kernel(
            kernel,
            #[inline(always)]
            || self.octaves_along(columns, z, out),
        );
    }

    /// [`Self::accumulate_row`]'s body, run in the kernel's copy.
    #[inline(always)]
    fn octaves_along(&mut self, columns: Range<usize>, z: f64, out: &mut [f32]) {
        let (fbm, kernel, vbmi) = (self.fbm, self.kernel, self.vbmi);
        let xs = &self.xs[columns.clone()];
        for (o, grid) in fbm.octaves().iter().zip(&mut self.octaves) {
            let y = o.z.lattice(z);
            match grid {
                OctaveGrid::Points => {
                    for (a, &x) in out.iter_mut().zip(xs) {
                        *a += o.amplitude * fbm.noise().noise2(o.x.lattice(x), y);
                    }
                }
                OctaveGrid::Lattice(ol) => {
                    let (yi, fy) = split_coordinate(y);
                    ol.hash_row(fbm.noise(), yi, vbmi);
                    let ol = &mut **ol;
                    match &mut ol.path {
                        Path::Runs(runs) => {
                            runs.accumulate(&ol.lattice, columns.clone(), fy, o.amplitude, out);
                        }
                        Path::Spread(spread) => {
                            spread.spread(
                                &ol.lattice,
                                (ol.generation, ol.advanced),
                                &columns,
                                kernel,
                            );
                            spread.accumulate(columns.clone(), fy, o.amplitude, out);
                        }
                        Path::Row => accumulate_on_lattice(
                            &ol.lattice,
                            ol.first_cell,
                            xs,
                            o.x,
                            fy,
                            o.amplitude,
                            out,
                            kernel,
                        ),
                    }
                }
            }
        }
        for v in out.iter_mut() {
            *v = fbm.finish(*v);
        }
    }
}
