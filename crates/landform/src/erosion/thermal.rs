//! Thermal erosion: where a slope is steeper than the talus angle, material slides downhill.
//!
//! Each iteration is a Jacobi step: every cell's outflow to its eight neighbours is computed from
//! the field as it was at the start of the iteration, then every cell takes its inflows. The
//! outflow of a cell is `rate * (largest excess)`, shared among its lower neighbours in
//! proportion to their excess over the talus height. Material moves between cells and never
//! leaves the field, so volume is conserved; rows are independent, so threads cannot change a
//! byte.
//!
//! The outflows are kept as eight planes a row (one per direction), so that a row's interior
//! cells, whose eight neighbours all lie on the field, are plain element-wise loops the
//! compiler vectorises (compiled for AVX2 where the CPU has it); the cells of the field's
//! edge take the neighbours they have one by one. Both give the same bits: the same
//! operations in the same order, a non-positive excess counting as zero (adding zero to the
//! total, or taking the larger of it and the largest so far, changes nothing).

use rayon::prelude::*;

use crate::simd::{with_kernel, Kernel};

const NEIGHBOURS: [(i32, i32, f32); 8] = [
    (-1, -1, std::f32::consts::SQRT_2),
    (0, -1, 1.0),
    (1, -1, std::f32::consts::SQRT_2),
    (-1, 0, 1.0),
    (1, 0, 1.0),
    (-1, 1, std::f32::consts::SQRT_2),
    (0, 1, 1.0),
    (1, 1, std::f32::consts::SQRT_2),
];

/// Runs `iterations` of thermal erosion on `heights` (`width x height`, `cell` metres apart).
#[cfg(test)]
pub(crate) fn thermal_erosion(
    heights: &mut [f32],
    width: usize,
    height: usize,
    cell: f64,
    talus_angle_degrees: f64,
    rate: f64,
    iterations: u32,
) {
    debug_assert_eq!(heights.len(), width * height);
    let mut sliding = Sliding::new(cell, talus_angle_degrees, rate);
    for _ in 0..iterations {
        sliding.step(heights, width, height);
    }
}

/// Thermal steps one at a time, on a field whose size may change between steps (a window
/// cropped as the steps' reach eats into it).
pub(crate) struct Sliding {
    talus: [f32; 8],
    rate: f32,
    kernel: Kernel,
    /// Row r's outflows: eight planes of the field's width, direction k's at `k * width`.
    outflow: Vec<f32>,
}

impl Sliding {
    pub(crate) fn new(cell: f64, talus_angle_degrees: f64, rate: f64) -> Self {
        Self {
            talus: NEIGHBOURS
                .map(|(_, _, d)| (talus_angle_degrees.to_radians().tan() * cell) as f32 * d),
            rate: rate as f32,
            kernel: Kernel::detect(),
            outflow: Vec::new(),
        }
    }

    /// One Jacobi step on `heights` (`width x height`).
    pub(crate) fn step(&mut self, heights: &mut [f32], width: usize, height: usize) {
        debug_assert_eq!(heights.len(), width * height);
        if width == 0 || height == 0 {
            return;
        }
        let (talus, rate, kernel) = (&self.talus, self.rate, self.kernel);
        // Every plane is written before it is read, so the buffer's old contents never matter.
        self.outflow.resize(8 * width * height, 0.0);
        let field = &*heights;
        self.outflow
            .par_chunks_mut(8 * width)
            .enumerate()
            .for_each(|(r, out)| {
                with_kernel(
                    kernel,
                    #[inline(always)]
                    || outflow_row(field, width, height, r, talus, rate, out),
                );
            });
        let outflow = &self.outflow[..8 * width * height];
        heights
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(r, row)| {
                with_kernel(
                    kernel,
                    #[inline(always)]
                    || inflow_row(outflow, width, height, r, row),
                );
            });
    }
}

/// A cell's outflows from its excesses over the talus height (zero where not positive), in
/// direction order: `rate * largest` shared in proportion to each excess.
#[inline(always)]
fn share(excess: [f32; 8], rate: f32) -> [f32; 8] {
    let (mut total, mut largest) = (0.0f32, 0.0f32);
    for &e in &excess {
        total += e;
        largest = if e > largest { e } else { largest };
    }
    let moved = rate * largest;
    excess.map(|e| {
        if total > 0.0 {
            moved * (e / total)
        } else {
            0.0
        }
    })
}

