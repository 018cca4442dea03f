//! Biome weights: how much of each biome is present at a point, from its rules on the layout
//! maps. The biomes themselves are data ([`crate::config::BiomeConfig`]).
//!
//! The weight pipeline, per point: each rule gives a value in [0, 1] (1 inside its interval,
//! easing to 0 over its soft edge); a biome's rule values are added (as the first document does)
//! or multiplied; the result is raised to the blending factor; the weights are normalised to sum
//! to 1; and the minimum-weight threshold is applied by subtracting it and renormalising, so
//! that weights never jump. Every step is continuous, hence so are the weights, for every valid
//! config (see [`crate::config`] for what valid means: soft edges above 0, a threshold below
//! `1 / biome count`).

use crate::config::{BiomeConfig, BlendConfig, Combine};
use crate::layout::LayoutValues;
use crate::simd::{self, Kernel};
use crate::slot::{filled, Slot};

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
        let maps = layout.values();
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
        self.weights_row_with(Kernel::detect(), maps, out, sum, kept);
    }

    /// [`Self::weights_row`] compiled for `kernel` (every kernel gives the same bits).
    pub fn weights_row_with(
        &self,
        kernel: Kernel,
        maps: [&[f32]; 4],
        out: &mut [&mut [f32]],
        sum: &mut [f32],
        kept: &mut [f32],
    ) {
        let planes = out.iter_mut().map(|plane| &mut **plane).collect();
        self.weights_row_into(kernel, maps, planes, sum, kept);
    }

    /// [`Self::weights_row_with`] into the slots `out`, a row per biome, which need not hold
    /// values yet (a grid row's room): the weights, as `f32`.
    pub(crate) fn weights_row_into<'o, S: Slot>(
        &self,
        kernel: Kernel,
        maps: [&[f32]; 4],
        out: Vec<&'o mut [S]>,
        sum: &mut [f32],
        kept: &mut [f32],
    ) -> Vec<&'o mut [f32]> {
        let mut planes: Vec<&'o mut [f32]> = out
            .into_iter()
            .zip(&self.ranges)
            .map(|(plane, &range)| filled(plane, self.identity(range)))
            .collect();
        simd::with_wide_kernel(
            kernel,
            #[inline(always)]
            || self.weights_row_body(maps, &mut planes, sum, kept),
        );
        planes
    }

    /// What a biome's rules combine from: 1 for a product (or no rules), 0 for a sum.
    fn identity(&self, (start, end, combine): (usize, usize, Combine)) -> f32 {
        if start == end || combine == Combine::Multiply {
            1.0
        } else {
            0.0
        }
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
            // (Filled with the rules' identity by the caller.)
            let plane = &mut **plane;
            for r in &self.rules[start..end] {
                for (o, &v) in plane.iter_mut().zip(maps[r.map]) {
                    // 1 inside [min, max]; a smoothstep down to 0 across the soft edge.
                    // A plain comparison: `f32::max` also handles one NaN side, which cannot
                    // occur (both sides come from `v`), at the cost of two more operations.
                    let (below, above) = (r.min - v, v - r.max);
                    let outside = if below > above { below } else { above };
                    let t = (outside * r.inv_softness).clamp(0.0, 1.0);
                    let value = 1.0 - t * t * (3.0 - 2.0 * t);
                    *o = match combine {
                        Combine::Add => *o + value,
                        Combine::Multiply => *o * value,
                    };
                }
            }
            // One loop per kind of power, so that the common ones stay plain vector loops.
            #[inline(always)]
            fn power(plane: &mut [f32], sum: &mut [f32], f: impl Fn(f32) -> f32) {
                for (o, s) in plane.iter_mut().zip(sum.iter_mut()) {
                    *o = f(*o) + EPSILON;
                    *s += *o;
                }
            }
            let factor = self.factor;
            if factor == 1.0 {
                power(plane, sum, |raw| raw);
            } else if factor == 2.0 {
                power(plane, sum, |raw| raw * raw);
            } else {
                power(plane, sum, |raw| raw.powf(factor));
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
