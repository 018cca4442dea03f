//! Vegetation on the CPU side: which model each species draws with, how far and at which level
//! of detail, and each chunk's instances in the compact form the renderer gathers from.
//!
//! **Triangle budget.** 100,000 visible instances at 60 frames a second on an ordinary
//! discrete GPU (a few hundred million triangles a second left for plants after the terrain)
//! allow about 50 triangles per instance on average. Most visible instances are far away, so
//! the budget is set per level of detail: [`TRIANGLE_BUDGET`] (at most 400, 120 and 40
//! triangles), with level 0 only within tens of metres and level 2 beyond a few hundred. The
//! procedural defaults stay within it (a test holds them to it), and `--bench-frames` prints
//! the mean triangles per drawn instance.

use std::path::Path;

use bytemuck::{Pod, Zeroable};
use glam::DVec3;
use landform::scatter::{Instance, Species};

use crate::models::{self, Kind, Model};

pub use crate::models::TRIANGLE_BUDGET;

/// How plants are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VegetationSettings {
    /// Draw plants at all.
    pub enabled: bool,
    /// Share of the world's instances drawn, 0 to 1 (a fixed per-instance draw, so thinning
    /// is stable as the camera moves).
    pub density: f32,
    /// Trees fade out by this distance, metres; smaller plants sooner (see [`SpeciesDraw`]).
    pub distance: f32,
    /// Grass fades out by this distance, metres.
    pub grass_distance: f32,
}

impl Default for VegetationSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            density: 1.0,
            distance: 1400.0,
            grass_distance: 120.0,
        }
    }
}

/// One species as the renderer draws it.
#[derive(Debug, Clone)]
pub struct SpeciesDraw {
    /// `"<biome>/<species>"`.
    pub name: String,
    /// Its model.
    pub model: Model,
    /// Whether it is grass (its own, shorter distance).
    pub grass: bool,
}

impl SpeciesDraw {
    /// Distance at which this species has faded out: 100 times its height, between 60 m
    /// and the tree distance; grass at the grass distance.
    #[must_use]
    pub fn max_distance(&self, settings: &VegetationSettings) -> f32 {
        if self.grass {
            settings.grass_distance
        } else {
            (self.model.height * 100.0).clamp(60.0, settings.distance.max(60.0))
        }
    }

    /// The level of detail at `distance` metres: level `k` up to `max(20, 8 x height) x 4^k`.
    #[must_use]
    pub fn lod_at(&self, distance: f32) -> usize {
        let step = (self.model.height * 8.0).max(20.0);
        let mut limit = step;
        for lod in 0..self.model.lods.len() - 1 {
            if distance < limit {
                return lod;
            }
            limit *= 4.0;
        }
        self.model.lods.len() - 1
    }
}

/// The models of `species`: each species' `model` file (relative to `config_dir`) when it has
/// one and it loads, else the procedural default its name picks. Also returns one message
/// per model that failed, naming the species and the file; those species draw the default.
#[must_use]
pub fn species_draws(
    species: &[Species],
    config_dir: Option<&Path>,
) -> (Vec<SpeciesDraw>, Vec<String>) {
    let mut errors = Vec::new();
    let draws = species
        .iter()
        .map(|sp| {
            let kind = Kind::for_species(&sp.config.name);
            let model = match &sp.config.model {
                Some(file) => {
                    let path = models::resolve(config_dir, file);
                    models::load(&path).unwrap_or_else(|e| {
                        let default = kind.model();
                        errors.push(format!(
                            "species {}: model {e}; drawing the default {}",
                            sp.name, default.name
                        ));
                        default
                    })
                }
                None => kind.model(),
            };
            SpeciesDraw {
                name: sp.name.clone(),
                model,
                grass: kind == Kind::Grass && sp.config.model.is_none(),
            }
        })
        .collect();
    (draws, errors)
}

/// One instance, relative to its chunk's origin: `[x, y, z, yaw]` and `[scale, keep, 0, 0]`,
/// where `keep` in [0, 1) is a fixed draw the density setting thins by.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct PlantInstance {
    /// Position from the chunk origin, metres, and yaw in radians.
    pub position_yaw: [f32; 4],
    /// Scale and the thinning draw.
    pub scale_keep: [f32; 2],
}

/// A chunk's instances, by species.
#[derive(Debug, Clone, Default)]
pub struct ChunkPlants {
    /// World position the instances are relative to.
    pub origin: DVec3,
    /// Bounds of every instance position, relative to `origin` (min, max).
    pub bounds: ([f32; 3], [f32; 3]),
    /// One list per species, in species order.
    pub by_species: Vec<Vec<PlantInstance>>,
}

impl ChunkPlants {
    /// `instances` of a chunk grouped by species (`species` of them), relative to `origin`.
    #[must_use]
    pub fn new(origin: DVec3, instances: &[Instance], species: usize) -> Self {
        let mut by_species = vec![Vec::new(); species];
        let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
        for i in instances {
            let p = DVec3::from_array(i.position) - origin;
            let p = p.as_vec3().to_array();
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            // A draw from the position alone: the same instance keeps it in every chunk build.
            let bits = i.position[0].to_bits() ^ i.position[2].to_bits().rotate_left(29);
            let keep = (landform::seed::mix64(bits) >> 40) as f32 / (1u64 << 24) as f32;
            if let Some(list) = by_species.get_mut(usize::from(i.species)) {
                list.push(PlantInstance {
                    position_yaw: [p[0], p[1], p[2], i.yaw],
                    scale_keep: [i.scale, keep],
                });
            }
        }
        Self {
            origin,
            bounds: (lo, hi),
            by_species,
        }
    }

    /// Instances in all.
    #[must_use]
    pub fn len(&self) -> usize {
        self.by_species.iter().map(Vec::len).sum()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
