//! The JSON metadata of every output: `world.json` (generate), and the biome and height
//! descriptions that `terrain.json` (export) and `manifest.json` (tiles) share with it.

use std::path::Path;

use landform::WorldConfig;
use serde::Serialize;

use crate::{splat_channel, HeightRange, IoError};

/// One biome as every metadata file lists it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct BiomeInfo {
    /// Name.
    pub name: String,
    /// The name as it appears in file names (`weight_<file_stem>.png`).
    pub file_stem: String,
    /// sRGB colour.
    pub color: [u8; 3],
    /// The splat image and channel holding its weight, e.g. `"splat.png:R"`; none where no
    /// splat maps were written.
    pub splat_channel: Option<String>,
}

impl BiomeInfo {
    /// The biomes of `config` in config order; `splat` says whether splat maps were written.
    #[must_use]
    pub fn list(config: &WorldConfig, splat: bool) -> Vec<Self> {
        let names: Vec<&str> = config.biomes.iter().map(|b| b.name.as_str()).collect();
        config
            .biomes
            .iter()
            .zip(file_stems(&names))
            .enumerate()
            .map(|(b, (biome, file_stem))| Self {
                name: biome.name.clone(),
                file_stem,
                color: biome.color,
                splat_channel: splat.then(|| splat_channel(b)),
            })
            .collect()
    }
}

/// Longest file stem, characters.
const MAX_STEM: usize = 48;

/// Names made safe and unique as file names: lower case ASCII letters, digits, `-` and `_`
/// (anything else becomes `_`), at most 48 characters, and where two would collide ("Desert"
/// and "desert", "a b" and "a_b", "ü" and "é") the later gets its index appended.
#[must_use]
pub fn file_stems(names: &[&str]) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    for (i, name) in names.iter().enumerate() {
        let mut stem: String = name
            .chars()
            .take(MAX_STEM)
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect();
        if stem.is_empty() {
            stem = "biome".into();
        }
        let mut unique = stem.clone();
        let mut k = i;
        while out.contains(&unique) {
            unique = format!("{stem}_{k}");
            k += names.len();
        }
        out.push(unique);
    }
    out
}

/// Seconds a pipeline stage took.
#[derive(Debug, Clone, Serialize)]
pub struct StageTime {
    /// Stage name.
    pub stage: String,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// What erosion did, for `world.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ErosionInfo {
    /// Droplets simulated.
    pub droplets: u64,
    /// Droplets per second of the hydraulic stage (all cores).
    pub droplets_per_second: f64,
    /// Cubic metres removed, added, and carried off the edge.
    pub eroded_m3: f64,
    /// Cubic metres added.
    pub deposited_m3: f64,
    /// Cubic metres carried off the map edge.
    pub lost_m3: f64,
    /// Metres that 65535 stands for in `erosion_mask.png` (0 stands for 0).
    pub erosion_mask_max_m: f32,
    /// Metres that 65535 stands for in `deposition_mask.png`.
    pub deposition_mask_max_m: f32,
}

/// One lake, for `world.json`.
#[derive(Debug, Clone, Serialize)]
pub struct LakeInfo {
    /// The water surface, metres.
    pub level_m: f64,
    /// Square metres under water.
    pub area_m2: f64,
    /// The deepest water, metres.
    pub max_depth_m: f64,
    /// Cubic metres of water.
    pub volume_m3: f64,
    /// World position of the deepest water, `[x, z]` metres.
    pub deepest: [f64; 2],
}

/// The lakes and rivers of an eroded world, for `world.json`.
#[derive(Debug, Clone, Serialize)]
pub struct WaterInfo {
    /// Metres of water that one step of `water.png` stands for.
    pub depth_step_m: f64,
    /// Least upstream area of a river, square metres.
    pub river_area_m2: f64,
    /// Cells a river runs through.
    pub river_cells: usize,
    /// The lakes, largest first.
    pub lakes: Vec<LakeInfo>,
}

/// The contents of `world.json`.
#[derive(Debug, Clone, Serialize)]
pub struct WorldMetadata {
    /// Landform's version.
    pub generator: String,
    /// World seed.
    pub seed: u64,
    /// SHA-256 of the config's canonical TOML.
    pub config_digest: String,
    /// Samples per row and rows.
    pub size: [usize; 2],
    /// Metres between samples.
    pub cell: f64,
    /// World position of sample (0, 0), `[x, z]` metres.
    pub origin: [f64; 2],
    /// Metres of the 16-bit heightmaps' 0 and 65535.
    pub height_range: HeightRange,
    /// Metres per 16-bit step.
    pub height_step: f64,
    /// The world's sea level in metres (`null`: no sea).
    pub sea_level: Option<f64>,
    /// The biomes in config order.
    pub biomes: Vec<BiomeInfo>,
    /// Files written, with what each holds.
    pub files: Vec<(String, String)>,
    /// Time per stage.
    pub timings: Vec<StageTime>,
    /// Present when the world was eroded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub erosion: Option<ErosionInfo>,
    /// Lakes and rivers, present when the world was eroded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub water: Option<WaterInfo>,
}

impl WorldMetadata {
    /// Writes the metadata as pretty JSON.
    ///
    /// # Errors
    /// If the file cannot be written.
    pub fn write(&self, path: &Path) -> Result<(), IoError> {
        let text = serde_json::to_string_pretty(self).expect("metadata serialises");
        std::fs::write(path, text + "\n").map_err(IoError::io(path))
    }
}

#[cfg(test)]
mod tests {
    use super::file_stems;

    #[test]
    fn colliding_and_long_names_get_unique_bounded_stems() {
        let long = "x".repeat(300);
        let names = [
            "Desert",
            "desert",
            "a b",
            "a_b",
            "ü",
            "é",
            "",
            long.as_str(),
        ];
        let stems = file_stems(&names);
        assert_eq!(&stems[..4], ["desert", "desert_1", "a_b", "a_b_3"]);
        assert_eq!(&stems[4..6], ["_", "__5"]);
        assert_eq!(stems[6], "biome");
        assert_eq!(stems[7].len(), 48);
        let mut sorted = stems.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "{stems:?}");
    }
}
