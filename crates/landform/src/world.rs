//! The world: layout, biome weights and per-biome shapes blended into one height function.
//!
//! `World` owns the prepared samplers; [`World::sample`] is the definition of the world at a
//! point, and [`World::generate`] fills a [`Region`] in parallel with exactly the same values.
//! It is the layer that joins the algorithms below it (layout, biome weights, erosion, mesh,
//! scatter) into one world; chunks and erosion tiles ([`crate::join`]) build on it.

use rayon::prelude::*;

use crate::biome::BiomeWeights;
use crate::config::{BiomeConfig, ConfigError, LayoutMap, WorldConfig, MAX_BIOMES};
use crate::curve::Curve;
use crate::erosion::{self, Climate, ErosionError, ErosionMaps};
use crate::grid::{HeightField, Region, RegionError, WorldGrid};
use crate::layout::{Layout, LayoutValues};
use crate::mesh::{self, Mesh, MeshError, MeshOptions};
use crate::noise::{Fbm, RowScratch};
use crate::scatter::{self, Ground, Instance, Species};
use crate::seed::derive_seed;
use crate::simd::{self, Kernel};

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
}

impl BiomeShape {
    /// The biome's remapped noise along (part of) a row: its fBm, then its curve.
    fn shaped_row(&self, xs: &[f64], z: f64, out: &mut [f32], scratch: &mut RowScratch) {
        self.fbm.sample_row(xs, z, out, scratch);
        if let Some(c) = &self.curve {
            c.remap_slice_with(scratch.kernel(), out, f32::MIN, f32::MAX);
        }
    }

    /// [`Self::shaped_row`] at one point, bit for bit.
    fn shaped(&self, x: f64, z: f64) -> f32 {
        let mut v = [self.fbm.sample(x, z)];
        if let Some(c) = &self.curve {
            c.remap_slice(&mut v, f32::MIN, f32::MAX);
        }
        v[0]
    }
}

