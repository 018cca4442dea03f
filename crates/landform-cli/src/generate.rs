//! `landform generate`.

use std::io::IsTerminal;
use std::time::Instant;

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressStyle};
use landform::World;
use landform_io::{ErosionInfo, StageTime, WorldMetadata};

use crate::args::GenerateArgs;
use crate::world_files::{
    config_digest, water_of, write_erosion_files, write_water, write_world_files,
};
use crate::Failure;

/// A progress bar over `total` steps on stderr when it is a terminal; hidden otherwise.
#[must_use]
pub fn progress_bar(total: u64, what: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:40}] {pos}/{len} {per_sec} eta {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}

/// Bytes a sample erosion needs beside the grid (see [`run`]).
pub const EROSION_BYTES_PER_SAMPLE: usize = 24;

/// Bytes each node of the breach's grid (`erosion.breach_cell`) needs: its floor, heights,
/// copy and parent (f64 each) and its flags.
pub const BREACH_BYTES_PER_NODE: usize = 44;

/// Bytes a sample erosion with `config`'s settings needs beside the grid, at `cell` metres
/// between samples: where it breaches, its grid's nodes, shared by the samples under each (one
/// a sample on a field as coarse as the grid), and the biomes' depths (f32) where one sets its
/// own; the biomes' rain multiplier (f32) where one sets `rainfall`.
#[must_use]
pub fn erosion_bytes_per_sample(config: &landform::WorldConfig, cell: f64) -> usize {
    let breach = if config.breaches(config.erosion.breach_depth) {
        let step = (config.erosion.breach_cell / cell).max(1.0);
        let depths = if config.breach_varies() { 4 } else { 0 };
        depths + (BREACH_BYTES_PER_NODE as f64 / (step * step)).ceil() as usize
    } else {
        0
    };
    let rain = if config.rains() { 4 } else { 0 };
    EROSION_BYTES_PER_SAMPLE + breach + rain
}

