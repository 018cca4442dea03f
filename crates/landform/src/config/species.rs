//! Species of plants and rocks (`[[biome.species]]`): data only; placement is
//! [`crate::scatter`].

use serde::{Deserialize, Serialize};

/// One species of plant or rock (`[[biome.species]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesConfig {
    /// Name, unique within its biome.
    pub name: String,
    /// Instances per hectare where its biome has full weight, at least 0. At most one instance
    /// fits each `min_spacing`-sized cell, which caps the density. By default 10.
    #[serde(default = "default_density")]
    pub density: f64,
    /// Least distance between two instances of the species, metres, above 0. By default 4 m.
    #[serde(default = "default_spacing")]
    pub min_spacing: f64,
    /// Steepest ground it grows on, degrees in (0, 90]. By default 35.
    #[serde(default = "default_slope")]
    pub max_slope: f64,
    /// Lowest and highest ground, metres. By default any.
    #[serde(default = "default_altitude")]
    pub altitude: [f64; 2],
    /// Smallest and largest scale factor, above 0. By default `[0.8, 1.2]`.
    #[serde(default = "default_scale")]
    pub scale: [f64; 2],
    /// Model file for the explorer, relative to the config: OBJ (with its MTL and textures),
    /// glTF or GLB, in metres. By default none: a procedural model chosen by the name.
    #[serde(default)]
    pub model: Option<String>,
}

fn default_density() -> f64 {
    10.0
}
fn default_spacing() -> f64 {
    4.0
}
fn default_slope() -> f64 {
    35.0
}
fn default_altitude() -> [f64; 2] {
    [-1e9, 1e9]
}
fn default_scale() -> [f64; 2] {
    [0.8, 1.2]
}
