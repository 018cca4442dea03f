//! Erosion without seams for endless worlds.
//!
//! Droplets travel, so a chunk eroded on its own disagrees with its neighbour along their edge.
//! The world's lattice is eroded in two stages of fixed tiles, each a pure function of the
//! config, the seed and the tile's coordinates, whoever asks for it and whenever:
//!
//! 1. **Rain tiles** of `rain` cells, the smallest multiple of 16 above twice a droplet's
//!    reach (80 for the preset's reach of 37). Rain tile `(x, z)`'s droplets start in its core
//!    and run on its window, the core and a droplet's reach on every side. The tiles rain in
//!    four phases by the parity of their coordinates (`x mod 2 + 2 (z mod 2)`), as
//!    [`crate::erosion::erode`]'s colours do: a tile's window starts from the ground its
//!    neighbours of earlier phases left (each point the output of the latest-phase neighbour
//!    whose window holds it, else the un-eroded world), and tiles of one phase are too far
//!    apart to touch. So the droplets make one consistent eroded field, each droplet simulated
//!    once: no droplet is run again in an apron, and no seam is left between tiles. The
//!    dependencies reach at most three tiles. Small tiles waste few droplets: a finite block
//!    of finish tiles needs the rain tiles within reach of its windows, a ring of tiles wide.
//! 2. **Finish tiles** of `tile` cells settle the sediment and run the thermal steps on their
//!    window of the rained field: the core and an apron of `erosion::exact_margin`
//!    cells, two a step. Both are Jacobi steps whose outflows from a cell read its neighbours
//!    (four for settling, eight for the thermal steps) and are shared or scaled by all of
//!    them together, so a cell's next value depends on the values within two cells of it
//!    before the step: what the window's edge changes travels at most two cells a step and
//!    never reaches the core. Every sample of a core is what settling and sliding the whole
//!    rained world would give, to the bit; a point's eroded height is its finish tile's core
//!    there, and no cross-fade is needed. Each step runs only on the part of the window still
//!    exact after the step before (`erosion::Inset::Shrinking`), so the wide apron
//!    costs about what every step on a window half as wide would. Since any window gives
//!    those bits that far inside its edges, a finish tile keeps a ring of 8 samples around its
//!    core as well (its apron is 8 cells wider), so that a grid a little larger than a core (a
//!    chunk's apron of normals, its plants' margin) is served by one tile; and a grid that
//!    needs only a sliver of a tile nobody has made settles a window around the sliver
//!    instead of making the whole tile (the edge of a finite range).
//!
//! The un-eroded ground the windows start from (heights with the valleys cut, humidity,
//! erodibility, soil) is made once per block of `block x block` samples (the in-field erosion
//! tile, 128 for the preset) and shared by every window over it.
//!
//! Every point's eroded height therefore depends only on the config, the seed and its
//! position. The endless world runs the droplets, settling and thermal steps of its
//! `[erosion]` settings; the fluvial pass, pit filling before and the last filling need the
//! whole of a finite field (rivers gather from anywhere upstream, a hollow drains over its
//! lowest rim), which an endless world is not; a finite range's valleys come from [`Valleys`],
//! cut into the ground before the droplets.
//!
//! The rain tiles a finish window needs, and the earlier-phase tiles they rain after, are made
//! phase by phase, the tiles of a phase in parallel on rayon's pool. Tiles are kept in a
//! bounded cache. A thread that needs a tile another thread is making
//! waits for it, unless it is a worker of rayon's pool: a worker that waited could, while
//! waiting, run (steal) a job that needs a tile it is making itself, so it makes the tile too
//! (the same bytes) and keeps whichever was stored first.

use std::collections::{HashMap, HashSet, VecDeque};

use rayon::prelude::*;
use std::sync::{Arc, Condvar, Mutex};

use super::valleys::Valleys;
use super::JoinError;
use crate::config::{ErosionConfig, LayoutMap};
use crate::erosion::{exact_margin, rain_on_window, settle_and_slide, Climate, Inset};
use crate::grid::WorldGrid;
use crate::seed::{derive_seed, mix64};
use crate::world::World;

type TileKey = (i64, i64);

/// Planes of a ground block: heights, humidity, erodibility, soil, rain multiplier.
const GROUND_PLANES: usize = 5;

