//! Generates the default world at 1024x1024 and prints its height range and timing, side by
//! side with the same world blended by the first document's `heights` method (runs alternate,
//! so both see the same machine).
//!
//! `cargo run --release -p landform --example default_world [SIZE]`

#[path = "common/mod.rs"]
mod common;

use std::time::Instant;

use landform::config::BlendMethod;
use landform::{Region, World, WorldConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size: usize = common::first_arg(1024)?;
    let config = WorldConfig::preset("default")?;
    let mut heights = config.clone();
    heights.blend.method = BlendMethod::Heights;
    let worlds = [
        (config.blend.method.name(), World::new(&config)?),
        ("heights", World::new(&heights)?),
    ];
    let region = Region::new([0.0, 0.0], config.cell, size, size).expect("valid region");
    for _ in 0..5 {
        for (name, world) in &worlds {
            let start = Instant::now();
            let grid = world.generate(&region);
            let t = start.elapsed().as_secs_f64();
            let (lo, hi) = grid.height_range();
            println!(
                "{size}x{size} ({name}): heights {lo:.1}..{hi:.1} m, {:.1} ms, {:.1} ns/point",
                t * 1e3,
                t * 1e9 / region.len() as f64
            );
        }
    }
    Ok(())
}
