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
//! A lattice column's run must be long for this to pay: octaves with few samples per lattice
//! cell go through the row kernel ([`super::row`]), and octaves whose lattice is finer than the
//! grid are sampled point by point. Which path an octave takes changes its speed, never a bit.

use std::ops::Range;

use super::fbm::{Fbm, Octave};
use super::improved::{fade32, lerp32, split_coordinate, ImprovedNoise};
use super::row::{accumulate_on_lattice, Lattice};
use crate::simd::{self, Kernel};

/// Octaves with fewer samples than this per lattice cell go through the row kernel: the loop
/// over a lattice column's run costs more to start than a short run repays.
const MIN_RUN: f64 = 12.0;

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
    lattice: Lattice,
    /// For octaves with long runs of samples in each lattice cell; the others go through the
    /// row kernel.
    runs: Option<Runs>,
}

impl OctaveLattice {
    fn new(octave: &Octave, xs: &[f64], runs: bool) -> Self {
        let first_cell = octave.x.lattice(xs[0]).floor();
        let last_cell = octave.x.lattice(xs[xs.len() - 1]).floor();
        Self {
            first_cell,
            columns: (last_cell - first_cell) as usize + 2,
            yi: None,
            lattice: Lattice::default(),
            runs: runs.then(|| Runs::new(octave, xs, first_cell)),
        }
    }

    /// Makes `lattice` hold lattice row `yi`.
    fn hash_row(&mut self, noise: &ImprovedNoise, yi: usize, vbmi: bool) {
        if self.yi != Some(yi) {
            self.lattice
                .fill(noise, self.first_cell, self.columns, yi, vbmi);
            self.yi = Some(yi);
        }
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

impl Runs {
    fn new(octave: &Octave, xs: &[f64], first_cell: f64) -> Self {
        let mut col = Vec::with_capacity(xs.len());
        let mut fx = Vec::with_capacity(xs.len());
        for &x in xs {
            let t = octave.x.lattice(x);
            let cell = t.floor();
            col.push((cell - first_cell) as u32);
            fx.push((t - cell) as f32);
        }
        let u = fx.iter().map(|&f| fade32(f)).collect();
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
            for i in 0..out.len() {
                let (f, f1) = (fx[i], fx[i] - 1.0);
                let g00 = x00 * f + y00;
                let g10 = x10 * f1 + y10;
                let g01 = x01 * f + y01;
                let g11 = x11 * f1 + y11;
                let value = lerp32(v, lerp32(u[i], g00, g10), lerp32(u[i], g01, g11));
                out[i] += amplitude * value;
            }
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
                    OctaveGrid::Lattice(Box::new(OctaveLattice::new(o, xs, per_cell >= MIN_RUN)))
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
        assert_eq!(out.len(), columns.len(), "one output per column");
        out.fill(0.0);
        if columns.is_empty() {
            return;
        }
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
                    let ol = &**ol;
                    match &ol.runs {
                        Some(runs) => simd::with_wide_kernel(
                            kernel,
                            #[inline(always)]
                            || runs.accumulate(&ol.lattice, columns.clone(), fy, o.amplitude, out),
                        ),
                        None => accumulate_on_lattice(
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