/// Runs `landform generate`.
///
/// # Errors
/// Bad input (exit code 2) or a failed write (exit code 1); nothing is left in the target.
pub fn run(args: &GenerateArgs) -> Result<(), Failure> {
    let config = args.world.config()?;
    // Erosion adds a working copy of the heights, the heights before, the erosion and
    // deposition masks, the flow map and the erodibility plane: 24 bytes a sample (and the
    // breach's planes where it breaches); its lakes and rivers the water's routing.
    let erosion_bytes = if args.erosion {
        erosion_bytes_per_sample(&config, args.world.cell_of(&config))
            + crate::drainage::ROUTING_BYTES_PER_SAMPLE
    } else {
        0
    };
    let region = args.world.region_with(
        &config,
        crate::args::bytes_per_sample(config.biomes.len()) + erosion_bytes,
    )?;
    let world = World::new(&config).map_err(|e| Failure::input(anyhow!("config: {e}")))?;
    if args.erosion {
        crate::budget::check_erosion_budgets(&config.erosion, &region, args.world.force)?;
    }
    let out = args.output.create()?;

    let started = Instant::now();
    let bar = progress_bar(region.height() as u64, "rows");
    let mut grid = world.generate_with_progress(&region, &|n| bar.inc(n as u64));
    bar.finish_and_clear();
    let generated = started.elapsed().as_secs_f64();

    let mut timings = vec![StageTime {
        stage: "generate (layout, weights, blend)".into(),
        seconds: generated,
    }];
    let mut eroded = None;
    if args.erosion {
        let started = Instant::now();
        let droplets = config.erosion.droplet_count(region.len());
        let bar = progress_bar(droplets, "droplets");
        let maps = world
            .erode(&mut grid, &|n| bar.inc(n))
            .map_err(|e| Failure::input(anyhow!("{e}")))?;
        bar.finish_and_clear();
        let seconds = started.elapsed().as_secs_f64();
        timings.push(StageTime {
            stage: "erosion (hydraulic and thermal)".into(),
            seconds,
        });
        eroded = Some((maps, seconds));
    }

    let water = eroded.is_some().then(|| {
        let started = Instant::now();
        let water = water_of(grid.heights(), grid.region(), config.sea_level);
        timings.push(StageTime {
            stage: "water (lakes and rivers)".into(),
            seconds: started.elapsed().as_secs_f64(),
        });
        water
    });
    let depth = water.as_ref().map(|w| &w.depth[..]);
    let started = Instant::now();
    let written = write_world_files(&out, &config, depth, &grid).map_err(Failure::other)?;
    let encoded = started.elapsed().as_secs_f64();
    timings.push(StageTime {
        stage: "encode files".into(),
        seconds: encoded,
    });

    let mut files = written.files;
    let erosion = match &eroded {
        Some((maps, seconds)) => {
            let (erosion_max, deposition_max) =
                write_erosion_files(&out, &grid, maps, config.sea_level, &mut files)
                    .map_err(Failure::other)?;
            Some(ErosionInfo {
                droplets: maps.stats.droplets,
                droplets_per_second: maps.stats.droplets as f64 / seconds.max(1e-9),
                eroded_m3: maps.stats.eroded,
                deposited_m3: maps.stats.deposited,
                lost_m3: maps.stats.lost,
                erosion_mask_max_m: erosion_max,
                deposition_mask_max_m: deposition_max,
            })
        }
        None => None,
    };
    let water = match &water {
        Some(water) => {
            Some(write_water(&out, water, grid.region(), &mut files).map_err(Failure::other)?)
        }
        None => None,
    };
    files.push(("world.json".into(), "this file".into()));
    let meta = WorldMetadata {
        generator: format!("landform {}", env!("CARGO_PKG_VERSION")),
        seed: config.seed,
        config_digest: config_digest(&config),
        size: [region.width(), region.height()],
        cell: region.cell(),
        origin: region.origin(),
        height_range: written.range,
        height_step: written.range.step(),
        sea_level: config.sea_level,
        biomes: written.biomes,
        files,
        timings,
        erosion,
        water,
    };
    let total_seconds: f64 = meta.timings.iter().map(|t| t.seconds).sum();
    meta.write(&out.file("world.json"))
        .map_err(Failure::other)?;
    let target = out.commit().map_err(Failure::io)?;
    eprintln!(
        "wrote {}x{} samples ({:.0} m x {:.0} m, heights {:.1} to {:.1} m) to {} in {:.2} s",
        region.width(),
        region.height(),
        (region.width() - 1) as f64 * region.cell(),
        (region.height() - 1) as f64 * region.cell(),
        written.range.min,
        written.range.max,
        target.display(),
        total_seconds
    );
    if let Some((maps, seconds)) = &eroded {
        eprintln!(
            "eroded with {} droplets in {seconds:.2} s ({:.0} droplets/s)",
            maps.stats.droplets,
            maps.stats.droplets as f64 / seconds.max(1e-9)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The breach's grid is shared by the samples under each node: at the default 256 m grid
    /// a sample of 8 m carries a byte of it, one of 512 m (coarser than the grid) all 44; the
    /// biomes' depths are a plane only where a biome sets its own, the rain only where one
    /// sets `rainfall` (the default preset's desert does).
    #[test]
    fn erosion_memory_counts_what_the_breach_and_the_rain_allocate() {
        let mut config = landform::WorldConfig::preset("default").unwrap();
        let rain = 4;
        assert_eq!(erosion_bytes_per_sample(&config, 8.0), 24 + 1 + rain);
        assert_eq!(erosion_bytes_per_sample(&config, 512.0), 24 + 44 + rain);
        config.biomes[3].breach_depth = Some(10.0);
        assert_eq!(erosion_bytes_per_sample(&config, 8.0), 24 + 4 + 1 + rain);
        config.biomes[3].breach_depth = None;
        config.erosion.breach_depth = 0.0;
        assert_eq!(erosion_bytes_per_sample(&config, 8.0), 24 + rain);
        for b in &mut config.biomes {
            b.rainfall = 1.0;
        }
        assert_eq!(erosion_bytes_per_sample(&config, 8.0), 24);
    }
}
