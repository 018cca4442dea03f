use std::path::PathBuf;

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system refused (the cause is the error's source).
    #[error("{path}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The image encoder refused (the cause is the error's source).
    #[error("{path}")]
    Image {
        /// The file.
        path: PathBuf,
        /// What the encoder said.
        source: image::ImageError,
    },
    /// The output exists and is not a folder.
    #[error("{0}: exists and is not a folder")]
    NotADirectory(PathBuf),
    /// The output folder holds files Landform did not write.
    #[error(
        "{0}: the folder holds files Landform did not write; choose an empty or new folder, or \
         pass --overwrite to replace it and everything in it"
    )]
    NotOurs(PathBuf),
    /// A replaced output could neither be removed nor put back.
    #[error("{target}: written, but the output it replaced is still at {old}; remove it by hand")]
    Stranded {
        /// Where the old output is.
        old: PathBuf,
        /// The new output.
        target: PathBuf,
    },
    /// A clockwise mesh for a format whose front faces are counter-clockwise.
    #[error(
        "--clockwise: glTF's front faces are counter-clockwise, so a clockwise GLB is invalid \
         (engines convert the winding on import); use --clockwise with --format obj only"
    )]
    Clockwise,
    /// A mesh too large for its file format.
    #[error("{0}")]
    TooLarge(String),
}

impl IoError {
    /// Whether the user's input is at fault (exit code 2) rather than the system.
    #[must_use]
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            Self::NotADirectory(_) | Self::NotOurs(_) | Self::TooLarge(_) | Self::Clockwise
        )
    }
}

impl IoError {
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}
