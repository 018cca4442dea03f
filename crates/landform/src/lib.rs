//! Landform: a biome-first procedural terrain generator.
//!
//! The pipeline, each stage a pure function of the world config, the seed and a world position:
//! [`noise`] → [`layout`] maps → [`biome`] weights → per-biome shapes blended into a height
//! ([`world`]). See `ARCHITECTURE.md` for the design.
//!
//! # Coordinate system
//!
//! Units are metres. Right-handed, +Y up, +X east, +Z south (glTF's convention). A height field
//! is row-major: row `r` lies at `z = origin_z + r * cell`, column `c` at `x = origin_x + c * cell`.

pub mod biome;
pub mod chunk;
pub mod config;
pub mod curve;
pub mod erosion;
pub mod erosion_tiles;
pub mod field;
pub mod layout;
pub mod mesh;
pub mod noise;
pub mod scatter;
pub mod seed;
pub mod world;

pub use biome::{BiomeConfig, BlendConfig, Combine, Rule};
pub use chunk::{Chunk, ChunkCoord};
pub use config::{ConfigError, WorldConfig};
pub use erosion::{ErosionConfig, ErosionMaps};
pub use field::HeightField;
pub use layout::{LayoutMap, LayoutValues};
pub use noise::NoiseSettings;
pub use world::{Region, Sample, World, WorldGrid};
