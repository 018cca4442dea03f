//! Makes a row of chunks with their meshes on one thread and prints the time per chunk.
//!
//! `cargo run --release -p landform --example chunks [COUNT]`

#[path = "common/mod.rs"]
mod common;

use std::time::Instant;

use landform::mesh::MeshOptions;
use landform::{Chunk, ChunkCoord, World, WorldConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let count: i32 = common::first_arg(200)?;
    let world = World::new(&WorldConfig::preset("default")?)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let start = Instant::now();
    pool.install(|| -> Result<(), landform::JoinError> {
        for k in 0..count {
            std::hint::black_box(Chunk::new(
                &world,
                ChunkCoord::new(k, 3),
                &MeshOptions::default(),
            )?);
        }
        Ok(())
    })?;
    let t = start.elapsed().as_secs_f64();
    println!(
        "{count} chunks of {} cells: {:.3} ms per chunk on one thread",
        world.chunk_size(),
        t * 1e3 / f64::from(count)
    );
    Ok(())
}
