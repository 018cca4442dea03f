//! Chunks of an endless world: square pieces on the world's sample lattice that can be made on
//! their own, in any order, on any thread, and join their neighbours exactly.
//!
//! A chunk of `n` cells (the config's `chunk_size`, a power of two) has `n + 1` samples a side;
//! chunk `(x, z)` starts at lattice sample `(x * n, z * n)`, so neighbours share their edge
//! samples, computed from the very same coordinates ([`World::generate_lattice`]).
//! Meshes take their normals from a one-sample apron, so they agree along shared edges too, and
//! hang skirts against cracks between levels of detail.

use super::erosion_tiles::ErosionTiles;
use super::ground::LatticeGround;
use super::JoinError;
use crate::grid::{RegionError, WorldGrid};
use crate::mesh::{build_mesh, Mesh, MeshOptions};
use crate::scatter::{self, Instance, Species};
use crate::world::World;

/// Which chunk: `x` runs east, `z` south.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ChunkCoord {
    /// Chunk column (east).
    pub x: i32,
    /// Chunk row (south).
    pub z: i32,
}

impl ChunkCoord {
    /// The chunk `(x, z)`.
    #[must_use]
    pub const fn new(x: i32, z: i32) -> Self {
        Self { x, z }
    }

    /// The chunk holding world point `(x, z)` for chunks of `size` cells of `cell` metres.
    #[must_use]
    pub fn containing(x: f64, z: f64, size: usize, cell: f64) -> Self {
        let span = size as f64 * cell;
        Self {
            x: (x / span).floor() as i32,
            z: (z / span).floor() as i32,
        }
    }

    /// The lattice sample of the chunk's first corner.
    #[must_use]
    pub fn first_sample(self, size: usize) -> [i64; 2] {
        [
            i64::from(self.x) * size as i64,
            i64::from(self.z) * size as i64,
        ]
    }

    /// The samples of this chunk of `world` with a one-sample apron: `(n + 3) x (n + 3)`.
    ///
    /// # Errors
    /// If the chunk lies beyond the coordinate range the noise supports.
    pub fn apron_grid(self, world: &World) -> Result<WorldGrid, RegionError> {
        let n = world.chunk_size();
        let [x0, z0] = self.first_sample(n);
        world.generate_lattice([x0 - 1, z0 - 1], world.config().cell, n + 3, n + 3)
    }

    /// The square `[x0, x1) x [z0, z1)` metres this chunk of `world` owns: instances and tiles
    /// belong to exactly one chunk.
    #[must_use]
    pub fn bounds(self, world: &World) -> ([f64; 2], [f64; 2]) {
        let n = world.chunk_size() as i64;
        let cell = world.config().cell;
        let [x0, z0] = self.first_sample(n as usize);
        (
            [x0 as f64 * cell, (x0 + n) as f64 * cell],
            [z0 as f64 * cell, (z0 + n) as f64 * cell],
        )
    }

    /// The vegetation instances of this chunk on the un-eroded `world`.
    #[must_use]
    pub fn instances(self, world: &World) -> Vec<Instance> {
        let (x, z) = self.bounds(world);
        world.scatter(x, z)
    }
}

/// One chunk: its samples and its mesh, made together by [`Chunk::new`] (or
/// [`Chunk::eroded`]) so that they always describe the same ground.
///
/// A chunk of `chunk_size` cells has `chunk_size + 1` samples a side on the world's lattice:
/// neighbours share their edge samples and normals exactly, whichever is made first or on
/// which thread.
///
/// # Example
///
/// ```
/// use landform::mesh::MeshOptions;
/// use landform::{Chunk, ChunkCoord, World, WorldConfig};
///
/// let world = World::new(&WorldConfig::preset("default")?)?;
/// let west = Chunk::new(&world, ChunkCoord::new(0, 0), &MeshOptions::default())?;
/// let east = Chunk::new(&world, ChunkCoord::new(1, 0), &MeshOptions::default())?;
/// let n = world.chunk_size() + 1;
/// let (w, e) = (west.grid().heights(), east.grid().heights());
/// for row in 0..n {
///     assert_eq!(w[row * n + n - 1], e[row * n]); // the shared edge, bit for bit
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Chunk {
    coord: ChunkCoord,
    lod: u32,
    grid: WorldGrid,
    mesh: Mesh,
    instances: Vec<Instance>,
}

impl Chunk {
    /// Which chunk.
    #[must_use]
    pub fn coord(&self) -> ChunkCoord {
        self.coord
    }

    /// Level of detail of the mesh.
    #[must_use]
    pub fn lod(&self) -> u32 {
        self.lod
    }

    /// Heights, weights and layout of its `(n + 1) x (n + 1)` samples.
    #[must_use]
    pub fn grid(&self) -> &WorldGrid {
        &self.grid
    }

