//! Fractal Brownian motion over improved noise: the noise settings of the first document's Fig. 5.

use serde::{Deserialize, Serialize};

use super::improved::ImprovedNoise;
use super::row::{accumulate_octave, Axis, RowScratch};
use crate::seed::{mix64, SplitMix64};

/// The settings of one fractal noise (the seed document's Fig. 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NoiseSettings {
    /// Extra seed mixed into the seed this noise derives from the world seed and its name; change
    /// it to reroll one map and keep the rest. By default 0.
    pub seed: u64,
    /// Number of layers of noise, 1 to 16. By default 6.
    pub octaves: u32,
    /// Amplitude factor from one octave to the next, above 0 (usually below 1). By default 0.5.
    pub persistence: f64,
    /// Frequency factor from one octave to the next, at least 1. By default 2.
    pub lacunarity: f64,
    /// Metres per lattice cell of the first octave: larger values give larger features. Above 0.
    /// By default 256 m.
    pub scale: f64,
    /// Metres added to the sample point before scaling, `[x, z]`: scrolls the pattern without
    /// changing it. By default `[0, 0]`.
    pub offset: [f64; 2],
}

impl Default for NoiseSettings {
    fn default() -> Self {
        Self {
            seed: 0,
            octaves: 6,
            persistence: 0.5,
            lacunarity: 2.0,
            scale: 256.0,
            offset: [0.0, 0.0],
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Octave {
    pub x: Axis,
    pub z: Axis,
    pub amplitude: f32,
}

/// A ready-to-sample fBm: a seeded permutation and the per-octave frequencies, amplitudes and
/// lattice shifts.
///
/// The value at `(x, z)` (metres) is `0.5 + 0.5 * sum_o(a_o * noise2(p_o)) / sum_o(a_o)`, with
/// `a_o = persistence^o` and `p_o = (point + offset) * lacunarity^o / scale + shift_o`, clamped to
/// [0, 1]. The normalisation is a constant of the settings, never a property of a sampled region,
/// so every region of the world agrees. The shifts `shift_o` (each coordinate uniform in
/// [0, 256)) come from [`SplitMix64`] seeded with the noise's seed; they keep the octaves from
/// sharing lattice points at the origin.
#[derive(Debug, Clone)]
pub struct Fbm {
    noise: ImprovedNoise,
    octaves: Vec<Octave>,
    inv_total: f32,
}

impl Fbm {
    /// An fBm for `settings`, seeded with `derived_seed` (the map's seed from the world seed and
    /// its name; see [`crate::seed::derive_seed`]) mixed with `settings.seed`.
    ///
    /// The settings must be valid (see [`crate::config`]); this constructor does not check them.
    #[must_use]
    pub fn new(settings: &NoiseSettings, derived_seed: u64) -> Self {
        let seed = mix64(derived_seed ^ mix64(settings.seed));
        let noise = ImprovedNoise::new(seed);
        let mut rng = SplitMix64::new(seed ^ 0x6f63_7461_7665_7321);
        let mut frequency = 1.0 / settings.scale;
        let mut amplitude = 1.0f64;
        let mut octaves = Vec::with_capacity(settings.octaves as usize);
        let mut total = 0.0f32;
        for _ in 0..settings.octaves {
            let shift_x = rng.next_f64() * 256.0;
            let shift_z = rng.next_f64() * 256.0;
            let amp = amplitude as f32;
            total += amp;
            octaves.push(Octave {
                x: Axis {
                    offset: settings.offset[0],
                    frequency,
                    shift: shift_x,
                },
                z: Axis {
                    offset: settings.offset[1],
                    frequency,
                    shift: shift_z,
                },
                amplitude: amp,
            });
            frequency *= settings.lacunarity;
            amplitude *= settings.persistence;
        }
        Self {
            noise,
            octaves,
            inv_total: 1.0 / total,
        }
    }

    pub(super) fn octaves(&self) -> &[Octave] {
        &self.octaves
    }

    pub(super) fn noise(&self) -> &ImprovedNoise {
        &self.noise
    }

    #[inline(always)]
    pub(super) fn finish(&self, sum: f32) -> f32 {
        ((sum * self.inv_total) * 0.5 + 0.5).clamp(0.0, 1.0)
    }

    /// The value at world point `(x, z)` in metres, in [0, 1].
    #[must_use]
    pub fn sample(&self, x: f64, z: f64) -> f32 {
        let mut sum = 0.0f32;
        for o in &self.octaves {
            sum += o.amplitude * self.noise.noise2(o.x.lattice(x), o.z.lattice(z));
        }
        self.finish(sum)
    }

    /// Fills `out[i]` with `sample(xs[i], z)`, bit for bit, for a non-decreasing row `xs`.
    pub fn sample_row(&self, xs: &[f64], z: f64, out: &mut [f32], scratch: &mut RowScratch) {
        out.fill(0.0);
        for o in &self.octaves {
            accumulate_octave(
                &self.noise,
                xs,
                o.x,
                o.z.lattice(z),
                o.amplitude,
                out,
                scratch,
            );
        }
        for v in out.iter_mut() {
            *v = self.finish(*v);
        }
    }
}
