//! The joining layer: pieces of an endless world that can be made on their own, in any order,
//! on any thread, and join their neighbours exactly: chunks with meshes and instances
//! ([`chunk`]), and erosion on fixed tiles (rain tiles in phases, then exact finish tiles) into
//! one seamless eroded world
//! ([`erosion_tiles`]), and the valleys of a finite range that tiles share ([`valleys`]).
//! Everything here is built from [`crate::world::World`] and the grids
//! below it; nothing below imports from here.

pub mod chunk;
pub mod erosion_tiles;
pub mod ground;
pub mod valleys;

pub use chunk::{Chunk, ChunkCoord};
pub use erosion_tiles::{ErosionTiles, TileWindow};
pub use ground::LatticeGround;
pub use valleys::Valleys;

use crate::erosion::ErosionError;
use crate::grid::RegionError;
use crate::mesh::MeshError;

/// Why a chunk or an erosion tile could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JoinError {
    /// The chunk or tile lies beyond the coordinates the noise supports.
    #[error(transparent)]
    Region(#[from] RegionError),
    /// The mesh failed (a level of detail coarser than the chunk).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Erosion failed.
    #[error(transparent)]
    Erosion(#[from] ErosionError),
}
