//! Erosion: stream-power fluvial erosion, droplet hydraulic erosion (Beyer 2015), settling of
//! the sediment laid down, and thermal erosion, deterministic and parallel.
//!
//! This module owns changing a height field by simulated water and gravity; it does not know
//! about biomes or layout maps except through the optional [`Climate`] planes.
//!
//! # Determinism
//!
//! Droplets are grouped by the tile of the field they start in. Tiles are `tile_size` cells
//! square, with `tile_size` a power of two above twice a droplet's reach
//! ([`ErosionConfig::reach`]), so that tiles of the same colour in a 2x2 colouring are farther
//! apart than any two droplets can reach: they touch disjoint windows of the field and run in
//! parallel. Each tile's droplets run in a fixed order on a copy of its window, which is written
//! back when the colour is done. The droplets are split into `ROUNDS` rounds, each round running
//! the four colours in turn. The result depends only on the config, the seed and the field, never
//! on the thread count.

mod droplet;
pub mod fill;
pub mod fluvial;
mod queue;
mod settle;
mod thermal;
pub mod uplift;

use rayon::prelude::*;

use crate::config::ErosionConfig;
use crate::grid::HeightField;
use crate::seed::{derive_seed, mix64, SplitMix64};
use droplet::{run_droplets, Bounds, Brush, Params, Patch, Rain};

/// Each tile's droplets are run in this many rounds of the four tile colours, so that no colour
/// runs all its rain before the others.
const ROUNDS: u64 = 4;

/// Optional per-cell inputs that make erosion differ by region.
#[derive(Debug, Clone, Copy, Default)]
pub struct Climate<'a> {
    /// Humidity in [0, 1] per cell, scaling rainfall by `humidity_rainfall`.
    pub humidity: Option<&'a [f32]>,
    /// How easily each cell wears, a multiplier on what a droplet erodes: 1 is normal, 0.5 rock
    /// twice as hard. [`crate::World::erode`] makes it from the biomes' `hardness`.
    pub erodibility: Option<&'a [f32]>,
    /// Metres of soil per cell that settling may move besides the sediment laid down (see
    /// [`ErosionConfig::soil_depth`], used where this is `None`). [`crate::World::erode`]
    /// makes it from the biomes' `soil_depth`.
    pub soil: Option<&'a [f32]>,
    /// Metres each cell may be cut to breach a closed basin (see
    /// [`ErosionConfig::breach_depth`], used where this is `None`). [`crate::World::erode`]
    /// makes it from the biomes' `breach_depth`.
    pub breach: Option<&'a [f32]>,
    /// How much rain falls on each cell, a multiplier on the humidity's rain (droplets' water
    /// and the fluvial pass's drainage area): 1 everywhere where this is `None`.
    /// [`crate::World::erode`] makes it from the biomes' `rainfall`.
    pub rain: Option<&'a [f32]>,
    /// Sea level in metres, base level: droplets reaching it lay their sediment there, and the
    /// fluvial pass takes ground at or below it as sea (an outlet whose height stays).
    pub sea_level: Option<f64>,
}

/// Totals of one erosion run, in cubic metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErosionStats {
    /// Droplets simulated.
    pub droplets: u64,
    /// Volume by which cells that ended lower were lowered (hydraulic and thermal).
    pub eroded: f64,
    /// Volume by which cells that ended higher were raised.
    pub deposited: f64,
    /// Volume of sediment carried off the field's edge or left suspended where droplets died.
    pub lost: f64,
}

/// What erosion did, cell by cell.
#[derive(Debug, Clone, PartialEq)]
pub struct ErosionMaps {
    /// Metres each cell ended lower than it started (0 where it ended higher).
    pub eroded: Vec<f32>,
    /// Metres each cell ended higher than it started (0 where it ended lower).
    pub deposited: Vec<f32>,
    /// Droplet visits per cell (steps that started in it).
    pub flow: Vec<u32>,
    /// Totals.
    pub stats: ErosionStats,
}

/// Why erosion could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErosionError {
    /// A parameter is out of range.
    #[error("erosion.{field}: {message}")]
    Invalid {
        /// The parameter.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A climate plane does not match the field.
    #[error("climate plane `{0}` has the wrong length")]
    ClimateSize(&'static str),
}

impl ErosionConfig {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`ErosionError::Invalid`] naming the first parameter out of range.
    pub fn validate(&self) -> Result<(), ErosionError> {
        self.check()
            .map_err(|(field, message)| ErosionError::Invalid { field, message })
    }

    /// These settings on a field of `cell` metres, every length in cells: `radius_m` and
    /// `lifetime_m` (where set) become `radius` and `max_lifetime`.
    ///
    /// # Errors
    /// [`ErosionError::Invalid`] if a parameter is out of range, or a length comes to too few
    /// or too many cells at this cell size.
    pub fn resolved(&self, cell: f64) -> Result<Self, ErosionError> {
        self.validate()?;
        self.in_cells(cell)
            .map_err(|(field, message)| ErosionError::Invalid { field, message })
    }

    /// Side of the erosion tiles in cells (see the module documentation).
    #[must_use]
    pub fn tile_size(&self) -> usize {
        (2 * self.reach() + 1).next_power_of_two().max(64)
    }
}

struct Tile {
    /// Column and row of the tile's first cell.
    origin: (usize, usize),
    size: (usize, usize),
    /// Index in the tile grid: the droplets' seed.
    index: u64,
    droplets: u64,
}

/// The gradient, metres a cell, that pit filling leaves across filled ground.
pub const FILL_EPSILON: f32 = 1e-3;

