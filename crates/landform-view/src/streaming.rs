//! Endless terrain: chunks around the camera made on named worker threads (never on the render
//! thread), uploaded within a per-frame budget, replaced when their level of detail changes
//! and evicted past the view distance.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use landform::mesh::{ColorMode, Mesh, MeshOptions, Shading};
use landform::{Chunk, ChunkCoord, World};

use crate::camera::Camera;
use crate::renderer::{GpuMesh, Renderer};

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
        }
    }
}

struct Job {
    coord: ChunkCoord,
    lod: u32,
    options: MeshOptions,
    generation: u64,
}

struct Done {
    coord: ChunkCoord,
    lod: u32,
    generation: u64,
    result: Result<Mesh, String>,
    latency: Duration,
}

struct Loaded {
    lod: u32,
    mesh: GpuMesh,
}

/// Streams chunks of one world.
pub struct Streamer {
    world: Arc<World>,
    jobs: Option<Sender<(Job, Instant)>>,
    done: Receiver<Done>,
    workers: Vec<JoinHandle<()>>,
    /// Ordered, so meshes draw in the same order every run and a frame's pixels repeat.
    loaded: BTreeMap<ChunkCoord, Loaded>,
    pending: HashMap<ChunkCoord, u32>,
    wanted: HashMap<ChunkCoord, u32>,
    failed: HashSet<(ChunkCoord, u32)>,
    /// Loaded chunks drawn with old colours or shading, kept until their rebuild arrives.
    stale: HashSet<ChunkCoord>,
    settings: StreamSettings,
    generation: u64,
    /// Latencies (request to upload) of chunks finished so far.
    latencies: Vec<Duration>,
    errors: Vec<String>,
}

impl std::fmt::Debug for Streamer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Streamer")
            .field("loaded", &self.loaded.len())
            .field("pending", &self.pending.len())
            .finish_non_exhaustive()
    }
}

