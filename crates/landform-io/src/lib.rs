//! Landform's files: 16-bit heightmaps (PNG and RAW r16), splat maps, preview pictures and the
//! JSON metadata that says what the pixels mean.
//!
//! This crate owns file formats and nothing of the pipeline: it takes grids from
//! [`landform::WorldGrid`] and writes them. Outputs go to a staging folder beside the target
//! ([`OutputDir`]) and appear only once complete.

#![forbid(unsafe_code)]

mod dem;
pub mod engine;
mod error;
mod glb;
mod heightmap;
mod images;
mod metadata;
mod obj;
pub mod options;
mod output;
mod preview;
mod splat;

pub use dem::{may_give_cell_size, read_dem, Dem, DemError, GroundCells, MAX_DEM_SAMPLES};
pub use error::IoError;
pub use glb::{glb_bytes, glb_size, gltf_json, write_glb, MAX_GLB_BYTES};
pub use heightmap::{quantize_heights, write_exr_heights, write_png16, write_r16, HeightRange};
pub use images::{write_gray8, write_rgb8, write_rgba8};
pub use metadata::{
    file_stems, BiomeInfo, ErosionInfo, LakeInfo, StageTime, WaterInfo, WorldMetadata,
};
pub use obj::write_obj;
pub use output::{OutputDir, MARKER};
pub use preview::{biome_map, lay_water, layout_ramp, relief, LAYOUT_RAMP_COLOURS};
pub use splat::{
    splat_channel, splat_picture, splat_weights, write_splat_maps, write_splat_pictures,
};