/// Erodes `field` with `config`'s fluvial pass, droplets, settling, thermal iterations and last
/// filling (after filling its pits when `fill_pits` is on: [`fill::fill_depressions`]; the
/// masks count only the erosion). `seed` places the droplets
/// (derive it from the world seed, e.g. `derive_seed(world_seed, "erosion")`). `progress` is
/// called with droplets finished, from worker threads.
///
/// # Errors
/// If a parameter is out of range or a climate plane does not match the field.
pub fn erode(
    field: &mut HeightField,
    config: &ErosionConfig,
    seed: u64,
    climate: &Climate<'_>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ErosionMaps, ErosionError> {
    let config = &config.resolved(field.region().cell())?;
    let (w, h) = (field.region().width(), field.region().height());
    let n = w * h;
    for (name, plane) in [
        ("humidity", climate.humidity),
        ("erodibility", climate.erodibility),
        ("soil", climate.soil),
        ("breach", climate.breach),
        ("rain", climate.rain),
    ] {
        if plane.is_some_and(|p| p.len() != n) {
            return Err(ErosionError::ClimateSize(name));
        }
    }
    let sea = climate.sea_level.map(|s| s as f32);
    let mut maps = ErosionMaps {
        eroded: vec![0.0; n],
        deposited: vec![0.0; n],
        flow: vec![0; n],
        stats: ErosionStats::default(),
    };
    if config.fill_pits {
        fill::fill_depressions_to(field.data_mut(), w, h, FILL_EPSILON, sea);
    }
    let before = field.data().to_vec();
    // No cell is cut deeper than its breach depth below the ground it started from.
    let depth = |i: usize| {
        climate
            .breach
            .map_or(config.breach_depth, |b| f64::from(b[i]))
    };
    let breaches =
        config.breach_depth > 0.0 || climate.breach.is_some_and(|b| b.iter().any(|&d| d > 0.0));
    // The grid the breach cuts on, and the lowest each of its nodes may go (both passes').
    let floor = Coarse::over(field, config.breach_cell)
        .filter(|_| breaches)
        .map(|coarse| {
            let floor = coarse.average(&|i| f64::from(before[i]) - depth(i));
            (coarse, floor)
        });
    if let Some((coarse, floor)) = &floor {
        breach(field, *coarse, floor, climate.sea_level);
    }
    if config.fluvial.enabled {
        fluvial_pass(field, &config.fluvial, config.humidity_rainfall, climate);
    }
    if w >= 2 && h >= 2 {
        hydraulic(field, config, seed, climate, &mut maps, progress);
    }
    let cell = field.region().cell();
    settle_and_slide(
        field.data_mut(),
        &before,
        (w, h),
        cell,
        config,
        climate,
        Inset::Whole,
    );
    // Again at the end: what the droplets and slides laid in the cut valleys would dam them.
    // (On the coarse grid too: cut at the field's own cells, the valleys would be slots a cell
    // wide that roughen flat ground; the last filling drains the hollows the detail below the
    // grid leaves.)
    if let Some((coarse, floor)) = &floor {
        breach(field, *coarse, floor, climate.sea_level);
    }
    // Erosion that changed nothing (flat ground) leaves the field as it was, bit for bit.
    if config.fill_after && field.data() != before.as_slice() {
        fill::fill_shallow(
            field.data_mut(),
            w,
            h,
            FILL_EPSILON,
            sea,
            config.fill_depth as f32,
        );
    }
    // Net masks: what each cell lost or gained over the whole run.
    for (((e, d), &b), &a) in maps
        .eroded
        .iter_mut()
        .zip(maps.deposited.iter_mut())
        .zip(&before)
        .zip(field.data())
    {
        *e = (b - a).max(0.0);
        *d = (a - b).max(0.0);
    }
    let area = field.region().cell() * field.region().cell();
    maps.stats.eroded = maps.eroded.iter().map(|&v| f64::from(v)).sum::<f64>() * area;
    maps.stats.deposited = maps.deposited.iter().map(|&v| f64::from(v)).sum::<f64>() * area;
    maps.stats.lost *= area;
    Ok(maps)
}

/// Settling then thermal erosion of `heights` (`w x h`, `cell` metres apart), as [`erode`]
/// runs them after the droplets: the loose layer is what was laid on `before` (the ground
/// before any erosion) and the soil of land (`climate.soil`, else `config.soil_depth`; none at
/// or below sea level: the sea floor keeps its rock). With [`Inset::Shrinking`] the field is
/// cropped as the steps go; the part left at the start of `heights` is returned.
pub(crate) fn settle_and_slide(
    heights: &mut [f32],
    before: &[f32],
    (w, h): (usize, usize),
    cell: f64,
    config: &ErosionConfig,
    climate: &Climate<'_>,
    inset: Inset,
) -> Cropped {
    let sea = climate.sea_level.map(|s| s as f32);
    let mut field = Cropped {
        offset: 0,
        width: w,
        height: h,
        last_reach: 0,
    };
    if config.settle_iterations > 0 {
        let default = config.soil_depth as f32;
        let soil: Vec<f32> = before
            .iter()
            .enumerate()
            .map(|(i, &b)| match sea {
                Some(s) if b <= s => 0.0,
                _ => climate.soil.map_or(default, |plane| plane[i].max(0.0)),
            })
            .collect();
        let soil = soil.iter().any(|&s| s > 0.0).then_some(soil.as_slice());
        let mut settling = settle::Settling::new(heights, before, soil, config.settle_rate as f32);
        for _ in 0..config.settle_iterations {
            let n = field.before_step(inset, heights, Some(&mut settling));
            settling.step(&mut heights[..n], field.width, field.height);
            field.last_reach = SETTLE_REACH;
        }
    }
    if config.thermal_iterations > 0 {
        let mut sliding = thermal::Sliding::new(cell, config.talus_angle, config.thermal_rate);
        for _ in 0..config.thermal_iterations {
            let n = field.before_step(inset, heights, None);
            sliding.step(&mut heights[..n], field.width, field.height);
            field.last_reach = THERMAL_REACH;
        }
    }
    field
}

