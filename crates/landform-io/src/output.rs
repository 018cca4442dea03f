//! All-or-nothing output folders.

use std::fs;
use std::path::{Path, PathBuf};

use crate::IoError;

/// A folder that fills in a staging folder beside its final path (`.<name>.partial-<pid>`) and
/// appears under the final path only on [`OutputDir::commit`]. Dropped without a commit, the
/// staging folder is removed: a failed run leaves no files in the target.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutputDir {
    /// Starts an output for `target`. Its parent must exist or be creatable.
    ///
    /// # Errors
    /// If `target` exists and is not a folder, or the staging folder cannot be made.
    pub fn create(target: &Path) -> Result<Self, IoError> {
        if target.exists() && !target.is_dir() {
            return Err(IoError::NotADirectory(target.to_path_buf()));
        }
        let name = target
            .file_name()
            .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        fs::create_dir_all(parent).map_err(IoError::io(parent))?;
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(IoError::io(&staging))?;
        }
        fs::create_dir(&staging).map_err(IoError::io(&staging))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// The path of file `name` inside the staging folder.
    #[must_use]
    pub fn file(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// The final folder.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the finished folder into place, replacing an earlier output at the target.
    ///
    /// # Errors
    /// If a rename or removal fails; the staging folder is then removed.
    pub fn commit(mut self) -> Result<PathBuf, IoError> {
        if self.target.exists() {
            let old = self.staging.with_extension("old");
            fs::rename(&self.target, &old).map_err(IoError::io(&self.target))?;
            fs::rename(&self.staging, &self.target).map_err(IoError::io(&self.target))?;
            fs::remove_dir_all(&old).map_err(IoError::io(&old))?;
        } else {
            fs::rename(&self.staging, &self.target).map_err(IoError::io(&self.target))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: the error that made us drop matters more than a leftover folder.
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