/// The outflows of row `r` of `field` into `out` (eight planes of `width`).
#[inline(always)]
fn outflow_row(
    field: &[f32],
    width: usize,
    height: usize,
    r: usize,
    talus: &[f32; 8],
    rate: f32,
    out: &mut [f32],
) {
    let edge_cell = |c: usize, out: &mut [f32]| {
        let h = field[r * width + c];
        let mut excess = [0.0f32; 8];
        for (k, &(dx, dz, _)) in NEIGHBOURS.iter().enumerate() {
            let (x, z) = (c as i32 + dx, r as i32 + dz);
            if x < 0 || z < 0 || x >= width as i32 || z >= height as i32 {
                continue;
            }
            let d = h - field[z as usize * width + x as usize] - talus[k];
            excess[k] = if d > 0.0 { d } else { 0.0 };
        }
        for (k, v) in share(excess, rate).into_iter().enumerate() {
            out[k * width + c] = v;
        }
    };
    if r == 0 || r + 1 == height || width < 3 {
        for c in 0..width {
            edge_cell(c, out);
        }
        return;
    }
    edge_cell(0, out);
    edge_cell(width - 1, out);
    // The interior's m cells and their eight neighbours as slices of one length, so the loop
    // needs no bounds checks and vectorises.
    let m = width - 2;
    let row = |z: usize, dx: usize| &field[z * width + dx..z * width + dx + m];
    let around: [&[f32]; 8] = std::array::from_fn(|k| {
        let (dx, dz, _) = NEIGHBOURS[k];
        row((r as i32 + dz) as usize, (1 + dx) as usize)
    });
    let centre = row(r, 1);
    let [p0, p1, p2, p3, p4, p5, p6, p7] = split8(out, width);
    let planes = [
        &mut p0[1..=m],
        &mut p1[1..=m],
        &mut p2[1..=m],
        &mut p3[1..=m],
        &mut p4[1..=m],
        &mut p5[1..=m],
        &mut p6[1..=m],
        &mut p7[1..=m],
    ];
    let [o0, o1, o2, o3, o4, o5, o6, o7] = planes;
    for i in 0..m {
        let h = centre[i];
        let excess: [f32; 8] = std::array::from_fn(|k| {
            let d = h - around[k][i] - talus[k];
            if d > 0.0 {
                d
            } else {
                0.0
            }
        });
        let f = share(excess, rate);
        (o0[i], o1[i], o2[i], o3[i]) = (f[0], f[1], f[2], f[3]);
        (o4[i], o5[i], o6[i], o7[i]) = (f[4], f[5], f[6], f[7]);
    }
}

/// Row `r`'s heights take their inflows and lose their outflows.
#[inline(always)]
fn inflow_row(outflow: &[f32], width: usize, height: usize, r: usize, row: &mut [f32]) {
    // Direction k's plane of row z.
    let plane = |z: usize, k: usize| &outflow[(z * 8 + k) * width..(z * 8 + k + 1) * width];
    let own: [&[f32]; 8] = std::array::from_fn(|k| plane(r, k));
    let lost = |c: usize| {
        let mut lost = -0.0f32;
        for p in &own {
            lost += p[c];
        }
        lost
    };
    let edge_cell = |c: usize, h: &mut f32| {
        let mut gained = 0.0f32;
        for (k, &(dx, dz, _)) in NEIGHBOURS.iter().enumerate() {
            let (x, z) = (c as i32 + dx, r as i32 + dz);
            if x < 0 || z < 0 || x >= width as i32 || z >= height as i32 {
                continue;
            }
            // The neighbour's flow towards this cell is its flow in the opposite direction:
            // index 7 - k.
            gained += plane(z as usize, 7 - k)[x as usize];
        }
        *h += gained - lost(c);
    };
    if r == 0 || r + 1 == height || width < 3 {
        for (c, h) in row.iter_mut().enumerate() {
            edge_cell(c, h);
        }
        return;
    }
    edge_cell(0, &mut row[0]);
    edge_cell(width - 1, &mut row[width - 1]);
    // Direction k's neighbour of a cell sends its flow in direction 7 - k: the interior's m
    // cells' inflows and outflows as slices of one length.
    let m = width - 2;
    let from: [&[f32]; 8] = std::array::from_fn(|k| {
        let (dx, dz, _) = NEIGHBOURS[k];
        let p = plane((r as i32 + dz) as usize, 7 - k);
        let start = (1 + dx) as usize;
        &p[start..start + m]
    });
    let mine: [&[f32]; 8] = std::array::from_fn(|k| &own[k][1..=m]);
    let heights = &mut row[1..=m];
    for i in 0..m {
        let mut gained = 0.0f32;
        for p in &from {
            gained += p[i];
        }
        let mut lost = -0.0f32;
        for p in &mine {
            lost += p[i];
        }
        heights[i] += gained - lost;
    }
}

