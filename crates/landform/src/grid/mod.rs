//! Grids of samples: where they lie ([`Region`]) and what they hold ([`WorldGrid`],
//! [`HeightField`]).
//!
//! Every type here keeps its invariants behind private fields and checked constructors: a
//! `Region` is always usable, a `WorldGrid`'s planes always match its region, so the algorithms
//! above index them without checking again. A bad region is always a [`RegionError`].

mod height_field;
mod region;
mod world_grid;

pub use height_field::HeightField;
pub use region::{Region, RegionError};
pub use world_grid::{PlaneSizeError, WorldGrid};
pub(crate) use world_grid::{Room, RowPlanes, Unfilled, UnfilledRow};
