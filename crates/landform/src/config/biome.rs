//! Biome definitions (`[[biome]]`) and the blend between them (`[blend]`): data only; the
//! weights they give are computed in [`crate::biome`].

use serde::{Deserialize, Serialize};

use super::layout::LayoutMap;
use super::species::SpeciesConfig;
use super::uplift::Shape;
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
    /// How the biome's relief is made: `noise` (its noise remapped by its curve) or
    /// `uplift` (ranges raised and carved by rivers over that pattern, `[uplift]`). By
    /// default `noise`.
    #[serde(default)]
    pub shape: Shape,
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
    /// Metres of soil over the rock that creeps with the sediment when erosion settles
    /// (`erosion.settle_iterations`), 0 to 100: deep sand rounds off every crease, bare rock
    /// keeps its texture. By default `erosion.soil_depth`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soil_depth: Option<f64>,
    /// The deepest cut, metres, 0 to 10^6, by which erosion breaches a closed basin's rim here
    /// (`erosion.breach_depth`): 0 keeps the biome's basins closed (a dune field's interdune
    /// hollows, a desert's playas). By default `erosion.breach_depth`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breach_depth: Option<f64>,
    /// How much rain falls here, 0 to 10, a multiplier on the humidity map's rain (droplets'
    /// water and the fluvial pass's drainage area): 0.2 is an arid desert whose ground rivers
    /// from wetter land cross but its own rain hardly wears. By default 1.
    #[serde(default = "one")]
    pub rainfall: f64,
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

/// How the biomes' shapes are joined where their weights overlap (`blend.method`). Every method
/// gives the same world at a point whatever the region, chunk or order of work; they differ only
/// inside blend zones (where one biome's weight is 1, all four give that biome's height).
/// `docs/guide/src/borders.md` compares them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum BlendMethod {
    /// The first document's: the weights from the rules, then each biome's height
    /// (`baseline + multiplier * curve(noise)`) blended by weight.
    Heights,
    /// Climate-space blending: the biomes' baselines, multipliers, curves and noise values are
    /// blended by weight and the shape evaluated once,
    /// `B + M * C(N)` with `B = Σ w baseline`, `M = Σ w multiplier`, `N = Σ w noise`,
    /// `C(t) = Σ w curve(t)`.
    Parameters,
    /// The weights of `heights`, blurred over `radius` metres (a cubic B-spline over a world
    /// lattice of weights `radius / 2` apart), then the heights blended by them.
    Smoothed,
    /// Height-aware: the raw weights where the biomes' heights agree, the blurred ones where
    /// they differ by `relief` metres or more (eased between), so zones widen only where a tall
    /// biome meets a low one. The default: on the default world it is the one method whose
    /// zones are no steeper and no rougher than the biomes they join while keeping most of the
    /// biomes' interiors (`docs/guide/src/borders.md`).
    #[default]
    Adaptive,
}

impl BlendMethod {
    /// Every method, in the order the docs compare them.
    pub const ALL: [Self; 4] = [
        Self::Heights,
        Self::Parameters,
        Self::Smoothed,
        Self::Adaptive,
    ];

    /// The name in a config file.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Heights => "heights",
            Self::Parameters => "parameters",
            Self::Smoothed => "smoothed",
            Self::Adaptive => "adaptive",
        }
    }

    /// The method named `name` (as in a config file).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the method reads blurred weights (a lattice of weights around each point).
    #[must_use]
    pub fn smooths(self) -> bool {
        matches!(self, Self::Smoothed | Self::Adaptive)
    }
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
    /// How the biomes' shapes are joined (see [`BlendMethod`]). By default `adaptive`.
    pub method: BlendMethod,
    /// Metres the weights are blurred over by `smoothed` and `adaptive` (half the blur kernel's
    /// width), from 10 m to 100 km. By default 400 m.
    pub radius: f64,
    /// Metres of height difference between the blended biomes at which `adaptive` uses the
    /// blurred weights alone, above 0. By default 40 m.
    pub relief: f64,
}

impl Default for BlendConfig {
    fn default() -> Self {
        Self {
            factor: 2.0,
            min_weight: 0.05,
            method: BlendMethod::Adaptive,
            radius: 400.0,
            relief: 40.0,
        }
    }
}
