//! Endless terrain: chunks around the camera made on named worker threads (never on the render
//! thread), uploaded within a per-frame budget, replaced when their level of detail changes
//! and evicted past the view distance.
//!
//! Workers take jobs from one queue that the render thread replaces on every update with what
//! the view needs now, nearest first: a job the view no longer wants is dropped before any
//! worker starts it, so moving, switching colours or closing the window never waits behind a
//! backlog. With erosion on, a chunk first comes plain (fast) and is replaced when its erosion
//! tiles are done; every chunk carries its plants, scattered on the very ground it shows.

use std::collections::{BTreeMap, HashMap, HashSet, VecDeque};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use landform::join::ErosionTiles;
use landform::mesh::{ColorMode, HeightBands, MeshOptions, Shading};
use landform::scatter::Species;
use landform::{Chunk, ChunkCoord, World};

use crate::camera::{self, Camera};
use crate::ground::GroundLayers;
use crate::renderer::{Geometry, GpuMesh, Renderer, Scene};
use crate::vegetation::{ChunkPlants, SpeciesDraw, VegetationSettings};
use crate::water::WaterTiles;

/// Erosion tile side, cells (the CLI's `tiles` uses the same, so both erode alike).
pub const EROSION_TILE: usize = 256;

/// How far and how finely the world streams.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamSettings {
    /// Chunks whose centre lies within this many metres of the camera are loaded.
    pub view_distance: f64,
    /// Chunks within this distance get full detail; each doubling of the distance beyond halves
    /// the detail (one level of detail more), up to `max_lod`.
    pub full_detail_distance: f64,
    /// Coarsest level of detail (every `2^max_lod`-th sample).
    pub max_lod: u32,
    /// Chunk meshes uploaded per frame at most.
    pub uploads_per_frame: usize,
    /// Vertex colours.
    pub color_mode: ColorMode,
    /// Flat shading.
    pub flat: bool,
    /// Show the eroded world (each chunk first plain, then eroded).
    pub erosion: bool,
    /// Scatter plants on chunks of this level of detail or finer; `None`: no plants.
    pub plants_up_to_lod: Option<u32>,
}

impl Default for StreamSettings {
    fn default() -> Self {
        Self {
            view_distance: 4000.0,
            full_detail_distance: 700.0,
            max_lod: 4,
            uploads_per_frame: 4,
            color_mode: ColorMode::BiomeBlend,
            flat: false,
            erosion: false,
            plants_up_to_lod: Some(1),
        }
    }
}

/// What a job makes; equal keys make equal chunks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct JobKey {
    coord: ChunkCoord,
    lod: u32,
    eroded: bool,
    generation: u64,
}

/// One world as the workers make it: the world, its erosion tiles, species and ground layers.
/// Every job carries the state it was asked for, so an edited world swaps in without new
/// workers, and a job of the old world still in a worker's hands finishes on its own world.
struct WorldState {
    world: Arc<World>,
    tiles: ErosionTiles<'static>,
    species: Vec<Species>,
    ground: Arc<GroundLayers>,
    /// Rivers and lakes, routed on world-anchored water tiles.
    water: WaterTiles,
}

impl WorldState {
    fn new(world: Arc<World>, ground: Arc<GroundLayers>, settings: &StreamSettings) -> Self {
        // Enough finish tiles for the view and its neighbours, bounded: about 0.6 MB a finish
        // tile with its share of rain tiles (`ErosionTiles::cache_bytes`).
        let span = EROSION_TILE as f64 * world.config().cell;
        let across = (2.0 * settings.view_distance / span).ceil() as usize + 3;
        Self {
            tiles: ErosionTiles::shared(world.clone(), EROSION_TILE, (across * across).min(400)),
            species: world.species(),
            water: WaterTiles::of_world(world.clone()),
            world,
            ground,
        }
    }