/// `out`'s eight planes of `width`.
fn split8(out: &mut [f32], width: usize) -> [&mut [f32]; 8] {
    let mut rest = out;
    std::array::from_fn(|_| {
        let (plane, tail) = std::mem::take(&mut rest).split_at_mut(width);
        rest = tail;
        plane
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed::SplitMix64;

    /// The cell-by-cell Jacobi step the planes replaced, kept to hold their bytes.
    fn reference(h: &mut [f32], w: usize, hh: usize, cell: f64, angle: f64, rate: f64, it: u32) {
        let talus: [f32; 8] =
            NEIGHBOURS.map(|(_, _, d)| (angle.to_radians().tan() * cell) as f32 * d);
        let rate = rate as f32;
        let on = |x: i32, z: i32| x >= 0 && z >= 0 && x < w as i32 && z < hh as i32;
        let mut outflow = vec![[0.0f32; 8]; w * hh];
        for _ in 0..it {
            for r in 0..hh {
                for c in 0..w {
                    let v = h[r * w + c];
                    let mut excess = [0.0f32; 8];
                    let (mut total, mut largest) = (0.0f32, 0.0f32);
                    for (k, &(dx, dz, _)) in NEIGHBOURS.iter().enumerate() {
                        let (x, z) = (c as i32 + dx, r as i32 + dz);
                        if !on(x, z) {
                            continue;
                        }
                        let d = v - h[z as usize * w + x as usize] - talus[k];
                        if d > 0.0 {
                            excess[k] = d;
                            total += d;
                            largest = largest.max(d);
                        }
                    }
                    let out = &mut outflow[r * w + c];
                    *out = [0.0; 8];
                    if total > 0.0 {
                        let moved = rate * largest;
                        for k in 0..8 {
                            out[k] = moved * (excess[k] / total);
                        }
                    }
                }
            }
            for r in 0..hh {
                for c in 0..w {
                    let lost: f32 = outflow[r * w + c].iter().sum();
                    let mut gained = 0.0f32;
                    for (k, &(dx, dz, _)) in NEIGHBOURS.iter().enumerate() {
                        let (x, z) = (c as i32 + dx, r as i32 + dz);
                        if on(x, z) {
                            gained += outflow[z as usize * w + x as usize][7 - k];
                        }
                    }
                    h[r * w + c] += gained - lost;
                }
            }
        }
    }

    /// Rough fields (steep noise and flat runs) from 1x1 to 37x29 cells, on every kernel the
    /// CPU has, on one and on three threads: the planes give the cell-by-cell step's bytes.
    #[test]
    fn planes_give_the_cell_by_cell_steps_bytes() {
        let mut rng = SplitMix64::new(11);
        for (w, h) in [
            (1, 1),
            (1, 5),
            (5, 1),
            (2, 2),
            (3, 3),
            (4, 7),
            (37, 29),
            (16, 3),
        ] {
            let field: Vec<f32> = (0..w * h)
                .map(|i| {
                    let v = (rng.next_f64() * 40.0) as f32;
                    if i % 7 < 2 {
                        12.5
                    } else {
                        v
                    }
                })
                .collect();
            let mut want = field.clone();
            reference(&mut want, w, h, 2.0, 35.0, 0.25, 6);
            for threads in [1, 3] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let mut got = field.clone();
                pool.install(|| thermal_erosion(&mut got, w, h, 2.0, 35.0, 0.25, 6));
                if w * h > 1 {
                    assert_ne!(want, field, "{w}x{h}: the steps moved something");
                }
                for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{w}x{h}, cell {k}: {a} against {b}"
                    );
                }
            }
        }
    }
}
