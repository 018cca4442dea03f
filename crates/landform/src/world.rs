//! The world: layout, biome weights and per-biome shapes blended into one height function.
//!
//! `World` owns the prepared samplers; [`World::sample`] is the definition of the world at a
//! point, and [`World::generate`] fills a [`Region`] in parallel with exactly the same values.

use rayon::prelude::*;

use crate::biome::{BiomeConfig, BiomeWeights, MAX_BIOMES};
use crate::config::{ConfigError, WorldConfig, MAX_COORDINATE};
use crate::curve::Curve;
use crate::layout::{Layout, LayoutMap, LayoutValues};
use crate::noise::{Fbm, RowScratch};
use crate::seed::derive_seed;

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

/// A rectangular grid of sample points: `width x height` samples, `cell` metres apart, the first
/// at `origin` (`[x, z]`). Sample `(c, r)` lies at [`Region::x_at`]`(c)`, [`Region::z_at`]`(r)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// World position of sample (0, 0), metres, `[x, z]`.
    pub origin: [f64; 2],
    /// Metres between neighbouring samples.
    pub cell: f64,
    /// Samples per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

impl Region {
    /// The x of column `c`: `origin_x + c * cell`.
    #[must_use]
    #[inline]
    pub fn x_at(&self, c: usize) -> f64 {
        self.origin[0] + c as f64 * self.cell
    }

    /// The z of row `r`: `origin_z + r * cell`.
    #[must_use]
    #[inline]
    pub fn z_at(&self, r: usize) -> f64 {
        self.origin[1] + r as f64 * self.cell
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.width * self.height
    }

    /// Whether the region has no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks the region is usable: finite origin within range, positive cell, at least one
    /// sample.
    ///
    /// # Errors
    /// Names the first bad field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: String| ConfigError::Invalid {
            field: field.to_string(),
            message,
        };
        if !(self.cell.is_finite() && self.cell > 0.0) {
            return Err(bad("cell", format!("must be above 0, got {}", self.cell)));
        }
        if self.width == 0 || self.height == 0 {
            return Err(bad(
                "size",
                format!("must be at least 1x1, got {}x{}", self.width, self.height),
            ));
        }
        for (axis, o, n) in [
            ("x", self.origin[0], self.width),
            ("z", self.origin[1], self.height),
        ] {
            let far = o + n as f64 * self.cell;
            if !o.is_finite() || o.abs() > MAX_COORDINATE || far.abs() > MAX_COORDINATE {
                return Err(bad(
                    &format!("origin.{axis}"),
                    format!("the region must lie within ±{MAX_COORDINATE:e} m, got {o}"),
                ));
            }
        }
        Ok(())
    }
}

/// A filled region: heights, weights and layout maps, each row-major `width x height`.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldGrid {
    /// The region the grid covers.
    pub region: Region,
    /// Heights in metres.
    pub heights: Vec<f32>,
    /// One plane per biome, in config order.
    pub weights: Vec<Vec<f32>>,
    /// One plane per layout map, in [`LayoutMap::ALL`] order.
    pub layout: [Vec<f32>; 4],
}

impl WorldGrid {
    /// The height at column `c`, row `r`.
    #[must_use]
    pub fn height(&self, c: usize, r: usize) -> f32 {
        self.heights[r * self.region.width + c]
    }

    /// The smallest and largest height (0, 0 for an empty grid).
    #[must_use]
    pub fn height_range(&self) -> (f32, f32) {
        self.heights
            .iter()
            .fold(None, |acc: Option<(f32, f32)>, &h| {
                Some(acc.map_or((h, h), |(lo, hi)| (lo.min(h), hi.max(h))))
            })
            .unwrap_or((0.0, 0.0))
    }

    /// The sub-grid of `width x height` samples starting at column `c0`, row `r0`.
    ///
    /// # Panics
    /// If the window does not lie inside the grid (a programming error).
    #[must_use]
    pub fn crop(&self, c0: usize, r0: usize, width: usize, height: usize) -> WorldGrid {
        let w = self.region.width;
        assert!(
            c0 + width <= w && r0 + height <= self.region.height,
            "crop inside the grid"
        );
        let cut = |plane: &[f32]| -> Vec<f32> {
            (r0..r0 + height)
                .flat_map(|r| plane[r * w + c0..r * w + c0 + width].iter().copied())
                .collect()
        };
        WorldGrid {
            region: Region {
                origin: [self.region.x_at(c0), self.region.z_at(r0)],
                cell: self.region.cell,
                width,
                height,
            },
            heights: cut(&self.heights),
            weights: self.weights.iter().map(|p| cut(p)).collect(),
            layout: self.layout.each_ref().map(|p| cut(p)),
        }
    }

