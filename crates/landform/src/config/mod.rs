//! The world config (TOML): every serde struct, its validation and the embedded presets.
//!
//! Every field has a default and a unit in its doc comment; unknown keys are errors. A config is
//! valid when [`WorldConfig::validate`] accepts it; every layer above may then rely on it. This
//! layer holds data and its checks only: no sampling, no algorithms.

mod biome;
mod erosion;
mod layout;
mod species;

pub use biome::{BiomeConfig, BlendConfig, Combine, Rule, MAX_BIOMES};
pub use erosion::ErosionConfig;
pub use layout::{LayoutConfig, LayoutMap, LayoutMapConfig};
pub use species::SpeciesConfig;

use serde::{Deserialize, Serialize};

use crate::curve::Curve;
use crate::noise::NoiseSettings;

/// The largest |coordinate| in metres the noise keeps full precision for; origins and offsets
/// beyond it are refused.
pub const MAX_COORDINATE: f64 = 1e9;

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
    /// How biomes blend.
    pub blend: BlendConfig,
    /// The layout maps.
    pub layout: LayoutConfig,
    /// Hydraulic and thermal erosion (applied by `landform generate --erosion`).
    pub erosion: ErosionConfig,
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
            blend: BlendConfig::default(),
            layout: LayoutConfig::default(),
            erosion: ErosionConfig::default(),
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
    #[error("unknown preset `{0}` (known: {known})", known = PRESETS.iter().map(|p| p.0).collect::<Vec<_>>().join(", "))]
    UnknownPreset(String),
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// The embedded presets: name and TOML.
pub const PRESETS: &[(&str, &str)] = &[
    ("default", include_str!("../../../../presets/default.toml")),
    ("islands", include_str!("../../../../presets/islands.toml")),
];

impl WorldConfig {
    /// Parses and validates a TOML config.
    ///
    /// # Errors
    /// [`ConfigError::Parse`] with line and column for syntax and schema errors,
    /// [`ConfigError::Invalid`] naming the field for values out of range.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|e| {
            let (line, column) = e
                .span()
                .map_or((1, 1), |span| line_column(text, span.start));
            ConfigError::Parse {
                message: e.message().trim().to_string(),
                line,
                column,
            }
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
    /// curve's range over [0, 1]). Erosion only moves material downhill, so it stays within
    /// these too. Tiled exports share this range so every tile's 16-bit values mean the same.
    #[must_use]
    pub fn height_bounds(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for b in &self.biomes {
            let curve = b
                .curve
                .as_ref()
                .map(|k| Curve::new(k).expect("validated curve"));
            for k in 0..=1024 {
                let t = f64::from(k) / 1024.0;
                let v = curve.as_ref().map_or(t, |c| f64::from(c.eval(t as f32)));
                let h = b.baseline + b.height_multiplier * v;
                lo = lo.min(h);
                hi = hi.max(h);
            }
        }
        let (e0, e1) = (
            self.elevation_base,
            self.elevation_base + self.elevation_height,
        );
        (lo + e0.min(e1), hi + e0.max(e1))
    }

