//! Erosion without seams for endless worlds.
//!
//! Droplets travel, so a chunk eroded on its own disagrees with its neighbour along their edge.
//! Instead the world's lattice is cut into fixed erosion tiles of `tile` cells. Tile `(tx, tz)`
//! erodes the window of its core plus an apron of `apron` cells on every side, from the
//! un-eroded world, with droplets seeded by the world seed and the tile's coordinates: a pure
//! function of the tile, whoever asks for it and whenever. A point's eroded height is its
//! un-eroded height plus the tiles' erosion there, cross-faded: each tile's weight is 1 inside
//! its core, easing to 0 over `fade` cells centred on the core's edge, so that the weights of
//! the (at most four) tiles at a point sum to 1. The fade band lies where both tiles are
//! trustworthy: at least `apron - fade / 2` cells from either window's edge, more than a
//! droplet's reach and the settling's, so no droplet was cut short there. Every point's eroded
//! height therefore depends only on the config, the seed and its position.

use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Mutex, OnceLock};

use super::valleys::Valleys;
use super::JoinError;
use crate::config::ErosionConfig;
use crate::grid::WorldGrid;
use crate::seed::{derive_seed, mix64};
use crate::world::World;

type TileKey = (i64, i64);

/// One erosion tile's window, eroded on its own: its un-eroded and eroded heights, each
/// [`ErosionTiles::window`] squared, row-major.
#[derive(Debug, Clone)]
pub struct TileWindow {
    first: [i64; 2],
    base: Vec<f32>,
    eroded: Vec<f32>,
}

impl TileWindow {
    /// The window's first lattice sample.
    #[must_use]
    pub fn first(&self) -> [i64; 2] {
        self.first
    }

    /// Un-eroded heights, metres.
    #[must_use]
    pub fn base(&self) -> &[f32] {
        &self.base
    }

    /// Eroded heights, metres.
    #[must_use]
    pub fn eroded(&self) -> &[f32] {
        &self.eroded
    }
}
type TileDelta = Arc<Vec<f32>>;

/// The world erosion tiles read: borrowed, or shared with the threads that ask for tiles.
#[derive(Debug)]
enum WorldRef<'w> {
    Borrowed(&'w World),
    Shared(Arc<World>),
}

impl std::ops::Deref for WorldRef<'_> {
    type Target = World;
    fn deref(&self) -> &World {
        match self {
            WorldRef::Borrowed(w) => w,
            WorldRef::Shared(w) => w,
        }
    }
}

/// Eroded tiles of one world, made on demand and kept in a bounded cache. One set of tiles can
/// serve many threads (it is `Sync`); [`ErosionTiles::shared`] owns its world, so worker
/// threads that outlive any one borrow can hold it in an `Arc`.
#[derive(Debug)]
pub struct ErosionTiles<'w> {
    world: WorldRef<'w>,
    tile: i64,
    apron: i64,
    fade: i64,
    capacity: usize,
    cache: Mutex<Cache>,
    /// The fluvial change of a finite range, added to the un-eroded ground before the droplets
    /// (`tiles`); none for the endless explorer.
    valleys: Option<Arc<Valleys>>,
}

#[derive(Debug, Default)]
struct Cache {
    tiles: HashMap<TileKey, Arc<OnceLock<Result<TileDelta, JoinError>>>>,
    order: VecDeque<TileKey>,
}

impl ErosionTiles<'static> {
    /// [`ErosionTiles::new`] owning a share of `world`, for threads that live longer than any
    /// borrow (the explorer's chunk workers).
    #[must_use]
    pub fn shared(world: Arc<World>, tile: usize, capacity: usize) -> Self {
        Self::with_world(WorldRef::Shared(world), tile, capacity)
    }
}

impl<'w> ErosionTiles<'w> {
    /// Erosion tiles of `tile` cells for `world` (its `[erosion]` settings), keeping up to
    /// `capacity` tiles. The apron is the droplet reach plus the settling's reach and half the
    /// fade, rounded up to a multiple of 16; the fade is 32 cells.
    #[must_use]
    pub fn new(world: &'w World, tile: usize, capacity: usize) -> Self {
        Self::with_world(WorldRef::Borrowed(world), tile, capacity)
    }

    fn with_world(world: WorldRef<'w>, tile: usize, capacity: usize) -> Self {
        let fade = 32i64;
        let config = world.config();
        let settings = config
            .erosion
            .resolved(config.cell)
            .expect("a validated config's erosion");
        let reach = (settings.reach() + settings.settle_reach()) as i64;
        let apron = (reach + fade / 2 + 15) / 16 * 16;
        Self {
            world,
            tile: tile.max(fade as usize * 2) as i64,
            apron,
            fade,
            capacity: capacity.max(4),
            cache: Mutex::new(Cache::default()),
            valleys: None,
        }
    }

    /// These tiles erode the ground `valleys` has cut (the valleys are added to every window
    /// before its droplets, and to every grid [`Self::erode_grid`] erodes).
    #[must_use]
    pub fn with_valleys(mut self, valleys: Arc<Valleys>) -> Self {
        self.valleys = Some(valleys);
        self
    }

    /// The valleys these tiles erode, if any.
    #[must_use]
    pub fn valleys(&self) -> Option<&Valleys> {
        self.valleys.as_deref()
    }

    /// The world the tiles erode.
    #[must_use]
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Samples a side of one tile's window.
    #[must_use]
    pub fn window(&self) -> usize {
        (self.tile + 2 * self.apron + 1) as usize
    }