/// Cells a settling step reaches: two, since what a neighbour sends a cell is scaled by all
/// the neighbour's outflows together (no more than its loose layer), which read all of the
/// neighbour's neighbours.
pub(crate) const SETTLE_REACH: usize = 2;

/// Cells a thermal step reaches: two, since what a neighbour sends a cell is its share of the
/// neighbour's largest excess, which reads all of the neighbour's neighbours.
pub(crate) const THERMAL_REACH: usize = 2;

/// Cells inside a window's edge from which [`settle_and_slide`] gives the whole world's
/// heights, to the bit: the reach of all its steps. What the edge changes (a cell there misses
/// its neighbours beyond) travels no farther.
#[must_use]
pub(crate) fn exact_margin(config: &ErosionConfig) -> usize {
    config.settle_iterations as usize * SETTLE_REACH
        + config.thermal_iterations as usize * THERMAL_REACH
}

/// Whether [`settle_and_slide`] steps the whole field, or only what is still exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Inset {
    /// Every step on every cell: the whole field's settling (one field eroded whole).
    Whole,
    /// A window of a larger world, each step on the part of the window the last step's reach
    /// inside the part it ran on: what the window's edge has changed is never stepped again,
    /// and the cells [`exact_margin`] inside the window's edge are the whole world's to the
    /// bit, as when every step ran on the whole window.
    Shrinking,
}

/// The field [`settle_and_slide`] leaves at the start of its buffer: `width x height` cells
/// from `offset` cells inside the first cell's row and column; `last_reach`, the reach of the
/// step last run on it (0 before the first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Cropped {
    pub(crate) offset: usize,
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) last_reach: usize,
}

impl Cropped {
    /// Before a step, where the field is inset: crops it (and the loose layer of `settling`)
    /// by the last step's reach. Returns the cells left.
    fn before_step(
        &mut self,
        inset: Inset,
        heights: &mut [f32],
        settling: Option<&mut settle::Settling>,
    ) -> usize {
        let (w, h, reach) = (self.width, self.height, self.last_reach);
        if inset == Inset::Shrinking && reach > 0 && w > 2 * reach && h > 2 * reach {
            if let Some(s) = settling {
                s.crop(w, h, reach);
            }
            (self.width, self.height) = crop(heights, w, h, reach);
            self.offset += reach;
        }
        self.width * self.height
    }
}

/// Crops the `width x height` field at the start of `plane` to its cells `margin` inside every
/// edge, moved to the plane's start; returns their width and height.
pub(crate) fn crop(
    plane: &mut [f32],
    width: usize,
    height: usize,
    margin: usize,
) -> (usize, usize) {
    let (w, h) = (width - 2 * margin, height - 2 * margin);
    for r in 0..h {
        let from = (r + margin) * width + margin;
        plane.copy_within(from..from + w, r * w);
    }
    (w, h)
}

/// Drains `field`'s closed basins through their rims on `coarse`, the grid the fluvial pass
/// uses: the field averaged onto it, [`fill::breach_depressions`] there (the edge and the sea
/// as outlets, no node below `floor`), and the cuts carried back by the cubic B-spline, with
/// node values that make the spline read each cut node at its cut ([`spline_cuts`]). A valley
/// so cut is about three coarse cells wide and smooth, where one cut at the field's own cells
/// would be a slot a cell wide that roughens flat ground.
fn breach(field: &mut HeightField, coarse: Coarse, floor: &[f64], sea_level: Option<f64>) {
    let data = field.data();
    let before = coarse.average(&|i| f64::from(data[i]));
    let sea = sea_level.unwrap_or(f64::NEG_INFINITY);
    let outlet: Vec<bool> = before.iter().map(|&v| v <= sea).collect();
    let mut after = before.clone();
    if fill::breach_depressions(
        &mut after,
        coarse.cw,
        coarse.ch,
        &outlet,
        floor,
        BREACH_FALL,
    ) == 0
    {
        return;
    }
    if coarse.step == 1.0 {
        // The field's own cells: the cuts as they are.
        for (v, &a) in field.data_mut().iter_mut().zip(&after) {
            *v = v.min(a as f32);
        }
        return;
    }
    let want: Vec<f64> = after.iter().zip(&before).map(|(a, b)| a - b).collect();
    let delta = spline_cuts(&want, coarse.cw, coarse.ch);
    coarse.carry_back(&delta, field.data_mut());
}

/// Node values for the cuts `want` (metres, 0 or below, `w x h` row-major) such that the cubic
/// B-spline read of them gives each cut node its cut. The read weighs a node's 3x3
/// neighbourhood (`[1 4 1] / 6` each way), so cuts read as they are would come up short
/// wherever the ground they cut is not a plane (a one-node valley by a third of its depth) and
/// leave sills that dam it. Solved on the cut nodes alone (the rest stay 0) by Jacobi
/// iteration, never raising a node.
fn spline_cuts(want: &[f64], w: usize, h: usize) -> Vec<f64> {
    const ROUNDS: usize = 24;
    let cut: Vec<usize> = (0..want.len()).filter(|&k| want[k] < 0.0).collect();
    let mut value = want.to_vec();
    let mut next = value.clone();
    for _ in 0..ROUNDS {
        for &k in &cut {
            next[k] = (value[k] + want[k] - spline_read(&value, w, h, k)).min(0.0);
        }
        for &k in &cut {
            value[k] = next[k];
        }
    }
    value
}

