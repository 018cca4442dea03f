//! Helpers every test module of the library shares.

use landform::{Chunk, ChunkCoord, World, WorldConfig};

/// The world of embedded preset `name`.
pub fn preset_world(name: &str) -> World {
    World::new(&WorldConfig::preset(name).expect("embedded preset")).expect("valid preset")
}

/// The default preset's world.
pub fn default_world() -> World {
    preset_world("default")
}

/// The default world with chunks of `chunk_size` cells and `thermal_iterations` thermal steps
/// (small chunks and little thermal erosion keep chunk tests fast).
pub fn chunk_world(chunk_size: u32, thermal_iterations: u32) -> World {
    let mut config = WorldConfig::preset("default").expect("embedded preset");
    config.chunk_size = chunk_size;
    config.erosion.thermal_iterations = thermal_iterations;
    World::new(&config).expect("valid config")
}

/// Every byte a chunk holds: its samples, its mesh's vertices and indices.
pub fn chunk_bytes(c: &Chunk) -> Vec<u8> {
    let mut b = Vec::new();
    for v in c
        .grid()
        .heights()
        .iter()
        .chain(c.grid().weights().iter().flatten())
    {
        b.extend_from_slice(&v.to_le_bytes());
    }
    for v in c.mesh().vertices() {
        for f in v.position.iter().chain(&v.normal).chain(&v.uv) {
            b.extend_from_slice(&f.to_le_bytes());
        }
        b.extend_from_slice(&v.color);
    }
    for i in c.mesh().indices() {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

/// The chunks at `order`, made by `make` in that order on a pool of `threads` threads, as
/// (coordinate, hash of every byte) sorted by coordinate.
pub fn chunk_hashes(
    order: &[(i32, i32)],
    threads: usize,
    make: impl Fn(ChunkCoord) -> Chunk + Sync,
) -> Vec<(ChunkCoord, u64)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let mut out: Vec<(ChunkCoord, u64)> = pool.install(|| {
        order
            .iter()
            .map(|&(x, z)| {
                let c = make(ChunkCoord::new(x, z));
                (c.coord(), landform::seed::fnv1a64(&chunk_bytes(&c)))
            })
            .collect()
    });
    out.sort();
    out
}
