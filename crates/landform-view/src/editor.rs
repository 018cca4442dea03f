//! The explorer's world editor, apart from any window: the config on screen, the draft the
//! panels change, validation by the library, undo and redo, open, save and reset.
//!
//! An edit is a new draft; [`Editor::commit`] validates it by making its [`World`] (the
//! library's checks, with its message naming the field). A valid draft becomes the config on
//! screen and the one before it goes on the undo stack; an invalid one is kept for the user to
//! fix, with its error, while the world on screen stays the last valid one.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use landform::config::ConfigError;
use landform::{World, WorldConfig};
use landform_io::options::load_config;

/// Most steps kept for undo.
pub const UNDO_DEPTH: usize = 500;

/// The editor's state.
#[derive(Debug, Clone)]
pub struct Editor {
    config: WorldConfig,
    /// What the panels edit; equal to `config` unless an edit is pending or invalid.
    pub draft: WorldConfig,
    undo: Vec<WorldConfig>,
    redo: Vec<WorldConfig>,
    error: Option<ConfigError>,
    path: Option<PathBuf>,
}

impl Editor {
    /// An editor of `config` (already valid), saved to `path` by [`Editor::save`].
    #[must_use]
    pub fn new(config: WorldConfig, path: Option<PathBuf>) -> Self {
        Self {
            draft: config.clone(),
            config,
            undo: Vec::new(),
            redo: Vec::new(),
            error: None,
            path,
        }
    }

    /// The config of the world on screen.
    #[must_use]
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// Why the draft was refused, naming the field; `None` when it is valid.
    #[must_use]
    pub fn error(&self) -> Option<String> {
        self.error.as_ref().map(ToString::to_string)
    }

    /// The refused field's dotted path (as in the config error: `biome[2].noise.octaves`) and
    /// the library's message about it; `None` when the draft is valid or the refusal is not
    /// about one field.
    #[must_use]
    pub fn refused_field(&self) -> Option<(&str, &str)> {
        match self.error.as_ref()? {
            ConfigError::Invalid { field, message } => Some((field, message)),
            _ => None,
        }
    }

    /// The file [`Editor::save`] writes.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Whether undo and redo have anything.
    #[must_use]
    pub fn can_undo_redo(&self) -> (bool, bool) {
        (!self.undo.is_empty(), !self.redo.is_empty())
    }

    fn world(config: &WorldConfig) -> Result<Arc<World>, ConfigError> {
        World::new(config).map(Arc::new)
    }

    /// Takes the draft if it changed and is valid: returns the new world to show. An invalid
    /// draft keeps the world on screen and records why.
    pub fn commit(&mut self) -> Option<Arc<World>> {
        if self.draft == self.config {
            self.error = None;
            return None;
        }
        match Self::world(&self.draft) {
            Ok(world) => {
                let old = std::mem::replace(&mut self.config, self.draft.clone());
                self.undo.push(old);
                if self.undo.len() > UNDO_DEPTH {
                    self.undo.remove(0);
                }
                self.redo.clear();
                self.error = None;
                Some(world)
            }
            Err(e) => {
                self.error = Some(e);
                None
            }
        }
    }

    fn restore(&mut self, config: WorldConfig) -> Option<Arc<World>> {
        let world = Self::world(&config).ok()?;
        self.draft = config.clone();
        self.config = config;
        self.error = None;
        Some(world)
    }

    /// Goes back one edit; returns the world to show.
    pub fn undo(&mut self) -> Option<Arc<World>> {
        let previous = self.undo.pop()?;
        self.redo.push(self.config.clone());
        self.restore(previous)
    }

    /// Goes forward one undone edit; returns the world to show.
    pub fn redo(&mut self) -> Option<Arc<World>> {
        let next = self.redo.pop()?;
        self.undo.push(self.config.clone());
        self.restore(next)
    }

    /// Writes the config on screen as TOML to `path` (or the last path), atomically.
    ///
    /// # Errors
    /// No path, or the file cannot be written; a message naming the file.
    pub fn save(&mut self, path: Option<&Path>) -> Result<PathBuf, String> {
        let path = path
            .map(Path::to_path_buf)
            .or_else(|| self.path.clone())
            .ok_or("no file to save to: choose one (Save as)")?;
        let text = format!(
            "# Saved by landform-view: `landform generate --config {}` makes this world.\n{}",
            path.display(),
            self.config.to_toml()
        );
        let partial = path.with_extension("toml.partial");
        std::fs::write(&partial, text)
            .and_then(|()| std::fs::rename(&partial, &path))
            .map_err(|e| {
                let _ = std::fs::remove_file(&partial);
                format!("{}: cannot write: {e}", path.display())
            })?;
        self.path = Some(path.clone());
        Ok(path)
    }