/// The cubic B-spline read of `values` (`w x h` nodes) at node `k`: its 3x3 neighbourhood
/// weighed `[1 4 1] / 6` each way, the edge clamped as the carry-back's taps clamp it.
fn spline_read(values: &[f64], w: usize, h: usize, k: usize) -> f64 {
    const WEIGHT: [f64; 3] = [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0];
    let (c, r) = ((k % w) as isize, (k / w) as isize);
    let mut read = 0.0;
    for (dr, wr) in (-1..=1isize).zip(WEIGHT) {
        let rr = (r + dr).clamp(0, h as isize - 1) as usize;
        for (dc, wc) in (-1..=1isize).zip(WEIGHT) {
            let cc = (c + dc).clamp(0, w as isize - 1) as usize;
            read += wr * wc * values[rr * w + cc];
        }
    }
    read
}

/// Metres a breached valley's floor falls from one cell to the next downstream.
const BREACH_FALL: f64 = 1e-3;

/// A coarse grid over a field: nodes every `step` samples from its first, `cw x ch` of them,
/// enough to cover its last row and column.
#[derive(Debug, Clone, Copy)]
struct Coarse {
    /// The field's size.
    w: usize,
    h: usize,
    /// Samples between nodes (at least 1).
    step: f64,
    /// The grid's size.
    cw: usize,
    ch: usize,
}

impl Coarse {
    /// The grid of `cell` metres (at least the field's own) over `field`; `None` for a field
    /// under 3 samples a side.
    fn over(field: &HeightField, cell: f64) -> Option<Self> {
        let (w, h) = (field.region().width(), field.region().height());
        if w < 3 || h < 3 {
            return None;
        }
        let step = (cell / field.region().cell()).max(1.0);
        Some(Self {
            w,
            h,
            step,
            cw: ((w - 1) as f64 / step).ceil() as usize + 1,
            ch: ((h - 1) as f64 / step).ceil() as usize + 1,
        })
    }

    /// The mean of the field's cells within half a coarse cell of each node, of `plane`.
    fn average(&self, plane: &dyn Fn(usize) -> f64) -> Vec<f64> {
        let Self { w, h, step, cw, ch } = *self;
        let mut out = Vec::with_capacity(cw * ch);
        let span = |k: usize, len: usize| {
            let centre = k as f64 * step;
            let lo = (centre - step / 2.0).ceil().max(0.0) as usize;
            let hi = ((centre + step / 2.0).floor() as usize).min(len - 1);
            lo.min(len - 1)..=hi.max(lo.min(len - 1))
        };
        for r in 0..ch {
            for c in 0..cw {
                let (mut sum, mut count) = (0.0, 0.0);
                for fr in span(r, h) {
                    for fc in span(c, w) {
                        sum += plane(fr * w + fc);
                        count += 1.0;
                    }
                }
                out.push(sum / count);
            }
        }
        out
    }

    /// Adds the grid's change `delta` to every cell of `data` by cubic B-spline interpolation
    /// in both directions: the carried change is smooth across the coarse cells' edges
    /// (bilinear interpolation would crease the ground along every one of them).
    fn carry_back(&self, delta: &[f64], data: &mut [f32]) {
        let Self { w, h, step, cw, ch } = *self;
        let column_taps: Vec<[(usize, f64); 4]> = (0..w)
            .map(|c| {
                let fx = c as f64 / step;
                let c0 = (fx.floor() as usize).min(cw - 2);
                bspline_taps(fx - c0 as f64, c0, cw)
            })
            .collect();
        let mut row = vec![0.0f64; cw];
        for r in 0..h {
            let fz = r as f64 / step;
            let r0 = (fz.floor() as usize).min(ch - 2);
            let rows = bspline_taps(fz - r0 as f64, r0, ch);
            for (c, v) in row.iter_mut().enumerate() {
                *v = rows.iter().map(|&(rr, wt)| wt * delta[rr * cw + c]).sum();
            }
            for (c, taps) in column_taps.iter().enumerate() {
                let d: f64 = taps.iter().map(|&(cc, wt)| wt * row[cc]).sum();
                data[r * w + c] += d as f32;
            }
        }
    }
}

/// The fluvial pass over `field`: its heights averaged onto a grid of `config.cell` metres
/// (at least the field's cell) whose nodes sit every `cell` metres from the field's first
/// sample, [`fluvial::stream_power`] on that grid, and the change in height carried back to
/// every cell of the field by cubic B-spline interpolation, so the field keeps its own detail.
/// Detail finer than the coarse cell still holds hollows along the cut channels' floors: the
/// last filling (`fill_after`) drains them. A pass that changes nothing (flat ground without
/// uplift) leaves the field as it was, bit for bit.
fn fluvial_pass(
    field: &mut HeightField,
    config: &crate::config::FluvialConfig,
    humidity_rainfall: f64,
    climate: &Climate<'_>,
) {
    let Some(coarse) = Coarse::over(field, config.cell) else {
        return;
    };
    let data = field.data();
    let before = coarse.average(&|i| f64::from(data[i]));
    let erodibility = climate
        .erodibility
        .map(|e| coarse.average(&|i| f64::from(e[i])));
    let rainfall = (climate.humidity.is_some() || climate.rain.is_some()).then(|| {
        coarse.average(&|i| fluvial_rain_at(humidity_rainfall, climate.humidity, climate.rain, i))
    });
    let mut grid = fluvial::FluvialGrid {
        w: coarse.cw,
        h: coarse.ch,
        cell: coarse.step * field.region().cell(),
        heights: before.clone(),
    };
    fluvial::stream_power(
        &mut grid,
        config,
        &fluvial::FluvialInputs {
            erodibility: erodibility.as_deref(),
            rainfall: rainfall.as_deref(),
            sea_level: climate.sea_level,
        },
    );
    let delta: Vec<f64> = grid
        .heights
        .iter()
        .zip(&before)
        .map(|(a, b)| a - b)
        .collect();
    if delta.iter().all(|&d| d == 0.0) {
        return;
    }
    coarse.carry_back(&delta, field.data_mut());
}

