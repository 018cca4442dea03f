//! The world: layout, biome weights and per-biome shapes blended into one height function.
//!
//! `World` owns the prepared samplers; [`World::sample`] is the definition of the world at a
//! point, and [`World::generate`] fills a [`Region`] in parallel with exactly the same values.
//! It is the layer that joins the algorithms below it (layout, biome weights, erosion, mesh,
//! scatter) into one world; chunks and erosion tiles ([`crate::join`]) build on it.

mod ranges;

use std::sync::Arc;

use rayon::prelude::*;

use crate::biome::BiomeWeights;
use crate::config::{
    BiomeConfig, BlendMethod, ConfigError, LayoutMap, Shape, WorldConfig, MAX_BIOMES, RELIEF_CAP,
};
use crate::curve::Curve;
use crate::erosion::{self, Climate, ErosionError, ErosionMaps};
use crate::grid::{
    HeightField, Region, RegionError, Room, RowPlanes, Unfilled, UnfilledRow, WorldGrid,
};
use crate::layout::{Layout, LayoutValues};
use crate::mesh::{self, Mesh, MeshError, MeshOptions};
use crate::noise::{Fbm, FbmGrid};
use crate::scatter::{self, Ground, Instance, Species};
use crate::seed::derive_seed;
use crate::simd::{self, Kernel};
use crate::slot::Slot;
use ranges::{Ranges, ReliefNodes};

/// Everything the world says about one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Height in metres.
    pub height: f32,
    /// One weight per biome, in config order, summing to 1.
    pub weights: Vec<f32>,
    /// The layout maps' values.
    pub layout: LayoutValues,
}

#[derive(Debug, Clone)]
struct BiomeShape {
    fbm: Fbm,
    curve: Option<Curve>,
    baseline: f64,
    multiplier: f64,
    /// `shape = "uplift"`: the value blended is the ranges' relief (in multipliers) plus
    /// `detail` times the curved noise.
    uplift: bool,
    detail: f64,
}

impl BiomeShape {
    /// An uplift biome's value from the ranges' relief `relief` (metres) and its curved noise
    /// `noise`: the same operations for points and rows. A biome whose multiplier is zero or
    /// negative adds no uplift (the ranges clamp the blended uplift at zero), so it shows none
    /// of the ranges' relief, and 0 / 0 never reaches a height.
    fn lift(&self, relief: f64, noise: f32) -> f32 {
        let ranges = if self.multiplier > 0.0 {
            (relief / self.multiplier).clamp(0.0, RELIEF_CAP)
        } else {
            0.0
        };
        (ranges + self.detail * f64::from(noise)) as f32
    }

    /// Applies the biome's curve (if any) to values of its fBm.
    fn remap(&self, kernel: Kernel, values: &mut [f32]) {
        if let Some(c) = &self.curve {
            c.remap_slice_with(kernel, values, f32::MIN, f32::MAX);
        }
    }

    /// The biome's remapped noise at one point, bit for bit what a grid's rows give.
    fn shaped(&self, x: f64, z: f64) -> f32 {
        let mut v = [self.fbm.sample(x, z)];
        self.remap(Kernel::detect(), &mut v);
        v[0]
    }
}

/// A prepared world: sample it anywhere, or fill regions.
///
/// Made once from a validated [`WorldConfig`]; then every method is a pure function of the
/// config and the world point, so the same point gives the same bits from [`World::height_at`],
/// [`World::sample`], any [`Region`] of [`World::generate`] and any chunk, on any
/// thread count. `World` is `Sync`: share it between threads by reference or in an `Arc`.
///
/// # Example
///
/// ```
/// use landform::{Region, World, WorldConfig};
///
/// let world = World::new(&WorldConfig::preset("default")?)?;
/// let s = world.sample(250.0, 1000.0);              // height, weights, layout values
/// assert!((s.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
/// let grid = world.generate(&Region::new([250.0, 1000.0], 8.0, 4, 4)?);
/// assert_eq!(grid.heights()[0], s.height);          // a grid equals its points
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct World {
    config: WorldConfig,
    layout: Layout,
    weights: BiomeWeights,
    shapes: Vec<BiomeShape>,
    method: BlendMethod,
    /// Metres between the nodes of the blurred-weight lattice (`smoothed`, `adaptive`).
    spacing: f64,
    /// `1 / blend.relief`, for `adaptive`.
    inv_relief: f64,
    /// The uplift biomes' ranges, where there are any (shared by clones: the same world).
    ranges: Option<Arc<Ranges>>,
}

impl World {
    /// Validates `config` and prepares its samplers.
    ///
    /// # Errors
    /// Whatever [`WorldConfig::validate`] finds.
    pub fn new(config: &WorldConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        let shapes = config
            .biomes
            .iter()
            .map(|b| BiomeShape {
                fbm: Fbm::new(
                    &b.noise,
                    derive_seed(config.seed, &format!("biome/{}", b.name)),
                ),
                curve: b
                    .curve
                    .as_ref()
                    .map(|k| Curve::new(k).expect("validated curve")),
                baseline: b.baseline,
                multiplier: b.height_multiplier,
                uplift: b.shape == Shape::Uplift,
                detail: config.uplift.detail,
            })
            .collect();
        Ok(Self {
            layout: Layout::new(&config.layout, config.seed),
            weights: BiomeWeights::new(&config.biomes, &config.blend),
            config: config.clone(),
            shapes,
            method: config.blend.method,
            spacing: config.blend.radius / 2.0,
            inv_relief: 1.0 / config.blend.relief,
            ranges: Ranges::new(config).map(Arc::new),
        })
    }

    /// The config this world was made from.
    #[must_use]
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// The biomes, in config order.
    #[must_use]
    pub fn biomes(&self) -> &[BiomeConfig] {
        &self.config.biomes
    }