    fn build(&self, job: &Job) -> Result<Built, String> {
        let world = &*self.world;
        let key = job.key;
        let tiles = key.eroded.then_some(&self.tiles);
        let chunk = if job.plants {
            Chunk::with_instances(world, key.coord, &job.options, tiles, &self.species)
        } else if let Some(tiles) = tiles {
            Chunk::eroded(world, key.coord, &job.options, tiles)
        } else {
            Chunk::new(world, key.coord, &job.options)
        }
        .map_err(|e| format!("chunk {:?}: {e}", key.coord))?;
        let mut geometry = Geometry::from(chunk.mesh());
        let first = key.coord.first_sample(world.chunk_size());
        self.ground.paint(
            &mut geometry.vertices,
            chunk.mesh(),
            chunk.grid(),
            first,
            world.config().cell,
        );
        crate::occlusion::bake(
            &mut geometry,
            world.config().cell,
            &crate::occlusion::world_lattice(world),
        );
        // Plants stand on dry ground: none under a river or a lake.
        let plants = job.plants.then(|| {
            let dry: Vec<_> = chunk
                .instances()
                .iter()
                .filter(|i| !self.water.is_wet(i.position[0], i.position[2]))
                .copied()
                .collect();
            ChunkPlants::new(geometry.origin, &dry, self.species.len())
        });
        // The chunk's rivers and lakes, over its cells.
        let n = world.chunk_size() as i64;
        let heights = chunk.grid().heights();
        let side = n + 1;
        let drawn = |x: i64, z: i64| {
            let (c, r) = (x - first[0], z - first[1]);
            ((0..side).contains(&c) && (0..side).contains(&r))
                .then(|| heights[(r * side + c) as usize])
        };
        let water = self.water.surface(
            (first[0], first[0] + n),
            (first[1], first[1] + n),
            geometry.origin,
            &drawn,
        );
        Ok(Built {
            geometry,
            plants,
            heights: chunk.grid().heights().to_vec(),
            water,
        })
    }
}

#[derive(Clone)]
struct Job {
    state: Arc<WorldState>,
    key: JobKey,
    options: MeshOptions,
    plants: bool,
    asked: Instant,
}

/// A built chunk: its geometry, plants and the heights of its `(n + 1)^2` samples.
struct Built {
    geometry: Geometry,
    plants: Option<ChunkPlants>,
    water: Option<Geometry>,
    heights: Vec<f32>,
}

struct Done {
    key: JobKey,
    result: Result<Built, String>,
    latency: Duration,
}

#[derive(Default)]
struct Queue {
    jobs: VecDeque<Job>,
    in_flight: HashSet<JobKey>,
    shutdown: bool,
}

/// The queue every worker takes from.
struct Shared {
    queue: Mutex<Queue>,
    wake: Condvar,
}

impl Shared {
    fn lock(&self) -> std::sync::MutexGuard<'_, Queue> {
        self.queue.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn work(&self, done: &Sender<Done>) {
        loop {
            let job = {
                let mut q = self.lock();
                loop {
                    if q.shutdown {
                        return;
                    }
                    if let Some(job) = q.jobs.pop_front() {
                        q.in_flight.insert(job.key);
                        break job;
                    }
                    q = self.wake.wait(q).unwrap_or_else(PoisonError::into_inner);
                }
            };
            // A panic building one chunk must not take the viewer down: report it and go on.
            let result =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job.state.build(&job)))
                    .unwrap_or_else(|_| Err(format!("chunk {:?}: worker panicked", job.key.coord)));
            self.lock().in_flight.remove(&job.key);
            let sent = done.send(Done {
                key: job.key,
                result,
                latency: job.asked.elapsed(),
            });
            if sent.is_err() {
                return;
            }
        }
    }
}

struct Loaded {
    lod: u32,
    eroded: bool,
    mesh: GpuMesh,
    plants: Option<ChunkPlants>,
    heights: Vec<f32>,
    /// Its rivers and lakes.
    water: Option<GpuMesh>,
}

/// Streams chunks of one world.
pub struct Streamer {
    state: Arc<WorldState>,
    shared: Arc<Shared>,
    done: Receiver<Done>,
    workers: Vec<JoinHandle<()>>,
    /// Ordered, so meshes draw in the same order every run and a frame's pixels repeat.
    loaded: BTreeMap<ChunkCoord, Loaded>,
    wanted: HashMap<ChunkCoord, u32>,
    failed: HashSet<(ChunkCoord, u32, bool)>,
    /// Loaded chunks drawn with old colours or shading, kept until their rebuild arrives.
    stale: HashSet<ChunkCoord>,
    settings: StreamSettings,
    generation: u64,
    /// Latencies (request to upload) of plain and of eroded chunks finished so far.
    latencies: Vec<Duration>,
    eroded_latencies: Vec<Duration>,
    errors: Vec<String>,
    /// Chunks uploaded since the generation last changed.
    fresh: usize,
}

