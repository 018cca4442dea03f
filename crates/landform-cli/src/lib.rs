//! The `landform` command's internals: argument types, the commands, and the benchmark kernels
//! that `landform bench` and the criterion benchmarks share.

#![forbid(unsafe_code)]

pub mod args;
pub mod bench;
pub mod erosion_baseline;
pub mod export;
pub mod generate;
#[cfg(feature = "peers")]
pub mod peers;
pub mod tiles;
pub mod world_files;

/// An error that carries the process exit code: 2 for bad input, 1 for anything else.
#[derive(Debug)]
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// What to tell the user.
    pub error: anyhow::Error,
}

impl Failure {
    /// Bad input from the user: exit code 2.
    pub fn input(error: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 2,
            error: error.into(),
        }
    }

    /// Anything else: exit code 1.
    pub fn other(error: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 1,
            error: error.into(),
        }
    }
}
