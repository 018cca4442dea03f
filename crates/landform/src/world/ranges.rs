//! Ranges: the relief the uplift biomes (`shape = "uplift"`) share, a pure function of the
//! world point, so that every region, chunk and tile of an endless world reads the same.
//!
//! A river network is global, and an endless world has no whole to solve. The relief is
//! therefore solved on a fixed world-anchored lattice of `uplift.cell` metres cut into
//! *windows*: window `(tx, tz)` owns the nodes of its core, `uplift.window` nodes square (`C`)
//! from node `(tx * C, tz * C)`, and is solved over its core plus a margin of a third of that
//! on each side
//! ([`crate::erosion::uplift`], outlets at the window's edge and wherever no uplift biome has
//! weight). A node's relief is its window's, cross-faded over a sixteenth of `C` on each side of a
//! core's edge with the neighbour's (a smoothstep in each axis, so up to four windows at a
//! corner). Exact (the very same relief from both windows) wherever a range and the ground it
//! drains to lie within both windows' reach; approximate where one range is larger than a
//! window's margin: there its two solutions differ in the band, and the cross-fade joins them
//! without a step (the guide's *Erosion* chapter measures by how much). Each window is a
//! function of its coordinate and the config alone, so the thread count, the order of work and
//! the region asked for never change a bit.
//!
//! A sample reads the nodes around it by a cubic B-spline (continuous slope), from a
//! [`ReliefNodes`] prepared for the region it lies in; points prepare the 4x4 they read.

use std::collections::HashMap;
use std::sync::Arc;

use rayon::prelude::*;

use super::World;
use crate::config::{LayoutMap, Shape, WorldConfig};
use crate::erosion::uplift::{steady_state, UpliftGrid, UpliftParams};
use crate::memo::Memo;
use crate::noise::{FbmGrid, NoiseSettings};
use crate::seed::{derive_seed, mix64, unit_f64};
use crate::simd::Kernel;

/// How the lattice is cut into windows, in nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Windows {
    /// A window's core side.
    core: i64,
    /// How far a window is solved beyond its core on each side.
    margin: i64,
    /// How far each side of a core's edge two windows' relief is cross-faded.
    band: i64,
}

impl Windows {
    fn new(core: u32) -> Self {
        let core = i64::from(core);
        Self {
            core,
            margin: (core / 3).max(4),
            band: (core / 16).max(2),
        }
    }

    /// Nodes a window's side is solved over.
    fn side(self) -> i64 {
        self.core + 2 * self.margin
    }

    /// The windows of one axis that node `i` reads and their shares (the second may be 0).
    fn share(self, i: i64) -> [(i64, f64); 2] {
        let t = i.div_euclid(self.core);
        let p = i.rem_euclid(self.core) as f64 + 0.5;
        let (core, band) = (self.core as f64, self.band as f64);
        let ease = |s: f64| s * s * (3.0 - 2.0 * s);
        if p < band {
            let a = ease((p + band) / (2.0 * band));
            [(t, a), (t - 1, 1.0 - a)]
        } else if p > core - band {
            let a = ease((core - p + band) / (2.0 * band));
            [(t, a), (t + 1, 1.0 - a)]
        } else {
            [(t, 1.0), (t, 0.0)]
        }
    }

    /// Node `(i, j)`'s relief in window `key`'s solution.
    fn relief_in(self, window: &[f32], [tx, tz]: [i64; 2], i: i64, j: i64) -> f32 {
        if window.is_empty() {
            return 0.0;
        }
        let side = self.side();
        let (c, r) = (
            i - (tx * self.core - self.margin),
            j - (tz * self.core - self.margin),
        );
        debug_assert!((0..side).contains(&c) && (0..side).contains(&r));
        window[(r * side + c) as usize]
    }
}
/// Windows kept solved (FIFO, over every world of the process; about 1 MB each): a 4 km view
/// reads four, a 100 km square sampled at random about seventy.
const CACHED_WINDOWS: usize = 128;

/// A window of one relief: the text of what the relief depends on, and the window.
type Key = (Arc<str>, [i64; 2]);

/// The solved windows of every world in the process, shared by worlds whose relief is the same
/// (the same layout, rules, uplift biomes and `[uplift]`: a blend method or an erosion setting
/// changed in the explorer's editor solves nothing again). A pure function's memo: what it
/// holds never changes a result.
static SOLVED: Memo<Key, Arc<Vec<f32>>> = Memo::new(CACHED_WINDOWS);

/// The uplift biomes' evolution for one world.
pub(crate) struct Ranges {
    cell: f64,
    windows: Windows,
    params: UpliftParams,
    seed: u64,
    /// What the relief depends on, as text: the cache's key.
    source: Arc<str>,
}