impl std::fmt::Debug for Streamer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Streamer")
            .field("loaded", &self.loaded.len())
            .field("generation", &self.generation)
            .finish_non_exhaustive()
    }
}

impl Streamer {
    /// A streamer with `threads` workers (named `chunk-worker-N`), its ground layers from the
    /// world's biomes (procedural, or their `texture` files relative to the working folder);
    /// the renderer must draw with the same layers ([`Renderer::set_ground`]).
    #[must_use]
    pub fn new(world: Arc<World>, settings: StreamSettings, threads: usize) -> Self {
        let (ground, _) = GroundLayers::new(&world, None);
        Self::with_ground(world, settings, threads, Arc::new(ground))
    }

    /// A streamer painting vertices with the layers of `ground` (the renderer's).
    #[must_use]
    pub fn with_ground(
        world: Arc<World>,
        settings: StreamSettings,
        threads: usize,
        ground: Arc<GroundLayers>,
    ) -> Self {
        let state = Arc::new(WorldState::new(world, ground, &settings));
        let shared = Arc::new(Shared {
            queue: Mutex::new(Queue::default()),
            wake: Condvar::new(),
        });
        let (done_tx, done) = channel::<Done>();
        let workers = (0..threads.max(1))
            .map(|k| {
                let (shared, done_tx) = (shared.clone(), done_tx.clone());
                std::thread::Builder::new()
                    .name(format!("chunk-worker-{k}"))
                    .spawn(move || shared.work(&done_tx))
                    .expect("spawn a chunk worker")
            })
            .collect();
        Self {
            state,
            shared,
            done,
            workers,
            loaded: BTreeMap::new(),
            wanted: HashMap::new(),
            failed: HashSet::new(),
            stale: HashSet::new(),
            settings,
            generation: 0,
            latencies: Vec::new(),
            eroded_latencies: Vec::new(),
            errors: Vec::new(),
            fresh: 0,
        }
    }

    /// Streams `world` instead (an edited config): the chunks on screen stay drawn until their
    /// rebuild for the new world arrives, nearest first; every queued job of the old world is
    /// dropped at the next update, and one a worker holds finishes and is discarded.
    pub fn set_world(&mut self, world: Arc<World>, ground: Arc<GroundLayers>) {
        if world.chunk_size() != self.world().chunk_size()
            || world.config().cell != self.world().config().cell
        {
            // Chunks of another size cannot stand in for the new ones.
            self.loaded.clear();
        }
        self.state = Arc::new(WorldState::new(world, ground, &self.settings));
        self.generation += 1;
        self.fresh = 0;
        self.failed.clear();
        self.stale = self.loaded.keys().copied().collect();
        self.shared.lock().jobs.clear();
    }