    /// The first stage of every method along a row: the weights the method blends by, into
    /// `out[b][i]`, from the layout planes `maps[m][i]` at `(xs[i], z)`. `adaptive` also leaves
    /// the rules' own weights in `raw` (it mixes the two once the heights are known); the other
    /// methods leave `raw` alone. `nodes` holds the blurred-weight lattice around the row for
    /// the methods that read it; `scratch`, the working rows.
    fn row_weights<'o, S: Slot>(
        &self,
        kernel: Kernel,
        maps: [&[f32]; 4],
        (xs, z): (&[f64], f64),
        nodes: Option<(&WeightNodes, &ColumnTaps)>,
        (out, raw): (Vec<&'o mut [S]>, &mut [&mut [f32]]),
        scratch: &mut WeightScratch,
    ) -> Vec<&'o mut [f32]> {
        let w = xs.len();
        // (Both zeroed where they are summed into, `weights_row_body`.)
        let sum = sized(&mut scratch.sum, w, 0.0);
        let kept = sized(&mut scratch.kept, w, 0.0);
        match self.method {
            BlendMethod::Heights | BlendMethod::Parameters => {
                self.weights.weights_row_into(kernel, maps, out, sum, kept)
            }
            BlendMethod::Smoothed | BlendMethod::Adaptive => {
                let (nodes, columns) = nodes.expect("a smoothing method has its lattice");
                let blur = &mut scratch.blur;
                let mut out = out;
                simd::with_wide_kernel(
                    kernel,
                    #[inline(always)]
                    || nodes.interpolate_row(columns, z, &mut out, blur),
                );
                // SAFETY: `interpolate_row` puts every slot of every plane (it checks that
                // there is a plane per biome, each a value per column).
                let out = out.into_iter().map(|p| unsafe { S::written(p) }).collect();
                if self.method == BlendMethod::Adaptive {
                    self.weights.weights_row_with(kernel, maps, raw, sum, kept);
                }
                out
            }
        }
    }

    /// Whether biome `b`'s noise is needed at each sample of a row (its weight, or for
    /// `adaptive` its raw or blurred weight, above 0), into `need`.
    fn needs_noise_row(
        &self,
        kernel: Kernel,
        weights: &[&mut [f32]],
        raw: &[&mut [f32]],
        b: usize,
        need: &mut [bool],
    ) {
        let wb: &[f32] = weights[b];
        simd::with_wide_kernel(
            kernel,
            #[inline(always)]
            || {
                if self.method == BlendMethod::Adaptive {
                    let rb: &[f32] = &raw[b][..need.len()];
                    for ((n, &w), &r) in need.iter_mut().zip(wb).zip(rb) {
                        *n = w > 0.0 || r > 0.0;
                    }
                } else {
                    for (n, &w) in need.iter_mut().zip(wb) {
                        *n = w > 0.0;
                    }
                }
            },
        );
    }

    /// The last stage along a row: heights from the elevation map, the weights and each biome's
    /// noise (`noise[b * n + i]`, read only where [`Self::needs_noise_row`]; remapped by its curve
    /// except for `parameters`, which takes the fBm value and applies the curves itself).
    /// `adaptive` rewrites `weights` to the mix it blends by (from them and the rules' own,
    /// `raw`). The single definition that points (rows of one) and grids share.
    fn finish_row<'o, S: Slot>(
        &self,
        kernel: Kernel,
        elevation: &[f32],
        (weights, raw): (&mut [&mut [f32]], &[&mut [f32]]),
        (noise, relief): (&[f32], &[f64]),
        out: &'o mut [S],
        scratch: &mut FinishScratch,
    ) -> &'o mut [f32] {
        let n = out.len();
        assert_eq!(elevation.len(), n, "an elevation a height");
        // (Zeroed by the body that sums into it.)
        let acc = sized(&mut scratch.acc, n, 0.0);
        match self.method {
            BlendMethod::Heights | BlendMethod::Smoothed => {}
            BlendMethod::Adaptive => {
                let spread = sized(&mut scratch.spread, n, 0.0);
                simd::with_wide_kernel(
                    kernel,
                    #[inline(always)]
                    || {
                        self.adapt_row_body(weights, raw, noise, acc, spread);
                    },
                );
            }
            BlendMethod::Parameters => {
                self.parameters_row(kernel, elevation, weights, (noise, relief), acc, out);
                // SAFETY: `parameters_row` puts every height (one per elevation, checked).
                return unsafe { S::written(out) };
            }
        }
        simd::with_wide_kernel(
            kernel,
            #[inline(always)]
            || {
                self.blend_row_body(elevation, weights, noise, acc, out);
            },
        );
        // SAFETY: `blend_row_body` puts every height (one per elevation, checked above).
        unsafe { S::written(out) }
    }

    /// `elevation_base + elevation_height * e + Σ_b w_b (baseline_b + multiplier_b * v_b)` along
    /// a row, `v_b` the biome's remapped noise.
    #[inline(always)]
    fn blend_row_body<S: Slot>(
        &self,
        elevation: &[f32],
        weights: &[&mut [f32]],
        noise: &[f32],
        acc: &mut [f64],
        out: &mut [S],
    ) {
        let n = out.len();
        acc.fill(0.0);
        for ((shape, wb), nb) in self.shapes.iter().zip(weights).zip(noise.chunks(n)) {
            for ((a, &w), &v) in acc.iter_mut().zip(wb.iter()).zip(nb.iter()) {
                let term = f64::from(w) * (shape.baseline + shape.multiplier * f64::from(v));
                *a += if w > 0.0 { term } else { 0.0 };
            }
        }
        let (base, height) = (self.config.elevation_base, self.config.elevation_height);
        for ((o, &e), &a) in out.iter_mut().zip(elevation).zip(acc.iter()) {
            o.put((base + height * f64::from(e) + a) as f32);
        }
    }

    /// `adaptive`: the blurred weights' mean height `H` and spread `S = Σ w_b |h_b - H|` (each
    /// biome's own height `h_b`), then `a = smoothstep(S / relief)` and the weights
    /// `(1 - a) raw + a blurred`. Where the biomes' heights agree the rules' zone stays as
    /// drawn; where a tall biome meets a low one the zone widens to the blur's.
    #[inline(always)]
    fn adapt_row_body(
        &self,
        weights: &mut [&mut [f32]],
        raw: &[&mut [f32]],
        noise: &[f32],
        mean: &mut [f64],
        spread: &mut [f64],
    ) {
        let n = mean.len();
        // The biome's baseline and multiplier read once a row: read under the weight's test,
        // they were loaded by a masked gather a vector (some twenty cycles each on this Xeon).
        let own = |shape: &BiomeShape| {
            let (baseline, multiplier) = (shape.baseline, shape.multiplier);
            move |v: f32| baseline + multiplier * f64::from(v)
        };
        mean.fill(0.0);
        for ((shape, wb), nb) in self.shapes.iter().zip(weights.iter()).zip(noise.chunks(n)) {
            let own = own(shape);
            for ((m, &w), &v) in mean.iter_mut().zip(wb.iter()).zip(nb.iter()) {
                *m += if w > 0.0 { f64::from(w) * own(v) } else { 0.0 };
            }
        }
        spread.fill(0.0);
        for ((shape, wb), nb) in self.shapes.iter().zip(weights.iter()).zip(noise.chunks(n)) {
            let own = own(shape);
            for (((s, &m), &w), &v) in spread.iter_mut().zip(mean.iter()).zip(wb.iter()).zip(nb) {
                *s += if w > 0.0 {
                    f64::from(w) * (own(v) - m).abs()
                } else {
                    0.0
                };
            }
        }
        for s in spread.iter_mut() {
            let t = (*s * self.inv_relief).min(1.0);
            *s = t * t * (3.0 - 2.0 * t);
        }
        for (wb, rb) in weights.iter_mut().zip(raw) {
            for ((w, &r), &a) in wb.iter_mut().zip(rb.iter()).zip(spread.iter()) {
                *w = ((1.0 - a) * f64::from(r) + a * f64::from(*w)) as f32;
            }
        }
    }

    /// `parameters`: `elevation + B + M * C(N)` with `B`, `M`, `N` and `C` the weight blends of
    /// the baselines, multipliers, fBm values (`noise`, before any curve) and curves; an uplift
    /// biome's curve value is its ranges' value ([`BiomeShape::lift`]) from `relief`, the
    /// ranges' relief at each sample.
    fn parameters_row<S: Slot>(
        &self,
        kernel: Kernel,
        elevation: &[f32],
        weights: &[&mut [f32]],
        (noise, relief): (&[f32], &[f64]),
        acc: &mut [f64],
        out: &mut [S],
    ) {
        let n = out.len();
        let mut mixed = vec![0.0f32; n];
        simd::with_wide_kernel(
            kernel,
            #[inline(always)]
            || {
                acc.fill(0.0);
                for (wb, nb) in weights.iter().zip(noise.chunks(n)) {
                    for ((a, &w), &v) in acc.iter_mut().zip(wb.iter()).zip(nb.iter()) {
                        *a += if w > 0.0 {
                            f64::from(w) * f64::from(v)
                        } else {
                            0.0
                        };
                    }
                }
                for (m, &a) in mixed.iter_mut().zip(acc.iter()) {
                    *m = a as f32;
                }
            },
        );
        // C(N): each weighted biome's curve at the blended noise.
        let mut value = vec![0.0f64; n];
        let (mut base, mut mult) = (vec![0.0f64; n], vec![0.0f64; n]);
        let mut remapped = vec![0.0f32; n];
        for (shape, wb) in self.shapes.iter().zip(weights) {
            remapped.copy_from_slice(&mixed);
            if let Some(c) = &shape.curve {
                c.remap_slice_with(kernel, &mut remapped, f32::MIN, f32::MAX);
            }
            if shape.uplift {
                for ((v, &r), &w) in remapped.iter_mut().zip(relief).zip(wb.iter()) {
                    if w > 0.0 {
                        *v = shape.lift(r, *v);
                    }
                }
            }
            simd::with_wide_kernel(
                kernel,
                #[inline(always)]
                || {
                    for i in 0..n {
                        let w = f64::from(wb[i]);
                        if w > 0.0 {
                            value[i] += w * f64::from(remapped[i]);
                            base[i] += w * shape.baseline;
                            mult[i] += w * shape.multiplier;
                        }
                    }
                },
            );
        }
        let (b0, height) = (self.config.elevation_base, self.config.elevation_height);
        simd::with_wide_kernel(
            kernel,
            #[inline(always)]
            || {
                for i in 0..n {
                    out[i].put(
                        (b0 + height * f64::from(elevation[i]) + base[i] + mult[i] * value[i])
                            as f32,
                    );
                }
            },
        );
    }

    /// Every uplift biome's noise made its ranges' value ([`BiomeShape::lift`]) from `relief`
    /// (a value per sample; empty without uplift biomes), where it is needed; `parameters`
    /// does this inside its blend instead (it blends the bare fBm first).
    fn lift_row(
        &self,
        kernel: Kernel,
        (weights, raw): (&[&mut [f32]], &[&mut [f32]]),
        noise: &mut [f32],
        relief: &[f64],
        need: &mut [bool],
    ) {
        let n = relief.len();
        if n == 0 || self.method == BlendMethod::Parameters {
            return;
        }
        for (b, (shape, nb)) in self.shapes.iter().zip(noise.chunks_mut(n)).enumerate() {
            if !shape.uplift {
                continue;
            }
            self.needs_noise_row(kernel, weights, raw, b, need);
            for ((v, &r), &needed) in nb.iter_mut().zip(relief).zip(need.iter()) {
                if needed {
                    *v = shape.lift(r, *v);
                }
            }
        }
    }

    /// Each biome's noise as the method blends it: remapped by its curve, or the bare fBm for
    /// `parameters`.
    fn noise_at(&self, shape: &BiomeShape, x: f64, z: f64) -> f32 {
        if self.method == BlendMethod::Parameters {
            shape.fbm.sample(x, z)
        } else {
            shape.shaped(x, z)
        }
    }

    /// [`Self::noise_at`] along the grid columns `columns` of row `z`, bit for bit.
    fn noise_row(
        &self,
        shape: &BiomeShape,
        grid: &mut FbmGrid<'_>,
        columns: std::ops::Range<usize>,
        z: f64,
        out: &mut [f32],
        kernel: Kernel,
    ) {
        grid.sample_row(columns, z, out);
        if self.method != BlendMethod::Parameters {
            shape.remap(kernel, out);
        }
    }

    /// The blurred-weight lattice a point or grid at `xs` x `zs` reads, if the method reads one.
    fn nodes(&self, xs: &[f64], zs: &[f64]) -> Option<WeightNodes> {
        self.method
            .smooths()
            .then(|| WeightNodes::new(self, xs, zs))
    }

    /// Weights, noise and height at one point, through the row functions (a row of one).
    /// `prepared` is a lattice read where it covers the point (a [`Sampler`]'s); elsewhere the
    /// point makes the nodes it reads.
    fn point(
        &self,
        x: f64,
        z: f64,
        layout: &LayoutValues,
        weights: &mut [f32],
        (prepared, relief): Prepared<'_>,
    ) -> f32 {
        let kernel = Kernel::detect();
        let nb = self.shapes.len();
        let maps = layout.values();
        let maps = [&maps[0..1], &maps[1..2], &maps[2..3], &maps[3..4]];
        let own;
        let nodes = match prepared {
            Some(n) if n.covers(x, z) => Some(n),
            _ => {
                own = self.nodes(&[x], &[z]);
                own.as_ref()
            }
        };
        let mut scratch = RowScratch::default();
        let mut raw = [0.0f32; MAX_BIOMES];
        let mut raw: Vec<&mut [f32]> = if self.method == BlendMethod::Adaptive {
            raw.chunks_mut(1).take(nb).collect()
        } else {
            Vec::new()
        };
        let planes: Vec<&mut [f32]> = weights.chunks_mut(1).take(nb).collect();
        let columns = nodes.map(|n| n.column_taps(&[x]));
        let nodes = nodes.zip(columns.as_ref());
        let mut planes = self.row_weights(
            kernel,
            maps,
            (&[x], z),
            nodes,
            (planes, &mut raw),
            &mut scratch.weights,
        );
        let mut noise = [0.0f32; MAX_BIOMES];
        let mut lifted = false;
        for (b, shape) in self.shapes.iter().enumerate() {
            let mut need = [false];
            self.needs_noise_row(kernel, &planes, &raw, b, &mut need);
            if need[0] {
                noise[b] = self.noise_at(shape, x, z);
                lifted |= shape.uplift;
            }
        }
        // The ranges' relief only where an uplift biome is blended (it may solve a window).
        let relief = [if lifted {
            self.relief_at(x, z, relief)
        } else {
            0.0
        }];
        let relief = &relief[..usize::from(self.ranges.is_some())];
        self.lift_row(
            kernel,
            (&planes, &raw),
            &mut noise[..nb],
            relief,
            &mut [false],
        );
        let mut out = [0.0f32];
        self.finish_row(
            kernel,
            &[layout.get(LayoutMap::Elevation)],
            (&mut planes, &raw),
            (&noise[..nb], relief),
            &mut out,
            &mut scratch.finish,
        );
        out[0]
    }

    /// Height, weights and layout at world point `(x, z)` in metres.
    #[must_use]
    pub fn sample(&self, x: f64, z: f64) -> Sample {
        self.sample_with(x, z, (None, None))
    }

    fn sample_with(&self, x: f64, z: f64, prepared: Prepared<'_>) -> Sample {
        let layout = self.layout.sample(x, z);
        let mut weights = vec![0.0; self.shapes.len()];
        let height = self.point(x, z, &layout, &mut weights, prepared);
        Sample {
            height,
            weights,
            layout,
        }
    }

    /// Height in metres at world point `(x, z)`; equal to `sample(x, z).height`.
    #[must_use]
    pub fn height_at(&self, x: f64, z: f64) -> f32 {
        self.height_with(x, z, (None, None))
    }

    fn height_with(&self, x: f64, z: f64, prepared: Prepared<'_>) -> f32 {
        let layout = self.layout.sample(x, z);
        let mut weights = [0.0; MAX_BIOMES];
        self.point(x, z, &layout, &mut weights[..self.shapes.len()], prepared)
    }

    /// The ranges' relief at `(x, z)`: from `prepared` where it covers the point, else from
    /// the nodes the point reads.
    fn relief_at(&self, x: f64, z: f64, prepared: Option<&ReliefNodes>) -> f64 {
        match prepared {
            Some(r) if r.covers(x, z) => r.at(x, z),
            _ => self
                .relief_nodes([x, x], [z, z])
                .map_or(0.0, |r| r.at(x, z)),
        }
    }

    /// The ranges' relief nodes that samples inside `[x0, x1] x [z0, z1]` read; `None` for a
    /// world without uplift biomes.
    fn relief_nodes(&self, x: [f64; 2], z: [f64; 2]) -> Option<ReliefNodes> {
        let ranges = self.ranges.as_ref()?;
        let [i, j] = ranges.span_of(x, z);
        Some(ranges.nodes(self, i, j))
    }

    /// A point sampler for many points inside `[x0, x1] x [z0, z1]` metres: the same values as
    /// [`Self::sample`] bit for bit, anywhere, but for the blurring methods (`smoothed`,
    /// `adaptive`) it prepares the weight lattice over the area once instead of for each point
    /// (sixteen layout samples a point). Scatter and the explorer's minimap read through one.
    #[must_use]
    pub fn sampler(&self, [x0, x1]: [f64; 2], [z0, z1]: [f64; 2]) -> Sampler<'_> {
        let nodes = self.method.smooths().then(|| {
            let span = |a: f64, b: f64| {
                let (lo, hi) = (
                    WeightNodes::locate(a.min(b), self.spacing).0,
                    WeightNodes::locate(a.max(b), self.spacing).0,
                );
                // A huge area is not worth preparing: its points make their own nodes.
                (hi - lo < 4096).then(|| (lo - 1..=hi + 2).collect::<Vec<i64>>())
            };
            match (span(x0, x1), span(z0, z1)) {
                (Some(cols), Some(rows)) => Some(WeightNodes::from_indices(self, cols, rows)),
                _ => None,
            }
        });
        // The ranges' nodes over the area, unless it is huge (2048 nodes a side: 64 km at the
        // default 32 m); its points then read their own.
        let relief = self.ranges.as_ref().and_then(|r| {
            let [i, j] = r.span_of([x0.min(x1), x0.max(x1)], [z0.min(z1), z0.max(z1)]);
            (i[1] - i[0] <= 2048 && j[1] - j[0] <= 2048).then(|| r.nodes(self, i, j))
        });
        Sampler {
            world: self,
            nodes: nodes.flatten(),
            relief,
        }
    }

    /// The mesh of `region` (generated with its one-sample apron for edge normals).
    ///
    /// # Errors
    /// If the apron reaches beyond the supported coordinates or the region does not suit the
    /// options (see [`mesh::build_mesh`]).
    pub fn mesh(&self, region: &Region, options: &MeshOptions) -> Result<Mesh, MeshError> {
        let grid = self.generate(&region.grown(1)?);
        mesh::build_mesh(&grid, &self.biome_colours(), options)
    }

    /// Cells a chunk side of this world's endless form (the config's `chunk_size`).
    #[must_use]
    pub fn chunk_size(&self) -> usize {
        self.config.chunk_size as usize
    }

    /// The biomes' colours, sRGB, in config order.
    #[must_use]
    pub fn biome_colours(&self) -> Vec<[u8; 3]> {
        self.biomes().iter().map(|b| b.color).collect()
    }

    /// Erodes a generated grid in place with the config's `[erosion]` settings: rainfall follows
    /// the humidity map and the biomes' `rainfall`, and each cell wears by its biomes' hardness
    /// (weight-blended). Returns the erosion and deposition masks and the flow map. `progress`
    /// gets droplets finished.
    ///
    /// # Errors
    /// If the erosion settings are out of range (a validated config's never are).
    pub fn erode(
        &self,
        grid: &mut WorldGrid,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<ErosionMaps, ErosionError> {
        self.erode_seeded(grid, derive_seed(self.config.seed, "erosion"), progress)
    }

    /// [`Self::erode`] with droplets placed by `seed` (erosion tiles give each tile its own).
    ///
    /// # Errors
    /// If the erosion settings are out of range (a validated config's never are).
    pub fn erode_seeded(
        &self,
        grid: &mut WorldGrid,
        seed: u64,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<ErosionMaps, ErosionError> {
        self.erode_with(grid, &self.config.erosion, seed, progress)
    }

    /// [`Self::erode_seeded`] with `settings` in place of the config's `[erosion]`.
    pub(crate) fn erode_with(
        &self,
        grid: &mut WorldGrid,
        settings: &crate::config::ErosionConfig,
        seed: u64,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<ErosionMaps, ErosionError> {
        let erodibility = self.erodibility(grid);
        let soil = self.soil(grid, settings.soil_depth);
        // The biomes' breach depths, where any breaches and a biome sets its own (else the
        // erosion's depth holds everywhere, and no plane is made).
        let breach = (self.config.breaches(settings.breach_depth) && self.config.breach_varies())
            .then(|| self.breach_depths(grid, settings.breach_depth));
        let rain = self.rains().then(|| self.rain(grid));
        let region = *grid.region();
        // The heights move into the field and back: no copy of the largest plane.
        let heights = std::mem::take(grid.heights_vec());
        let mut field =
            HeightField::new(region, heights).expect("a grid's heights match its region");
        let result = {
            let climate = Climate {
                humidity: Some(&grid.layout()[LayoutMap::Humidity.index()]),
                erodibility: Some(&erodibility),
                soil: Some(&soil),
                breach: breach.as_deref(),
                rain: rain.as_deref(),
                sea_level: self.config.sea_level,
            };
            erosion::erode(&mut field, settings, seed, &climate, progress)
        };
        *grid.heights_vec() = field.into_data();
        result
    }

    /// How easily each sample of `grid` wears: its biomes' `1 / hardness`, weight-blended.
    #[must_use]
    pub fn erodibility(&self, grid: &WorldGrid) -> Vec<f32> {
        self.blend_per_biome(grid, |biome| (1.0 / biome.hardness) as f32)
    }

    /// Metres of soil at each sample of `grid`: its biomes' `soil_depth` (`default` where a
    /// biome sets none), weight-blended.
    #[must_use]
    pub fn soil(&self, grid: &WorldGrid, default: f64) -> Vec<f32> {
        self.blend_per_biome(grid, |biome| biome.soil_depth.unwrap_or(default) as f32)
    }

    /// Metres erosion may cut at each sample of `grid` to breach a closed basin: its biomes'
    /// `breach_depth` (`default` where a biome sets none), weight-blended.
    #[must_use]
    pub fn breach_depths(&self, grid: &WorldGrid, default: f64) -> Vec<f32> {
        self.blend_per_biome(grid, |biome| biome.breach_depth.unwrap_or(default) as f32)
    }

    /// How much rain falls on each sample of `grid`, a multiplier on the humidity's: its
    /// biomes' `rainfall`, weight-blended.
    #[must_use]
    pub fn rain(&self, grid: &WorldGrid) -> Vec<f32> {
        self.blend_per_biome(grid, |biome| biome.rainfall as f32)
    }

    /// Whether any biome's `rainfall` differs from 1 (else [`Self::rain`] is 1 everywhere, up
    /// to rounding, and erosion takes the humidity's rain as it is): [`WorldConfig::rains`].
    #[must_use]
    pub fn rains(&self) -> bool {
        self.config.rains()
    }

    /// A value per biome, blended by `grid`'s weights at each of its samples (summed in config
    /// order).
    fn blend_per_biome(&self, grid: &WorldGrid, value: impl Fn(&BiomeConfig) -> f32) -> Vec<f32> {
        let mut out = vec![0.0f32; grid.heights().len()];
        for (plane, biome) in grid.weights().iter().zip(self.biomes()) {
            let v = value(biome);
            for (o, &w) in out.iter_mut().zip(plane) {
                *o += w * v;
            }
        }
        out
    }

    /// Every species of every biome, in config order.
    #[must_use]
    pub fn species(&self) -> Vec<Species> {
        Species::prepare(self.config().seed, self.biomes(), self.config().sea_level)
    }

    /// The instances standing in `[x0, x1) x [z0, z1)` metres on the un-eroded world.
    #[must_use]
    pub fn scatter(&self, x: [f64; 2], z: [f64; 2]) -> Vec<Instance> {
        self.scatter_species(&self.species(), x, z)
    }

    /// [`Self::scatter`] for `species` (this world's [`Self::species`], prepared once for many
    /// areas), through a [`Sampler`] over the area and the candidates' reach.
    #[must_use]
    pub fn scatter_species(&self, species: &[Species], x: [f64; 2], z: [f64; 2]) -> Vec<Instance> {
        let ground = self.sampler_for_scatter(species, x, z);
        scatter::scatter(species, &ground, x, z)
    }

    /// A [`Sampler`] over what a scatter of `species` in `[x0, x1) x [z0, z1)` reads: candidates
    /// lie up to two spacings outside the area, and slopes are read around them.
    #[must_use]
    pub fn sampler_for_scatter(
        &self,
        species: &[Species],
        x: [f64; 2],
        z: [f64; 2],
    ) -> Sampler<'_> {
        let margin =
            species.iter().map(scatter::reach).fold(0.0, f64::max) + self.config.cell.max(1.0);
        self.sampler(
            [x[0] - margin, x[1] + margin],
            [z[0] - margin, z[1] + margin],
        )
    }

    /// Fills `region` on the rayon thread pool. Every value equals [`Self::sample`] at
    /// `(region.x_at(c), region.z_at(r))` bit for bit, whatever the region or thread count.
    #[must_use]
    pub fn generate(&self, region: &Region) -> WorldGrid {
        self.generate_with_progress(region, &|_| {})
    }

    /// [`Self::generate`], calling `progress(rows)` as rows finish (from worker threads).
    #[must_use]
    pub fn generate_with_progress(
        &self,
        region: &Region,
        progress: &(dyn Fn(usize) + Sync),
    ) -> WorldGrid {
        self.generate_region(region, Kernel::detect(), progress)
    }

    /// [`Self::generate`] with every SIMD kernel set to `kernel` (one the CPU lacks falls back
    /// to the best it has): the same bits whatever the kernel; the tests and benchmarks compare
    /// them.
    #[must_use]
    pub fn generate_with_kernel(&self, region: &Region, kernel: Kernel) -> WorldGrid {
        self.generate_region(region, kernel, &|_| {})
    }

    fn generate_region(
        &self,
        region: &Region,
        kernel: Kernel,
        progress: &(dyn Fn(usize) + Sync),
    ) -> WorldGrid {
        let xs: Vec<f64> = (0..region.width()).map(|c| region.x_at(c)).collect();
        let zs: Vec<f64> = (0..region.height()).map(|r| region.z_at(r)).collect();
        self.generate_axes(*region, &xs, &zs, kernel, progress)
    }

    /// Fills the grid of world lattice samples `(first[0] + c, first[1] + r)`, each at
    /// `((first[0] + c) * cell, (first[1] + r) * cell)` metres: the form chunks and tiles use, so
    /// that a sample two of them share is computed from the very same coordinates.
    ///
    /// # Errors
    /// If the region it covers is invalid (see [`Region::lattice`]).
    pub fn generate_lattice(
        &self,
        first: [i64; 2],
        cell: f64,
        width: usize,
        height: usize,
    ) -> Result<WorldGrid, RegionError> {
        let region = Region::lattice(first, cell, width, height)?;
        let xs: Vec<f64> = (0..width as i64)
            .map(|c| (first[0] + c) as f64 * cell)
            .collect();
        let zs: Vec<f64> = (0..height as i64)
            .map(|r| (first[1] + r) as f64 * cell)
            .collect();
        Ok(self.generate_axes(region, &xs, &zs, Kernel::detect(), &|_| {}))
    }

    /// The grid at every `(xs[c], zs[r])`; `region` is recorded as its description.
    fn generate_axes(
        &self,
        region: Region,
        xs: &[f64],
        zs: &[f64],
        kernel: Kernel,
        progress: &(dyn Fn(usize) + Sync),
    ) -> WorldGrid {
        let mut grid = Unfilled::new(region, self.shapes.len());
        let span = |v: &[f64]| {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            [lo, hi]
        };
        let relief = if xs.is_empty() || zs.is_empty() {
            None
        } else {
            self.relief_nodes(span(xs), span(zs))
        };
        let relief = relief.as_ref();
        // Hand each row of every plane to one task, which writes it. Rows are
        // independent, so any split of the work over threads gives the same bytes.
        let rows: Vec<(f64, UnfilledRow<'_>)> = zs.iter().copied().zip(grid.rows()).collect();
        if !self.method.smooths() {
            rows.into_par_iter()
                .with_min_len(rows_per_task(zs.len()))
                .for_each_init(
                    || RowWork::new(self, kernel),
                    |work, (z, row)| {
                        row.write(|h, w, l| self.fill_row(xs, z, (h, w, l), (None, relief), work));
                        progress(1);
                    },
                );
            return grid.finish();
        }
        // Bands of rows, each with the lattice it reads (one band unless the grid is far
        // coarser than the lattice).
        let cols = WeightNodes::indices(xs, self.spacing).len();
        let most_rows = (MAX_BAND_VALUES / (cols * self.shapes.len()).max(1)).max(4);
        let mut rows = rows.into_iter().peekable();
        while rows.peek().is_some() {
            let mut band = Vec::new();
            let mut node_rows = std::collections::BTreeSet::new();
            while let Some(&(z, _)) = rows.peek() {
                let j = WeightNodes::locate(z, self.spacing).0;
                let new = (j - 1..=j + 2).filter(|k| !node_rows.contains(k)).count();
                if !band.is_empty() && node_rows.len() + new > most_rows {
                    break;
                }
                node_rows.extend(j - 1..=j + 2);
                band.push(rows.next().expect("peeked"));
            }
            let band_zs: Vec<f64> = band.iter().map(|&(z, _)| z).collect();
            let nodes = WeightNodes::new(self, xs, &band_zs);
            let columns = nodes.column_taps(xs);
            band.into_par_iter()
                .with_min_len(rows_per_task(zs.len()))
                .for_each_init(
                    || RowWork::new(self, kernel),
                    |work, (z, row)| {
                        row.write(|h, w, l| {
                            let nodes = Some((&nodes, &columns));
                            self.fill_row(xs, z, (h, w, l), (nodes, relief), work)
                        });
                        progress(1);
                    },
                );
        }
        grid.finish()
    }

    /// Writes row `z` of a grid with columns `xs` into the room of its planes (heights, a
    /// row per biome, the four layout rows), each value put once by the function that makes
    /// it: the planes, written.
    fn fill_row<'a, 'r>(
        &'a self,
        xs: &'a [f64],
        z: f64,
        (heights, weights, layout): (Room<'r>, Vec<Room<'r>>, [Room<'r>; 4]),
        (nodes, relief): (Option<(&WeightNodes, &ColumnTaps)>, Option<&ReliefNodes>),
        work: &mut RowWork<'a>,
    ) -> RowPlanes<'r> {
        let w = xs.len();
        let n_biomes = self.shapes.len();
        let kernel = work.kernel;
        let mut rooms = layout.into_iter();
        let layout = LayoutMap::ALL.map(|m| {
            let room = rooms.next().expect("a room per layout map");
            let out = work.layout[m.index()]
                .get_or_insert_with(|| FbmGrid::new(self.layout.fbm(m), xs, kernel))
                .sample_row_into(0..w, z, room);
            self.layout.remap(m, out);
            out
        });
        let maps = layout.each_ref().map(|p| &**p);
        let adaptive = self.method == BlendMethod::Adaptive;
        let scratch = &mut work.scratch;
        // (Each plane filled with its rules' identity by `weights_row_with`.)
        let raw = sized(
            &mut scratch.raw,
            if adaptive { n_biomes * w } else { 0 },
            0.0,
        );
        let mut raw: Vec<&mut [f32]> = raw.chunks_mut(w.max(1)).collect();
        let mut weights = self.row_weights(
            kernel,
            maps,
            (xs, z),
            nodes,
            (weights, &mut raw),
            &mut scratch.weights,
        );
        // Each biome's noise only over the runs of samples where it is needed, and read only
        // there (the blends take a term only where its weight is above 0, where the noise was
        // needed): what an earlier row left elsewhere is never used, so the rows are not
        // cleared. `need` is written whole.
        let noise = sized(&mut scratch.noise, n_biomes * w, 0.0);
        let need = sized(&mut scratch.need, w, false);
        // Where an uplift biome's noise is needed: where the ranges' relief is read.
        let lifted = cleared(&mut scratch.lifted, w, false);
        for (b, nb) in noise.chunks_mut(w).enumerate() {
            self.needs_noise_row(kernel, &weights, &raw, b, need);
            if self.shapes[b].uplift {
                for (l, &n) in lifted.iter_mut().zip(need.iter()) {
                    *l |= n;
                }
            }
            let mut from = 0;
            while from < w {
                let start = first_equal(need, from, true);
                if start == w {
                    break;
                }
                let end = first_equal(need, start, false);
                let shape = &self.shapes[b];
                let grid =
                    work.biomes[b].get_or_insert_with(|| FbmGrid::new(&shape.fbm, xs, kernel));
                self.noise_row(shape, grid, start..end, z, &mut nb[start..end], kernel);
                from = end;
            }
        }
        // The ranges' relief where an uplift biome is blended, 0 elsewhere (never read there;
        // none without uplift biomes).
        let relief_row = match relief {
            Some(r) => {
                let row = cleared(&mut scratch.relief, w, 0.0);
                for ((v, &x), &l) in row.iter_mut().zip(xs).zip(lifted.iter()) {
                    if l {
                        *v = r.at(x, z);
                    }
                }
                &*row
            }
            None => &[][..],
        };
        self.lift_row(kernel, (&weights, &raw), noise, relief_row, need);
        let heights = self.finish_row(
            kernel,
            maps[LayoutMap::Elevation.index()],
            (&mut weights, &raw),
            (noise, relief_row),
            heights,
            &mut scratch.finish,
        );
        (heights, weights, layout)
    }
}

/// The first index at or after `from` where `flags` holds `value`, else `flags.len()`. Eight
/// flags a step, as one word (a byte each, 0 or 1): a flag at a time, this scan was some 6 % of
/// a world's time.
fn first_equal(flags: &[bool], from: usize, value: bool) -> usize {
    // Each byte of a word is 1 where its flag differs from the one sought, after the flip.
    let flip = if value { 0 } else { 0x0101_0101_0101_0101 };
    let mut i = from;
    while let Some(eight) = flags.get(i..i + 8) {
        let eight: &[bool; 8] = eight.try_into().expect("eight flags");
        let hits = u64::from_le_bytes(eight.map(u8::from)) ^ flip;
        if hits != 0 {
            return i + (hits.trailing_zeros() / 8) as usize;
        }
        i += 8;
    }
    flags[i.min(flags.len())..]
        .iter()
        .position(|&f| f == value)
        .map_or(flags.len(), |k| i + k)
}

/// Rows of a grid one task fills in order at least: its noises' columns are prepared once for
/// them, and neighbouring rows share lattice rows.
const ROWS_PER_TASK: usize = 16;

/// Grids of at most this many rows (a chunk's, a tile's) go in one task per thread.
const FEW_ROWS: usize = 256;

/// Rows of a grid of `rows` that one task fills at least: [`ROWS_PER_TASK`], or for a grid of
/// [`FEW_ROWS`] or fewer an equal share per thread, so that each thread prepares the noises
/// for its columns once (a chunk on one thread did it twice, in two tasks). Larger grids keep
/// the small tasks, which balance rows of unequal cost (sea, mountains) over the threads.
fn rows_per_task(rows: usize) -> usize {
    if rows <= FEW_ROWS {
        rows.div_ceil(rayon::current_num_threads())
            .max(ROWS_PER_TASK)
    } else {
        ROWS_PER_TASK
    }
}

/// What one worker keeps from row to row of a grid: each noise prepared for the grid's columns
/// (made when a row first needs it), so that rows share their columns' and lattice rows' work.
struct RowWork<'a> {
    kernel: Kernel,
    layout: [Option<FbmGrid<'a>>; 4],
    biomes: Vec<Option<FbmGrid<'a>>>,
    scratch: RowScratch,
}

impl RowWork<'_> {
    fn new(world: &World, kernel: Kernel) -> Self {
        Self {
            kernel,
            layout: Default::default(),
            biomes: world.shapes.iter().map(|_| None).collect(),
            scratch: RowScratch::default(),
        }
    }
}

/// The working rows a row of the world passes through, kept from row to row by a worker so
/// that a row takes no allocations (it made about eighteen; freeing a 1024-wide row's had the
/// heap trimmed and grown again each row, a quarter of a one-thread world's time).
#[derive(Debug, Default)]
struct RowScratch {
    /// `adaptive`: the rules' own weights, a row per biome.
    raw: Vec<f32>,
    /// Each biome's noise, a row per biome.
    noise: Vec<f32>,
    /// Where a biome's noise is needed.
    need: Vec<bool>,
    /// The ranges' relief along the row.
    relief: Vec<f64>,
    /// Where an uplift biome's noise is needed along the row.
    lifted: Vec<bool>,
    weights: WeightScratch,
    finish: FinishScratch,
}

/// [`World::row_weights`]' working rows.
#[derive(Debug, Default)]
struct WeightScratch {
    sum: Vec<f32>,
    kept: Vec<f32>,
    blur: BlurScratch,
}

/// [`WeightNodes::interpolate_row`]'s working rows.
#[derive(Debug, Default)]
struct BlurScratch {
    along: Vec<f64>,
    blurred: Vec<f64>,
    kept: Vec<f64>,
    /// `1 / kept`.
    inv: Vec<f64>,
}

/// [`World::finish_row`]'s working rows.
#[derive(Debug, Default)]
struct FinishScratch {
    acc: Vec<f64>,
    spread: Vec<f64>,
}

/// `v` as `n` copies of `value`, in the room it already has once it has grown to the largest
/// row: a fresh `vec![value; n]` without the allocation.
fn cleared<T: Copy>(v: &mut Vec<T>, n: usize, value: T) -> &mut [T] {
    v.clear();
    v.resize(n, value);
    v
}

/// `v` as `n` values, in the room it already has: what an earlier row left, and `value` past
/// it, for a row its user writes before it reads (no pass of `value` over it each row).
fn sized<T: Copy>(v: &mut Vec<T>, n: usize, value: T) -> &mut [T] {
    v.resize(n, value);
    v
}

/// The most lattice values (nodes times biomes) one band of a grid computes at once: a grid far
/// coarser than the lattice reads few nodes of each node row, so it goes in bands of rows.
const MAX_BAND_VALUES: usize = 1 << 22;

/// The blurred-weight lattice around a point or grid: node `(i, j)` lies at
/// `(i * spacing, j * spacing)` metres and holds the rules' weights there. Only the node columns
/// and rows some sample reads are kept; a node's values are the same whichever grid or point
/// asks, so every region reads one field.
#[derive(Debug)]
struct WeightNodes {
    spacing: f64,
    /// `blend.min_weight`, cut from the blurred weights as from the rules' own.
    min_weight: f64,
    cols: Vec<i64>,
    rows: Vec<i64>,
    biomes: usize,
    /// `values[(r * cols.len() + c) * biomes + b]`.
    values: Vec<f32>,
}

impl WeightNodes {
    /// The lattice index below `v` metres and the fraction past it.
    fn locate(v: f64, spacing: f64) -> (i64, f64) {
        let u = v / spacing;
        let i = u.floor();
        (i as i64, u - i)
    }

    /// The four node indices each of `coords` reads, sorted, once each. A grid's coordinates
    /// are in order, so each sample's four follow the ones before them or repeat some: kept
    /// once in one pass (sorting a chunk's 524 took some 4 % of its instructions); others are
    /// sorted.
    fn indices(coords: &[f64], spacing: f64) -> Vec<i64> {
        if coords.windows(2).all(|w| w[0] <= w[1]) {
            let mut v: Vec<i64> = Vec::with_capacity(coords.len() + 3);
            for &c in coords {
                let i = Self::locate(c, spacing).0;
                for j in i - 1..=i + 2 {
                    if v.last().is_none_or(|&l| l < j) {
                        v.push(j);
                    }
                }
            }
            return v;
        }
        let mut v: Vec<i64> = coords
            .iter()
            .flat_map(|&c| {
                let i = Self::locate(c, spacing).0;
                i - 1..=i + 2
            })
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    fn new(world: &World, xs: &[f64], zs: &[f64]) -> Self {
        let spacing = world.spacing;
        Self::from_indices(
            world,
            Self::indices(xs, spacing),
            Self::indices(zs, spacing),
        )
    }

    /// The nodes of columns `cols` and rows `rows` (each sorted, once each).
    fn from_indices(world: &World, cols: Vec<i64>, rows: Vec<i64>) -> Self {
        let spacing = world.spacing;
        let biomes = world.shapes.len();
        let mut values = vec![0.0f32; cols.len() * rows.len() * biomes];
        let fill = |(plane, &j): (&mut [f32], &i64)| {
            for (out, &i) in plane.chunks_mut(biomes).zip(&cols) {
                let layout = world.layout.sample(i as f64 * spacing, j as f64 * spacing);
                world.weights.weights(&layout, out);
            }
        };
        let row_len = cols.len() * biomes;
        if rows.len() * cols.len() <= 16 {
            values.chunks_mut(row_len).zip(&rows).for_each(fill);
        } else {
            values.par_chunks_mut(row_len).zip(&rows).for_each(fill);
        }
        Self {
            spacing,
            min_weight: world.config.blend.min_weight,
            cols,
            rows,
            biomes,
            values,
        }
    }

    /// Position in `list` of the first of the four nodes a sample at lattice index `i` reads,
    /// if `list` holds all four.
    fn first_tap(list: &[i64], i: i64) -> Option<usize> {
        let at = list.binary_search(&(i - 1)).ok()?;
        (list.get(at + 3) == Some(&(i + 2))).then_some(at)
    }

    /// Whether the lattice holds every node the point `(x, z)` reads.
    fn covers(&self, x: f64, z: f64) -> bool {
        let (i, j) = (
            Self::locate(x, self.spacing).0,
            Self::locate(z, self.spacing).0,
        );
        Self::first_tap(&self.cols, i).is_some() && Self::first_tap(&self.rows, j).is_some()
    }

    /// Position in `list` of the first of the four nodes `v` reads, and their cubic B-spline
    /// weights (which sum to 1 and make the field twice continuously differentiable).
    fn taps(list: &[i64], v: f64, spacing: f64) -> (usize, [f64; 4]) {
        let (i, t) = Self::locate(v, spacing);
        let at = Self::first_tap(list, i).expect("the lattice holds every node a sample reads");
        let (t2, t3) = (t * t, t * t * t);
        let u = 1.0 - t;
        let b = [
            u * u * u / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ];
        (at, b)
    }

    /// Where the samples at `xs` read the lattice's node columns, for [`Self::interpolate_row`].
    fn column_taps(&self, xs: &[f64]) -> ColumnTaps {
        let mut runs: Vec<(usize, std::ops::Range<usize>)> = Vec::new();
        let mut bx: [Vec<f64>; 4] =
            std::array::from_fn(|_| Vec::with_capacity(xs.len() + RUN_LANES));
        for (i, &x) in xs.iter().enumerate() {
            let (c0, b) = Self::taps(&self.cols, x, self.spacing);
            for (list, w) in bx.iter_mut().zip(b) {
                list.push(w);
            }
            match runs.last_mut() {
                Some((c, run)) if *c == c0 => run.end = i + 1,
                _ => runs.push((c0, i..i + 1)),
            }
        }
        // A vector of zero weights past the last column, for the runs' last vectors.
        for list in &mut bx {
            list.resize(xs.len() + RUN_LANES, 0.0);
        }
        ColumnTaps {
            runs,
            bx,
            width: xs.len(),
        }
    }

    /// The blurred weights along the row at `z`, into `out[b][i]` for sample `i` of `columns`.
    ///
    /// The B-spline is separable: the row first blends each node column's four rows at `z`
    /// (every column it holds, once), then each sample its four columns, each run of samples
    /// between two node columns with their values held; a point (a row of one) does the same
    /// in the same order.
    #[inline(always)]
    fn interpolate_row<S: Slot>(
        &self,
        columns: &ColumnTaps,
        z: f64,
        out: &mut [&mut [S]],
        scratch: &mut BlurScratch,
    ) {
        let (r0, bz) = Self::taps(&self.rows, z, self.spacing);
        let stride = self.cols.len() * self.biomes;
        let along = cleared(&mut scratch.along, stride, 0.0);
        for (j, &wz) in bz.iter().enumerate() {
            let row = &self.values[(r0 + j) * stride..(r0 + j + 1) * stride];
            for (a, &v) in along.iter_mut().zip(row) {
                *a += wz * f64::from(v);
            }
        }
        let w = columns.width;
        // Each plane is a vector longer than the row: a run is taken in whole vectors, its
        // last running on into the next run's samples (which that run writes again) or the
        // padding, so no run ends in a sample at a time. (Written whole: the runs cover every
        // column.)
        let stride = w + RUN_LANES;
        let blurred = sized(&mut scratch.blurred, stride * self.biomes, 0.0);
        for (b, plane) in blurred.chunks_exact_mut(stride).enumerate() {
            for (c0, run) in &columns.runs {
                let a: [f64; 4] = std::array::from_fn(|k| along[(c0 + k) * self.biomes + b]);
                let span = run.start..run.start + run.len().next_multiple_of(RUN_LANES);
                let [b0, b1, b2, b3] = columns.bx.each_ref().map(|l| &l[span.clone()]);
                let p = &mut plane[span];
                for i in 0..p.len() {
                    let mut sum = 0.0f64;
                    sum += b0[i] * a[0];
                    sum += b1[i] * a[1];
                    sum += b2[i] * a[2];
                    sum += b3[i] * a[3];
                    // The blur's thin tails cut as the rules' weights are: biomes this weak
                    // drop out without a jump, so a biome's core keeps its own shape.
                    p[i] = (sum - self.min_weight).max(0.0);
                }
            }
        }
        let kept = cleared(&mut scratch.kept, w, 0.0);
        for plane in blurred.chunks_exact(stride) {
            for (k, &p) in kept.iter_mut().zip(plane) {
                *k += p;
            }
        }
        // The largest blurred weight is at least 1 / n > min_weight, so `kept` > 0. Every
        // slot of every plane is put (the grid rows' room is written here first).
        //
        // Each weight is `p / k`, correctly rounded, from one division a sample: with `y` the
        // rounded `1 / k` and `q = p y`, the residual `p - q k` is exact as one fused
        // multiply-add, and `q + (p - q k) y` rounded is `p / k` rounded (Markstein's theorem;
        // the range here is far from underflow and overflow): the same bits as a division a
        // weight, which cost a quarter of this function (some 2 cycles a weight on this Xeon).
        let inv = sized(&mut scratch.inv, w, 0.0);
        for (y, &k) in inv.iter_mut().zip(kept.iter()) {
            *y = 1.0 / k;
        }
        assert_eq!(out.len(), self.biomes, "a plane per biome");
        for (o, plane) in out.iter_mut().zip(blurred.chunks_exact(stride)) {
            assert_eq!(o.len(), w, "a weight per column");
            for (((o, &p), &k), &y) in o.iter_mut().zip(plane).zip(kept.iter()).zip(inv.iter()) {
                o.put(quotient(p, k, y) as f32);
            }
        }
    }
}

/// `p / k` correctly rounded, given `y`, the correctly rounded `1 / k` (Markstein's correction
/// of `p y`; `k` and the quotient normal).
#[inline(always)]
fn quotient(p: f64, k: f64, y: f64) -> f64 {
    let q = p * y;
    let residual = (-q).mul_add(k, p);
    residual.mul_add(y, q)
}

/// Where each sample of a row reads a [`WeightNodes`] lattice: runs of samples that read the
/// same four node columns (the position in the lattice's list of the first), and each sample's
/// four B-spline weights.
#[derive(Debug)]
struct ColumnTaps {
    runs: Vec<(usize, std::ops::Range<usize>)>,
    /// Padded with [`RUN_LANES`] zeros.
    bx: [Vec<f64>; 4],
    /// Samples in the row.
    width: usize,
}

/// Samples [`WeightNodes::interpolate_row`] takes at once along a run: a vector of `f64` in
/// AVX-512.
const RUN_LANES: usize = 8;

/// Points of one area of a world, with what they share prepared ([`World::sampler`]).
#[derive(Debug)]
pub struct Sampler<'a> {
    world: &'a World,
    nodes: Option<WeightNodes>,
    relief: Option<ReliefNodes>,
}

/// What a point may read prepared: a blurred-weight lattice and the ranges' nodes.
type Prepared<'a> = (Option<&'a WeightNodes>, Option<&'a ReliefNodes>);

impl Sampler<'_> {
    /// [`World::sample`], bit for bit.
    #[must_use]
    pub fn sample(&self, x: f64, z: f64) -> Sample {
        self.world
            .sample_with(x, z, (self.nodes.as_ref(), self.relief.as_ref()))
    }

    /// [`World::height_at`], bit for bit.
    #[must_use]
    pub fn height_at(&self, x: f64, z: f64) -> f32 {
        self.world
            .height_with(x, z, (self.nodes.as_ref(), self.relief.as_ref()))
    }
}

impl Ground for Sampler<'_> {
    fn height_and_weight(&self, x: f64, z: f64, biome: usize) -> (f64, f32) {
        let s = self.sample(x, z);
        (f64::from(s.height), s.weights[biome])
    }

    fn slope_degrees(&self, x: f64, z: f64) -> f64 {
        let d = 0.5;
        let dx = f64::from(self.height_at(x + d, z) - self.height_at(x - d, z)) / (2.0 * d);
        let dz = f64::from(self.height_at(x, z + d) - self.height_at(x, z - d)) / (2.0 * d);
        (dx * dx + dz * dz).sqrt().atan().to_degrees()
    }
}

