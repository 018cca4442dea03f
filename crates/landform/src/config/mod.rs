//! The world config (TOML): every serde struct, its validation and the embedded presets.
//!
//! Every field has a default and a unit in its doc comment; unknown keys are errors. A config is
//! valid when [`WorldConfig::validate`] accepts it; every layer above may then rely on it. This
//! layer holds data and its checks only: no sampling, no algorithms.

mod biome;
mod erosion;
mod layout;

mod species;
mod uplift;
mod validate;

pub use biome::{BiomeConfig, BlendConfig, BlendMethod, Combine, Rule, MAX_BIOMES};
pub use erosion::{ErosionConfig, FluvialConfig};
pub use layout::{LayoutConfig, LayoutMap, LayoutMapConfig};
pub use species::SpeciesConfig;
pub use uplift::{Shape, UpliftConfig, RELIEF_CAP};

use serde::{Deserialize, Serialize};

use crate::curve::Curve;

pub use crate::limits::MAX_COORDINATE;

/// A complete world description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldConfig {
    /// The world seed. By default 2026.
    pub seed: u64,
    /// Metres between samples when a region's cell size is not given. Above 0. By default 4 m.
    pub cell: f64,
    /// Cells a chunk side for endless worlds: a power of two from 8 to 1024. By default 128.
    pub chunk_size: u32,
    /// Metres of the elevation term at elevation 0. By default 0 m.
    pub elevation_base: f64,
    /// Metres the elevation term rises from elevation 0 to elevation 1. By default 150 m.
    pub elevation_height: f64,
    /// Sea level in metres, within ±10^6 m: ground below it is under water. The explorer's
    /// water plane, the relief preview and the height bands follow it; no plant stands below
    /// it; erosion takes it as base level (droplets reaching the sea lay their sediment there,
    /// rivers of the fluvial pass end there). Not set by default: no sea.
    pub sea_level: Option<f64>,
    /// How biomes blend.
    pub blend: BlendConfig,
    /// The layout maps.
    pub layout: LayoutConfig,
    /// Hydraulic and thermal erosion (applied by `landform generate --erosion`).
    pub erosion: ErosionConfig,
    /// How the biomes with `shape = "uplift"` evolve.
    pub uplift: UpliftConfig,
    /// The biomes (`[[biome]]`), at least one and at most [`MAX_BIOMES`].
    #[serde(rename = "biome")]
    pub biomes: Vec<BiomeConfig>,
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            seed: 2026,
            cell: 4.0,
            chunk_size: 128,
            elevation_base: 0.0,
            elevation_height: 150.0,
            sea_level: None,
            blend: BlendConfig::default(),
            layout: LayoutConfig::default(),
            erosion: ErosionConfig::default(),
            uplift: UpliftConfig::default(),
            biomes: Vec::new(),
        }
    }
}

