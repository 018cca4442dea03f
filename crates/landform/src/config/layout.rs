//! Settings of the four layout maps (`[layout.elevation]`, ...): data only; the maps are
//! sampled in [`crate::layout`].

use serde::{Deserialize, Serialize};

use crate::noise::NoiseSettings;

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

    /// Position in [`Self::ALL`] and in [`crate::layout::LayoutValues`].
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
