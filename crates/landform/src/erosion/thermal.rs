//! Thermal erosion: where a slope is steeper than the talus angle, material slides downhill.
//!
//! Each iteration is a Jacobi step: every cell's outflow to its eight neighbours is computed from
//! the field as it was at the start of the iteration, then every cell takes its inflows. The
//! outflow of a cell is `rate * (largest excess)`, shared among its lower neighbours in
//! proportion to their excess over the talus height. Material moves between cells and never
//! leaves the field, so volume is conserved; rows are independent, so threads cannot change a
//! byte.

use rayon::prelude::*;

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
pub(crate) fn thermal_erosion(
    heights: &mut [f32],
    width: usize,
    height: usize,
    cell: f64,
    talus_angle_degrees: f64,
    rate: f64,
    iterations: u32,
) {
    let talus: [f32; 8] =
        NEIGHBOURS.map(|(_, _, d)| (talus_angle_degrees.to_radians().tan() * cell) as f32 * d);
    let rate = rate as f32;
    let mut outflow = vec![[0.0f32; 8]; width * height];
    for _ in 0..iterations {
        let field = &*heights;
        outflow
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(r, row)| {
                for (c, out) in row.iter_mut().enumerate() {
                    let h = field[r * width + c];
                    let mut excess = [0.0f32; 8];
                    let (mut total, mut largest) = (0.0f32, 0.0f32);
                    for (k, &(dx, dz, _)) in NEIGHBOURS.iter().enumerate() {
                        let (x, z) = (c as i32 + dx, r as i32 + dz);
                        if x < 0 || z < 0 || x >= width as i32 || z >= height as i32 {
                            continue;
                        }
                        let d = h - field[z as usize * width + x as usize] - talus[k];
                        if d > 0.0 {
                            excess[k] = d;
                            total += d;
                            largest = largest.max(d);
                        }
                    }
                    *out = [0.0; 8];
                    if total > 0.0 {
                        let moved = rate * largest;
                        for k in 0..8 {
                            out[k] = moved * (excess[k] / total);
                        }
                    }
                }
            });
        let outflow = &outflow;
        heights
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(r, hrow)| {
                for c in 0..width {
                    let lost: f32 = outflow[r * width + c].iter().sum();
                    let mut gained = 0.0f32;
                    for (k, &(dx, dz, _)) in NEIGHBOURS.iter().enumerate() {
                        let (x, z) = (c as i32 + dx, r as i32 + dz);
                        if x < 0 || z < 0 || x >= width as i32 || z >= height as i32 {
                            continue;
                        }
                        // The neighbour's flow towards this cell is its flow in the opposite
                        // direction: index 7 - k.
                        gained += outflow[z as usize * width + x as usize][7 - k];
                    }
                    hrow[c] += gained - lost;
                }
            });
    }
}
