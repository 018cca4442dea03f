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
    pub species: Vec<crate::scatter::SpeciesConfig>,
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

/// Keeps the normalisation defined (and continuous) where no biome's rules hold: each weight is
/// `(p_i + EPSILON) / (sum p + n * EPSILON)`, so a point no rule covers gets equal weights.
const EPSILON: f32 = 1e-9;

#[derive(Debug, Clone, Copy)]
struct CompiledRule {
    map: usize,
    min: f32,
    max: f32,
    inv_softness: f32,
}

/// The weight rules of a world's biomes and blend, prepared for evaluation at many points.
///
/// Points and rows share one implementation ([`BiomeWeights::weights_row`]; a point is a row of
/// one), written as element-wise loops that the compiler vectorises, so both give the same bits.
#[derive(Debug, Clone)]
pub struct BiomeWeights {
    /// Rules of all biomes, back to back; biome `b` owns `rules[ranges[b].0..ranges[b].1]`.
    rules: Vec<CompiledRule>,
    ranges: Vec<(usize, usize, Combine)>,
    factor: f32,
    min_weight: f32,
}

impl BiomeWeights {
    /// Prepares `biomes` and `blend` (a validated config's).
    #[must_use]
    pub fn new(biomes: &[BiomeConfig], blend: &BlendConfig) -> Self {
        let mut rules = Vec::new();
        let mut ranges = Vec::new();
        for b in biomes {
            let start = rules.len();
            rules.extend(b.rules.iter().map(|r| CompiledRule {
                map: r.map.index(),
                min: r.min as f32,
                max: r.max as f32,
                inv_softness: (1.0 / r.softness) as f32,
            }));
            ranges.push((start, rules.len(), b.combine));
        }
        Self {
            rules,
            ranges,
            factor: blend.factor as f32,
            min_weight: blend.min_weight as f32,
        }
    }

    /// Number of biomes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ranges.len()
    }

    /// Whether there are no biomes (never, for a valid config).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// The weights at one point with layout values `layout`, written to `out[..self.len()]`.
    pub fn weights(&self, layout: &LayoutValues, out: &mut [f32]) {
        let maps = layout.0;
        let mut planes: Vec<&mut [f32]> = out.chunks_mut(1).take(self.len()).collect();
        let maps = [&maps[0..1], &maps[1..2], &maps[2..3], &maps[3..4]];
        self.weights_row(maps, &mut planes, &mut [0.0], &mut [0.0]);
    }

    /// The weights along a row: `out[b][i]` for biome `b` at sample `i`, from the layout planes
    /// `maps[m][i]`. `sum` and `kept` are scratch, one element per sample. Weights sum to 1 (to
    /// f32 rounding) and are continuous in the layout values.
    pub fn weights_row(
        &self,
        maps: [&[f32]; 4],
        out: &mut [&mut [f32]],
        sum: &mut [f32],
        kept: &mut [f32],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2. The body is the same IEEE operations per element
                // (no fused multiply-add, no reassociation), so it matches the portable build.
                unsafe { self.weights_row_avx2(maps, out, sum, kept) };
                return;
            }
        }
        self.weights_row_body(maps, out, sum, kept);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn weights_row_avx2(
        &self,
        maps: [&[f32]; 4],
        out: &mut [&mut [f32]],
        sum: &mut [f32],
        kept: &mut [f32],
    ) {
        self.weights_row_body(maps, out, sum, kept);
    }

    #[inline(always)]
    fn weights_row_body(
        &self,
        maps: [&[f32]; 4],
        out: &mut [&mut [f32]],
        sum: &mut [f32],
        kept: &mut [f32],
    ) {
        sum.fill(0.0);
        kept.fill(0.0);
        for (plane, &(start, end, combine)) in out.iter_mut().zip(&self.ranges) {
            let plane = &mut **plane;
            let rules = &self.rules[start..end];
            let identity = if rules.is_empty() || combine == Combine::Multiply {
                1.0
            } else {
                0.0
            };
            plane.fill(identity);
            for r in rules {
                for (o, &v) in plane.iter_mut().zip(maps[r.map]) {
                    // 1 inside [min, max]; a smoothstep down to 0 across the soft edge.
                    let outside = (r.min - v).max(v - r.max);
                    let t = (outside * r.inv_softness).clamp(0.0, 1.0);
                    let value = 1.0 - t * t * (3.0 - 2.0 * t);
                    *o = match combine {
                        Combine::Add => *o + value,
                        Combine::Multiply => *o * value,
                    };
                }
            }
            for (o, s) in plane.iter_mut().zip(sum.iter_mut()) {
                let raw = *o;
                let powered = if self.factor == 1.0 {
                    raw
                } else if self.factor == 2.0 {
                    raw * raw
                } else {
                    raw.powf(self.factor)
                };
                *o = powered + EPSILON;
                *s += *o;
            }
        }
        for s in sum.iter_mut() {
            *s = 1.0 / *s;
        }
        for plane in out.iter_mut() {
            for ((o, &inv), k) in plane.iter_mut().zip(sum.iter()).zip(kept.iter_mut()) {
                *o = (*o * inv - self.min_weight).max(0.0);
                *k += *o;
            }
        }
        // The largest normalised weight is at least 1/n > min_weight, so `kept` > 0.
        for k in kept.iter_mut() {
            *k = 1.0 / *k;
        }
        for plane in out.iter_mut() {
            for (o, &inv) in plane.iter_mut().zip(kept.iter()) {
                *o *= inv;
            }
        }
    }
}
