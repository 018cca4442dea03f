//! Biome definitions (`[[biome]]`) and the blend between them (`[blend]`): data only; the
//! weights they give are computed in [`crate::biome`].

use serde::{Deserialize, Serialize};

use super::layout::LayoutMap;
use super::species::SpeciesConfig;
use crate::noise::NoiseSettings;

/// The most biomes one world may define.
pub const MAX_BIOMES: usize = 32;

/// How a biome's rule values combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// Sum of the rule values (the first document's method): a biome is present where any rule
    /// holds, most where all do.
    Add,
    /// Product of the rule values: present only where every rule holds.
    #[default]
    Multiply,
}

/// A rule: the biome belongs where `map` lies in `[min, max]`, fading out over `softness`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// The layout map the rule reads.
    pub map: LayoutMap,
    /// Lower end of the interval, in [0, 1]. By default 0.
    #[serde(default)]
    pub min: f64,
    /// Upper end of the interval, in [0, 1], at least `min`. By default 1.
    #[serde(default = "one")]
    pub max: f64,
    /// Width of the soft edge on each side, in map units, above 0: the rule's value eases from
    /// 1 at the interval's end to 0 this far outside it. By default 0.1.
    #[serde(default = "default_softness")]
    pub softness: f64,
}

fn one() -> f64 {
    1.0
}

fn default_softness() -> f64 {
    0.1
}

/// One biome (a `[[biome]]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BiomeConfig {
    /// Unique name, also the seed name (`"biome/<name>"`).
    pub name: String,
    /// Display colour, sRGB `[r, g, b]`. By default mid grey.
    #[serde(default = "grey")]
    pub color: [u8; 3],
    /// The biome's own terrain noise.
    #[serde(default)]
    pub noise: NoiseSettings,
    /// Metres the remapped noise (in [0, 1]) is multiplied by. By default 100 m.
    #[serde(default = "default_multiplier")]
    pub height_multiplier: f64,
    /// Metres added to the biome's height. By default 0 m.
    #[serde(default)]
    pub baseline: f64,
    /// Optional remap curve for the noise, `[input, output]` keys. By default the identity.
    #[serde(default)]
    pub curve: Option<Vec<[f64; 2]>>,
    /// Rock hardness for erosion, above 0: droplets erode `1 / hardness` times as much here
    /// (volcanic rock is harder than desert sand). By default 1.
    #[serde(default = "one")]
    pub hardness: f64,
    /// How the rules combine. By default `multiply`.
    #[serde(default)]
    pub combine: Combine,
    /// Where the biome belongs. No rules: everywhere, with raw weight 1.
    #[serde(default, rename = "rule")]
    pub rules: Vec<Rule>,
    /// Plants and rocks scattered over the biome (`[[biome.species]]`).
    #[serde(default)]
    pub species: Vec<SpeciesConfig>,
    /// Ground texture (PNG or JPEG) for the explorer's `textured` mode, relative to the config.
    /// By default a procedural one chosen by the biome's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub texture: Option<String>,
}

fn grey() -> [u8; 3] {
    [128, 128, 128]
}

fn default_multiplier() -> f64 {
    100.0
}

/// Settings of the blend between biomes (`[blend]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BlendConfig {
    /// The blending factor: raw presences are raised to this power before normalising. Above 0;
    /// higher values let dominant biomes dominate, lower ones mix biomes more. By default 2.
    pub factor: f64,
    /// Minimum weight: after normalising, this is subtracted from every weight (negative results
    /// become 0) and the rest renormalised, so biomes this weak drop out without a jump. At least 0
    /// and below `1 / biome count`. By default 0.05.
    pub min_weight: f64,
}

impl Default for BlendConfig {
    fn default() -> Self {
        Self {
            factor: 2.0,
            min_weight: 0.05,
        }
    }
}