/// The fluvial pass's rain on ground of `humidity` (mean about 1): even rain where
/// `humidity_rainfall` is 0, proportional to humidity where it is 1.
fn fluvial_rain(humidity_rainfall: f64, humidity: f32) -> f64 {
    ((1.0 - humidity_rainfall) + humidity_rainfall * 2.0 * f64::from(humidity)).max(0.0)
}

/// The fluvial pass's rain on cell `i`: [`fluvial_rain`] of its `humidity` (1 without one)
/// times its `rain` multiplier (1 without one).
pub(crate) fn fluvial_rain_at(
    humidity_rainfall: f64,
    humidity: Option<&[f32]>,
    rain: Option<&[f32]>,
    i: usize,
) -> f64 {
    humidity.map_or(1.0, |h| fluvial_rain(humidity_rainfall, h[i]))
        * rain.map_or(1.0, |r| f64::from(r[i]))
}

/// The four nodes (clamped to `0..len`) and uniform cubic B-spline weights of a point `t` in
/// [0, 1] past node `k`: the interpolation that carries a coarse grid's change back to a fine
/// one (the fluvial pass here, and [`crate::join::valleys`] for tiles).
///
/// The B-spline is smooth to the second derivative, so a channel the coarse solver cuts one
/// node wide comes back as a rounded trough. Catmull-Rom, which passes through the nodes, has
/// a jump in curvature at every node and overshoots beside a narrow cut: on the default
/// world's desert interiors the fluvial pass alone left |Laplacian| p99 3.1x the un-eroded
/// ground's with it, 1.7x with the B-spline. The price is that the change at a node is the
/// `[1 4 1] / 6` average of its neighbourhood (a valley cut one node wide keeps two thirds of
/// its depth along its floor).
pub(crate) fn bspline_taps(t: f64, k: usize, len: usize) -> [(usize, f64); 4] {
    let (t2, t3, u) = (t * t, t * t * t, 1.0 - t);
    let weights = [
        u * u * u / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ];
    let at = |o: isize| (k as isize + o).clamp(0, len as isize - 1) as usize;
    [
        (at(-1), weights[0]),
        (at(0), weights[1]),
        (at(1), weights[2]),
        (at(2), weights[3]),
    ]
}

/// Where droplets start: `size` cells from `origin`, on a field `width` cells wide, given in
/// the coordinates of a patch whose first cell is the field's `patch`.
#[derive(Debug, Clone, Copy)]
struct Area {
    origin: (usize, usize),
    size: (usize, usize),
    patch: (usize, usize),
    width: usize,
}

/// `count` droplets spread evenly over `area`, drawing two numbers each from `placed`: their
/// starts in patch coordinates (below `bounds`) and their water, `water0` scaled by the
/// field's `humidity` with `rain` its weight and by the field's rain multiplier `wet`.
fn starts<'a>(
    area: Area,
    bounds: Bounds,
    (humidity, wet): (Option<&'a [f32]>, Option<&'a [f32]>),
    (water0, rain): (f32, f32),
    placed: &'a mut SplitMix64,
    count: u64,
) -> impl Iterator<Item = ((f32, f32), f32)> + 'a {
    let Area {
        origin,
        size,
        patch: (c0, r0),
        width,
    } = area;
    (0..count).map(move |_| {
        let gx = origin.0 as f64 + placed.next_f64() * size.0 as f64;
        let gz = origin.1 as f64 + placed.next_f64() * size.1 as f64;
        // Rounding to f32 may land on the field's far edge: keep inside it.
        let start = (
            ((gx - c0 as f64) as f32).min(bounds.max_x.next_down()),
            ((gz - r0 as f64) as f32).min(bounds.max_z.next_down()),
        );
        let cell = gz as usize * width + gx as usize;
        let water = match humidity {
            Some(hum) => water0 * ((1.0 - rain) + rain * 2.0 * hum[cell]).max(0.0),
            None => water0,
        };
        (start, wet.map_or(water, |w| water * w[cell]))
    })
}

/// What rain falls with: the droplet physics, brush, kernel and water of one run of erosion.
struct Shower<'a> {
    kernel: crate::simd::Kernel,
    params: Params,
    brush: Brush,
    /// Humidity and the rain multiplier per cell of the field the areas are given in, scaling
    /// each droplet's water.
    humidity: (Option<&'a [f32]>, Option<&'a [f32]>),
    /// Water of a droplet and the weight of humidity in it.
    water: (f32, f32),
}