    /// Its mesh, with skirts.
    #[must_use]
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The vegetation instances standing on this chunk's ground (none unless it was made by
    /// [`Chunk::with_instances`]).
    #[must_use]
    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    /// The grid and the mesh, consuming the chunk.
    #[must_use]
    pub fn into_parts(self) -> (WorldGrid, Mesh) {
        (self.grid, self.mesh)
    }

    /// The mesh and the instances, consuming the chunk.
    #[must_use]
    pub fn into_mesh_and_instances(self) -> (Mesh, Vec<Instance>) {
        (self.mesh, self.instances)
    }

    /// Chunk `coord` of `world` (eroded by `tiles` when given) with the instances of `species`
    /// (from [`World::species`]) standing on the very ground its mesh shows: heights, weights
    /// and slopes bilinear between its lattice samples ([`LatticeGround`]). The lattice is
    /// generated with a margin wide enough for every candidate the scatter reads, so the
    /// instances, like the mesh, are the same from any chunk in any order. Species whose
    /// reach is wider than one chunk are tested on the un-eroded world and then stood on
    /// this ground.
    ///
    /// # Errors
    /// As [`Chunk::new`] and [`Chunk::eroded`].
    pub fn with_instances(
        world: &World,
        coord: ChunkCoord,
        options: &MeshOptions,
        tiles: Option<&ErosionTiles<'_>>,
        species: &[Species],
    ) -> Result<Self, JoinError> {
        let n = world.chunk_size();
        let cell = world.config().cell;
        let margin_for = |sp: &Species| (scatter::reach(sp) / cell).ceil() as usize + 2;
        let margin = species
            .iter()
            .map(margin_for)
            .filter(|&m| m <= n)
            .fold(1, usize::max);
        let [x0, z0] = coord.first_sample(n);
        let first = [x0 - margin as i64, z0 - margin as i64];
        let side = n + 1 + 2 * margin;
        let mut grid = world.generate_lattice(first, cell, side, side)?;
        if let Some(tiles) = tiles {
            tiles.erode_grid(&mut grid, first)?;
        }
        let apron = grid.crop(margin - 1, margin - 1, n + 3, n + 3);
        let ground = LatticeGround::new(grid, first, cell);
        let (x, z) = coord.bounds(world);
        let mut instances = Vec::new();
        // Species reaching beyond the grid read the un-eroded world, through one sampler.
        let mut wide = None;
        for (k, sp) in species.iter().enumerate() {
            if margin_for(sp) <= margin {
                scatter::scatter_species(k, sp, &ground, x, z, &mut instances);
            } else {
                let start = instances.len();
                let sampler = wide.get_or_insert_with(|| world.sampler_for_scatter(species, x, z));
                scatter::scatter_species(k, sp, sampler, x, z, &mut instances);
                for i in &mut instances[start..] {
                    i.position[1] = ground.height(i.position[0], i.position[2]);
                }
            }
        }
        let mut chunk = Self::from_apron(world, coord, apron, options)?;
        chunk.instances = instances;
        Ok(chunk)
    }

    /// Chunk `coord` of `world` with a mesh at level of detail `options.lod` (every
    /// `2^lod`-th sample), coloured by `options.color_mode`. Skirts are always on.
    ///
    /// # Errors
    /// If the chunk lies beyond the supported coordinates or `2^lod` exceeds the chunk size.
    pub fn new(world: &World, coord: ChunkCoord, options: &MeshOptions) -> Result<Self, JoinError> {
        let apron = coord.apron_grid(world)?;
        Self::from_apron(world, coord, apron, options)
    }

    /// Chunk `coord` of the eroded `world`: its samples (and apron) get the eroded heights of
    /// `tiles`, the same bits from any chunk, so eroded chunks join exactly too.
    ///
    /// # Errors
    /// As [`Chunk::new`], or if erosion fails.
    pub fn eroded(
        world: &World,
        coord: ChunkCoord,
        options: &MeshOptions,
        tiles: &ErosionTiles<'_>,
    ) -> Result<Self, JoinError> {
        let mut apron = coord.apron_grid(world)?;
        let [x0, z0] = coord.first_sample(world.chunk_size());
        tiles.erode_grid(&mut apron, [x0 - 1, z0 - 1])?;
        Self::from_apron(world, coord, apron, options)
    }

    /// Chunk `coord` of `world` from its apron grid (possibly eroded), see [`Chunk::new`].
    ///
    /// # Errors
    /// If `2^lod` exceeds the chunk size.
    pub fn from_apron(
        world: &World,
        coord: ChunkCoord,
        apron: WorldGrid,
        options: &MeshOptions,
    ) -> Result<Self, JoinError> {
        let n = world.chunk_size();
        let options = MeshOptions {
            skirts: true,
            ..options.clone()
        };
        let mesh = build_mesh(&apron, &world.biome_colours(), &options)?;
        Ok(Self {
            coord,
            lod: options.lod,
            grid: apron.into_crop(1, 1, n + 1, n + 1),
            mesh,
            instances: Vec::new(),
        })
    }
}
