//! Noise: Ken Perlin's improved noise, its f32 grid kernels and fractal sums of it.
//!
//! This module owns every source of pseudo-random variation in space. It knows nothing of maps,
//! biomes or heights: those live in [`crate::layout`] and [`crate::biome`].

mod fbm;
mod grid;
mod improved;
mod row;

pub use fbm::{Fbm, NoiseSettings};
pub use grid::FbmGrid;
pub use improved::ImprovedNoise;
pub use row::RowScratch;