/// Which stage a cached tile belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Stage {
    /// A rain tile's heights over its window after its droplets.
    Rain,
    /// A finish tile's core, eroded.
    Finish,
    /// A block of `block x block` samples of un-eroded ground: heights, humidity, erodibility
    /// and soil, four planes one after another.
    Ground,
}

type Key = (Stage, i64, i64);

/// The exact part of a finish tile's window, eroded (its core and ring): its un-eroded and
/// eroded heights, [`TileWindow::size`] squared, row-major.
#[derive(Debug, Clone)]
pub struct TileWindow {
    window: Window,
    base: Vec<f32>,
    eroded: Vec<f32>,
}

impl TileWindow {
    /// The first lattice sample.
    #[must_use]
    pub fn first(&self) -> [i64; 2] {
        self.window.first
    }

    /// Samples along x and z.
    #[must_use]
    pub fn size(&self) -> [usize; 2] {
        self.window.size.map(|v| v as usize)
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

type Plane = Arc<Vec<f32>>;

/// A window after its settling and thermal steps: the un-eroded heights over the whole
/// window, and the eroded heights of the part the steps left (`stepped`, at the start of
/// `eroded`), of which `exact` is the whole world's.
struct Settled {
    window: Window,
    base: Vec<f32>,
    exact: Window,
    stepped: Window,
    eroded: Vec<f32>,
}

impl Settled {
    /// Copies the eroded heights of `region` (in the exact part) into `dst`, a plane laid over
    /// `to`.
    fn copy_eroded(&self, to: Window, dst: &mut [f32], region: Region) {
        debug_assert!(
            self.exact.holds(&region),
            "only the exact part is the world's"
        );
        self.stepped.copy(&self.eroded, to, dst, region);
    }
}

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

/// A rectangle of lattice samples: its first sample and its size along x and z.
#[derive(Debug, Clone, Copy)]
struct Window {
    first: [i64; 2],
    size: [i64; 2],
}

/// Samples of a window as ranges of lattice indices along x and z.
type Region = [std::ops::Range<i64>; 2];

impl Window {
    /// Whether the window holds every sample of `region`.
    fn holds(self, [xs, zs]: &Region) -> bool {
        xs.start >= self.first[0]
            && xs.end <= self.first[0] + self.size[0]
            && zs.start >= self.first[1]
            && zs.end <= self.first[1] + self.size[1]
    }

    /// Copies `region` (which both windows hold) from `src`, a plane laid over `self`, into
    /// `dst`, a plane laid over `to`, a row at a time.
    fn copy(self, src: &[f32], to: Window, dst: &mut [f32], [xs, zs]: Region) {
        let len = (xs.end - xs.start) as usize;
        for j in zs {
            let at = |w: Window| ((j - w.first[1]) * w.size[0] + xs.start - w.first[0]) as usize;
            let (from, into) = (at(self), at(to));
            dst[into..into + len].copy_from_slice(&src[from..from + len]);
        }
    }

    /// The window's samples `margin` or more inside its edges.
    fn inset(self, margin: i64) -> Window {
        Window {
            first: self.first.map(|v| v + margin),
            size: self.size.map(|v| v - 2 * margin),
        }
    }

    /// Every sample of the window, as ranges of lattice indices.
    fn region(self) -> Region {
        [0, 1].map(|a| self.first[a]..self.first[a] + self.size[a])
    }

    /// The samples both windows hold, as ranges of lattice indices along x and z.
    fn overlap(self, other: Window) -> Option<Region> {
        let along = |a: usize| {
            let lo = self.first[a].max(other.first[a]);
            let hi = (self.first[a] + self.size[a]).min(other.first[a] + other.size[a]);
            (lo < hi).then_some(lo..hi)
        };
        Some([along(0)?, along(1)?])
    }
}

/// Eroded tiles of one world, made on demand and kept in a bounded cache. One set of tiles can
/// serve many threads (it is `Sync`); [`ErosionTiles::shared`] owns its world, so worker
/// threads that outlive any one borrow can hold it in an `Arc`.
///
/// Each tile is eroded from its own window of the world, so an eroded sample is the same
/// whichever chunk or grid asks for it, in any order: eroded chunks join exactly.
///
/// # Example
///
/// ```
/// use landform::mesh::MeshOptions;
/// use landform::{Chunk, ChunkCoord, ErosionTiles, World, WorldConfig};
///
/// let world = World::new(&WorldConfig::preset("default")?)?;
/// let tiles = ErosionTiles::new(&world, 256, 16);   // 256-cell tiles, at most 16 cached
/// let at = ChunkCoord::new(0, 0);
/// let plain = Chunk::new(&world, at, &MeshOptions::default())?;
/// let eroded = Chunk::eroded(&world, at, &MeshOptions::default(), &tiles)?;
/// assert_ne!(plain.grid().heights(), eroded.grid().heights());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct ErosionTiles<'w> {
    world: WorldRef<'w>,
    /// The world's erosion settings in cells, the steps an endless world runs.
    settings: ErosionConfig,
    /// Finish tiles: side and apron, in cells; `exact`, the cells inside a window's edge from
    /// which its settled samples are the whole world's; `ring`, the samples around the core a
    /// finish tile keeps (exact too), so that a grid a little larger than a core (a chunk's
    /// apron of normals, its plants' margin) is served by one tile.
    tile: i64,
    apron: i64,
    exact: i64,
    ring: i64,
    /// Rain tiles: side, and the droplets' reach around the core.
    rain: i64,
    reach: i64,
    /// Ground blocks: side.
    block: i64,
    capacity: usize,
    rain_capacity: usize,
    cache: Mutex<Cache>,
    /// The fluvial change of a finite range, added to the un-eroded ground before the droplets
    /// (`tiles`); none for the endless explorer.
    valleys: Option<Arc<Valleys>>,
}

/// A cached tile: made, or being made by a thread that others may wait for.
#[derive(Debug)]
enum Slot {
    Ready(Plane),
    Making(Arc<Making>),
}

/// A tile being made; `done` turns true (and the condition is notified) when it is stored or
/// its maker failed.
#[derive(Debug, Default)]
struct Making {
    done: Mutex<bool>,
    ready: Condvar,
}

impl Making {
    fn finish(&self) {
        *self.done.lock().expect("tile lock") = true;
        self.ready.notify_all();
    }