    /// The index of the biome with the largest weight at each sample (the first on ties).
    #[must_use]
    pub fn dominant_biomes(&self) -> Vec<u8> {
        (0..self.heights.len())
            .map(|i| {
                let mut best = 0;
                for b in 1..self.weights.len() {
                    if self.weights[b][i] > self.weights[best][i] {
                        best = b;
                    }
                }
                best as u8
            })
            .collect()
    }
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
            c.remap_slice(out, f32::MIN, f32::MAX);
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
        elevation: &[f32],
        weights: &[&[f32]],
        noise: &[f32],
        acc: &mut [f64],
        out: &mut [f32],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2; the body is the same IEEE operations per element.
                unsafe { self.blend_row_avx2(elevation, weights, noise, acc, out) };
                return;
            }
        }
        self.blend_row_body(elevation, weights, noise, acc, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn blend_row_avx2(
        &self,
        elevation: &[f32],
        weights: &[&[f32]],
        noise: &[f32],
        acc: &mut [f64],
        out: &mut [f32],
    ) {
        self.blend_row_body(elevation, weights, noise, acc, out);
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
    /// If the region is invalid or does not suit the options (see [`crate::mesh::build_mesh`]).
    pub fn mesh(
        &self,
        region: &Region,
        options: &crate::mesh::MeshOptions,
    ) -> Result<crate::mesh::Mesh, crate::mesh::MeshError> {
        region.validate()?;
        let grid = self.generate(&crate::mesh::apron_region(region))?;
        let colours: Vec<[u8; 3]> = self.biomes().iter().map(|b| b.color).collect();
        crate::mesh::build_mesh(&grid, &colours, options)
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
    ) -> Result<crate::ErosionMaps, crate::erosion::ErosionError> {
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
    ) -> Result<crate::ErosionMaps, crate::erosion::ErosionError> {
        let erodibility = self.erodibility(grid);
        let region = grid.region;
        let mut field = crate::HeightField::new(
            region.width,
            region.height,
            region.cell,
            std::mem::take(&mut grid.heights),
        );
        let climate = crate::erosion::Climate {
            humidity: Some(&grid.layout[LayoutMap::Humidity.index()]),
            erodibility: Some(&erodibility),
        };
        let result =
            crate::erosion::erode(&mut field, &self.config.erosion, seed, &climate, progress);
        grid.heights = field.into_data();
        result
    }

    /// Fills `region` on the rayon thread pool. Every value equals [`Self::sample`] at
    /// `(region.x_at(c), region.z_at(r))` bit for bit, whatever the region or thread count.
    ///
    /// # Errors
    /// If the region is invalid (see [`Region::validate`]).
    pub fn generate(&self, region: &Region) -> Result<WorldGrid, ConfigError> {
        self.generate_with_progress(region, &|_| {})
    }

    /// [`Self::generate`], calling `progress(rows)` as rows finish (from worker threads).
    ///
    /// # Errors
    /// If the region is invalid (see [`Region::validate`]).
    pub fn generate_with_progress(
        &self,
        region: &Region,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<WorldGrid, ConfigError> {
        region.validate()?;
        let xs: Vec<f64> = (0..region.width).map(|c| region.x_at(c)).collect();
        let zs: Vec<f64> = (0..region.height).map(|r| region.z_at(r)).collect();
        Ok(self.generate_axes(*region, &xs, &zs, progress))
    }

    /// Fills the grid of world lattice samples `(first[0] + c, first[1] + r)`, each at
    /// `((first[0] + c) * cell, (first[1] + r) * cell)` metres: the form chunks and tiles use, so
    /// that a sample two of them share is computed from the very same coordinates.
    ///
    /// # Errors
    /// If the region it covers is invalid (see [`Region::validate`]).
    pub fn generate_lattice(
        &self,
        first: [i64; 2],
        cell: f64,
        width: usize,
        height: usize,
    ) -> Result<WorldGrid, ConfigError> {
        let region = Region {
            origin: [first[0] as f64 * cell, first[1] as f64 * cell],
            cell,
            width,
            height,
        };
        region.validate()?;
        let xs: Vec<f64> = (0..width as i64)
            .map(|c| (first[0] + c) as f64 * cell)
            .collect();
        let zs: Vec<f64> = (0..height as i64)
            .map(|r| (first[1] + r) as f64 * cell)
            .collect();
        Ok(self.generate_axes(region, &xs, &zs, &|_| {}))
    }

    /// The grid at every `(xs[c], zs[r])`; `region` is recorded as its description.
    fn generate_axes(
        &self,
        region: Region,
        xs: &[f64],
        zs: &[f64],
        progress: &(dyn Fn(usize) + Sync),
    ) -> WorldGrid {
        let (w, n) = (xs.len(), xs.len() * zs.len());
        let n_biomes = self.shapes.len();
        let mut grid = WorldGrid {
            region,
            heights: vec![0.0; n],
            weights: vec![vec![0.0; n]; n_biomes],
            layout: std::array::from_fn(|_| vec![0.0; n]),
        };
        // Hand each row of every plane to one task. Rows are independent, so any split of the
        // work over threads gives the same bytes.
        let mut weight_rows: Vec<_> = grid.weights.iter_mut().map(|p| p.chunks_mut(w)).collect();
        let mut layout_rows = grid.layout.each_mut().map(|p| p.chunks_mut(w));
        let rows: Vec<RowTarget<'_>> = grid
            .heights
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
        rows.into_par_iter()
            .for_each_init(RowScratch::default, |scratch, mut row| {
                self.fill_row(xs, &mut row, scratch);
                progress(1);
            });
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
        self.weights
            .weights_row(maps, &mut row.weights, &mut sum, &mut kept);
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