#[cfg(test)]
mod tests {
    use super::{first_equal, quotient, WeightNodes};

    /// The one-pass node indices of ordered coordinates are the sorted, deduplicated ones: rows
    /// finer and coarser than the nodes, negative coordinates, repeats, one sample, none; and
    /// coordinates out of order still come back sorted.
    #[test]
    fn node_indices_of_ordered_coordinates_are_sorted_once_each() {
        let sorted = |coords: &[f64], spacing: f64| {
            let mut v: Vec<i64> = coords
                .iter()
                .flat_map(|&c| {
                    let i = (c / spacing).floor() as i64;
                    i - 1..=i + 2
                })
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let mut rng = crate::seed::SplitMix64::new(7);
        for case in 0..400 {
            let n = case % 40;
            let (start, step) = (rng.next_f64() * 4000.0 - 2000.0, rng.next_f64() * 900.0);
            let spacing = 50.0 + rng.next_f64() * 300.0;
            let mut coords: Vec<f64> = (0..n)
                .map(|k| start + step * (k / (1 + case % 3)) as f64)
                .collect();
            assert_eq!(
                WeightNodes::indices(&coords, spacing),
                sorted(&coords, spacing),
                "{coords:?} at {spacing}"
            );
            coords.reverse();
            assert_eq!(
                WeightNodes::indices(&coords, spacing),
                sorted(&coords, spacing)
            );
        }
    }

    /// Markstein's correction gives the division's bits over the weights' range: a million
    /// pairs `p <= k` (random, equal, a few ulps apart, tiny `p`) checked. (Four billion such
    /// pairs were checked once, none differed; without the correction a quarter do.)
    #[test]
    fn quotient_is_the_division_bit_for_bit() {
        let mut rng = crate::seed::SplitMix64::new(0x9E37_79B9_7F4A_7C15);
        for i in 0..1_000_000u64 {
            let k = 0.01 + 8.0 * rng.next_f64();
            let p = match i % 4 {
                0 => k * rng.next_f64(),
                1 => k,
                2 => f64::from_bits(k.to_bits() - (rng.next_u64() & 0xff)),
                _ => k * rng.next_f64() * 1e-12,
            };
            let p = p.min(k);
            let q = quotient(p, k, 1.0 / k);
            assert_eq!(q.to_bits(), (p / k).to_bits(), "{p:e} / {k:e}");
        }
        assert_eq!(quotient(0.0, 0.5, 2.0).to_bits(), 0.0f64.to_bits());
    }

    /// Every pattern of up to seventeen flags, from every start, for both values: the word scan
    /// finds what a flag-at-a-time scan finds (the word boundaries, the tail, an empty rest).
    #[test]
    fn first_equal_finds_what_a_plain_scan_finds() {
        for len in 0..=17usize {
            for bits in 0..1u32 << len {
                let flags: Vec<bool> = (0..len).map(|i| bits >> i & 1 == 1).collect();
                for from in 0..=len {
                    for value in [false, true] {
                        let plain = flags[from..]
                            .iter()
                            .position(|&f| f == value)
                            .map_or(len, |k| from + k);
                        assert_eq!(first_equal(&flags, from, value), plain, "{flags:?} {from}");
                    }
                }
            }
        }
    }
}