    /// Bytes the cache holds when full: `capacity` windows of f32 deltas.
    #[must_use]
    pub fn cache_bytes(&self) -> usize {
        self.capacity * self.window() * self.window() * 4
    }

    /// Tile side in cells.
    #[must_use]
    pub fn tile_size(&self) -> usize {
        self.tile as usize
    }

    /// The erosion (eroded minus un-eroded height) over tile `key`'s window.
    fn delta(&self, key: TileKey) -> Result<TileDelta, JoinError> {
        let slot = {
            let mut cache = self.cache.lock().expect("cache lock");
            if let Some(slot) = cache.tiles.get(&key) {
                slot.clone()
            } else {
                while cache.order.len() >= self.capacity {
                    if let Some(old) = cache.order.pop_front() {
                        cache.tiles.remove(&old);
                    }
                }
                let slot = Arc::new(OnceLock::new());
                cache.tiles.insert(key, slot.clone());
                cache.order.push_back(key);
                slot
            }
        };
        slot.get_or_init(|| self.erode_tile(key)).clone()
    }

    fn erode_tile(&self, key: TileKey) -> Result<TileDelta, JoinError> {
        let t = self.tile_window(key)?;
        Ok(Arc::new(
            t.eroded.iter().zip(&t.base).map(|(e, b)| e - b).collect(),
        ))
    }

    /// Tile `key`'s window eroded on its own, as a field larger than any chunk.
    ///
    /// # Errors
    /// If the tile lies beyond the supported coordinates or the erosion settings are out of
    /// range.
    pub fn tile_window(&self, (tx, tz): TileKey) -> Result<TileWindow, JoinError> {
        let n = self.window();
        let first = [tx * self.tile - self.apron, tz * self.tile - self.apron];
        let config = self.world.config();
        let mut grid = self.world.generate_lattice(first, config.cell, n, n)?;
        if let Some(v) = &self.valleys {
            v.apply(grid.heights_mut(), first, n);
        }
        let base = grid.heights().to_vec();
        let seed =
            mix64(derive_seed(config.seed, "erosion/tiles") ^ mix64(tx as u64 ^ mix64(tz as u64)));
        // The droplets, settling and thermal erosion only: the fluvial pass and the last
        // filling need the whole of a finite field (rivers gather from anywhere upstream, a
        // hollow drains over its lowest rim), which an endless world's tile is not; a finite
        // range's valleys come from [`Valleys`], cut into the window above.
        let mut settings = ErosionConfig {
            fill_after: false,
            ..config.erosion.clone()
        };
        settings.fluvial.enabled = false;
        self.world.erode_with(&mut grid, &settings, seed, &|_| {})?;
        Ok(TileWindow {
            first,
            base,
            eroded: grid.heights().to_vec(),
        })
    }

    /// The tile whose core holds lattice sample `(i, j)`.
    #[must_use]
    pub fn tile_of(&self, i: i64, j: i64) -> (i64, i64) {
        (i.div_euclid(self.tile), j.div_euclid(self.tile))
    }

    /// Cells of the cross-fade band (centred on each tile edge).
    #[must_use]
    pub fn fade(&self) -> usize {
        self.fade as usize
    }

    /// A tile's weight along one axis at lattice index `i`: 1 in its core, a smoothstep over
    /// `fade` cells centred on each edge of the core.
    fn axis_weight(&self, t: i64, i: i64) -> f32 {
        let half = self.fade / 2;
        let ramp = |x: i64| {
            let u = ((x + half) as f32 / self.fade as f32).clamp(0.0, 1.0);
            u * u * (3.0 - 2.0 * u)
        };
        let (lo, hi) = (t * self.tile, (t + 1) * self.tile);
        ramp(i - lo) * (1.0 - ramp(i - hi))
    }

    /// Erodes `grid`, a grid on the world lattice starting at sample `first`, in place: each
    /// sample gets the valleys' change (if any) and the cross-faded erosion of the tiles over it.
    ///
    /// # Errors
    /// If the erosion settings are out of range (a validated config's never are).
    pub fn erode_grid(&self, grid: &mut WorldGrid, first: [i64; 2]) -> Result<(), JoinError> {
        let (w, h) = (grid.region().width() as i64, grid.region().height() as i64);
        let half = self.fade / 2;
        let span =
            |a: i64, b: i64| (a - half).div_euclid(self.tile)..=(b + half).div_euclid(self.tile);
        let n = self.window() as i64;
        if let Some(v) = &self.valleys {
            v.apply(grid.heights_mut(), first, w as usize);
        }
        let heights = grid.heights_mut();
        for tz in span(first[1], first[1] + h - 1) {
            for tx in span(first[0], first[0] + w - 1) {
                let delta = self.delta((tx, tz))?;
                let origin = [tx * self.tile - self.apron, tz * self.tile - self.apron];
                for r in 0..h {
                    let j = first[1] + r;
                    let wz = self.axis_weight(tz, j);
                    if wz == 0.0 {
                        continue;
                    }
                    for c in 0..w {
                        let i = first[0] + c;
                        let wgt = wz * self.axis_weight(tx, i);
                        if wgt > 0.0 {
                            let (li, lj) = (i - origin[0], j - origin[1]);
                            debug_assert!((0..n).contains(&li) && (0..n).contains(&lj));
                            heights[(r * w + c) as usize] += wgt * delta[(lj * n + li) as usize];
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