impl Streamer {
    /// A streamer with `threads` workers (named `chunk-worker-N`).
    #[must_use]
    pub fn new(world: Arc<World>, settings: StreamSettings, threads: usize) -> Self {
        let (jobs, job_rx) = channel::<(Job, Instant)>();
        let (done_tx, done) = channel::<Done>();
        let job_rx = Arc::new(Mutex::new(job_rx));
        let workers = (0..threads.max(1))
            .map(|k| {
                let (world, job_rx, done_tx) = (world.clone(), job_rx.clone(), done_tx.clone());
                std::thread::Builder::new()
                    .name(format!("chunk-worker-{k}"))
                    .spawn(move || loop {
                        let next = job_rx.lock().map(|rx| rx.recv());
                        let Ok(Ok((job, asked))) = next else { return };
                        // A panic building one chunk must not take the viewer down: report it
                        // and go on with the next.
                        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                            Chunk::new(&world, job.coord, &job.options).map(|c| c.into_parts().1)
                        }));
                        let result = match result {
                            Ok(Ok(mesh)) => Ok(mesh),
                            Ok(Err(e)) => Err(format!("chunk {:?}: {e}", job.coord)),
                            Err(_) => Err(format!("chunk {:?}: worker panicked", job.coord)),
                        };
                        let sent = done_tx.send(Done {
                            coord: job.coord,
                            lod: job.lod,
                            generation: job.generation,
                            result,
                            latency: asked.elapsed(),
                        });
                        if sent.is_err() {
                            return;
                        }
                    })
                    .expect("spawn a chunk worker")
            })
            .collect();
        Self {
            world,
            jobs: Some(jobs),
            done,
            workers,
            loaded: BTreeMap::new(),
            pending: HashMap::new(),
            wanted: HashMap::new(),
            failed: HashSet::new(),
            stale: HashSet::new(),
            settings,
            generation: 0,
            latencies: Vec::new(),
            errors: Vec::new(),
        }
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> StreamSettings {
        self.settings
    }

    /// Changes the settings; a new colour mode or shading rebuilds every chunk.
    pub fn set_settings(&mut self, settings: StreamSettings) {
        let remesh =
            settings.color_mode != self.settings.color_mode || settings.flat != self.settings.flat;
        self.settings = settings;
        if remesh {
            self.generation += 1;
            self.pending.clear();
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
            .min(self.world.chunk_size().trailing_zeros().saturating_sub(1));
        if distance <= s.full_detail_distance {
            0
        } else {
            ((distance / s.full_detail_distance).log2().floor() as u32 + 1).min(max)
        }
    }

    /// Requests what the camera needs: every chunk within the view distance at its ring's level
    /// of detail, nearest first. Chunks past the view distance are dropped.
    pub fn update(&mut self, camera: &Camera) {
        let n = self.world.chunk_size();
        let cell = self.world.config().cell;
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
        self.pending.retain(|c, _| wanted_set.contains_key(c));
        let options = |lod| MeshOptions {
            lod,
            color_mode: self.settings.color_mode,
            shading: if self.settings.flat {
                Shading::Flat
            } else {
                Shading::Smooth
            },
            skirts: true,
            ..Default::default()
        };
        let Some(jobs) = &self.jobs else { return };
        for &(_, coord, lod) in &wanted {
            let current = self.loaded.get(&coord).map(|l| l.lod);
            let up_to_date = current == Some(lod) && self.generation_ok(coord);
            if up_to_date
                || self.pending.get(&coord) == Some(&lod)
                || self.failed.contains(&(coord, lod))
            {
                continue;
            }
            let job = Job {
                coord,
                lod,
                options: options(lod),
                generation: self.generation,
            };
            if jobs.send((job, Instant::now())).is_ok() {
                self.pending.insert(coord, lod);
            }
        }
    }

    fn generation_ok(&self, coord: ChunkCoord) -> bool {
        self.loaded
            .get(&coord)
            .is_some_and(|_| !self.stale.contains(&coord))
    }

    /// Uploads up to the per-frame budget of finished chunks; returns how many.
    pub fn receive(&mut self, renderer: &Renderer) -> usize {
        let mut uploaded = 0;
        while uploaded < self.settings.uploads_per_frame {
            let Ok(done) = self.done.try_recv() else {
                break;
            };
            if done.generation != self.generation
                || self.pending.get(&done.coord) != Some(&done.lod)
            {
                continue;
            }
            self.pending.remove(&done.coord);
            match done.result {
                Ok(mesh) => {
                    self.loaded.insert(
                        done.coord,
                        Loaded {
                            lod: done.lod,
                            mesh: renderer.upload(&mesh),
                        },
                    );
                    self.stale.remove(&done.coord);
                    self.latencies.push(done.latency);
                    uploaded += 1;
                }
                Err(e) => {
                    self.failed.insert((done.coord, done.lod));
                    self.errors.push(e);
                }
            }
        }
        uploaded
    }

    /// Whether everything wanted is loaded at its level of detail (or failed).
    #[must_use]
    pub fn settled(&self) -> bool {
        self.pending.is_empty()
            && self.wanted.iter().all(|(c, l)| {
                self.loaded
                    .get(c)
                    .is_some_and(|x| x.lod == *l && !self.stale.contains(c))
                    || self.failed.contains(&(*c, *l))
            })
    }

    /// The meshes to draw.
    pub fn meshes(&self) -> impl Iterator<Item = &GpuMesh> {
        self.loaded.values().map(|l| &l.mesh)
    }

    /// Chunks loaded and chunks on their way.
    #[must_use]
    pub fn counts(&self) -> (usize, usize) {
        (self.loaded.len(), self.pending.len())
    }

    /// Request-to-upload latencies so far.
    #[must_use]
    pub fn latencies(&self) -> &[Duration] {
        &self.latencies
    }

    /// Chunks that failed, with why.
    #[must_use]
    pub fn errors(&self) -> &[String] {
        &self.errors
    }

    /// The world streamed.
    #[must_use]
    pub fn world(&self) -> &World {
        &self.world
    }
}

impl Drop for Streamer {
    fn drop(&mut self) {
        // Closing the job channel ends the workers' loops.
        self.jobs = None;
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}