impl<'a> Shower<'a> {
    /// The rain of `config` (settings in cells) over a field with `humidity` and rain
    /// multiplier.
    fn new(
        config: &ErosionConfig,
        sea_level: Option<f64>,
        humidity: (Option<&'a [f32]>, Option<&'a [f32]>),
    ) -> Self {
        Self {
            kernel: crate::simd::Kernel::detect(),
            params: Params::new(config, sea_level),
            brush: Brush::new(config.radius),
            humidity,
            water: (config.initial_water as f32, config.humidity_rainfall as f32),
        }
    }

    /// Runs `count` droplets on `patch`, their starts spread over `area` drawn from `placed`,
    /// their flat-ground directions from `rng`.
    fn fall(
        &self,
        patch: &mut Patch,
        bounds: Bounds,
        area: Area,
        placed: &mut SplitMix64,
        rng: &mut SplitMix64,
        count: u64,
    ) {
        let mut droplets = starts(area, bounds, self.humidity, self.water, placed, count);
        let brush = self.brush.laid_out(patch.width);
        run_droplets(
            self.kernel,
            Rain {
                patch,
                params: &self.params,
                brush: &brush,
                bounds,
                droplets: &mut droplets,
                rng,
            },
        );
    }
}

/// One tile of an endless world's rain ([`crate::join::ErosionTiles`]): the config's droplets
/// for the cells of the `core` of a `width x height` window (its first cell and size; the
/// window's `hardness`, `humidity` and rain multiplier per cell), starting in the core and
/// running on the whole window, which is larger than the core by at least a droplet's reach
/// on every side, so none reaches the window's edge. The same droplet physics as [`erode`]'s, with one
/// sequence of droplets drawn from `seed` (no rounds: the tile runs all its rain at once).
/// Returns the sediment lost, in metres (cell areas).
#[allow(clippy::too_many_arguments)]
pub(crate) fn rain_on_window(
    heights: &mut Vec<f32>,
    hardness: Vec<f32>,
    humidity: (Option<&[f32]>, Option<&[f32]>),
    (width, height): (usize, usize),
    core: ((usize, usize), (usize, usize)),
    config: &ErosionConfig,
    sea_level: Option<f64>,
    seed: u64,
) -> f64 {
    debug_assert_eq!(heights.len(), width * height);
    debug_assert_eq!(hardness.len(), width * height);
    if width < 2 || height < 2 {
        return 0.0;
    }
    let mut patch = Patch {
        origin: (0, 0),
        width,
        height,
        heights: std::mem::take(heights),
        hardness,
        flow: vec![0; width * height],
        lost: 0.0,
    };
    let bounds = Bounds {
        max_x: (width - 1) as f32,
        max_z: (height - 1) as f32,
    };
    let area = Area {
        origin: core.0,
        size: core.1,
        patch: (0, 0),
        width,
    };
    Shower::new(config, sea_level, humidity).fall(
        &mut patch,
        bounds,
        area,
        &mut SplitMix64::new(mix64(seed ^ 1)),
        &mut SplitMix64::new(mix64(seed ^ 2)),
        config.droplet_count(core.1 .0 * core.1 .1),
    );
    *heights = patch.heights;
    patch.lost
}

