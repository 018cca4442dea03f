//! The world layout: elevation, temperature, humidity and erosion maps, each in [0, 1].
//!
//! This module owns the four layout maps and nothing about biomes: each map is an fBm with its
//! own settings and an optional remap curve, seeded from the world seed and the map's name
//! (`"layout/elevation"` and so on, see [`crate::seed::derive_seed`]).

use serde::{Deserialize, Serialize};

use crate::curve::Curve;
use crate::noise::{Fbm, NoiseSettings, RowScratch};
use crate::seed::derive_seed;

/// One of the four layout maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LayoutMap {
    /// Large-scale height.
    Elevation,
    /// Warm and cold regions.
    Temperature,
    /// Moisture.
    Humidity,
    /// How worn the ground is.
    Erosion,
}

impl LayoutMap {
    /// All four maps, in their storage order.
    pub const ALL: [Self; 4] = [
        Self::Elevation,
        Self::Temperature,
        Self::Humidity,
        Self::Erosion,
    ];

    /// The map's lower-case name, as in configs and file names.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Elevation => "elevation",
            Self::Temperature => "temperature",
            Self::Humidity => "humidity",
            Self::Erosion => "erosion",
        }
    }

    /// Position in [`Self::ALL`] and in [`LayoutValues`].
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Settings of one layout map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct LayoutMapConfig {
    /// The map's fractal noise.
    pub noise: NoiseSettings,
    /// Optional remap curve as `[input, output]` keys, inputs strictly increasing, outputs in
    /// [0, 1]. By default none (the identity).
    pub curve: Option<Vec<[f64; 2]>>,
}

/// Settings of the four layout maps (`[layout.elevation]`, `[layout.temperature]`, ...).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct LayoutConfig {
    /// Elevation map.
    pub elevation: LayoutMapConfig,
    /// Temperature map.
    pub temperature: LayoutMapConfig,
    /// Humidity map.
    pub humidity: LayoutMapConfig,
    /// Erosion map.
    pub erosion: LayoutMapConfig,
}

impl LayoutConfig {
    /// The settings of `map`.
    #[must_use]
    pub fn map(&self, map: LayoutMap) -> &LayoutMapConfig {
        match map {
            LayoutMap::Elevation => &self.elevation,
            LayoutMap::Temperature => &self.temperature,
            LayoutMap::Humidity => &self.humidity,
            LayoutMap::Erosion => &self.erosion,
        }
    }
}

/// The four layout values at one point, each in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LayoutValues(pub [f32; 4]);

impl LayoutValues {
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

    /// Fills `out` with `map`'s values along a row, bit for bit equal to [`Self::sample`].
    pub fn sample_row(
        &self,
        map: LayoutMap,
        xs: &[f64],
        z: f64,
        out: &mut [f32],
        scratch: &mut RowScratch,
    ) {
        let m = &self.maps[map.index()];
        m.fbm.sample_row(xs, z, out, scratch);
        m.remap(out);
    }
}