/// A prepared world: sample it anywhere, or fill regions.
#[derive(Debug, Clone)]
pub struct World {
    config: WorldConfig,
    layout: Layout,
    weights: BiomeWeights,
    shapes: Vec<BiomeShape>,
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
            })
            .collect();
        Ok(Self {
            layout: Layout::new(&config.layout, config.seed),
            weights: BiomeWeights::new(&config.biomes, &config.blend),
            config: config.clone(),
            shapes,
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

    /// Heights along a row from the elevation map, the weights (`weights[b][i]`) and each
    /// biome's remapped noise (`noise[b * n + i]`, read only where the weight is above 0).
    /// `acc` is scratch. The single definition that points (rows of one) and
    /// grids share:
    /// `elevation_base + elevation_height * e + Σ_b w_b (baseline_b + multiplier_b * curve_b(noise_b))`.
    fn blend_row(
        &self,
        kernel: Kernel,
        elevation: &[f32],
        weights: &[&[f32]],
        noise: &[f32],
        acc: &mut [f64],
        out: &mut [f32],
    ) {
        simd::with_kernel(kernel, || {
            self.blend_row_body(elevation, weights, noise, acc, out);
        });
    }

    #[inline(always)]
    fn blend_row_body(
        &self,
        elevation: &[f32],
        weights: &[&[f32]],
        noise: &[f32],
        acc: &mut [f64],
        out: &mut [f32],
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
            *o = (base + height * f64::from(e) + a) as f32;
        }
    }

    /// Weights, noise and height at one point, through the row functions (a row of one).
    fn point(&self, x: f64, z: f64, layout: &LayoutValues, weights: &mut [f32]) -> f32 {
        self.weights.weights(layout, weights);
        let mut noise = [0.0f32; MAX_BIOMES];
        for (b, shape) in self.shapes.iter().enumerate() {
            if weights[b] > 0.0 {
                noise[b] = shape.shaped(x, z);
            }
        }
        let planes: Vec<&[f32]> = weights.chunks(1).collect();
        let mut out = [0.0f32];
        self.blend_row(
            Kernel::detect(),
            &[layout.get(LayoutMap::Elevation)],
            &planes,
            &noise[..self.shapes.len()],
            &mut [0.0],
            &mut out,
        );
        out[0]
    }

    /// Height, weights and layout at world point `(x, z)` in metres.
    #[must_use]
    pub fn sample(&self, x: f64, z: f64) -> Sample {
        let layout = self.layout.sample(x, z);
        let mut weights = vec![0.0; self.shapes.len()];
        let height = self.point(x, z, &layout, &mut weights);
        Sample {
            height,
            weights,
            layout,
        }
    }

    /// Height in metres at world point `(x, z)`; equal to `sample(x, z).height`.
    #[must_use]
    pub fn height_at(&self, x: f64, z: f64) -> f32 {
        let layout = self.layout.sample(x, z);
        let mut weights = [0.0; MAX_BIOMES];
        self.point(x, z, &layout, &mut weights[..self.shapes.len()])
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
    /// the humidity map and each cell wears by its biomes' hardness (weight-blended). Returns the
    /// erosion and deposition masks and the flow map. `progress` gets droplets finished.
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
        let region = *grid.region();
        // The heights move into the field and back: no copy of the largest plane.
        let heights = std::mem::take(grid.heights_vec());
        let mut field =
            HeightField::new(region, heights).expect("a grid's heights match its region");
        let result = {
            let climate = Climate {
                humidity: Some(&grid.layout()[LayoutMap::Humidity.index()]),
                erodibility: Some(&erodibility),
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
        let mut out = vec![0.0f32; grid.heights().len()];
        for (plane, biome) in grid.weights().iter().zip(self.biomes()) {
            let factor = (1.0 / biome.hardness) as f32;
            for (e, &w) in out.iter_mut().zip(plane) {
                *e += w * factor;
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
        scatter::scatter(&self.species(), self, x, z)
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
        let w = xs.len();
        let mut grid = WorldGrid::zeroed(region, self.shapes.len());
        let (heights, weights, layout) = grid.planes_mut();
        // Hand each row of every plane to one task. Rows are independent, so any split of the
        // work over threads gives the same bytes.
        let mut weight_rows: Vec<_> = weights.iter_mut().map(|p| p.chunks_mut(w)).collect();
        let mut layout_rows = layout.each_mut().map(|p| p.chunks_mut(w));
        let rows: Vec<RowTarget<'_>> = heights
            .chunks_mut(w)
            .zip(zs)
            .map(|(heights, &z)| RowTarget {
                z,
                heights,
                weights: weight_rows
                    .iter_mut()
                    .map(|it| it.next().expect("row"))
                    .collect(),
                layout: layout_rows.each_mut().map(|it| it.next().expect("row")),
            })
            .collect();
        rows.into_par_iter().for_each_init(
            || RowScratch::new(kernel),
            |scratch, mut row| {
                self.fill_row(xs, &mut row, scratch);
                progress(1);
            },
        );
        grid
    }

    fn fill_row(&self, xs: &[f64], row: &mut RowTarget<'_>, scratch: &mut RowScratch) {
        let (w, z) = (xs.len(), row.z);
        let n_biomes = self.shapes.len();
        for (m, out) in LayoutMap::ALL.into_iter().zip(row.layout.iter_mut()) {
            self.layout.sample_row(m, xs, z, out, scratch);
        }
        let (mut sum, mut kept) = (vec![0.0; w], vec![0.0; w]);
        let maps = row.layout.each_ref().map(|p| &**p);
        self.weights.weights_row_with(
            scratch.kernel(),
            maps,
            &mut row.weights,
            &mut sum,
            &mut kept,
        );
        // Each biome's noise only over the runs of samples where its weight is not 0.
        let mut noise = vec![0.0f32; n_biomes * w];
        for (b, (wb, nb)) in row.weights.iter().zip(noise.chunks_mut(w)).enumerate() {
            let mut start = 0;
            while start < w {
                if wb[start] <= 0.0 {
                    start += 1;
                    continue;
                }
                let end = wb[start..]
                    .iter()
                    .position(|&x| x <= 0.0)
                    .map_or(w, |e| start + e);
                self.shapes[b].shaped_row(&xs[start..end], z, &mut nb[start..end], scratch);
                start = end;
            }
        }
        let weights: Vec<&[f32]> = row.weights.iter().map(|p| &**p).collect();
        let mut acc = vec![0.0f64; w];
        self.blend_row(
            scratch.kernel(),
            row.layout[LayoutMap::Elevation.index()],
            &weights,
            &noise,
            &mut acc,
            row.heights,
        );
    }
}

/// One row of every output plane.
struct RowTarget<'a> {
    z: f64,
    heights: &'a mut [f32],
    weights: Vec<&'a mut [f32]>,
    layout: [&'a mut [f32]; 4],
}

impl Ground for World {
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
