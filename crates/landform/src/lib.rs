//! Landform: a biome-first procedural terrain generator.
//!
//! The crate is built in layers; each module imports only from the layers above it in this
//! list (a test, `tests/layers.rs`, holds the rule):
//!
//! 1. Foundations: [`limits`] (every range a config or region must lie in), [`seed`] (stable
//!    seed derivation), [`simd`] (the one SIMD dispatch point), `slot` (where row functions put values), then [`curve`] (monotone remap
//!    curves) and [`noise`] (improved Perlin noise and fBm).
//! 2. [`config`]: every serde struct of a world config and its validation.
//! 3. [`grid`]: where samples lie ([`Region`]) and what they hold ([`WorldGrid`],
//!    [`HeightField`]), with checked constructors.
//! 4. The algorithms: [`layout`] maps, then [`biome`] weights, [`erosion`], [`mesh`],
//!    [`scatter`] and [`analyze`] (terrain measurements), each over the grids and configs only.
//! 5. [`world`]: one world from one config: `sample`, `height_at`, `generate`, erosion, meshes
//!    and scatter of a region.
//! 6. [`join`]: chunks and erosion tiles that make an endless world out of regions, seamless
//!    whatever the order they are made in.
//!
//! See `ARCHITECTURE.md` for the design.
//!
//! # Coordinate system
//!
//! Units are metres. Right-handed, +Y up, +X east, +Z south (glTF's convention). A height field
//! is row-major: row `r` lies at `z = origin_z + r * cell`, column `c` at `x = origin_x + c * cell`.
//!
//! # Example
//!
//! ```
//! use landform::{Region, World, WorldConfig};
//!
//! let world = World::new(&WorldConfig::preset("default")?)?;
//! let h = world.height_at(1200.0, -300.0);
//! let grid = world.generate(&Region::new([1200.0, -300.0], 4.0, 3, 3)?);
//! assert_eq!(grid.heights()[0], h);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod limits;
pub mod seed;
pub mod simd;
mod slot;

pub mod curve;
pub mod noise;

pub mod config;

pub mod grid;

pub mod analyze;
pub mod biome;
pub mod erosion;
pub mod layout;
pub mod mesh;
pub mod scatter;

pub mod world;

pub mod join;

pub use config::{BiomeConfig, BlendConfig, ConfigError, ErosionConfig, LayoutMap, WorldConfig};
pub use erosion::ErosionMaps;
pub use grid::{HeightField, Region, RegionError, WorldGrid};
pub use join::{Chunk, ChunkCoord, ErosionTiles, JoinError};
pub use layout::LayoutValues;
pub use noise::NoiseSettings;
pub use world::{Sample, Sampler, World};

/// The README's code blocks, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeDoctests;