impl std::fmt::Debug for Ranges {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ranges")
            .field("cell", &self.cell)
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl Ranges {
    /// The evolution of `config`'s uplift biomes; `None` where it has none.
    pub(crate) fn new(config: &WorldConfig) -> Option<Self> {
        if !config.biomes.iter().any(|b| b.shape == Shape::Uplift) {
            return None;
        }
        let u = &config.uplift;
        Some(Self {
            cell: u.cell,
            windows: Windows::new(u.window),
            params: UpliftParams::new(u),
            seed: derive_seed(config.seed, "uplift/jitter"),
            source: relief_source(config).into(),
        })
    }

    /// The relief at the nodes `[i0, i1) x [j0, j1)` (solving the windows they need, in
    /// parallel).
    pub(crate) fn nodes(
        &self,
        world: &World,
        [i0, i1]: [i64; 2],
        [j0, j1]: [i64; 2],
    ) -> ReliefNodes {
        let win = self.windows;
        let span = |a: i64, b: i64| {
            (a - win.band).div_euclid(win.core)..=(b - 1 + win.band).div_euclid(win.core)
        };
        let keys: Vec<[i64; 2]> = span(j0, j1)
            .flat_map(|tz| span(i0, i1).map(move |tx| [tx, tz]))
            .collect();
        let windows: HashMap<[i64; 2], Arc<Vec<f32>>> = keys
            .par_iter()
            .map(|&k| (k, self.window(world, k)))
            .collect();
        let (w, h) = ((i1 - i0) as usize, (j1 - j0) as usize);
        let mut values = vec![0.0f32; w * h];
        values
            .par_chunks_mut(w.max(1))
            .enumerate()
            .for_each(|(r, row)| {
                let j = j0 + r as i64;
                for (c, v) in row.iter_mut().enumerate() {
                    let i = i0 + c as i64;
                    let mut sum = 0.0f64;
                    for (tz, wz) in win.share(j) {
                        for (tx, wx) in win.share(i) {
                            if wz * wx > 0.0 {
                                let solved = &windows[&[tx, tz]];
                                sum += wz * wx * f64::from(win.relief_in(solved, [tx, tz], i, j));
                            }
                        }
                    }
                    *v = sum as f32;
                }
            });
        ReliefNodes {
            first: [i0, j0],
            w,
            h,
            cell: self.cell,
            values,
        }
    }

    /// The nodes a sample at `x` x `z` metres reads (any of them), as node ranges.
    pub(crate) fn span_of(&self, [x0, x1]: [f64; 2], [z0, z1]: [f64; 2]) -> [[i64; 2]; 2] {
        let lo = |v: f64| (v / self.cell).floor() as i64 - 1;
        let hi = |v: f64| (v / self.cell).floor() as i64 + 3;
        [[lo(x0), hi(x1)], [lo(z0), hi(z1)]]
    }

    /// Window `key`'s relief, solved once and kept.
    fn window(&self, world: &World, key: [i64; 2]) -> Arc<Vec<f32>> {
        // One thread solves; others asking for the same window wait (the solve itself runs
        // on the calling thread alone, so a waiting rayon worker holds nothing it needs).
        SOLVED.get_or_make((self.source.clone(), key), || {
            Arc::new(self.solve(world, key))
        })
    }

    /// Window `key` solved: the relief above the ranges' base at each of its nodes (empty
    /// where no uplift biome has weight in it).
    fn solve(&self, world: &World, [tx, tz]: [i64; 2]) -> Vec<f32> {
        let win = self.windows;
        let side = win.side() as usize;
        let (first_i, first_j) = (tx * win.core - win.margin, tz * win.core - win.margin);
        let n = side * side;
        let (mut uplift, mut base, mut outlet, mut jitter) =
            (vec![0.0; n], vec![0.0; n], vec![true; n], vec![0.0; n]);
        let config = &world.config;
        let kernel = Kernel::detect();
        // The inputs a row at a time, through the grid noise (the bits of point sampling).
        let xs: Vec<f64> = (0..side as i64)
            .map(|c| (first_i + c) as f64 * self.cell)
            .collect();
        let mut layout_grids =
            LayoutMap::ALL.map(|m| FbmGrid::new(world.layout.fbm(m), &xs, kernel));
        let mut biome_grids: Vec<Option<FbmGrid<'_>>> = world
            .shapes
            .iter()
            .map(|s| s.uplift.then(|| FbmGrid::new(&s.fbm, &xs, kernel)))
            .collect();
        let nb = world.shapes.len();
        let mut maps = vec![0.0f32; 4 * side];
        let mut weights = vec![0.0f32; nb * side];
        let mut noise = vec![0.0f32; side];
        let (mut sum, mut kept) = (vec![0.0f32; side], vec![0.0f32; side]);
        let mut lift = vec![0.0f64; side];
        let mut total = vec![0.0f64; side];
        for r in 0..side {
            let j = first_j + r as i64;
            let z = j as f64 * self.cell;
            for (m, (grid, row)) in layout_grids
                .iter_mut()
                .zip(maps.chunks_mut(side))
                .enumerate()
            {
                grid.sample_row(0..side, z, row);
                world.layout.remap(LayoutMap::ALL[m], row);
            }
            let rows: Vec<&[f32]> = maps.chunks(side).collect();
            let mut planes: Vec<&mut [f32]> = weights.chunks_mut(side).collect();
            world.weights.weights_row_with(
                kernel,
                [rows[0], rows[1], rows[2], rows[3]],
                &mut planes,
                &mut sum,
                &mut kept,
            );
            lift.fill(0.0);
            total.fill(0.0);
            for ((shape, grid), wb) in world.shapes.iter().zip(&mut biome_grids).zip(&planes) {
                let Some(grid) = grid else { continue };
                grid.sample_row(0..side, z, &mut noise);
                shape.remap(kernel, &mut noise);
                for c in 0..side {
                    if wb[c] > 0.0 {
                        let w = f64::from(wb[c]);
                        total[c] += w;
                        lift[c] += w * shape.multiplier * f64::from(noise[c]);
                    }
                }
            }
            let elevation = rows[LayoutMap::Elevation.index()];
            for c in 0..side {
                let k = r * side + c;
                let i = first_i + c as i64;
                uplift[k] = lift[c].max(0.0);
                outlet[k] = total[c] <= 0.0;
                base[k] = config.elevation_base + config.elevation_height * f64::from(elevation[c]);
                let hash = mix64(self.seed ^ mix64(i as u64 ^ mix64(j as u64)));
                jitter[k] = unit_f64(hash) * 2.0 - 1.0;
            }
        }
        if outlet.iter().all(|&o| o) {
            return Vec::new();
        }
        let grid = UpliftGrid {
            w: side,
            h: side,
            cell: self.cell,
            uplift: &uplift,
            base: &base,
            outlet: &outlet,
            jitter: &jitter,
        };
        let solved = steady_state(&grid, &self.params);
        solved
            .heights
            .iter()
            .zip(&base)
            .map(|(&h, &b)| (h - b).max(0.0) as f32)
            .collect()
    }
}

/// The parts of `config` the relief depends on, as TOML: the seed, the elevation term, the
/// layout, the rules' weights (every biome's rules, the blend's factor and minimum weight), the
/// uplift biomes' noise, curve and multiplier, and `[uplift]`. The rest (blend method and
/// radius, erosion, cell, sea, species, colours, baselines) is reset.
fn relief_source(config: &WorldConfig) -> String {
    let mut c = config.clone();
    let plain = WorldConfig::default();
    c.cell = plain.cell;
    c.chunk_size = plain.chunk_size;
    c.sea_level = None;
    c.erosion = plain.erosion;
    c.blend.method = plain.blend.method;
    c.blend.radius = plain.blend.radius;
    c.blend.relief = plain.blend.relief;
    for b in &mut c.biomes {
        b.color = [0, 0, 0];
        b.baseline = 0.0;
        b.hardness = 1.0;
        b.soil_depth = None;
        b.breach_depth = None;
        b.rainfall = 1.0;
        b.species.clear();
        b.texture = None;
        if b.shape != Shape::Uplift {
            b.noise = NoiseSettings::default();
            b.height_multiplier = 0.0;
            b.curve = None;
        }
    }
    c.to_toml()
}

/// The relief at a block of lattice nodes, read at any point inside by a cubic B-spline.
#[derive(Debug, Clone)]
pub(crate) struct ReliefNodes {
    first: [i64; 2],
    w: usize,
    h: usize,
    cell: f64,
    values: Vec<f32>,
}

impl ReliefNodes {
    /// The node left of (below) `v` metres and how far past it, 0 to 1.
    fn locate(&self, v: f64) -> (i64, f64) {
        let u = v / self.cell;
        let k = u.floor();
        (k as i64, u - k)
    }

