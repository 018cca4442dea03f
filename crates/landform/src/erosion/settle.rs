//! Sediment settling: the loose layer that erosion laid down, and the soil beneath it, creeps
//! downhill.
//!
//! Droplets drop their load a brush at a time where they slow, so fans and valley floors are
//! built of overlapping lumps a brush wide. Loose sediment does not stand in lumps: it slumps
//! and creeps until its surface is smooth. Each iteration is a Jacobi step of linear
//! diffusion, `dh = rate * sum(h_neighbour - h)` over the four neighbours, in which only the
//! loose layer can leave a cell: what the cell stands above its height before erosion, plus
//! its soil (metres of weathered ground over the rock, by biome). Rock below the soil keeps its
//! shape, so a cell never ends more than its soil below where it started; the soil lets the
//! concave creases where sediment's flat floor meets the slope above it round off, as hillslope
//! creep does (the transport-limited creep of landscape evolution models, limited here by the
//! soil there is to move). Material moves between cells and never leaves the field, so volume
//! is kept; rows are independent, so threads cannot change a byte.

use rayon::prelude::*;

/// Runs `iterations` of settling on `heights` (`width x height`), whose loose layer is what
/// each cell stands above `base` plus its `soil` (metres; `None`: none). `rate` is the
/// diffusion number, in (0, 0.25].
pub(crate) fn settle(
    heights: &mut [f32],
    base: &[f32],
    soil: Option<&[f32]>,
    width: usize,
    height: usize,
    rate: f32,
    iterations: u32,
) {
    debug_assert_eq!(heights.len(), width * height);
    debug_assert_eq!(base.len(), heights.len());
    debug_assert!(soil.is_none_or(|s| s.len() == heights.len()));
    // Per cell, what it sends west, east, north and south this iteration.
    let mut outflow = vec![[0.0f32; 4]; width * height];
    let mut loose: Vec<f32> = heights
        .iter()
        .zip(base)
        .enumerate()
        .map(|(i, (h, b))| (h - b).max(0.0) + soil.map_or(0.0, |s| s[i]))
        .collect();
    for _ in 0..iterations {
        let loose_now = &loose;
        let field = &*heights;
        outflow
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(r, row)| {
                let at = r * width;
                for (c, out) in row.iter_mut().enumerate() {
                    let i = at + c;
                    let h = field[i];
                    *out = [0.0; 4];
                    let loose = loose_now[i];
                    if loose <= 0.0 {
                        continue;
                    }
                    let neighbours = [
                        (c > 0).then(|| i - 1),
                        (c + 1 < width).then(|| i + 1),
                        (r > 0).then(|| i - width),
                        (r + 1 < height).then(|| i + width),
                    ];
                    let mut total = 0.0f32;
                    for (o, n) in out.iter_mut().zip(neighbours) {
                        if let Some(n) = n {
                            let d = h - field[n];
                            if d > 0.0 {
                                *o = rate * d;
                                total += *o;
                            }
                        }
                    }
                    if total > loose {
                        let scale = loose / total;
                        for o in out.iter_mut() {
                            *o *= scale;
                        }
                    }
                }
            });
        let outflow = &outflow;
        heights
            .par_chunks_mut(width)
            .zip(loose.par_chunks_mut(width))
            .enumerate()
            .for_each(|(r, (row, lrow))| {
                let at = r * width;
                for (c, (h, l)) in row.iter_mut().zip(lrow.iter_mut()).enumerate() {
                    let i = at + c;
                    let [w, e, n, s] = outflow[i];
                    let mut change = -(w + e + n + s);
                    // A neighbour's flow towards this cell: the west one's east flow, and so on.
                    if c > 0 {
                        change += outflow[i - 1][1];
                    }
                    if c + 1 < width {
                        change += outflow[i + 1][0];
                    }
                    if r > 0 {
                        change += outflow[i - width][3];
                    }
                    if r + 1 < height {
                        change += outflow[i + width][2];
                    }
                    *h += change;
                    *l = (*l + change).max(0.0);
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cone of loose sediment `height` high and `radius` cells wide on flat rock at 10 m.
    fn cone(n: usize, radius: f32, height: f32) -> (Vec<f32>, Vec<f32>) {
        let base = vec![10.0f32; n * n];
        let centre = (n / 2) as f32;
        let heights = (0..n * n)
            .map(|i| {
                let (x, z) = ((i % n) as f32 - centre, (i / n) as f32 - centre);
                10.0 + (height * (1.0 - (x * x + z * z).sqrt() / radius)).max(0.0)
            })
            .collect();
        (heights, base)
    }

    #[test]
    fn a_sediment_cone_spreads_keeping_its_volume_and_never_cuts_the_rock() {
        let n = 64;
        let (mut heights, base) = cone(n, 6.0, 4.0);
        let volume = |h: &[f32]| h.iter().map(|&v| f64::from(v) - 10.0).sum::<f64>();
        let (v0, top0) = (volume(&heights), heights[n / 2 * n + n / 2]);
        settle(&mut heights, &base, None, n, n, 0.2, 40);
        let top = heights[n / 2 * n + n / 2];
        assert!(top < top0 - 1.0, "the cone's top {top0} -> {top}");
        assert!(
            ((volume(&heights) - v0) / v0).abs() < 1e-4,
            "volume {v0} -> {}",
            volume(&heights)
        );
        assert!(heights.iter().zip(&base).all(|(h, b)| h >= b));
        // Smoother: the largest step between neighbours fell.
        let steepest = |h: &[f32]| {
            (0..n * n - 1)
                .filter(|i| (i + 1) % n != 0)
                .map(|i| (h[i] - h[i + 1]).abs())
                .fold(0.0f32, f32::max)
        };
        assert!(steepest(&heights) < 0.5 * steepest(&cone(n, 6.0, 4.0).0));
    }

    #[test]
    fn rock_without_sediment_keeps_its_shape_to_the_bit() {
        // A ridge with no loose layer: nothing may move.
        let n = 32;
        let heights: Vec<f32> = (0..n * n)
            .map(|i| 50.0 - ((i % n) as f32 - 16.0).abs() * 1.5)
            .collect();
        let mut settled = heights.clone();
        settle(&mut settled, &heights, None, n, n, 0.25, 100);
        assert!(settled
            .iter()
            .zip(&heights)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn sediment_in_a_cut_rill_moves_on_downhill() {
        // A slope of rock with a lump of sediment laid in a rill eroded below the rock: the lump
        // flows on (its own sediment is loose) instead of stopping where the rill is lowest.
        let (w, h) = (8, 40);
        let rock: Vec<f32> = (0..w * h).map(|i| 100.0 - 0.5 * (i / w) as f32).collect();
        let mut heights = rock.clone();
        heights[5 * w + 4] += 3.0;
        settle(&mut heights, &rock, None, w, h, 0.2, 60);
        let moved_below: f32 = (7 * w..w * h).map(|i| heights[i] - rock[i]).sum();
        assert!(moved_below > 0.5, "sediment below row 7: {moved_below}");
    }

    #[test]
    fn soil_rounds_the_crease_where_a_flat_floor_meets_a_slope() {
        // A valley in profile: a flat floor at 10 m meeting a slope of 0.5 m a cell at column
        // 20, the same in every row. Without soil nothing moves (no loose layer); with 1 m of
        // soil the concave crease rounds off, no cell sinks more than its soil and the volume
        // stays.
        let (w, h) = (48, 8);
        let rock: Vec<f32> = (0..w * h)
            .map(|i| 10.0 + 0.5 * ((i % w) as f32 - 20.0).max(0.0))
            .collect();
        // The sharpest bend around the crease (the slope's top, at the field's edge, wears
        // too: nothing comes down onto it).
        let crease = |v: &[f32]| {
            (10..30)
                .map(|c| (v[4 * w + c - 1] + v[4 * w + c + 1] - 2.0 * v[4 * w + c]).abs())
                .fold(0.0f32, f32::max)
        };
        let mut bare = rock.clone();
        settle(&mut bare, &rock, None, w, h, 0.2, 30);
        assert_eq!(bare, rock, "no soil, no sediment: nothing moves");
        let soil = vec![1.0f32; w * h];
        let mut soiled = rock.clone();
        settle(&mut soiled, &rock, Some(&soil), w, h, 0.2, 30);
        assert!(
            crease(&soiled) < 0.3 * crease(&rock),
            "sharpest bend {} -> {}",
            crease(&rock),
            crease(&soiled)
        );
        assert!(soiled.iter().zip(&rock).all(|(s, r)| *s >= r - 1.0 - 1e-4));
        let volume = |v: &[f32]| v.iter().map(|&x| f64::from(x)).sum::<f64>();
        assert!((volume(&soiled) - volume(&rock)).abs() < 1e-2);
        // Soil on the slope only (none below 12 m): the floor keeps its rock, the slope's foot
        // still gains what creeps down onto it.
        let upper: Vec<f32> = rock
            .iter()
            .map(|&r| if r > 12.0 { 1.0 } else { 0.0 })
            .collect();
        let mut part = rock.clone();
        settle(&mut part, &rock, Some(&upper), w, h, 0.2, 30);
        assert!(part
            .iter()
            .zip(&rock)
            .zip(&upper)
            .all(|((p, r), &s)| s > 0.0 || p >= r));
        // Flat ground with soil stays flat to the bit.
        let flat = vec![10.0f32; w * h];
        let mut settled = flat.clone();
        settle(&mut settled, &flat, Some(&soil), w, h, 0.2, 30);
        assert!(settled.iter().all(|v| v.to_bits() == 10.0f32.to_bits()));
    }
}
