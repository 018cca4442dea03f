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
//! is kept; every step reads the heights as they stood before it, so the bands the rows are
//! split into, and the threads, cannot change a byte.

use rayon::prelude::*;

/// Runs `iterations` of settling on `heights` (`width x height`), whose loose layer is what
/// each cell stands above `base` plus its `soil` (metres; `None`: none). `rate` is the
/// diffusion number, in (0, 0.25].
///
/// Each step runs down the rows of a band in one pass: the outflows of row `r + 1` (from the
/// heights as they stood at the step's start, since rows `r` to `r + 2` are not yet changed),
/// then row `r`'s change from the outflows of rows `r - 1` to `r + 1`, kept in a ring of three
/// rows. Bands run on the rayon pool, each with a copy of the two rows either side of it made
/// before the step, so the result is the Jacobi step's whatever the bands.
#[cfg(test)]
pub(crate) fn settle(
    heights: &mut [f32],
    base: &[f32],
    soil: Option<&[f32]>,
    width: usize,
    height: usize,
    rate: f32,
    iterations: u32,
) {
    let mut settling = Settling::new(heights, base, soil, rate);
    for _ in 0..iterations {
        settling.step(heights, width, height);
    }
}

/// Settling steps one at a time, on a field whose size may change between steps (a window
/// cropped as the steps' reach eats into it, [`Settling::crop`] cropping the loose layer
/// alike).
pub(crate) struct Settling {
    /// Each cell's loose layer, metres: what may still leave it.
    loose: Vec<f32>,
    rate: f32,
}

impl Settling {
    /// Settling of `heights` whose loose layer is what each cell stands above `base` plus its
    /// `soil`.
    pub(crate) fn new(heights: &[f32], base: &[f32], soil: Option<&[f32]>, rate: f32) -> Self {
        debug_assert_eq!(base.len(), heights.len());
        debug_assert!(soil.is_none_or(|s| s.len() == heights.len()));
        let loose = heights
            .iter()
            .zip(base)
            .enumerate()
            .map(|(i, (h, b))| (h - b).max(0.0) + soil.map_or(0.0, |s| s[i]))
            .collect();
        Self { loose, rate }
    }

    /// Crops the loose layer as [`super::crop`] crops the field of `width x height`.
    pub(crate) fn crop(&mut self, width: usize, height: usize, margin: usize) {
        let (w, h) = super::crop(&mut self.loose, width, height, margin);
        self.loose.truncate(w * h);
    }

    /// One Jacobi step on `heights` (`width x height`, the loose layer's size).
    pub(crate) fn step(&mut self, heights: &mut [f32], width: usize, height: usize) {
        debug_assert_eq!(heights.len(), width * height);
        debug_assert_eq!(self.loose.len(), heights.len());
        if width == 0 || height == 0 {
            return;
        }
        let loose = &mut self.loose;
        let grid = Grid {
            width,
            height,
            rate: self.rate,
        };
        // Two bands a thread, of whole rows: a thread's share of a tile's window stays in
        // cache.
        let band = height
            .div_ceil(2 * rayon::current_num_threads())
            .max(BAND_ROWS);
        let bands = height.div_ceil(band);
        let halos: Vec<Halo> = (0..bands)
            .map(|k| {
                Halo::around(
                    heights,
                    loose,
                    width,
                    k * band..((k + 1) * band).min(height),
                )
            })
            .collect();
        heights
            .par_chunks_mut(band * width)
            .zip(loose.par_chunks_mut(band * width))
            .zip(&halos)
            .enumerate()
            .for_each(|(k, ((rows, lrows), halo))| grid.step_band(k * band, rows, lrows, halo));
    }
}

/// The fewest rows a band of a settling step gets.
const BAND_ROWS: usize = 16;

/// Copies of the rows next to a band, as they stood before the step: the band reads them while
/// its neighbours change them.
struct Halo {
    /// Heights of the two rows above the band (nearest last), where the field has them.
    above: Vec<Vec<f32>>,
    /// Loose layer of the row just above, where there is one.
    loose_above: Vec<Vec<f32>>,
    /// Heights of the two rows below the band (nearest first).
    below: Vec<Vec<f32>>,
    /// Loose layer of the row just below.
    loose_below: Vec<Vec<f32>>,
}