fn hydraulic(
    field: &mut HeightField,
    config: &ErosionConfig,
    seed: u64,
    climate: &Climate<'_>,
    maps: &mut ErosionMaps,
    progress: &(dyn Fn(u64) + Sync),
) {
    let (w, h) = (field.region().width(), field.region().height());
    let total = config.droplet_count(w * h);
    maps.stats.droplets = total;
    let size = config.tile_size();
    let reach = config.reach();
    let (tiles_x, tiles_z) = (w.div_ceil(size), h.div_ceil(size));
    // Droplets start in [0, w - 1) x [0, h - 1), spread over tiles by area; the remainder goes
    // to the first tiles in order.
    let area = ((w - 1) * (h - 1)) as u128;
    let mut tiles: Vec<Tile> = Vec::with_capacity(tiles_x * tiles_z);
    for tz in 0..tiles_z {
        for tx in 0..tiles_x {
            let origin = (tx * size, tz * size);
            let sx = size.min(w - 1 - origin.0.min(w - 1));
            let sz = size.min(h - 1 - origin.1.min(h - 1));
            tiles.push(Tile {
                origin,
                size: (sx, sz),
                index: (tz * tiles_x + tx) as u64,
                droplets: (u128::from(total) * (sx * sz) as u128 / area) as u64,
            });
        }
    }
    let assigned: u64 = tiles.iter().map(|t| t.droplets).sum();
    for t in tiles.iter_mut().take((total - assigned) as usize) {
        t.droplets += 1;
    }
    let shower = Shower::new(config, climate.sea_level, (climate.humidity, climate.rain));
    let droplet_seed = mix64(seed ^ derive_seed(0, "erosion/droplets"));
    let ones;
    let erodibility = match climate.erodibility {
        Some(e) => e,
        None => {
            ones = vec![1.0f32; w * h];
            &ones
        }
    };
    let mut lost = 0.0f64;
    for round in 0..ROUNDS {
        for colour in 0..4 {
            let group: Vec<&Tile> = tiles
                .iter()
                .filter(|t| {
                    let (tx, tz) = (t.origin.0 / size, t.origin.1 / size);
                    (tx % 2) + 2 * (tz % 2) == colour
                })
                .collect();
            let heights = field.data();
            // One tile a task: tiles' costs differ (a tile of sea ends its droplets early), and
            // rayon's halves of the group left one thread idle for 8 % of the colours' time on
            // two threads (2.6 % with a tile a task, timed per colour).
            let patches: Vec<Patch> = group
                .par_iter()
                .with_max_len(1)
                .map(|tile| {
                    // This round's share of the tile's droplets, continuing its sequence.
                    let first = tile.droplets * round / ROUNDS;
                    let last = tile.droplets * (round + 1) / ROUNDS;
                    let c0 = tile.origin.0.saturating_sub(reach);
                    let r0 = tile.origin.1.saturating_sub(reach);
                    let c1 = (tile.origin.0 + tile.size.0 + reach + 1).min(w);
                    let r1 = (tile.origin.1 + tile.size.1 + reach + 1).min(h);
                    let (pw, ph) = (c1 - c0, r1 - r0);
                    let copy = |src: &[f32]| {
                        let mut v = Vec::with_capacity(pw * ph);
                        for r in r0..r1 {
                            v.extend_from_slice(&src[r * w + c0..r * w + c1]);
                        }
                        v
                    };
                    let mut patch = Patch {
                        origin: (c0, r0),
                        width: pw,
                        height: ph,
                        heights: copy(heights),
                        hardness: copy(erodibility),
                        flow: vec![0; pw * ph],
                        lost: 0.0,
                    };
                    let bounds = Bounds {
                        max_x: (w - 1 - c0) as f32,
                        max_z: (h - 1 - r0) as f32,
                    };
                    let mut rng =
                        SplitMix64::new(mix64(droplet_seed ^ mix64(tile.index) ^ (round << 32)));
                    // Skip the draws of earlier rounds so each droplet keeps its place.
                    let mut placed = SplitMix64::new(mix64(droplet_seed ^ mix64(tile.index) ^ 1));
                    for _ in 0..first {
                        placed.next_u64();
                        placed.next_u64();
                    }
                    let area = Area {
                        origin: tile.origin,
                        size: tile.size,
                        patch: (c0, r0),
                        width: w,
                    };
                    shower.fall(
                        &mut patch,
                        bounds,
                        area,
                        &mut placed,
                        &mut rng,
                        last - first,
                    );
                    progress(last - first);
                    patch
                })
                .collect();
            // Windows of one colour are disjoint: write each back whole.
            let data = field.data_mut();
            for patch in patches {
                let (c0, r0) = patch.origin;
                for r in 0..patch.height {
                    let g = (r0 + r) * w + c0;
                    let l = r * patch.width;
                    data[g..g + patch.width].copy_from_slice(&patch.heights[l..l + patch.width]);
                    for k in 0..patch.width {
                        maps.flow[g + k] += patch.flow[l + k];
                    }
                }
                lost += patch.lost;
            }
        }
    }
    maps.stats.lost = lost;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Region;

    /// A rough field (steps of metres between neighbours, steeper than the talus almost
    /// everywhere) and the rock under it: with its sediment and soil, a cell's loose layer is
    /// thinner than what its slopes would move in some places and not in others, so the
    /// settling's limit and the thermal shares are at work.
    fn rough(n: usize) -> (Vec<f32>, Vec<f32>) {
        let mut rng = SplitMix64::new(23);
        let rock: Vec<f32> = (0..n * n).map(|_| (rng.next_f64() * 30.0) as f32).collect();
        let heights = rock
            .iter()
            .map(|&r| r + (rng.next_f64() * 3.0) as f32)
            .collect();
        (heights, rock)
    }

    fn config(settle: u32, thermal: u32) -> ErosionConfig {
        ErosionConfig {
            settle_iterations: settle,
            thermal_iterations: thermal,
            soil_depth: 4.0,
            talus_angle: 30.0,
            ..ErosionConfig::default()
        }
    }

    /// The steps a window of `margin` around a 12-cell core runs, as one field or shrinking:
    /// the core's cells that differ from the whole field's.
    fn core_differences(config: &ErosionConfig, margin: usize, inset: Inset) -> usize {
        let n = 96;
        let (heights, rock) = rough(n);
        let climate = Climate::default();
        let mut whole = heights.clone();
        settle_and_slide(
            &mut whole,
            &rock,
            (n, n),
            2.0,
            config,
            &climate,
            Inset::Whole,
        );
        let (lo, core) = (42 - margin, 12);
        let side = core + 2 * margin;
        let cut = |plane: &[f32]| -> Vec<f32> {
            (lo..lo + side)
                .flat_map(|r| plane[r * n + lo..r * n + lo + side].to_vec())
                .collect()
        };
        let (mut window, base) = (cut(&heights), cut(&rock));
        let left = settle_and_slide(
            &mut window,
            &base,
            (side, side),
            2.0,
            config,
            &climate,
            inset,
        );
        let mut differ = 0;
        for r in 0..core {
            for c in 0..core {
                let at = (margin - left.offset + r) * left.width + margin - left.offset + c;
                let want = whole[(42 + r) * n + 42 + c];
                differ += usize::from(window[at].to_bits() != want.to_bits());
            }
        }
        differ
    }

    /// A window whose edge is its steps' reach from its core gives the core the whole field's
    /// bits, whether every step runs on the whole window or each on the part still exact; one
    /// cell a step is not enough (a neighbour's outflows are scaled or shared by all of them
    /// together, so what the edge changed travels two cells a step).
    #[test]
    fn a_window_its_steps_reach_wide_settles_its_core_exactly() {
        for (settle, thermal) in [(6, 0), (0, 6), (5, 4)] {
            let config = config(settle, thermal);
            let exact = exact_margin(&config);
            for inset in [Inset::Whole, Inset::Shrinking] {
                assert_eq!(
                    core_differences(&config, exact, inset),
                    0,
                    "{settle} settling and {thermal} thermal steps, {inset:?}"
                );
            }
            let short = (settle + thermal) as usize;
            assert!(
                core_differences(&config, short, Inset::Whole) > 0,
                "{settle} settling and {thermal} thermal steps: a margin of {short} was enough"
            );
        }
    }

    #[test]
    fn shrinking_steps_leave_the_field_the_last_steps_reach_inside_each_step() {
        let (mut heights, rock) = rough(40);
        let left = settle_and_slide(
            &mut heights,
            &rock,
            (40, 40),
            2.0,
            &config(3, 2),
            &Climate::default(),
            Inset::Shrinking,
        );
        // A settling step's reach before each of the second and third settling steps and the
        // first thermal step, a thermal step's before the second.
        let m = 3 * SETTLE_REACH + THERMAL_REACH;
        assert_eq!(
            left,
            Cropped {
                offset: m,
                width: 40 - 2 * m,
                height: 40 - 2 * m,
                last_reach: THERMAL_REACH,
            }
        );
    }

    #[test]
    fn cuts_read_back_by_the_spline_keep_their_depth() {
        // A valley one node wide, 10 m deep, crossing a 24 x 20 grid on a bend.
        let (w, h) = (24, 20);
        let mut want = vec![0.0f64; w * h];
        for c in 0..w {
            let r = 6 + c / 3;
            want[r * w + c] = -10.0 + 0.01 * c as f64;
        }
        let read_as_is: Vec<f64> = (0..w * h).map(|k| spline_read(&want, w, h, k)).collect();
        let values = spline_cuts(&want, w, h);
        assert!(values.iter().all(|&v| v <= 0.0), "never raises");
        for k in (0..w * h).filter(|&k| want[k] < 0.0) {
            let read = spline_read(&values, w, h, k);
            assert!(
                (read - want[k]).abs() < 0.2,
                "node {k}: {read} for {}",
                want[k]
            );
            // Read as it is, the valley keeps about two thirds of its depth.
            assert!(read_as_is[k] > 0.8 * want[k] + 1.0, "{}", read_as_is[k]);
        }
    }

    /// A 64 x 64 bowl of 4 m cells: a floor near 0, a rounded rim 12 m high 76 m from the
    /// middle, ground falling outside it to the edge.
    fn bowl_field() -> HeightField {
        let n = 64usize;
        let data = (0..n * n)
            .map(|i| {
                let (x, z) = ((i % n) as f64 - 31.5, (i / n) as f64 - 31.5);
                let d = (x * x + z * z).sqrt().min(32.0);
                let rim = (-((d - 19.0) / 5.0).powi(2)).exp();
                (12.0 * rim + 0.02 * x + 0.01 * d) as f32
            })
            .collect();
        HeightField::new(Region::new([0.0, 0.0], 4.0, n, n).unwrap(), data).unwrap()
    }

    /// How many cells of `field` lie in a closed basin deeper than 1 cm, and the deepest one's
    /// depth below its spill, metres.
    fn basins(field: &HeightField) -> (usize, f32) {
        let mut filled = field.data().to_vec();
        let (w, h) = (field.region().width(), field.region().height());
        fill::fill_depressions(&mut filled, w, h, 0.0);
        let depth: Vec<f32> = filled
            .iter()
            .zip(field.data())
            .map(|(f, v)| f - v)
            .collect();
        (
            depth.iter().filter(|&&d| d > 0.01).count(),
            depth.iter().copied().fold(0.0, f32::max),
        )
    }

    #[test]
    fn erosion_breaches_a_basin_within_its_depth_and_a_plane_of_zeros_keeps_it() {
        let only_breach = ErosionConfig {
            droplets: Some(0),
            thermal_iterations: 0,
            settle_iterations: 0,
            breach_depth: 20.0,
            breach_cell: 8.0,
            fluvial: crate::config::FluvialConfig {
                enabled: false,
                cell: 8.0,
                ..Default::default()
            },
            ..Default::default()
        };
        let before = bowl_field();
        let (lake, depth) = basins(&before);
        assert!(lake > 600 && depth > 11.0, "{lake} cells, {depth} m");
        let mut field = before.clone();
        erode(&mut field, &only_breach, 1, &Climate::default(), &|_| {}).unwrap();
        // What stays closed is what the detail below the coarse grid leaves along the cut:
        // a few hollows of a metre or two (the last filling, `fill_depth`, takes the rest).
        let (left, depth) = basins(&field);
        assert!(
            left * 20 < lake && depth < 3.0,
            "{left} of {lake} cells, {depth} m"
        );
        let deepest = field
            .data()
            .iter()
            .zip(before.data())
            .map(|(a, b)| b - a)
            .fold(0.0f32, f32::max);
        assert!(deepest > 5.0 && deepest <= 20.0 + 0.5, "cut {deepest} m");
        // Most of the rim stands: one valley, not a lowered ring.
        let rim: Vec<usize> = (0..64 * 64).filter(|&i| before.data()[i] > 11.0).collect();
        let cut = rim
            .iter()
            .filter(|&&i| field.data()[i] < before.data()[i] - 1.0)
            .count();
        assert!(cut * 5 < rim.len(), "{cut} of {} rim cells cut", rim.len());
        // A biome plane that allows no cut leaves the field as it was.
        let zeros = vec![0.0f32; 64 * 64];
        let closed = Climate {
            breach: Some(&zeros),
            ..Climate::default()
        };
        let mut kept = before.clone();
        erode(&mut kept, &only_breach, 1, &closed, &|_| {}).unwrap();
        assert!(kept.data() == before.data());
    }
}
