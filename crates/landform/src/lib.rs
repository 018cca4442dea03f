//! Landform: a biome-first procedural terrain generator.
//!
//! Layout maps (elevation, temperature, humidity, erosion) from fractal improved Perlin noise
//! decide where each biome belongs; each biome shapes its own ground (its noise, height
//! multiplier, baseline and remap curve); the shapes are blended by continuous weights onto
//! the elevation term, then optionally eroded, meshed and covered with plants. Every value is a
//! pure function of the config, the seed and the world point: the same bits from any region,
//! chunk, thread count or order of work.
//!
//! # Where to start
//!
//! - [`WorldConfig`]: a world's TOML config ([`WorldConfig::preset`],
//!   [`WorldConfig::from_toml_str`]), validated field by field with errors that name the field.
//! - [`World`]: the world made from a config; [`World::height_at`] and [`World::sample`] at a
//!   point, [`World::generate`] over a [`Region`] into a [`WorldGrid`], [`World::erode`],
//!   [`World::mesh`], [`World::scatter`].
//! - [`Chunk`] and [`ChunkCoord`]: an endless world in chunks that join exactly, with
//!   [`ErosionTiles`] for eroded chunks that join exactly too.
//! - [`mesh`]: triangle meshes with normals, UVs, the colour modes, LOD and skirts.
//!
//! The user guide (`docs/guide/` in the repository) explains the pipeline and every config
//! field; `landform-io` writes the files.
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
pub mod memo;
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

/// The user guide's library chapter, compiled and run as doc tests too.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/guide/src/library.md")]
struct GuideLibraryDoctests;