    /// The generations (worlds and modes) of the jobs queued, and how many jobs of older
    /// generations workers still hold: after any burst of edits and an update, at most one
    /// generation is queued and at most one old job per worker is in flight.
    #[must_use]
    pub fn pending_generations(&self) -> (usize, usize) {
        let q = self.shared.lock();
        let queued: HashSet<u64> = q.jobs.iter().map(|j| j.key.generation).collect();
        let old = q
            .in_flight
            .iter()
            .filter(|k| k.generation != self.generation)
            .count();
        (queued.len(), old)
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> StreamSettings {
        self.settings
    }

    /// Changes the settings; a new colour mode, shading or plant range rebuilds every chunk
    /// (the old ones stay drawn until their rebuild arrives). Switching erosion rebuilds the
    /// chunks that show the other ground.
    pub fn set_settings(&mut self, settings: StreamSettings) {
        let remesh = settings.color_mode != self.settings.color_mode
            || settings.flat != self.settings.flat
            || settings.plants_up_to_lod != self.settings.plants_up_to_lod;
        self.settings = settings;
        if remesh {
            self.generation += 1;
            self.fresh = 0;
            self.failed.clear();
            self.stale = self.loaded.keys().copied().collect();
        }
    }

    /// The level of detail for a chunk whose centre is `distance` metres away.
    #[must_use]
    pub fn lod_for(&self, distance: f64) -> u32 {
        let s = &self.settings;
        let max = s
            .max_lod
            .min(self.world().chunk_size().trailing_zeros().saturating_sub(1));
        if distance <= s.full_detail_distance {
            0
        } else {
            ((distance / s.full_detail_distance).log2().floor() as u32 + 1).min(max)
        }
    }

    fn job(&self, coord: ChunkCoord, lod: u32, eroded: bool, now: Instant) -> Job {
        Job {
            state: self.state.clone(),
            key: JobKey {
                coord,
                lod,
                eroded,
                generation: self.generation,
            },
            options: MeshOptions {
                lod,
                color_mode: self.settings.color_mode,
                shading: if self.settings.flat {
                    Shading::Flat
                } else {
                    Shading::Smooth
                },
                skirts: true,
                bands: HeightBands::for_sea_level(self.state.world.config().sea_level),
                ..Default::default()
            },
            plants: self.settings.plants_up_to_lod.is_some_and(|l| lod <= l),
            asked: now,
        }
    }

    fn up_to_date(&self, coord: ChunkCoord, lod: u32) -> bool {
        self.loaded.get(&coord).is_some_and(|l| {
            l.lod == lod && l.eroded == self.settings.erosion && !self.stale.contains(&coord)
        })
    }

    /// Requests what the camera needs: every chunk within the view distance at its ring's level
    /// of detail, nearest first (with erosion on, every plain chunk before any eroded one).
    /// Chunks past the view distance are dropped, and so are queued jobs no longer wanted.
    pub fn update(&mut self, camera: &Camera) {
        let n = self.world().chunk_size();
        let cell = self.world().config().cell;
        let span = n as f64 * cell;
        let (cx, cz) = (camera.position.x, camera.position.z);
        let here = ChunkCoord::containing(cx, cz, n, cell);
        let reach = (self.settings.view_distance / span).ceil() as i32 + 1;
        let mut wanted = Vec::new();
        for dz in -reach..=reach {
            for dx in -reach..=reach {
                let coord = ChunkCoord::new(here.x + dx, here.z + dz);
                let centre = (
                    (f64::from(coord.x) + 0.5) * span,
                    (f64::from(coord.z) + 0.5) * span,
                );
                let d = ((centre.0 - cx).powi(2) + (centre.1 - cz).powi(2)).sqrt();
                if d <= self.settings.view_distance {
                    wanted.push((d, coord, self.lod_for(d)));
                }
            }
        }
        wanted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        self.wanted = wanted.iter().map(|&(_, c, l)| (c, l)).collect();
        let wanted_set = &self.wanted;
        self.loaded.retain(|c, _| wanted_set.contains_key(c));
        self.stale.retain(|c| wanted_set.contains_key(c));

        let now = Instant::now();
        let erosion = self.settings.erosion;
        let (mut first, mut then) = (Vec::new(), Vec::new());
        for &(_, coord, lod) in &wanted {
            if self.up_to_date(coord, lod) {
                continue;
            }
            let loaded = self.loaded.get(&coord);
            let plain_ok = loaded.is_some_and(|l| l.lod == lod && !self.stale.contains(&coord));
            if erosion && !loaded.is_some_and(|l| l.eroded) && !plain_ok {
                // Show the plain chunk first, then replace it with the eroded one.
                if !self.failed.contains(&(coord, lod, false)) {
                    first.push(self.job(coord, lod, false, now));
                }
                then.push(self.job(coord, lod, true, now));
            } else if erosion && !loaded.is_some_and(|l| l.eroded) {
                then.push(self.job(coord, lod, true, now));
            } else {
                first.push(self.job(coord, lod, erosion, now));
            }
        }
        let failed = &self.failed;
        let mut q = self.shared.lock();
        let in_flight = q.in_flight.clone();
        q.jobs = first
            .into_iter()
            .chain(then)
            .filter(|j| {
                !in_flight.contains(&j.key)
                    && !failed.contains(&(j.key.coord, j.key.lod, j.key.eroded))
            })
            .collect();
        drop(q);
        self.shared.wake.notify_all();
    }

    /// Whether a finished job still shows what the view wants.
    fn wanted_now(&self, key: &JobKey) -> bool {
        if key.generation != self.generation || self.wanted.get(&key.coord) != Some(&key.lod) {
            return false;
        }
        if key.eroded {
            return self.settings.erosion;
        }
        // A plain chunk, wanted with erosion off, or on while nothing eroded is shown yet.
        !self.settings.erosion || !self.loaded.get(&key.coord).is_some_and(|l| l.eroded)
    }

    /// Uploads up to the per-frame budget of finished chunks; returns how many.
    pub fn receive(&mut self, renderer: &Renderer) -> usize {
        let mut uploaded = 0;
        while uploaded < self.settings.uploads_per_frame {
            let Ok(done) = self.done.try_recv() else {
                break;
            };
            if !self.wanted_now(&done.key) {
                continue;
            }
            let key = done.key;
            match done.result {
                Ok(built) => {
                    self.loaded.insert(
                        key.coord,
                        Loaded {
                            lod: key.lod,
                            eroded: key.eroded,
                            mesh: renderer.upload_geometry(&built.geometry),
                            plants: built.plants,
                            heights: built.heights,
                            water: built.water.as_ref().map(|g| renderer.upload_geometry(g)),
                        },
                    );
                    if key.eroded == self.settings.erosion {
                        self.stale.remove(&key.coord);
                    }
                    if key.eroded {
                        self.eroded_latencies.push(done.latency);
                    } else {
                        self.latencies.push(done.latency);
                    }
                    uploaded += 1;
                    self.fresh += 1;
                }
                Err(e) => {
                    self.failed.insert((key.coord, key.lod, key.eroded));
                    self.errors.push(e);
                }
            }
        }
        uploaded
    }

    /// Whether everything wanted is loaded at its level of detail and ground (or failed).
    #[must_use]
    pub fn settled(&self) -> bool {
        let q = self.shared.lock();
        q.jobs.is_empty()
            && q.in_flight.is_empty()
            && self.wanted.iter().all(|(c, l)| {
                self.up_to_date(*c, *l) || self.failed.contains(&(*c, *l, self.settings.erosion))
            })
    }

    /// The meshes to draw.
    pub fn meshes(&self) -> impl Iterator<Item = &GpuMesh> {
        self.loaded.values().map(|l| &l.mesh)
    }

    /// The frame to draw: every loaded mesh and its plants.
    #[must_use]
    pub fn scene(&self, vegetation: VegetationSettings) -> Scene<'_> {
        Scene {
            meshes: self.meshes().collect(),
            plants: self
                .loaded
                .values()
                .filter_map(|l| l.plants.as_ref())
                .collect(),
            water: self
                .loaded
                .values()
                .filter_map(|l| l.water.as_ref())
                .collect(),
            vegetation,
        }
    }