impl Halo {
    fn around(heights: &[f32], loose: &[f32], width: usize, rows: std::ops::Range<usize>) -> Self {
        let height = heights.len() / width;
        let row = |plane: &[f32], r: usize| plane[r * width..(r + 1) * width].to_vec();
        Self {
            above: (rows.start.saturating_sub(2)..rows.start)
                .map(|r| row(heights, r))
                .collect(),
            loose_above: (rows.start.saturating_sub(1)..rows.start)
                .map(|r| row(loose, r))
                .collect(),
            below: (rows.end..(rows.end + 2).min(height))
                .map(|r| row(heights, r))
                .collect(),
            loose_below: (rows.end..(rows.end + 1).min(height))
                .map(|r| row(loose, r))
                .collect(),
        }
    }
}

/// One row's outflows to the west, east, north and south.
struct RowFlows {
    west: Vec<f32>,
    east: Vec<f32>,
    north: Vec<f32>,
    south: Vec<f32>,
}

impl RowFlows {
    fn new(width: usize) -> Self {
        Self {
            west: vec![0.0; width],
            east: vec![0.0; width],
            north: vec![0.0; width],
            south: vec![0.0; width],
        }
    }
}

#[derive(Clone, Copy)]
struct Grid {
    width: usize,
    height: usize,
    rate: f32,
}

/// What a cell of height `h` sends to a neighbour of height `to`: its share of the difference
/// where the neighbour is lower, else nothing.
#[inline(always)]
fn share(rate: f32, h: f32, to: f32) -> f32 {
    let d = h - to;
    if d > 0.0 {
        rate * d
    } else {
        0.0
    }
}

/// Scales a cell's four outflows so that together they take no more than its loose layer.
#[inline(always)]
fn limited(out: [f32; 4], loose: f32) -> [f32; 4] {
    let total = out[0] + out[1] + out[2] + out[3];
    // `loose / max(total, loose)`: `loose / total` where the outflows exceed the loose layer,
    // exactly 1 where they do not (x / x is 1 in IEEE arithmetic), worked out in every lane so
    // that a row's cells go through side by side; nothing leaves a cell without a loose layer.
    let ratio = loose / total.max(loose);
    let scale = if loose > 0.0 { ratio } else { 0.0 };
    out.map(|o| o * scale)
}

