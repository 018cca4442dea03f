//! All-or-nothing output folders that never delete what Landform did not write.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::IoError;

/// The file that marks a folder as Landform's output, so that a later run may replace it.
pub const MARKER: &str = ".landform-output";

/// A folder that fills in a staging folder beside its final path and appears under the final
/// path only on [`OutputDir::commit`]. Dropped without a commit, the staging folder is removed:
/// a failed run leaves no files in the target and the target as it was.
///
/// An existing target is replaced only if it is empty or Landform wrote it (it holds
/// [`MARKER`]), unless the caller asks to overwrite it; a failed replacement puts the old
/// folder back.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

/// Staging names are short and unique per process and call, whatever the target's name:
/// concurrent runs on one target never share one, and a target name of 255 bytes still fits.
fn unique_sibling(parent: &Path, suffix: &str) -> PathBuf {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    parent.join(format!(".landform-{}-{n}.{suffix}", std::process::id()))
}

/// Whether `dir` is empty or a folder Landform wrote.
fn replaceable(dir: &Path) -> Result<bool, IoError> {
    let mut entries = fs::read_dir(dir).map_err(IoError::io(dir))?;
    Ok(entries.next().is_none() || dir.join(MARKER).is_file())
}

impl OutputDir {
    /// Starts an output for `target`. Its parent must exist or be creatable.
    ///
    /// # Errors
    /// If `target` exists and is not a folder, holds files Landform did not write (unless
    /// `overwrite`), or the staging folder cannot be made.
    pub fn create(target: &Path, overwrite: bool) -> Result<Self, IoError> {
        if target.exists() {
            if !target.is_dir() {
                return Err(IoError::NotADirectory(target.to_path_buf()));
            }
            if !overwrite && !replaceable(target)? {
                return Err(IoError::NotOurs(target.to_path_buf()));
            }
        }
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        fs::create_dir_all(parent).map_err(IoError::io(parent))?;
        let staging = loop {
            let candidate = unique_sibling(parent, "partial");
            match fs::create_dir(&candidate) {
                Ok(()) => break candidate,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(IoError::io(&candidate)(e)),
            }
        };
        let out = Self {
            target: target.to_path_buf(),
            staging,
            committed: false,
        };
        let marker = out.file(MARKER);
        fs::write(
            &marker,
            format!(
                "Written by landform {}; a later run may replace this folder.\n",
                env!("CARGO_PKG_VERSION")
            ),
        )
        .map_err(IoError::io(&marker))?;
        Ok(out)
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

    /// Moves the finished folder into place. An earlier output at the target is moved aside
    /// first and removed only once the new one is in place; if the new one cannot be moved in,
    /// the old one is put back.
    ///
    /// # Errors
    /// If a rename fails (the target is then as it was and the staging folder is removed), or
    /// the old output cannot be removed once replaced (the error says where it is).
    pub fn commit(mut self) -> Result<PathBuf, IoError> {
        if self.target.exists() {
            let parent = self.staging.parent().unwrap_or(Path::new("."));
            let old = unique_sibling(parent, "old");
            fs::rename(&self.target, &old).map_err(IoError::io(&self.target))?;
            if let Err(e) = fs::rename(&self.staging, &self.target) {
                // Put the old output back; if even that fails, say where it is.
                return Err(match fs::rename(&old, &self.target) {
                    Ok(()) => IoError::io(&self.target)(e),
                    Err(_) => IoError::Stranded {
                        old,
                        target: self.target.clone(),
                    },
                });
            }
            self.committed = true;
            fs::remove_dir_all(&old).map_err(|_| IoError::Stranded {
                old,
                target: self.target.clone(),
            })?;
        } else {
            fs::rename(&self.staging, &self.target).map_err(IoError::io(&self.target))?;
            self.committed = true;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_replacement_puts_the_old_output_back() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("world");
        let first = OutputDir::create(&target, false).unwrap();
        fs::write(first.file("a.txt"), "old").unwrap();
        first.commit().unwrap();
        let second = OutputDir::create(&target, false).unwrap();
        fs::write(second.file("a.txt"), "new").unwrap();
        // The new output vanishes before it can be moved in.
        fs::remove_dir_all(second.file("")).unwrap();
        assert!(second.commit().is_err());
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "old");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "nothing left beside it: {names:?}");
    }

    #[test]
    fn outputs_for_one_target_never_share_a_staging_folder() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("w");
        let a = OutputDir::create(&target, false).unwrap();
        let b = OutputDir::create(&target, false).unwrap();
        assert_ne!(a.file(""), b.file(""));
        drop((a, b));
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn someone_elses_folder_is_refused_unless_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("keep.txt"), "mine").unwrap();
        let err = OutputDir::create(dir.path(), false).unwrap_err();
        assert!(err.is_input(), "{err}");
        assert!(dir.path().join("keep.txt").is_file());
        OutputDir::create(dir.path(), true).unwrap();
    }
}