    fn wait(&self) {
        let mut done = self.done.lock().expect("tile lock");
        while !*done {
            done = self.ready.wait(done).expect("tile lock");
        }
    }
}

#[derive(Debug, Default)]
struct Cache {
    slots: HashMap<Key, Slot>,
    /// Made tiles of each stage, oldest first.
    rain: VecDeque<Key>,
    finish: VecDeque<Key>,
    ground: VecDeque<Key>,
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
    /// Erosion tiles for `world` (its `[erosion]` settings) with finish tiles of `tile` cells
    /// (at least 16), keeping up to `capacity` of them and the rain tiles their windows need
    /// (as many as `capacity` tiles laid out as a square need).
    #[must_use]
    pub fn new(world: &'w World, tile: usize, capacity: usize) -> Self {
        Self::with_world(WorldRef::Borrowed(world), tile, capacity)
    }

    fn with_world(world: WorldRef<'w>, tile: usize, capacity: usize) -> Self {
        let config = world.config();
        let mut settings = config
            .erosion
            .resolved(config.cell)
            .expect("a validated config's erosion");
        settings.fluvial.enabled = false;
        settings.fill_pits = false;
        settings.fill_after = false;
        settings.breach_depth = 0.0;
        // What a window's edge changes travels as far as its steps reach.
        let exact = exact_margin(&settings) as i64;
        let ring = 8;
        let apron = exact + ring;
        let tile = tile.max(16) as i64;
        let reach = settings.reach() as i64;
        // The smallest rain tiles whose phases work (tiles of one phase, a tile apart, too far
        // apart to touch), so that few droplets fall beyond the finish windows that need them.
        let rain = ((2 * reach + 1) as u64).div_ceil(16) as i64 * 16;
        let block = settings.tile_size() as i64;
        let capacity = capacity.max(4);
        // Rain tiles are needed while the finish tiles within their reach are made: as many
        // as the finish windows of the tiles kept, laid out as a square, need with their
        // earlier-phase neighbours (a rain tile more each side).
        let square = (capacity as f64).sqrt().ceil() as i64 * tile;
        let rain_capacity = ((square + 2 * (apron + reach + rain)) / rain + 1).pow(2) as usize;
        Self {
            world,
            settings,
            tile,
            apron,
            exact,
            ring,
            rain,
            reach,
            block,
            capacity,
            rain_capacity,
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

    /// Samples a side of one finish tile's window.
    #[must_use]
    pub fn window(&self) -> usize {
        self.finish_window((0, 0)).size[0] as usize
    }

    /// Samples a side of the largest window one tile erodes (a finish or a rain tile's).
    #[must_use]
    pub fn largest_window(&self) -> usize {
        self.window().max(self.rain_window((0, 0)).size[0] as usize)
    }

    /// Bytes the cache holds when full: `capacity` finish cores, the rain windows kept with
    /// them and the ground blocks under those being made, f32 each sample.
    #[must_use]
    pub fn cache_bytes(&self) -> usize {
        let side = self.rain_window((0, 0)).size[0] as usize;
        let block = self.ground_planes() * (self.block * self.block) as usize;
        (self.capacity * self.tile_size().pow(2)
            + self.rain_capacity * side * side
            + self.ground_capacity() * block)
            * 4
    }

    /// Planes a ground block holds: [`GROUND_PLANES`], less the rain multiplier where every
    /// biome's `rainfall` is 1.
    fn ground_planes(&self) -> usize {
        if self.world.rains() {
            GROUND_PLANES
        } else {
            GROUND_PLANES - 1
        }
    }

    /// Ground blocks kept: enough for the windows being made, a quarter of the rain tiles'
    /// area.
    fn ground_capacity(&self) -> usize {
        (self.rain_capacity * (self.rain * self.rain) as usize
            / (4 * (self.block * self.block) as usize))
            .max(64)
    }

    /// Finish tile side in cells.
    #[must_use]
    pub fn tile_size(&self) -> usize {
        self.tile as usize
    }

    /// Rain tile side in cells.
    #[must_use]
    pub fn rain_tile_size(&self) -> usize {
        self.rain as usize
    }

    fn finish_window(&self, (tx, tz): TileKey) -> Window {
        Window {
            first: [tx * self.tile - self.apron, tz * self.tile - self.apron],
            size: [self.tile + 2 * self.apron + 1; 2],
        }
    }

    fn rain_window(&self, (tx, tz): TileKey) -> Window {
        Window {
            first: [tx * self.rain - self.reach, tz * self.rain - self.reach],
            size: [self.rain + 2 * self.reach + 1; 2],
        }
    }

    /// A rain tile's phase: the order in which neighbours rain.
    fn phase((tx, tz): TileKey) -> i64 {
        tx.rem_euclid(2) + 2 * tz.rem_euclid(2)
    }

    /// The tile `key` from the cache, made with `make` if it is not there.
    fn cached(
        &self,
        key: Key,
        make: impl FnOnce() -> Result<Plane, JoinError>,
    ) -> Result<Plane, JoinError> {
        let claim = loop {
            let mut cache = self.cache.lock().expect("cache lock");
            match cache.slots.get(&key) {
                Some(Slot::Ready(plane)) => return Ok(plane.clone()),
                Some(Slot::Making(making)) => {
                    if rayon::current_thread_index().is_some() {
                        break None;
                    }
                    let making = making.clone();
                    drop(cache);
                    making.wait();
                }
                None => {
                    let making = Arc::new(Making::default());
                    cache.slots.insert(key, Slot::Making(making.clone()));
                    break Some(making);
                }
            }
        };
        let made = make();
        let mut cache = self.cache.lock().expect("cache lock");
        let stored = match &made {
            Ok(plane) => match cache.slots.get(&key) {
                Some(Slot::Ready(first)) => first.clone(),
                _ => {
                    cache.slots.insert(key, Slot::Ready(plane.clone()));
                    let (order, capacity) = match key.0 {
                        Stage::Rain => (&mut cache.rain, self.rain_capacity),
                        Stage::Finish => (&mut cache.finish, self.capacity),
                        Stage::Ground => (&mut cache.ground, self.ground_capacity()),
                    };
                    order.push_back(key);
                    let old: Vec<Key> = (capacity..order.len())
                        .filter_map(|_| order.pop_front())
                        .collect();
                    for k in old {
                        cache.slots.remove(&k);
                    }
                    plane.clone()
                }
            },
            Err(_) => {
                if claim.is_some() {
                    cache.slots.remove(&key);
                }
                drop(cache);
                if let Some(making) = claim {
                    making.finish();
                }
                return made;
            }
        };
        drop(cache);
        if let Some(making) = claim {
            making.finish();
        }
        Ok(stored)
    }

    /// The tile `key` if the cache holds it made.
    fn ready(&self, key: Key) -> Option<Plane> {
        match self.cache.lock().expect("cache lock").slots.get(&key) {
            Some(Slot::Ready(plane)) => Some(plane.clone()),
            _ => None,
        }
    }

    /// Ground block `key`: `block x block` samples from `key * block`, the un-eroded heights
    /// with the valleys cut, the humidity, erodibility, soil and (where a biome's `rainfall`
    /// is not 1) rain multiplier, one plane after another.
    fn ground_block(&self, key: TileKey) -> Result<Plane, JoinError> {
        self.cached((Stage::Ground, key.0, key.1), || {
            let d = self.block as usize;
            let first = [key.0 * self.block, key.1 * self.block];
            let mut grid = self
                .world
                .generate_lattice(first, self.world.config().cell, d, d)?;
            if let Some(v) = &self.valleys {
                v.apply(grid.heights_mut(), first, d);
            }
            let mut planes = Vec::with_capacity(self.ground_planes() * d * d);
            planes.extend_from_slice(grid.heights());
            planes.extend_from_slice(&grid.layout()[LayoutMap::Humidity.index()]);
            planes.extend_from_slice(&self.world.erodibility(&grid));
            planes.extend_from_slice(&self.world.soil(&grid, self.settings.soil_depth));
            if self.world.rains() {
                planes.extend_from_slice(&self.world.rain(&grid));
            }
            Ok(Arc::new(planes))
        })
    }

    /// The un-eroded ground over `window` from the ground blocks under it (each sample made
    /// once, however many windows hold it): heights (the valleys cut), humidity, erodibility,
    /// soil and rain multiplier (empty where the blocks hold none).
    fn ground(&self, window: Window) -> Result<[Vec<f32>; GROUND_PLANES], JoinError> {
        let [w, h] = window.size.map(|v| v as usize);
        let d = self.block;
        // The rain plane only where the blocks hold one.
        let held = self.ground_planes();
        let mut out: [Vec<f32>; GROUND_PLANES] = std::array::from_fn(|k| {
            if k < held {
                vec![0.0; w * h]
            } else {
                Vec::new()
            }
        });
        let blocks = |a: usize| {
            window.first[a].div_euclid(d)..=(window.first[a] + window.size[a] - 1).div_euclid(d)
        };
        for bz in blocks(1) {
            for bx in blocks(0) {
                let block = Window {
                    first: [bx * d, bz * d],
                    size: [d, d],
                };
                let Some([xs, zs]) = window.overlap(block) else {
                    continue;
                };
                let planes = self.ground_block((bx, bz))?;
                for (from, o) in planes.chunks_exact((d * d) as usize).zip(&mut out) {
                    block.copy(from, window, o, [xs.clone(), zs.clone()]);
                }
            }
        }
        Ok(out)
    }

    /// Writes onto `heights` (the samples of `window`) the rained heights of the tiles in
    /// `tiles` over it, in order of phase: each sample ends as the output of the latest
    /// phase's tile whose window holds it.
    fn lay_rain(
        &self,
        heights: &mut [f32],
        window: Window,
        mut tiles: Vec<TileKey>,
    ) -> Result<(), JoinError> {
        tiles.sort_by_key(|&k| (Self::phase(k), k));
        for key in tiles {
            let from = self.rain_window(key);
            if let Some(region) = window.overlap(from) {
                from.copy(&self.rained(key)?, window, heights, region);
            }
        }
        Ok(())
    }

    /// The neighbours of rain tile `key` of earlier phases: the tiles it rains after.
    fn earlier(key: TileKey) -> impl Iterator<Item = TileKey> {
        (-1..=1)
            .flat_map(move |dz| (-1..=1).map(move |dx| (key.0 + dx, key.1 + dz)))
            .filter(move |&k| Self::phase(k) < Self::phase(key))
    }

    /// Makes the rain tiles `tiles` and every earlier-phase neighbour they rain after, phase
    /// by phase, the tiles of a phase in parallel (each tile's droplets run on one thread, so
    /// one tile at a time would leave the other cores idle).
    fn make_rain(&self, tiles: &[TileKey]) -> Result<(), JoinError> {
        let mut need: HashSet<TileKey> = tiles.iter().copied().collect();
        let mut todo: Vec<TileKey> = tiles.to_vec();
        while let Some(key) = todo.pop() {
            for k in Self::earlier(key) {
                if need.insert(k) {
                    todo.push(k);
                }
            }
        }
        for phase in 0..4 {
            let mut group: Vec<TileKey> = need
                .iter()
                .copied()
                .filter(|&k| Self::phase(k) == phase)
                .filter(|&k| self.ready((Stage::Rain, k.0, k.1)).is_none())
                .collect();
            group.sort_unstable();
            // One tile a task, as `erosion::erode`'s colours: tiles differ in cost.
            group
                .par_iter()
                .with_max_len(1)
                .try_for_each(|&k| self.rained(k).map(|_| ()))?;
        }
        Ok(())
    }

    /// Rain tile `key`'s heights over its window after its droplets.
    fn rained(&self, key: TileKey) -> Result<Plane, JoinError> {
        self.cached((Stage::Rain, key.0, key.1), || {
            let window = self.rain_window(key);
            let [mut heights, humidity, erodibility, _, rain] = self.ground(window)?;
            self.lay_rain(&mut heights, window, Self::earlier(key).collect())?;
            let config = self.world.config();
            let seed = mix64(
                derive_seed(config.seed, "erosion/rain-tiles")
                    ^ mix64(key.0 as u64 ^ mix64(key.1 as u64)),
            );
            let n = window.size[0] as usize;
            let core = self.reach as usize;
            rain_on_window(
                &mut heights,
                erodibility,
                (Some(&humidity), self.world.rains().then_some(&rain[..])),
                (n, n),
                ((core, core), (self.rain as usize, self.rain as usize)),
                &self.settings,
                config.sea_level,
                seed,
            );
            Ok(Arc::new(heights))
        })
    }

    /// Finish tile `key`'s window: un-eroded, rained, settled and slid.
    fn finished(&self, key: TileKey) -> Result<Settled, JoinError> {
        self.settled(self.finish_window(key), Inset::Shrinking)
    }

    /// `window` un-eroded, rained, settled and slid; its part `exact` inside its edges is the
    /// whole world's to the bit. [`Inset::Shrinking`] runs each step on the part of the window
    /// a step's reach inside the last one's, so a window's steps cost about what every step on
    /// a window half its apron wider would.
    fn settled(&self, window: Window, inset: Inset) -> Result<Settled, JoinError> {
        let [base, _, _, soil, _] = self.ground(window)?;
        let mut heights = base.clone();
        let span = |a: usize| {
            let lo = -((self.rain + self.reach - window.first[a]).div_euclid(self.rain));
            let hi = (window.first[a] + window.size[a] - 1 + self.reach).div_euclid(self.rain);
            lo..=hi
        };
        let tiles: Vec<TileKey> = span(1).flat_map(|z| span(0).map(move |x| (x, z))).collect();
        self.make_rain(&tiles)?;
        self.lay_rain(&mut heights, window, tiles)?;
        let [w, h] = window.size.map(|v| v as usize);
        let climate = Climate {
            soil: Some(&soil),
            sea_level: self.world.config().sea_level,
            ..Climate::default()
        };
        let left = settle_and_slide(
            &mut heights,
            &base,
            (w, h),
            self.world.config().cell,
            &self.settings,
            &climate,
            inset,
        );
        Ok(Settled {
            window,
            base,
            exact: window.inset(self.exact),
            stepped: Window {
                first: window.first.map(|v| v + left.offset as i64),
                size: [left.width as i64, left.height as i64],
            },
            eroded: heights,
        })
    }

    /// Finish tile `key`'s core and ring eroded: `tile + 2 ring` samples a side from `ring`
    /// before the core's first, row-major.
    fn core(&self, key: TileKey) -> Result<Plane, JoinError> {
        self.cached((Stage::Finish, key.0, key.1), || {
            // The window's exact part holds the core and ring (its apron is exact + ring).
            let kept = self.kept(key);
            let mut core = vec![0.0; (kept.size[0] * kept.size[1]) as usize];
            self.finished(key)?
                .copy_eroded(kept, &mut core, kept.region());
            Ok(Arc::new(core))
        })
    }

    /// Samples a side of a finish tile's core and ring.
    fn core_side(&self) -> i64 {
        self.tile + 2 * self.ring
    }

    /// Finish tile `key`'s core and ring as a window.
    fn kept(&self, (tx, tz): TileKey) -> Window {
        Window {
            first: [tx * self.tile - self.ring, tz * self.tile - self.ring],
            size: [self.core_side(); 2],
        }
    }

    /// Finish tile `key`'s window eroded on its own, made anew (not from the cache of finish
    /// tiles) the plain way: every settling and thermal step on the whole window, as one field
    /// is eroded. Its exact part is what the cached tiles, which step only what is still
    /// exact, must give to the bit.
    ///
    /// # Errors
    /// If the tile lies beyond the supported coordinates.
    pub fn tile_window(&self, key: TileKey) -> Result<TileWindow, JoinError> {
        let s = self.settled(self.finish_window(key), Inset::Whole)?;
        let exact = s.exact;
        let cut = |from: Window, plane: &[f32]| {
            let mut part = vec![0.0; (exact.size[0] * exact.size[1]) as usize];
            from.copy(plane, exact, &mut part, exact.region());
            part
        };
        Ok(TileWindow {
            window: exact,
            base: cut(s.window, &s.base),
            eroded: cut(s.stepped, &s.eroded),
        })
    }

    /// The tile whose core holds lattice sample `(i, j)`.
    #[must_use]
    pub fn tile_of(&self, i: i64, j: i64) -> (i64, i64) {
        (i.div_euclid(self.tile), j.div_euclid(self.tile))
    }

    /// Erodes `grid`, a grid on the world lattice starting at sample `first`, in place: each
    /// sample takes its finish tile's eroded height (the valleys, if any, included).
    ///
    /// # Errors
    /// If the grid lies beyond the supported coordinates.
    pub fn erode_grid(&self, grid: &mut WorldGrid, first: [i64; 2]) -> Result<(), JoinError> {
        let (w, h) = (grid.region().width() as i64, grid.region().height() as i64);
        if w == 0 || h == 0 {
            return Ok(());
        }
        let t = self.tile;
        let span = |a: i64, len: i64| a.div_euclid(t)..=(a + len - 1).div_euclid(t);
        let area = Window {
            first,
            size: [w, h],
        };
        // Each sample from one tile: its own core's, or a neighbour's ring where that tile is
        // made or will be made for this grid anyway (the same bits either way).
        let parts: Vec<(TileKey, Region)> = span(first[1], h)
            .flat_map(|tz| span(first[0], w).map(move |tx| (tx, tz)))
            .filter_map(|key| {
                let core = Window {
                    first: [key.0 * t, key.1 * t],
                    size: [t, t],
                };
                area.overlap(core).map(|r| (key, r))
            })
            .collect();
        let large = |[xs, zs]: &Region| 4 * (xs.end - xs.start) * (zs.end - zs.start) >= t * t;
        let heights = grid.heights_mut();
        for (key, region) in &parts {
            let ready = |k: TileKey| self.ready((Stage::Finish, k.0, k.1));
            // A made tile that holds the region, else one this grid makes anyway (a tile with
            // a large part of the grid in its core, the region's own among them when large).
            let made = std::iter::once(*key)
                .chain(parts.iter().map(|p| p.0))
                .filter(|&k| self.kept(k).holds(region))
                .find_map(|k| ready(k).map(|plane| (k, plane)));
            let source = match made {
                Some(made) => Some(made),
                None => match parts
                    .iter()
                    .find(|p| large(&p.1) && self.kept(p.0).holds(region))
                {
                    Some(&(k, _)) => Some((k, self.core(k)?)),
                    None => None,
                },
            };
            match source {
                Some((k, plane)) => self.kept(k).copy(&plane, area, heights, region.clone()),
                None => {
                    // A sliver of a tile nobody made (a grid's edge): settle the sliver and the
                    // cells around it from which it is exact, not the whole tile.
                    let a = self.exact;
                    let [xs, zs] = region;
                    let window = Window {
                        first: [xs.start - a, zs.start - a],
                        size: [xs.end - xs.start + 2 * a, zs.end - zs.start + 2 * a],
                    };
                    self.settled(window, Inset::Shrinking)?.copy_eroded(
                        area,
                        heights,
                        region.clone(),
                    );
                }
            }
        }
        Ok(())
    }
}