impl Grid {
    /// One step over the band of `rows` (heights) and `lrows` (loose layer) starting at field
    /// row `first`, reading the rows beyond it from `halo`.
    fn step_band(&self, first: usize, rows: &mut [f32], lrows: &mut [f32], halo: &Halo) {
        let width = self.width;
        let count = rows.len() / width;
        // Field row `r` of a plane (heights or loose layer) as it stood at the step's start:
        // from the band for its rows not yet changed in this pass, else from the halo's copies
        // of the rows above and below it.
        fn at<'a>(
            (band, above, below): (&'a [f32], &'a [Vec<f32>], &'a [Vec<f32>]),
            (first, count, width): (usize, usize, usize),
            r: usize,
        ) -> &'a [f32] {
            if r < first {
                &above[above.len() - (first - r)]
            } else if r >= first + count {
                &below[r - first - count]
            } else {
                &band[(r - first) * width..(r - first + 1) * width]
            }
        }
        let shape = (first, count, width);
        let mut ring = [
            RowFlows::new(width),
            RowFlows::new(width),
            RowFlows::new(width),
        ];
        let slot = |r: usize| r % 3;
        // The outflows of field row `r` (inside the field), from rows not yet changed.
        let outflows = |rows: &[f32], lrows: &[f32], r: usize, out: &mut RowFlows| {
            let heights = (rows, &halo.above[..], &halo.below[..]);
            let loose = (lrows, &halo.loose_above[..], &halo.loose_below[..]);
            let up = (r > 0).then(|| at(heights, shape, r - 1));
            let down = (r + 1 < self.height).then(|| at(heights, shape, r + 1));
            self.outflow_row(up, at(heights, shape, r), down, at(loose, shape, r), out);
        };
        if first > 0 {
            outflows(rows, lrows, first - 1, &mut ring[slot(first - 1)]);
        }
        outflows(rows, lrows, first, &mut ring[slot(first)]);
        for r in first..first + count {
            if r + 1 < self.height {
                outflows(rows, lrows, r + 1, &mut ring[slot(r + 1)]);
            }
            let north = (r > 0).then(|| &ring[slot(r - 1)]);
            let south = (r + 1 < self.height).then(|| &ring[slot(r + 1)]);
            let at_row = (r - first) * width..(r - first + 1) * width;
            self.settle_row(
                north,
                &ring[slot(r)],
                south,
                &mut rows[at_row.clone()],
                &mut lrows[at_row],
            );
        }
    }

    /// The outflows of a row of heights `mid` (loose layer `loose`) between the rows `up` and
    /// `down` (`None` at the field's edges), into `out`.
    fn outflow_row(
        &self,
        up: Option<&[f32]>,
        mid: &[f32],
        down: Option<&[f32]>,
        loose: &[f32],
        out: &mut RowFlows,
    ) {
        let width = self.width;
        let rate = self.rate;
        let (west, east, north, south) = (
            &mut out.west[..width],
            &mut out.east[..width],
            &mut out.north[..width],
            &mut out.south[..width],
        );
        let (mid, loose) = (&mid[..width], &loose[..width]);
        // One cell, any cell: neighbours off the field get nothing.
        let edge = |c: usize| {
            let h = mid[c];
            let to = |v: Option<f32>| v.map_or(0.0, |v| share(rate, h, v));
            limited(
                [
                    to((c > 0).then(|| mid[c - 1])),
                    to((c + 1 < width).then(|| mid[c + 1])),
                    to(up.map(|u| u[c])),
                    to(down.map(|d| d[c])),
                ],
                loose[c],
            )
        };
        let mut put = |c: usize, o: [f32; 4]| {
            (west[c], east[c], north[c], south[c]) = (o[0], o[1], o[2], o[3]);
        };
        match (up, down) {
            (Some(up), Some(down)) if width >= 3 => {
                let (up, down) = (&up[..width], &down[..width]);
                // Cells off the edge, in a loop without branches on the position.
                for c in 1..width - 1 {
                    let h = mid[c];
                    put(
                        c,
                        limited(
                            [
                                share(rate, h, mid[c - 1]),
                                share(rate, h, mid[c + 1]),
                                share(rate, h, up[c]),
                                share(rate, h, down[c]),
                            ],
                            loose[c],
                        ),
                    );
                }
                for c in [0, width - 1] {
                    put(c, edge(c));
                }
            }
            _ => {
                for c in 0..width {
                    put(c, edge(c));
                }
            }
        }
    }

    /// A row takes what it sends (`here`) and what its neighbours send it: the rows `north`
    /// and `south` of it (`None` at the field's edges) and its cells to either side.
    fn settle_row(
        &self,
        north: Option<&RowFlows>,
        here: &RowFlows,
        south: Option<&RowFlows>,
        row: &mut [f32],
        lrow: &mut [f32],
    ) {
        let width = self.width;
        let (w, e, n, s) = (
            &here.west[..width],
            &here.east[..width],
            &here.north[..width],
            &here.south[..width],
        );
        let (row, lrow) = (&mut row[..width], &mut lrow[..width]);
        let apply = |h: &mut f32, l: &mut f32, change: f32| {
            *h += change;
            *l = (*l + change).max(0.0);
        };
        // One cell, any cell: what it sends, less what its neighbours on the field send it (the
        // west one's east flow, and so on), in the order the cells off the edge add them.
        let edge = |c: usize| {
            let mut change = -(w[c] + e[c] + n[c] + s[c]);
            if c > 0 {
                change += e[c - 1];
            }
            if c + 1 < width {
                change += w[c + 1];
            }
            if let Some(north) = north {
                change += north.south[c];
            }
            if let Some(south) = south {
                change += south.north[c];
            }
            change
        };
        match (north, south) {
            (Some(north), Some(south)) if width >= 3 => {
                // The row above's southward flows and the row below's northward ones.
                let (from_north, from_south) = (&north.south[..width], &south.north[..width]);
                for c in 1..width - 1 {
                    let mut change = -(w[c] + e[c] + n[c] + s[c]);
                    change += e[c - 1];
                    change += w[c + 1];
                    change += from_north[c];
                    change += from_south[c];
                    apply(&mut row[c], &mut lrow[c], change);
                }
                for c in [0, width - 1] {
                    apply(&mut row[c], &mut lrow[c], edge(c));
                }
            }
            _ => {
                for c in 0..width {
                    apply(&mut row[c], &mut lrow[c], edge(c));
                }
            }
        }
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

    /// The loop as first written, one cell at a time with a branch per neighbour: the rows
    /// worked out side by side must give its bytes.
    fn settle_reference(
        heights: &mut [f32],
        base: &[f32],
        soil: Option<&[f32]>,
        (width, height): (usize, usize),
        rate: f32,
        iterations: u32,
    ) {
        let mut outflow = vec![[0.0f32; 4]; width * height];
        let mut loose: Vec<f32> = (0..heights.len())
            .map(|i| (heights[i] - base[i]).max(0.0) + soil.map_or(0.0, |s| s[i]))
            .collect();
        for _ in 0..iterations {
            for i in 0..width * height {
                let (c, r, h) = (i % width, i / width, heights[i]);
                outflow[i] = [0.0; 4];
                if loose[i] <= 0.0 {
                    continue;
                }
                let neighbours = [
                    (c > 0).then(|| i - 1),
                    (c + 1 < width).then(|| i + 1),
                    (r > 0).then(|| i - width),
                    (r + 1 < height).then(|| i + width),
                ];
                let mut total = 0.0f32;
                for (o, n) in outflow[i].iter_mut().zip(neighbours) {
                    if let Some(n) = n {
                        let d = h - heights[n];
                        if d > 0.0 {
                            *o = rate * d;
                            total += *o;
                        }
                    }
                }
                if total > loose[i] {
                    let scale = loose[i] / total;
                    for o in outflow[i].iter_mut() {
                        *o *= scale;
                    }
                }
            }
            for i in 0..width * height {
                let (c, r) = (i % width, i / width);
                let [w, e, n, s] = outflow[i];
                let mut change = -(w + e + n + s);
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
                heights[i] += change;
                loose[i] = (loose[i] + change).max(0.0);
            }
        }
    }

    #[test]
    fn rows_side_by_side_give_the_cell_by_cell_loops_bytes() {
        let mut rng = crate::seed::SplitMix64::new(7);
        let sizes = [
            (1, 1),
            (1, 9),
            (9, 1),
            (2, 2),
            (3, 3),
            (2, 7),
            (17, 9),
            (64, 33),
            (7, 70),
            (40, 17),
        ];
        // On 1, 2 and 3 threads the fields split into other bands (a band of 16 rows at least:
        // 33 rows on two or three threads are 16 + 16 + 1, 70 on three 16 + 16 + 16 + 16 + 6).
        for ((w, h), threads) in sizes.into_iter().flat_map(|s| [(s, 1), (s, 2), (s, 3)]) {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for with_soil in [false, true] {
                // Rock with terraces (equal neighbours), a lumpy deposit on part of it.
                let base: Vec<f32> = (0..w * h)
                    .map(|_| (rng.next_f64() * 8.0).floor() as f32 * 0.5)
                    .collect();
                let heights: Vec<f32> = base
                    .iter()
                    .map(|&b| b + (rng.next_f64() as f32 - 0.4).max(0.0) * 3.0)
                    .collect();
                let soil: Vec<f32> = (0..w * h).map(|_| rng.next_f64() as f32).collect();
                let soil = with_soil.then_some(soil.as_slice());
                let (mut fast, mut slow) = (heights.clone(), heights);
                pool.install(|| settle(&mut fast, &base, soil, w, h, 0.2, 25));
                settle_reference(&mut slow, &base, soil, (w, h), 0.2, 25);
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&fast),
                    bits(&slow),
                    "{w}x{h} on {threads} threads, soil {with_soil}"
                );
            }
        }
    }
}
