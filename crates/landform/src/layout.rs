//! The world layout: elevation, temperature, humidity and erosion maps, each in [0, 1].
//!
//! This module samples the four layout maps and knows nothing about biomes: each map is an fBm
//! with its own settings and an optional remap curve, seeded from the world seed and the map's
//! name (`"layout/elevation"` and so on, see [`crate::seed::derive_seed`]).

use crate::config::{LayoutConfig, LayoutMap};
use crate::curve::Curve;
use crate::noise::Fbm;
use crate::seed::derive_seed;

/// The four layout values at one point, each in [0, 1], in [`LayoutMap::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LayoutValues([f32; 4]);

impl LayoutValues {
    /// Values in [`LayoutMap::ALL`] order, each clamped to [0, 1] (NaN becomes 0).
    #[must_use]
    pub fn new(values: [f32; 4]) -> Self {
        Self(values.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) }))
    }

    /// All four values, in [`LayoutMap::ALL`] order.
    #[must_use]
    pub fn values(&self) -> [f32; 4] {
        self.0
    }

    /// The value of `map`.
    #[must_use]
    pub fn get(&self, map: LayoutMap) -> f32 {
        self.0[map.index()]
    }
}

/// One prepared layout map.
#[derive(Debug, Clone)]
struct MapSampler {
    fbm: Fbm,
    curve: Option<Curve>,
}

impl MapSampler {
    /// Applies the map's curve (if any), keeping values in [0, 1].
    #[inline]
    fn remap(&self, values: &mut [f32]) {
        if let Some(c) = &self.curve {
            c.remap_slice(values, 0.0, 1.0);
        }
    }
}

/// The layout maps of one world, ready to sample.
#[derive(Debug, Clone)]
pub struct Layout {
    maps: [MapSampler; 4],
}

impl Layout {
    /// Prepares the maps of `config` for the world seed `seed`. The config must be valid.
    #[must_use]
    pub(crate) fn new(config: &LayoutConfig, seed: u64) -> Self {
        let maps = LayoutMap::ALL.map(|m| {
            let c = config.map(m);
            MapSampler {
                fbm: Fbm::new(&c.noise, derive_seed(seed, &format!("layout/{}", m.name()))),
                curve: c
                    .curve
                    .as_ref()
                    .map(|k| Curve::new(k).expect("validated curve")),
            }
        });
        Self { maps }
    }

    /// The four values at world point `(x, z)`.
    #[must_use]
    pub fn sample(&self, x: f64, z: f64) -> LayoutValues {
        LayoutValues(self.maps.each_ref().map(|m| {
            let mut v = [m.fbm.sample(x, z)];
            m.remap(&mut v);
            v[0]
        }))
    }

    /// The fBm of `map`, before its curve.
    pub(crate) fn fbm(&self, map: LayoutMap) -> &Fbm {
        &self.maps[map.index()].fbm
    }

    /// Applies `map`'s curve (if any) to values of its fBm, as [`Self::sample`] does.
    pub(crate) fn remap(&self, map: LayoutMap, values: &mut [f32]) {
        self.maps[map.index()].remap(values);
    }
}
