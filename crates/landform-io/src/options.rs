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
    /// A `--set KEY=VALUE` override that names no field, or gives it a bad value.
    #[error("--set {set}: {message}")]
    Set {
        /// The override as given.
        set: String,
        /// What is wrong, naming the field.
        message: String,
    },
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
    /// `KEY=VALUE` overrides applied in order after the seed (see [`apply_set`]).
    pub sets: Vec<String>,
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
        for set in &self.sets {
            config = apply_set(&config, set)?;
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

/// `config` with one override applied: `KEY=VALUE`, the key a dotted path through the config's
/// TOML (`blend.factor=3`, `layout.elevation.noise.octaves=5`, `seed=7`), where a biome or a
/// species is named by its name or its index (`biome.desert.height_multiplier=200`,
/// `biome.mountains.species.pine.density=30`) and any other array element by its index
/// (`biome.mountains.rule.0.min=0.5`). The value is TOML (`3`, `1.5`, `[0.6, 1.4]`,
/// `"add"`); a bare word is taken as a string (`biome.desert.combine=add`). The result is
/// validated like a config file.
///
/// # Errors
/// [`ConfigFileError::Set`]: no `=`, a key that names nothing, or a value the field refuses,
/// with the library's message naming the field.
pub fn apply_set(config: &WorldConfig, set: &str) -> Result<WorldConfig, ConfigFileError> {
    let fail = |message: String| ConfigFileError::Set {
        set: set.to_string(),
        message,
    };
    let (key, value) = set
        .split_once('=')
        .ok_or_else(|| fail("expected KEY=VALUE".into()))?;
    let (key, value) = (key.trim(), value.trim());
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(fail("the key is empty or has an empty part".into()));
    }
    let value = match format!("v = {value}").parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(String::new())),
        Err(_) => toml::Value::String(value.to_string()),
    };
    let mut root = toml::Value::Table(
        config
            .to_toml()
            .parse::<toml::Table>()
            .map_err(|e| fail(format!("the config does not read back: {e}")))?,
    );
    let parts: Vec<&str> = key.split('.').collect();
    let mut here = &mut root;
    for (k, part) in parts.iter().enumerate() {
        let last = k + 1 == parts.len();
        let path = parts[..=k].join(".");
        here = match here {
            toml::Value::Table(t) => {
                if last {
                    t.insert((*part).to_string(), value);
                    break;
                }
                t.entry((*part).to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(items) => {
                let index = part.parse::<usize>().ok().or_else(|| {
                    items
                        .iter()
                        .position(|v| v.get("name").and_then(toml::Value::as_str) == Some(*part))
                });
                let len = items.len();
                let slot = index.and_then(|i| items.get_mut(i)).ok_or_else(|| {
                    fail(format!("`{path}`: no element `{part}` (there are {len})"))
                })?;
                if last {
                    *slot = value;
                    break;
                }
                slot
            }
            _ => {
                return Err(fail(format!(
                    "`{}` is a value, not a table",
                    parts[..k].join(".")
                )))
            }
        };
    }
    let text = toml::to_string(&root).map_err(|e| fail(e.to_string()))?;
    WorldConfig::from_toml_str(&text).map_err(|e| fail(e.to_string()))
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
