//! The peer noise libraries that `landform bench` and the criterion benchmarks compare against,
//! built in only with the `peers` feature so the shipped binary does not carry them.

use landform::NoiseSettings;

/// The `noise` crate's `Fbm<Perlin>` over the grid of `crate::bench` with settings `s`.
#[must_use]
pub fn noise_rs_grid(size: usize, s: &NoiseSettings) -> f64 {
    use noise::{MultiFractal, NoiseFn};
    let fbm = noise::Fbm::<noise::Perlin>::new(1)
        .set_octaves(s.octaves as usize)
        .set_frequency(1.0 / s.scale)
        .set_lacunarity(s.lacunarity)
        .set_persistence(s.persistence);
    let mut sum = 0.0;
    for r in 0..size {
        for c in 0..size {
            sum += fbm.get([c as f64, r as f64]);
        }
    }
    sum
}

/// The `libnoise` crate's improved-Perlin fBm over the grid of `crate::bench` with settings `s`.
#[must_use]
pub fn libnoise_grid(size: usize, s: &NoiseSettings) -> f64 {
    use libnoise::prelude::*;
    let fbm =
        Source::<2>::improved_perlin(1).fbm(s.octaves, 1.0 / s.scale, s.lacunarity, s.persistence);
    let mut sum = 0.0;
    for r in 0..size {
        for c in 0..size {
            sum += fbm.sample([c as f64, r as f64]);
        }
    }
    sum
}
