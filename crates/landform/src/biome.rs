//! Biomes: data-driven definitions, their rules on the layout maps, and the weights that say how
//! much of each biome is present at a point.
//!
//! The weight pipeline, per point: each rule gives a value in [0, 1] (1 inside its interval,
//! easing to 0 over its soft edge); a biome's rule values are added (as the first document does)
//! or multiplied; the result is raised to the blending factor; the weights are normalised to sum
//! to 1; and the minimum-weight threshold is applied by subtracting it and renormalising, so
//! that weights never jump. Every step is continuous, hence so are the weights, for every valid
//! config (see [`crate::config`] for what valid means: soft edges above 0, a threshold below
//! `1 / biome count`).

use serde::{Deserialize, Serialize};

use crate::layout::{LayoutMap, LayoutValues};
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

impl Rule {
    /// The rule's value for map value `v`: 1 inside, a smoothstep down to 0 across the edge.
    #[must_use]
    #[inline]
    pub fn value(&self, v: f64) -> f64 {
        let outside = if v < self.min {
            self.min - v
        } else if v > self.max {
            v - self.max
        } else {
            return 1.0;
        };
        let t = (outside / self.softness).min(1.0);
        1.0 - t * t * (3.0 - 2.0 * t)
    }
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
    /// How the rules combine. By default `multiply`.
    #[serde(default)]
    pub combine: Combine,
    /// Where the biome belongs. No rules: everywhere, with raw weight 1.
    #[serde(default, rename = "rule")]
    pub rules: Vec<Rule>,
}

fn grey() -> [u8; 3] {
    [128, 128, 128]
}

fn default_multiplier() -> f64 {
    100.0
}

impl BiomeConfig {
    /// The biome's raw presence at a point, before the blending factor.
    #[must_use]
    pub fn presence(&self, layout: &LayoutValues) -> f64 {
        if self.rules.is_empty() {
            return 1.0;
        }
        let values = self
            .rules
            .iter()
            .map(|r| r.value(f64::from(layout.get(r.map))));
        match self.combine {
            Combine::Add => values.sum(),
            Combine::Multiply => values.product(),
        }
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
}

impl Default for BlendConfig {
    fn default() -> Self {
        Self {
            factor: 2.0,
            min_weight: 0.05,
        }
    }
}

/// Keeps the normalisation defined (and continuous) where no biome's rules hold: each weight is
/// `(p_i + EPSILON) / (sum p + n * EPSILON)`, so a point no rule covers gets equal weights.
const EPSILON: f64 = 1e-9;

/// The weights of `biomes` at a point with layout values `layout`, written to `out[..biomes.len()]`.
/// They sum to 1 (to f32 rounding).
pub fn biome_weights(
    biomes: &[BiomeConfig],
    blend: &BlendConfig,
    layout: &LayoutValues,
    out: &mut [f32],
) {
    let n = biomes.len();
    let mut p = [0.0f64; MAX_BIOMES];
    let mut sum = 0.0;
    for (pi, b) in p.iter_mut().zip(biomes) {
        let raw = b.presence(layout);
        *pi = if blend.factor == 1.0 {
            raw
        } else if blend.factor == 2.0 {
            raw * raw
        } else {
            raw.powf(blend.factor)
        } + EPSILON;
        sum += *pi;
    }
    let mut kept = 0.0;
    for pi in p.iter_mut().take(n) {
        *pi = (*pi / sum - blend.min_weight).max(0.0);
        kept += *pi;
    }
    // The largest normalised weight is at least 1/n > min_weight, so `kept` > 0.
    for (o, pi) in out.iter_mut().zip(&p[..n]) {
        *o = (pi / kept) as f32;
    }
}