    /// Opens a config file: it becomes the config on screen (undoable); returns its world.
    ///
    /// # Errors
    /// The file's error, naming the file and the field.
    pub fn open(&mut self, path: &Path) -> Result<Arc<World>, String> {
        let config = load_config(path).map_err(|e| e.to_string())?;
        let world = Self::world(&config).map_err(|e| e.to_string())?;
        self.undo
            .push(std::mem::replace(&mut self.config, config.clone()));
        self.redo.clear();
        self.draft = config;
        self.error = None;
        self.path = Some(path.to_path_buf());
        Ok(world)
    }

    /// Resets to preset `name` (undoable); returns its world.
    ///
    /// # Errors
    /// An unknown preset.
    pub fn reset(&mut self, name: &str) -> Result<Arc<World>, String> {
        let config = WorldConfig::preset(name).map_err(|e| e.to_string())?;
        if config == self.config {
            self.draft = config;
            return Self::world(&self.config).map_err(|e| e.to_string());
        }
        self.draft = config;
        self.commit()
            .ok_or_else(|| self.error().unwrap_or_default())
    }
}

/// The `landform export` arguments (after `landform export`) that write the square of `size`
/// metres centred on `(x, z)` of the world in `config_path` into `dir`: its corner snapped to
/// the world's lattice, so the files hold the very samples the explorer's chunks do.
#[must_use]
pub fn export_args(
    config_path: &Path,
    cell: f64,
    (x, z): (f64, f64),
    size: f64,
    eroded: bool,
    dir: &Path,
) -> Vec<String> {
    let samples = (size / cell).round().max(1.0) as u64 + 1;
    let corner = |c: f64| ((c - size / 2.0) / cell).round() * cell;
    let mut args = vec![
        "--config".to_string(),
        config_path.display().to_string(),
        "--origin".into(),
        format!("{},{}", corner(x), corner(z)),
        "--size".into(),
        samples.to_string(),
        "--out".into(),
        dir.display().to_string(),
        "--overwrite".into(),
    ];
    if eroded {
        args.push("--erosion".into());
    }
    args
}

/// How an export goes: stage, units done, units in all.
pub type ExportProgress = std::sync::Mutex<(String, u64, u64)>;

/// Exports the square of `size` metres around `(x, z)` of `config` into `dir` with the
/// command line's exporter (GLB, OBJ, heightmap PNG and r16, splat maps, instances,
/// metadata): the files `landform export` writes with [`export_args`]. The config is saved
/// beside the folder as `<dir>.toml`, so the export can be made again from the shell.
/// `progress` follows the exporter's stages (the HUD draws it as a bar).
///
/// # Errors
/// The exporter's message (a folder of the user's files is refused, as on the command line).
pub fn export_area(
    config: &WorldConfig,
    (x, z): (f64, f64),
    size: f64,
    eroded: bool,
    dir: &Path,
    progress: &ExportProgress,
) -> Result<PathBuf, String> {
    use clap::Parser;
    let config_path = dir.with_extension("toml");
    std::fs::write(&config_path, config.to_toml())
        .map_err(|e| format!("{}: cannot write: {e}", config_path.display()))?;
    let mut argv = vec!["landform".to_string(), "export".to_string()];
    argv.extend(export_args(
        &config_path,
        config.cell,
        (x, z),
        size,
        eroded,
        dir,
    ));
    let cli = landform_cli::args::Cli::try_parse_from(&argv).map_err(|e| e.to_string())?;
    match cli.command {
        landform_cli::args::Command::Export(args) => {
            let observe = |stage: &str, done: u64, total: u64| {
                if let Ok(mut p) = progress.lock() {
                    *p = (stage.to_string(), done, total);
                }
            };
            landform_cli::export::run_observed(&args, &observe)
                .map_err(|e| format!("{:#}", e.error))?;
        }
        _ => unreachable!("parsed as export"),
    }
    Ok(dir.to_path_buf())
}