    /// Whether every node a sample at `(x, z)` reads is here.
    pub(crate) fn covers(&self, x: f64, z: f64) -> bool {
        let (i, _) = self.locate(x);
        let (j, _) = self.locate(z);
        i > self.first[0]
            && j > self.first[1]
            && i + 2 < self.first[0] + self.w as i64
            && j + 2 < self.first[1] + self.h as i64
    }

    /// The relief at `(x, z)`, metres (the sample must be covered).
    pub(crate) fn at(&self, x: f64, z: f64) -> f64 {
        let (i, tx) = self.locate(x);
        let (j, tz) = self.locate(z);
        let (wx, wz) = (bspline(tx), bspline(tz));
        let (c0, r0) = (
            (i - 1 - self.first[0]) as usize,
            (j - 1 - self.first[1]) as usize,
        );
        let mut sum = 0.0f64;
        for (r, &wr) in wz.iter().enumerate() {
            let row = &self.values[(r0 + r) * self.w + c0..][..4];
            let along: f64 = row
                .iter()
                .zip(&wx)
                .fold(0.0, |a, (&v, &w)| a + w * f64::from(v));
            sum += wr * along;
        }
        sum
    }
}

/// The uniform cubic B-spline's four weights at `t` in [0, 1).
fn bspline(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let s = 1.0 - t;
    [
        s * s * s / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_shares_sum_to_one_and_join_across_each_core_edge() {
        for core in [16, 32, 100, 384, 2048] {
            let win = Windows::new(core);
            assert!(win.band < win.margin);
            let c = win.core;
            for i in -3 * c..3 * c {
                let [(a, wa), (b, wb)] = win.share(i);
                assert!((wa + wb - 1.0).abs() < 1e-12, "node {i}");
                assert_eq!(a, i.div_euclid(c));
                // Every window read holds the node inside what it solved.
                for (t, w) in [(a, wa), (b, wb)] {
                    if w > 0.0 {
                        let p = i - t * c;
                        assert!(
                            (-win.band..c + win.band).contains(&p),
                            "node {i} window {t}"
                        );
                    }
                }
            }
            // Across a core's edge the shares of the two windows swap exactly.
            let [(_, left), _] = win.share(c - 1);
            let [(_, right), _] = win.share(c);
            assert!((left - right).abs() < 1e-12);
        }
    }

    #[test]
    fn the_spline_reproduces_a_plane() {
        let nodes = ReliefNodes {
            first: [-4, -4],
            w: 12,
            h: 12,
            cell: 32.0,
            values: (0..144)
                .map(|k| ((k % 12) as f32 - 4.0) * 2.0 + ((k / 12) as f32 - 4.0))
                .collect(),
        };
        for (x, z) in [(0.0, 0.0), (17.5, 40.25), (-33.0, 64.0)] {
            assert!(nodes.covers(x, z));
            let want = 2.0 * x / 32.0 + z / 32.0;
            assert!((nodes.at(x, z) - want).abs() < 1e-5, "{x} {z}");
        }
        assert!(!nodes.covers(1000.0, 0.0));
    }
}

#[cfg(test)]
mod seams {
    use super::*;

    /// How closely two neighbouring windows' solutions agree in the band where they are
    /// cross-faded, on the `ranges` preset: the figures the guide quotes, and a bound.
    #[test]
    fn neighbouring_windows_agree_in_their_band() {
        let world = World::new(&WorldConfig::preset("ranges").unwrap()).unwrap();
        let ranges = world.ranges.as_ref().unwrap();
        let win = ranges.windows;
        let (left, right) = ([0, 0], [1, 0]);
        let (a, b) = (ranges.window(&world, left), ranges.window(&world, right));
        let (mut diffs, mut relief) = (Vec::new(), 0.0f64);
        for j in 0..win.core {
            for i in win.core - win.band..win.core + win.band {
                let (ra, rb) = (
                    f64::from(win.relief_in(&a, left, i, j)),
                    f64::from(win.relief_in(&b, right, i, j)),
                );
                if ra > 0.0 || rb > 0.0 {
                    diffs.push((ra - rb).abs());
                    relief += 0.5 * (ra + rb);
                }
            }
        }
        diffs.sort_by(f64::total_cmp);
        let n = diffs.len();
        let mean_relief = relief / n as f64;
        let same = diffs.iter().filter(|&&d| d < 1.0).count() as f64 / n as f64;
        let (p50, p90) = (diffs[n / 2], diffs[n * 9 / 10]);
        println!(
            "band of windows (0,0)|(1,0): {n} nodes with ranges, mean relief {mean_relief:.0} m, \
             |difference| p50 {p50:.1} m p90 {p90:.1} m, within 1 m {:.0} %",
            same * 100.0
        );
        // Measured 2026-12-24: mean relief 71 m, p50 0.3 m, p90 5.8 m, 82 % within 1 m (with a
        // margin of a sixth of the core instead of a third: p50 8.9 m, 37 % within 1 m).
        assert!(
            p50 < 0.05 * mean_relief,
            "p50 {p50} of relief {mean_relief}"
        );
        assert!(same > 0.6, "{same} within 1 m");
    }
}
