//! Valleys for tiled worlds: the fluvial pass over a finite range of an endless world.
//!
//! Rivers gather from anywhere upstream, so no erosion tile can cut them alone. [`Valleys`] runs
//! the stream-power pass ([`crate::erosion::fluvial`]) once over a coarse lattice covering a
//! range of the world's lattice plus a margin, from point samples of the un-eroded world at the
//! coarse nodes, and carries the change back to any fine lattice sample by cubic B-spline
//! interpolation. The result is a pure function of the config and the range: every job of a
//! tiled export (`landform tiles --part I/N` on any machine) makes the same valleys, and a tile
//! reads them at its own samples, so neighbours agree on their shared edge. The droplet tiles
//! ([`super::ErosionTiles::with_valleys`]) then erode the valley-cut ground.

use crate::erosion::{bspline_taps, fluvial, fluvial_rain_at};
use crate::world::World;
use crate::LayoutMap;

use super::JoinError;

/// Coarse cells of margin around the range: rivers leaving the range keep a way out, and the
/// coarse grid's edge (its base level) lies this far from the range's.
pub const VALLEY_MARGIN: i64 = 16;

/// The fluvial change of a range of the world, on a coarse lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct Valleys {
    /// Fine lattice cells a coarse cell spans.
    step: i64,
    /// Coarse index of the first node: node `(c, r)` lies at fine lattice index
    /// `((first[0] + c) * step, (first[1] + r) * step)`.
    first: [i64; 2],
    w: usize,
    h: usize,
    /// Change in height per node, metres (negative where valleys are cut).
    delta: Vec<f64>,
}

impl Valleys {
    /// Fine lattice cells a coarse cell of the config's `erosion.fluvial.cell` spans.
    #[must_use]
    pub fn step_of(world: &World) -> i64 {
        let config = world.config();
        (config.erosion.fluvial.cell / config.cell).round().max(1.0) as i64
    }

    /// Coarse nodes (columns, rows) the pass over fine lattice cells `first .. first + cells`
    /// runs on, margin included, and the coarse index of the first.
    #[must_use]
    pub fn nodes_of(world: &World, first: [i64; 2], cells: [u64; 2]) -> ([usize; 2], [i64; 2]) {
        let step = Self::step_of(world);
        let span = |a: i64, n: u64| {
            let lo = a.div_euclid(step) - VALLEY_MARGIN;
            let hi = (a.saturating_add(n as i64) + step - 1).div_euclid(step) + VALLEY_MARGIN;
            (lo, (hi - lo + 1) as usize)
        };
        let ((x0, w), (z0, h)) = (span(first[0], cells[0]), span(first[1], cells[1]));
        ([w, h], [x0, z0])
    }

    /// Runs the fluvial pass of `world`'s `[erosion.fluvial]` settings over fine lattice cells
    /// `first .. first + cells` plus [`VALLEY_MARGIN`] coarse cells each side: rain from the
    /// humidity map and the biomes' rainfall, wear from their hardness, the sea (if any) as
    /// base level.
    ///
    /// # Errors
    /// If the coarse lattice reaches beyond the supported coordinates.
    pub fn new(world: &World, first: [i64; 2], cells: [u64; 2]) -> Result<Self, JoinError> {
        let config = world.config();
        let step = Self::step_of(world);
        let ([w, h], node0) = Self::nodes_of(world, first, cells);
        let grid = world.generate_lattice(node0, step as f64 * config.cell, w, h)?;
        let before: Vec<f64> = grid.heights().iter().map(|&v| f64::from(v)).collect();
        let erodibility: Vec<f64> = world
            .erodibility(&grid)
            .iter()
            .map(|&e| f64::from(e))
            .collect();
        let rain = world.rains().then(|| world.rain(&grid));
        let humidity = &grid.layout()[LayoutMap::Humidity.index()];
        let rainfall: Vec<f64> = (0..humidity.len())
            .map(|i| {
                fluvial_rain_at(
                    config.erosion.humidity_rainfall,
                    Some(humidity),
                    rain.as_deref(),
                    i,
                )
            })
            .collect();
        let mut coarse = fluvial::FluvialGrid {
            w,
            h,
            cell: step as f64 * config.cell,
            heights: before.clone(),
        };
        if config.erosion.fluvial.enabled {
            fluvial::stream_power(
                &mut coarse,
                &config.erosion.fluvial,
                &fluvial::FluvialInputs {
                    erodibility: Some(&erodibility),
                    rainfall: Some(&rainfall),
                    sea_level: config.sea_level,
                },
            );
        }
        let delta = coarse
            .heights
            .iter()
            .zip(&before)
            .map(|(a, b)| a - b)
            .collect();
        Ok(Self {
            step,
            first: node0,
            w,
            h,
            delta,
        })
    }

    /// Coarse nodes, columns and rows.
    #[must_use]
    pub fn nodes(&self) -> [usize; 2] {
        [self.w, self.h]
    }

    /// Fine lattice cells a coarse cell spans.
    #[must_use]
    pub fn step(&self) -> i64 {
        self.step
    }

    /// Coarse index of the first node.
    #[must_use]
    pub fn first_node(&self) -> [i64; 2] {
        self.first
    }

    /// The change in height per coarse node, metres, row-major.
    #[must_use]
    pub fn delta(&self) -> &[f64] {
        &self.delta
    }

    /// The change in height at fine lattice sample `(i, j)`, metres: a cubic B-spline over the
    /// coarse nodes, so the cut is smooth across the coarse cells' edges. Beyond the coarse
    /// lattice the nearest nodes' change holds (the margin keeps a range's samples well inside).
    #[must_use]
    pub fn at(&self, i: i64, j: i64) -> f64 {
        let taps = |v: i64, first: i64, len: usize| {
            let u = v as f64 / self.step as f64 - first as f64;
            let k = u.floor().clamp(0.0, (len - 2) as f64);
            bspline_taps((u - k).clamp(0.0, 1.0), k as usize, len)
        };
        let (cols, rows) = (
            taps(i, self.first[0], self.w),
            taps(j, self.first[1], self.h),
        );
        cols.iter()
            .map(|&(c, wc)| {
                wc * rows
                    .iter()
                    .map(|&(r, wr)| wr * self.delta[r * self.w + c])
                    .sum::<f64>()
            })
            .sum()
    }

    /// Adds the change to `heights`, the samples of a lattice grid `width` wide whose first
    /// sample is fine lattice index `first`.
    pub fn apply(&self, heights: &mut [f32], first: [i64; 2], width: usize) {
        for (k, v) in heights.iter_mut().enumerate() {
            let (c, r) = ((k % width) as i64, (k / width) as i64);
            *v = (f64::from(*v) + self.at(first[0] + c, first[1] + r)) as f32;
        }
    }
}