    /// This config as TOML.
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a config always serialises")
    }

    /// Checks every range the pipeline relies on.
    ///
    /// # Errors
    /// The first field found out of range, by its dotted path.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("cell", self.cell)?;
        if !(self.chunk_size.is_power_of_two() && (8..=1024).contains(&self.chunk_size)) {
            return Err(invalid(
                "chunk_size",
                format!(
                    "must be a power of two from 8 to 1024, got {}",
                    self.chunk_size
                ),
            ));
        }
        finite("elevation_base", self.elevation_base)?;
        finite("elevation_height", self.elevation_height)?;
        positive("blend.factor", self.blend.factor)?;
        self.erosion
            .check()
            .map_err(|(field, message)| invalid(format!("erosion.{field}"), message))?;
        let n = self.biomes.len();
        if n == 0 {
            return Err(invalid("biome", "at least one [[biome]] is required"));
        }
        if n > MAX_BIOMES {
            return Err(invalid(
                "biome",
                format!("at most {MAX_BIOMES} biomes are supported, got {n}"),
            ));
        }
        let mw = self.blend.min_weight;
        finite("blend.min_weight", mw)?;
        if !(0.0..1.0 / n as f64).contains(&mw) {
            return Err(invalid(
                "blend.min_weight",
                format!(
                    "must be at least 0 and below 1 / biome count = {:.4}, got {mw}",
                    1.0 / n as f64
                ),
            ));
        }
        for map in LayoutMap::ALL {
            let c = self.layout.map(map);
            let field = format!("layout.{}", map.name());
            noise(&format!("{field}.noise"), &c.noise)?;
            if let Some(keys) = &c.curve {
                curve(&format!("{field}.curve"), keys, Some((0.0, 1.0)))?;
            }
        }
        for (i, b) in self.biomes.iter().enumerate() {
            let field = format!("biome[{i}]");
            if b.name.trim().is_empty() {
                return Err(invalid(format!("{field}.name"), "must not be empty"));
            }
            if let Some(j) = self.biomes[..i].iter().position(|o| o.name == b.name) {
                return Err(invalid(
                    format!("{field}.name"),
                    format!("duplicate biome name `{}` (also biome[{j}])", b.name),
                ));
            }
            noise(&format!("{field}.noise"), &b.noise)?;
            finite(&format!("{field}.height_multiplier"), b.height_multiplier)?;
            finite(&format!("{field}.baseline"), b.baseline)?;
            positive(&format!("{field}.hardness"), b.hardness)?;
            if let Some(keys) = &b.curve {
                curve(&format!("{field}.curve"), keys, None)?;
            }
            for (k, sp) in b.species.iter().enumerate() {
                let sf = format!("{field}.species[{k}]");
                if sp.name.trim().is_empty() {
                    return Err(invalid(format!("{sf}.name"), "must not be empty"));
                }
                if b.species[..k].iter().any(|o| o.name == sp.name) {
                    return Err(invalid(
                        format!("{sf}.name"),
                        format!("duplicate species `{}`", sp.name),
                    ));
                }
                finite(&format!("{sf}.density"), sp.density)?;
                if sp.density < 0.0 {
                    return Err(invalid(
                        format!("{sf}.density"),
                        format!("must be at least 0, got {}", sp.density),
                    ));
                }
                positive(&format!("{sf}.min_spacing"), sp.min_spacing)?;
                positive(&format!("{sf}.max_slope"), sp.max_slope)?;
                if sp.max_slope > 90.0 {
                    return Err(invalid(
                        format!("{sf}.max_slope"),
                        format!("must be at most 90 degrees, got {}", sp.max_slope),
                    ));
                }
                for (name, [lo, hi], pos) in
                    [("altitude", sp.altitude, false), ("scale", sp.scale, true)]
                {
                    finite(&format!("{sf}.{name}"), lo)?;
                    finite(&format!("{sf}.{name}"), hi)?;
                    if lo > hi || (pos && lo <= 0.0) {
                        return Err(invalid(
                            format!("{sf}.{name}"),
                            format!(
                                "needs {}min <= max, got [{lo}, {hi}]",
                                if pos { "0 < " } else { "" }
                            ),
                        ));
                    }
                }
            }
            for (k, r) in b.rules.iter().enumerate() {
                let rf = format!("{field}.rule[{k}]");
                finite(&format!("{rf}.min"), r.min)?;
                finite(&format!("{rf}.max"), r.max)?;
                if r.min > r.max {
                    return Err(invalid(
                        format!("{rf}.min"),
                        format!("min ({}) must not exceed max ({})", r.min, r.max),
                    ));
                }
                positive(&format!("{rf}.softness"), r.softness)?;
            }
        }
        Ok(())
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn finite(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, format!("must be a finite number, got {v}")))
    }
}

fn positive(field: &str, v: f64) -> Result<(), ConfigError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be above 0, got {v}")))
    }
}

fn noise(field: &str, n: &NoiseSettings) -> Result<(), ConfigError> {
    if !(1..=16).contains(&n.octaves) {
        return Err(invalid(
            format!("{field}.octaves"),
            format!("must be 1 to 16, got {}", n.octaves),
        ));
    }
    positive(&format!("{field}.persistence"), n.persistence)?;
    positive(&format!("{field}.scale"), n.scale)?;
    finite(&format!("{field}.lacunarity"), n.lacunarity)?;
    if n.lacunarity < 1.0 {
        return Err(invalid(
            format!("{field}.lacunarity"),
            format!("must be at least 1, got {}", n.lacunarity),
        ));
    }
    for (axis, v) in ["x", "z"].iter().zip(n.offset) {
        finite(&format!("{field}.offset.{axis}"), v)?;
        if v.abs() > MAX_COORDINATE {
            return Err(invalid(
                format!("{field}.offset.{axis}"),
                format!("must be within ±{MAX_COORDINATE:e} m, got {v}"),
            ));
        }
    }
    Ok(())
}

fn curve(field: &str, keys: &[[f64; 2]], outputs: Option<(f64, f64)>) -> Result<(), ConfigError> {
    Curve::new(keys).map_err(|e| invalid(field, e.to_string()))?;
    if let Some((lo, hi)) = outputs {
        if let Some((i, k)) = keys
            .iter()
            .enumerate()
            .find(|(_, k)| !(lo..=hi).contains(&k[1]))
        {
            return Err(invalid(
                format!("{field}[{i}]"),
                format!("output {} must lie in [{lo}, {hi}]", k[1]),
            ));
        }
    }
    Ok(())
}
