//! Measures what erosion does to the default world (issue 14's table): |Laplacian| p99 per
//! biome interior (weight at least 0.99), pits (cells lower than all 8 neighbours) per km², and
//! D8 drainage (flow accumulation p99 on mountains, share of cells draining to the map edge).
//!
//! `cargo run --release -p landform --example erosion_metrics [SIZE]` (default 1024; `CONFIG=FILE`
//! for another world than the default preset, `EROSION=k=v,...` to override its `[erosion]`).

#[path = "common/mod.rs"]
mod common;

use landform::analyze::{d8, laplacian, p99, pits};
use landform::{HeightField, LayoutMap, Region, World, WorldConfig, WorldGrid};

fn report(label: &str, grid: &WorldGrid, world: &World) -> Result<(), Box<dyn std::error::Error>> {
    let field = HeightField::new(*grid.region(), grid.heights().to_vec())?;
    let (h, cell) = (field.data(), grid.region().cell() as f32);
    let lap = laplacian(&field);
    let pit = pits(&field);
    let (acc, edge) = d8(&field);
    println!("{label}:");
    for (b, biome) in world.biomes().iter().enumerate() {
        let inside: Vec<usize> = (0..h.len())
            .filter(|&i| grid.weight(b)[i] >= 0.99)
            .collect();
        let l = p99(inside.iter().map(|&i| lap[i]).collect());
        let p = inside.iter().filter(|&&i| pit[i]).count();
        let f = p99(inside.iter().map(|&i| acc[i] as f32).collect());
        println!(
            "  {:<10} {:>7} cells  |Laplacian| p99 {l:.4} 1/m  pits {p:>6}  D8 flow p99 {f:>6.0}",
            biome.name,
            inside.len()
        );
    }
    let km2 = (h.len() as f32) * cell * cell / 1e6;
    let all_pits = pit.iter().filter(|&&p| p).count();
    let to_edge = edge.iter().filter(|&&e| e).count() as f32 / h.len() as f32;
    println!(
        "  whole map: {:.0} pits per km2, {to_edge:.3} of cells drain to the edge; humidity mean {:.3}",
        all_pits as f32 / km2,
        grid.layout()[LayoutMap::Humidity.index()].iter().sum::<f32>() / h.len() as f32
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size: usize = common::first_arg(1024)?;
    // `CONFIG=world.toml` measures that world in place of the default preset.
    let mut config = match std::env::var("CONFIG") {
        Ok(path) => WorldConfig::from_toml_str(&std::fs::read_to_string(path)?)?,
        Err(_) => WorldConfig::preset("default")?,
    };
    // Experiments: `EROSION=min_slope=0,radius=2,fluvial.k=1e-5` overrides [erosion] fields
    // (`fluvial.` ones in [erosion.fluvial], which the first of them turns on).
    if let Ok(overrides) = std::env::var("EROSION") {
        let mut table = toml::Table::try_from(&config.erosion)?;
        for kv in overrides.split(',') {
            let (k, v) = kv.split_once('=').ok_or("EROSION=key=value,...")?;
            let value = format!("v = {v}")
                .parse::<toml::Table>()
                .ok()
                .and_then(|mut t| t.remove("v"))
                .unwrap_or_else(|| v.into());
            match k.split_once('.') {
                Some((outer, inner)) => {
                    table
                        .entry(outer)
                        .or_insert_with(|| toml::Table::new().into())
                        .as_table_mut()
                        .ok_or("not a table")?
                        .insert(inner.into(), value);
                }
                None => {
                    table.insert(k.into(), value);
                }
            }
        }
        config.erosion = table.try_into()?;
    }
    let world = World::new(&config)?;
    let region = Region::new([0.0, 0.0], config.cell, size, size)?;
    let mut grid = world.generate(&region);
    report("un-eroded", &grid, &world)?;
    world.erode(&mut grid, &|_| {})?;
    report("eroded", &grid, &world)?;
    Ok(())
}