/// What is wrong with a config.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The TOML does not parse, or does not fit the schema (unknown key, wrong type).
    #[error("line {line}, column {column}: {message}")]
    Parse {
        /// What the parser said.
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// A value is out of its range.
    #[error("{field}: {message}")]
    Invalid {
        /// Dotted path of the field, such as `biome[2].noise.octaves`.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// No preset of that name.
    #[error("unknown preset `{}` (known: {known})", .0.escape_debug(), known = PRESETS.iter().map(|p| p.0).collect::<Vec<_>>().join(", "))]
    UnknownPreset(String),
}

pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// The embedded presets: name and TOML.
pub const PRESETS: &[(&str, &str)] = &[
    ("default", include_str!("../../presets/default.toml")),
    ("islands", include_str!("../../presets/islands.toml")),
    ("ranges", include_str!("../../presets/ranges.toml")),
];

impl WorldConfig {
    /// Whether erosion with a breach depth of `breach_depth` (`erosion.breach_depth` or an
    /// override of it) breaches closed basins anywhere: it does, or a biome's own does.
    #[must_use]
    pub fn breaches(&self, breach_depth: f64) -> bool {
        breach_depth > 0.0
            || self
                .biomes
                .iter()
                .any(|b| b.breach_depth.is_some_and(|d| d > 0.0))
    }

    /// Whether a biome sets its own `breach_depth`: erosion then needs a plane of the depths
    /// (else `erosion.breach_depth` holds everywhere).
    #[must_use]
    pub fn breach_varies(&self) -> bool {
        self.biomes.iter().any(|b| b.breach_depth.is_some())
    }

    /// Whether a biome's `rainfall` differs from 1: erosion then needs a plane of the rain
    /// multiplier (else the humidity's rain falls as it is).
    #[must_use]
    pub fn rains(&self) -> bool {
        self.biomes.iter().any(|b| b.rainfall != 1.0)
    }

    /// Parses and validates a TOML config.
    ///
    /// # Errors
    /// [`ConfigError::Parse`] with line and column for syntax and schema errors,
    /// [`ConfigError::Invalid`] naming the field for values out of range.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        if text.len() > crate::limits::MAX_CONFIG_BYTES {
            return Err(invalid(
                "config",
                format!(
                    "{} bytes, over the {}-byte limit for a config",
                    text.len(),
                    crate::limits::MAX_CONFIG_BYTES
                ),
            ));
        }
        // Count the biome tables before parsing, so a file of millions of them costs nothing.
        let tables = text
            .lines()
            .filter(|l| l.trim_start().starts_with("[[biome]]"))
            .count();
        if tables > MAX_BIOMES {
            return Err(invalid(
                "biome",
                format!("at most {MAX_BIOMES} biomes are supported, got {tables}"),
            ));
        }
        let parse_error = |e: toml::de::Error, path: Option<String>| {
            let (line, column) = e
                .span()
                .map_or((1, 1), |span| line_column(text, span.start));
            let message = e.message().trim().escape_debug().to_string();
            ConfigError::Parse {
                message: match path.filter(|p| !p.is_empty() && p != ".") {
                    Some(p) => format!("{p}: {message}"),
                    None => message,
                },
                line,
                column,
            }
        };
        let de = toml::Deserializer::parse(text).map_err(|e| parse_error(e, None))?;
        let config: Self = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            parse_error(e.into_inner(), Some(path))
        })?;
        config.validate()?;
        Ok(config)
    }

    /// The embedded preset `name`, validated.
    ///
    /// # Errors
    /// [`ConfigError::UnknownPreset`] if there is none of that name.
    pub fn preset(name: &str) -> Result<Self, ConfigError> {
        let (_, text) = PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| ConfigError::UnknownPreset(name.to_string()))?;
        Self::from_toml_str(text)
    }

    /// The TOML of preset `name`, as shipped.
    #[must_use]
    pub fn preset_text(name: &str) -> Option<&'static str> {
        PRESETS.iter().find(|(n, _)| *n == name).map(|p| p.1)
    }

    /// Metres no height of this world can go below or above: the elevation term's range plus
    /// the lowest and highest any biome can add (its baseline plus its multiplier times its
    /// curve's range over [0, 1]; an uplift biome's ranges reach at most [`RELIEF_CAP`]
    /// multipliers above its baseline, plus its detail). Erosion only moves material downhill, so it stays within
    /// these too. Tiled exports share this range so every tile's 16-bit values mean the same.
    #[must_use]
    pub fn height_bounds(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        // For `parameters`: the ranges of the blended baseline, multiplier and curve value.
        let (mut base, mut mult, mut value) = (
            [f64::INFINITY, f64::NEG_INFINITY],
            [f64::INFINITY, f64::NEG_INFINITY],
            [f64::INFINITY, f64::NEG_INFINITY],
        );
        let widen = |r: &mut [f64; 2], v: f64| *r = [r[0].min(v), r[1].max(v)];
        for b in &self.biomes {
            let curve = b
                .curve
                .as_ref()
                .map(|k| Curve::new(k).expect("validated curve"));
            widen(&mut base, b.baseline);
            widen(&mut mult, b.height_multiplier);
            for k in 0..=1024 {
                let t = f64::from(k) / 1024.0;
                let v = curve.as_ref().map_or(t, |c| f64::from(c.eval(t as f32)));
                widen(&mut value, v);
                // An uplift biome: its ranges (0 to RELIEF_CAP multipliers) plus its detail.
                let ends = match b.shape {
                    Shape::Noise => [v, v],
                    Shape::Uplift => [self.uplift.detail * v, RELIEF_CAP + self.uplift.detail * v],
                };
                for v in ends {
                    widen(&mut value, v);
                    let h = b.baseline + b.height_multiplier * v;
                    lo = lo.min(h);
                    hi = hi.max(h);
                }
            }
        }
        if self.blend.method == BlendMethod::Parameters {
            // B + M * C: every product of the multiplier's and the curve's extremes.
            let products = [
                mult[0] * value[0],
                mult[0] * value[1],
                mult[1] * value[0],
                mult[1] * value[1],
            ];
            lo = base[0] + products.into_iter().fold(f64::INFINITY, f64::min);
            hi = base[1] + products.into_iter().fold(f64::NEG_INFINITY, f64::max);
        }
        let (e0, e1) = (
            self.elevation_base,
            self.elevation_base + self.elevation_height,
        );
        (lo + e0.min(e1), hi + e0.max(e1))
    }

    /// The least `min_spacing` of any species, metres (none without species): what sets how
    /// many candidate cells a scatter over an area visits.
    #[must_use]
    pub fn smallest_spacing(&self) -> Option<f64> {
        self.biomes
            .iter()
            .flat_map(|b| &b.species)
            .map(|s| s.min_spacing)
            .reduce(f64::min)
    }

    /// This config as TOML.
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a config always serialises")
    }

    /// Checks every range the pipeline relies on (see [`crate::limits`]).
    ///
    /// # Errors
    /// The first field found out of range, by its dotted path.
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate::world(self)
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
