//! World options that both binaries take: config files and presets, sizes, origins, colour
//! modes. One parser each, so `landform` and `landform-view` accept and refuse the same text.

use std::path::{Path, PathBuf};

use landform::mesh::ColorMode;
use landform::WorldConfig;

/// Configs larger than this are refused before parsing: no real config comes near it, and a
/// parser fed a huge file of tables can exhaust memory.
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// Why a world's config could not be had.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigFileError {
    /// The file cannot be read.
    #[error("--config {path}: cannot read: {error}")]
    Read {
        /// The file.
        path: PathBuf,
        /// What the system said (in the message, not a separate cause, so it shows once).
        error: std::io::Error,
    },
    /// The file is larger than [`MAX_CONFIG_BYTES`].
    #[error("--config {path}: {bytes} bytes, over the {MAX_CONFIG_BYTES}-byte limit for a config")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
    },
    /// The file's config is invalid.
    #[error("{path}: {error}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field.
        error: landform::ConfigError,
    },
    /// No preset of that name.
    #[error("--preset: {0}")]
    Preset(landform::ConfigError),
}

/// Where a world's config comes from: a file, a preset (by default `default`), and an
/// optional seed override.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct WorldSource {
    /// Config file (TOML).
    pub config: Option<PathBuf>,
    /// Embedded preset name.
    pub preset: Option<String>,
    /// Seed override.
    pub seed: Option<u64>,
}

impl WorldSource {
    /// The validated config, with the seed override applied.
    ///
    /// # Errors
    /// An unreadable, oversized or invalid file, or an unknown preset.
    pub fn load(&self) -> Result<WorldConfig, ConfigFileError> {
        let mut config = match &self.config {
            Some(path) => load_config(path)?,
            None => WorldConfig::preset(self.preset.as_deref().unwrap_or("default"))
                .map_err(ConfigFileError::Preset)?,
        };
        if let Some(seed) = self.seed {
            config.seed = seed;
        }
        Ok(config)
    }

    /// Whether the config names an `[erosion]` table (the presets do): the explorer then shows
    /// the eroded world by default. A file that cannot be read says no; [`Self::load`] reports it.
    #[must_use]
    pub fn declares_erosion(&self) -> bool {
        let text = match &self.config {
            Some(path) => std::fs::read_to_string(path).unwrap_or_default(),
            None => WorldConfig::preset_text(self.preset.as_deref().unwrap_or("default"))
                .unwrap_or_default()
                .to_string(),
        };
        text.parse::<toml::Table>()
            .is_ok_and(|t| t.contains_key("erosion"))
    }
}

/// Reads and validates a config file, refusing files over [`MAX_CONFIG_BYTES`].
///
/// # Errors
/// As [`WorldSource::load`], naming the file.
pub fn load_config(path: &Path) -> Result<WorldConfig, ConfigFileError> {
    let read = |error| ConfigFileError::Read {
        path: path.to_path_buf(),
        error,
    };
    let bytes = std::fs::metadata(path).map_err(read)?.len();
    if bytes > MAX_CONFIG_BYTES {
        return Err(ConfigFileError::TooLarge {
            path: path.to_path_buf(),
            bytes,
        });
    }
    let text = std::fs::read_to_string(path).map_err(read)?;
    WorldConfig::from_toml_str(&text).map_err(|error| ConfigFileError::Invalid {
        path: path.to_path_buf(),
        error,
    })
}

/// `W` or `WxH`, whole numbers from 1 to `max`.
///
/// # Errors
/// A message naming the bad part.
pub fn parse_size(s: &str, max: usize) -> Result<(usize, usize), String> {
    let parse = |t: &str| {
        t.trim()
            .parse::<usize>()
            .ok()
            .filter(|&v| (1..=max).contains(&v))
            .ok_or_else(|| {
                format!(
                    "`{}` is not a whole number from 1 to {max}",
                    t.escape_debug()
                )
            })
    };
    match s.split_once(['x', 'X']) {
        Some((w, h)) => Ok((parse(w)?, parse(h)?)),
        None => parse(s).map(|w| (w, w)),
    }
}

/// `N` comma-separated finite numbers, such as `X,Z` metres or `azimuth,elevation`.
///
/// # Errors
/// A message naming the bad part.
pub fn parse_numbers<const N: usize>(s: &str, what: &str) -> Result<[f64; N], String> {
    let values: Vec<f64> = s
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{}` is not a finite number", t.escape_debug()))
        })
        .collect::<Result<_, _>>()?;
    values
        .try_into()
        .map_err(|_| format!("`{}` is not `{what}`", s.escape_debug()))
}

/// A colour mode by the name [`ColorMode::name`] gives.
///
/// # Errors
/// A message listing the modes.
pub fn parse_color_mode(s: &str) -> Result<ColorMode, String> {
    s.parse()
        .map_err(|e: landform::mesh::UnknownColorMode| e.to_string())
}