    /// The level of the lake at world `(x, z)`, if there is one (the sea is the world's
    /// `sea_level`; rivers are waded).
    #[must_use]
    pub fn lake_level(&self, x: f64, z: f64) -> Option<f64> {
        self.state.water.lake_level_at(x, z)
    }

    /// Chunks loaded and jobs queued or in flight.
    #[must_use]
    pub fn counts(&self) -> (usize, usize) {
        let q = self.shared.lock();
        (self.loaded.len(), q.jobs.len() + q.in_flight.len())
    }

    /// Chunks uploaded since the world or the mode last changed (plain or eroded).
    #[must_use]
    pub fn fresh_uploads(&self) -> usize {
        self.fresh
    }

    /// The jobs waiting for a worker, in the order they will be taken: chunk, level of detail,
    /// eroded.
    #[must_use]
    pub fn queued(&self) -> Vec<(ChunkCoord, u32, bool)> {
        self.shared
            .lock()
            .jobs
            .iter()
            .map(|j| (j.key.coord, j.key.lod, j.key.eroded))
            .collect()
    }

    /// Chunks wanted, and how many of them show eroded ground.
    #[must_use]
    pub fn eroded_counts(&self) -> (usize, usize) {
        let eroded = self
            .wanted
            .keys()
            .filter(|c| self.loaded.get(c).is_some_and(|l| l.eroded))
            .count();
        (self.wanted.len(), eroded)
    }

    /// Request-to-upload latencies of plain chunks so far.
    #[must_use]
    pub fn latencies(&self) -> &[Duration] {
        &self.latencies
    }

    /// Request-to-upload latencies of eroded chunks so far.
    #[must_use]
    pub fn eroded_latencies(&self) -> &[Duration] {
        &self.eroded_latencies
    }

    /// Chunks that failed, with why.
    #[must_use]
    pub fn errors(&self) -> &[String] {
        &self.errors
    }

    /// The world streamed.
    #[must_use]
    pub fn world(&self) -> &World {
        &self.state.world
    }

    /// The height of the ground shown at `(x, z)`: bilinear between the samples of the loaded
    /// chunk there (eroded or not, as drawn), else the un-eroded world's.
    #[must_use]
    pub fn ground_height(&self, x: f64, z: f64) -> f64 {
        let n = self.world().chunk_size();
        let cell = self.world().config().cell;
        let coord = ChunkCoord::containing(x, z, n, cell);
        let Some(l) = self.loaded.get(&coord) else {
            return f64::from(self.world().height_at(x, z));
        };
        let [i0, j0] = coord.first_sample(n);
        let (gx, gz) = (x / cell - i0 as f64, z / cell - j0 as f64);
        let (c, r) = (
            (gx.floor() as usize).min(n - 1),
            (gz.floor() as usize).min(n - 1),
        );
        let (tx, tz) = (gx - c as f64, gz - r as f64);
        let h = |c: usize, r: usize| f64::from(l.heights[r * (n + 1) + c]);
        let top = h(c, r) + (h(c + 1, r) - h(c, r)) * tx;
        let bottom = h(c, r + 1) + (h(c + 1, r + 1) - h(c, r + 1)) * tx;
        top + (bottom - top) * tz
    }

    /// Plant instances held by loaded chunks.
    #[must_use]
    pub fn plant_count(&self) -> usize {
        self.loaded
            .values()
            .filter_map(|l| l.plants.as_ref())
            .map(ChunkPlants::len)
            .sum()
    }
}

impl Drop for Streamer {
    fn drop(&mut self) {
        // Drop the backlog and wake every worker: each finishes at most the job in its hands.
        {
            let mut q = self.shared.lock();
            q.jobs.clear();
            q.shutdown = true;
        }
        self.shared.wake.notify_all();
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// Where a walk starts near `start`: the nearest point where `allowed` holds and no plant of
/// the view but grass stands within its reach and [`camera::START_CLEARANCE`] (the instances
/// of the chunks around, made as the streamer makes them, eroded where `eroded`, each reaching
/// its model's footprint at its scale; `species_draws` in the world's species order). `start`
/// itself where no such point lies within [`camera::CLEAR_SEARCH`] (a forest too dense to
/// stand clear in).
///
/// # Errors
/// If a chunk around `start` cannot be made.
pub fn clear_of_plants(
    world: &World,
    eroded: bool,
    species_draws: &[SpeciesDraw],
    start: (f64, f64),
    allowed: impl Fn(f64, f64) -> bool,
) -> Result<(f64, f64), landform::join::JoinError> {
    // Grass is walked through: only the other species stand in the way.
    let reach: Vec<Option<f64>> = species_draws
        .iter()
        .map(|s| (!s.grass).then(|| f64::from(s.model.footprint())))
        .collect();
    let widest = reach.iter().flatten().copied().fold(0.0, f64::max);
    let margin = camera::CLEAR_SEARCH + widest + camera::START_CLEARANCE;
    let (n, cell) = (world.chunk_size(), world.config().cell);
    let lo = ChunkCoord::containing(start.0 - margin, start.1 - margin, n, cell);
    let hi = ChunkCoord::containing(start.0 + margin, start.1 + margin, n, cell);
    let tiles = eroded.then(|| ErosionTiles::new(world, EROSION_TILE, 16));
    let species = world.species();
    let options = MeshOptions::default();
    let mut obstacles = Vec::new();
    for cz in lo.z..=hi.z {
        for cx in lo.x..=hi.x {
            let coord = ChunkCoord::new(cx, cz);
            let chunk = Chunk::with_instances(world, coord, &options, tiles.as_ref(), &species)?;
            obstacles.extend(chunk.instances().iter().filter_map(|i| {
                let reach = reach.get(usize::from(i.species)).copied().flatten()?;
                Some(camera::Obstacle {
                    x: i.position[0],
                    z: i.position[2],
                    reach: reach * f64::from(i.scale),
                })
            }));
        }
    }
    Ok(camera::clear_spot(start, &obstacles, allowed).unwrap_or(start))
}
