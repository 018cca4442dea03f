//! `landform bench` and the kernels the criterion benchmarks share: Landform's fBm grid against
//! the `noise` and `libnoise` crates on the same grid (with the `peers` feature, see
//! `peers.rs`), and the default world per point.
//!
//! The grid: `size x size` points one unit apart, fBm of 8 octaves, persistence 0.5,
//! lacunarity 2, first-octave frequency 1/256 per unit (so the 8th octave has half a lattice
//! cell per sample), one thread.

use std::time::Instant;

use landform::noise::{Fbm, FbmGrid, NoiseSettings, RowScratch};
use landform::simd::Kernel;
use landform::{Region, World, WorldConfig};

use crate::args::BenchArgs;
use crate::Failure;

/// The noise settings of the comparison.
#[must_use]
pub fn bench_settings() -> NoiseSettings {
    NoiseSettings {
        seed: 1,
        octaves: 8,
        persistence: 0.5,
        lacunarity: 2.0,
        scale: 256.0,
        offset: [0.0, 0.0],
    }
}

/// Landform's fBm over the grid with `kernel` through [`FbmGrid`] (columns prepared once per
/// grid, lattice rows once per lattice row), one thread; returns the checksum of the values.
#[must_use]
pub fn landform_grid(size: usize, kernel: Kernel) -> f64 {
    let fbm = Fbm::new(&bench_settings(), 0);
    let xs: Vec<f64> = (0..size).map(|c| c as f64).collect();
    let mut grid = FbmGrid::new(&fbm, &xs, kernel);
    let mut row = vec![0.0f32; size];
    let mut sum = 0.0f64;
    for r in 0..size {
        grid.sample_row(0..size, r as f64, &mut row);
        sum += checksum(&row);
    }
    sum
}

/// The sum of a row's values, so that no contender's work can be optimised away, in eight
/// running sums: one running sum is a chain of dependent additions that costs about a
/// nanosecond a sample, more than a vectorised octave of noise.
fn checksum(row: &[f32]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let chunks = row.chunks_exact(8);
    let rest: f64 = chunks.remainder().iter().map(|&v| f64::from(v)).sum();
    for chunk in chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            *lane += f64::from(v);
        }
    }
    lanes.iter().sum::<f64>() + rest
}

/// [`landform_grid`] row by row through [`Fbm::sample_row`] (each row on its own), the same
/// checksum.
#[must_use]
pub fn landform_rows(size: usize, kernel: Kernel) -> f64 {
    let fbm = Fbm::new(&bench_settings(), 0);
    let mut scratch = RowScratch::new(kernel);
    let xs: Vec<f64> = (0..size).map(|c| c as f64).collect();
    let mut row = vec![0.0f32; size];
    let mut sum = 0.0f64;
    for r in 0..size {
        fbm.sample_row(&xs, r as f64, &mut row, &mut scratch);
        sum += checksum(&row);
    }
    sum
}

/// The default world over `size x size` samples at its own cell size, on the rayon pool.
///
/// # Panics
/// Never for the embedded default preset.
#[must_use]
pub fn default_world_grid(world: &World, size: usize) -> f32 {
    let region = Region::new([0.0, 0.0], world.config().cell, size, size).expect("valid region");
    let grid = world.generate(&region);
    grid.heights()[grid.heights().len() / 2]
}

/// The default world's heights at `size x size`, for the erosion benchmark.
///
/// # Panics
/// Never for the embedded default preset.
#[must_use]
pub fn erosion_field(size: usize) -> (WorldConfig, landform::HeightField) {
    let config = WorldConfig::preset("default").expect("embedded preset");
    let world = World::new(&config).expect("valid preset");
    let region = Region::new([0.0, 0.0], config.cell, size, size).expect("valid region");
    let grid = world.generate(&region);
    let field =
        landform::HeightField::new(region, grid.heights().to_vec()).expect("one height a sample");
    (config, field)
}

/// Landform's hydraulic erosion (no thermal) of `droplets` droplets on `field`, all cores.
///
/// # Panics
/// Never for valid settings.
pub fn landform_erosion(field: &landform::HeightField, config: &WorldConfig, droplets: u64) -> f32 {
    let mut f = field.clone();
    let mut settings = landform::ErosionConfig {
        droplets: Some(droplets),
        thermal_iterations: 0,
        settle_iterations: 0,
        fill_after: false,
        breach_depth: 0.0,
        ..config.erosion.clone()
    };
    settings.fluvial.enabled = false;
    landform::erosion::erode(&mut f, &settings, 1, &Default::default(), &|_| {})
        .expect("valid settings");
    f.data()[f.data().len() / 2]
}

/// Landform's fluvial pass alone (the config's `[erosion.fluvial]`: averaging onto its grid,
/// the solver, the change carried back) on `field`.
///
/// # Panics
/// Never for valid settings.
pub fn landform_fluvial(field: &landform::HeightField, config: &WorldConfig) -> f32 {
    let mut f = field.clone();
    let mut settings = landform::ErosionConfig {
        droplets: Some(0),
        thermal_iterations: 0,
        settle_iterations: 0,
        fill_after: false,
        breach_depth: 0.0,
        ..config.erosion.clone()
    };
    settings.fluvial.enabled = true;
    landform::erosion::erode(&mut f, &settings, 1, &Default::default(), &|_| {})
        .expect("valid settings");
    f.data()[f.data().len() / 2]
}

/// The baseline port on the same field (heights in the algorithm's units, as Landform scales
/// them), one thread.
#[must_use]
pub fn baseline_erosion(
    baseline: &crate::erosion_baseline::LagueErosion,
    field: &landform::HeightField,
    config: &WorldConfig,
    droplets: u64,
) -> f32 {
    let unit = config.erosion.height_unit as f32;
    let mut map: Vec<f32> = field.data().iter().map(|h| h / unit).collect();
    baseline.erode(&mut map, droplets as usize, 1);
    map[map.len() / 2]
}

/// The default world's apron grid for a `size x size` mesh, and its biome colours.
///
/// # Panics
/// Never for the embedded default preset.
#[must_use]
pub fn mesh_grid(size: usize) -> (landform::WorldGrid, Vec<[u8; 3]>) {
    let config = WorldConfig::preset("default").expect("embedded preset");
    let world = World::new(&config).expect("valid preset");
    let region = Region::new([0.0, 0.0], config.cell, size, size).expect("valid region");
    let grid = world.generate(&region.grown(1).expect("inside the range"));
    let colours = config.biomes.iter().map(|b| b.color).collect();
    (grid, colours)
}

/// Builds the smooth, biome-coloured mesh of `grid` on the rayon pool.
///
/// # Panics
/// Never for a grid from [`mesh_grid`].
#[must_use]
pub fn build_mesh(grid: &landform::WorldGrid, colours: &[[u8; 3]]) -> landform::mesh::Mesh {
    landform::mesh::build_mesh(grid, colours, &landform::mesh::MeshOptions::default())
        .expect("valid grid")
}

/// (e) chunks: one 128-cell chunk with its mesh on one thread, and eroded chunks of a 16x16
/// area (seamless erosion tiles) against eroding that area as one field.
fn chunks(repeat: usize) {
    use landform::join::erosion_tiles::ErosionTiles;
    use landform::mesh::MeshOptions;
    use landform::{Chunk, ChunkCoord};
    use rayon::prelude::*;
    let config = WorldConfig::preset("default").expect("embedded preset");
    let world = World::new(&config).expect("valid preset");
    let options = MeshOptions::default();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let mut k = 0;
    let t_chunk = median_seconds(repeat.max(5) * 4, || {
        k += 1;
        one.install(|| {
            std::hint::black_box(
                Chunk::new(&world, ChunkCoord::new(k, 3), &options).expect("chunk"),
            )
        });
    });
    println!(
        "\n(e) one {0}-cell chunk ({1}x{1} samples) with its mesh, no erosion, one thread: {2:.2} ms",
        world.chunk_size(),
        world.chunk_size() + 1,
        t_chunk * 1e3
    );
    let side = 16;
    let threads = rayon::current_num_threads();
    let tiles = ErosionTiles::new(&world, crate::tiles::EROSION_TILE, 128);
    let coords: Vec<ChunkCoord> = (0..side)
        .flat_map(|z| (0..side).map(move |x| ChunkCoord::new(x, z)))
        .collect();
    let start = Instant::now();
    coords.par_iter().for_each(|&c| {
        std::hint::black_box(Chunk::eroded(&world, c, &options, &tiles).expect("chunk"));
    });
    let t_tiled = start.elapsed().as_secs_f64();
    let n = world.chunk_size() * side as usize + 1;
    let start = Instant::now();
    let mut grid = world
        .generate_lattice([0, 0], config.cell, n, n)
        .expect("valid region");
    // What the tiles run: the droplets, settling and thermal steps, without the finite field's
    // breach, fluvial pass and last filling.
    let mut droplets_only = config.clone();
    droplets_only.erosion.fill_after = false;
    droplets_only.erosion.breach_depth = 0.0;
    droplets_only.erosion.fluvial.enabled = false;
    World::new(&droplets_only)
        .expect("valid settings")
        .erode(&mut grid, &|_| {})
        .expect("valid settings");
    let t_whole = start.elapsed().as_secs_f64();
    println!(
        "    {side}x{side} eroded chunks ({threads} threads, erosion tiles of {} cells, cache {:.0} MB): {:.2} s, {:.1} ms per chunk; \
         the same {n}x{n} area eroded as one field: {:.2} s; ratio {:.2}",
        tiles.tile_size(),
        tiles.cache_bytes() as f64 / 1e6,
        t_tiled,
        t_tiled * 1e3 / coords.len() as f64,
        t_whole,
        t_tiled / t_whole
    );
}

fn median_seconds(repeat: usize, mut f: impl FnMut()) -> f64 {
    f(); // warm caches and lazily initialised state
    let mut t: Vec<f64> = (0..repeat.max(1))
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Runs `landform bench`.
///
/// # Errors
/// Bad arguments (exit code 2).
pub fn run(args: &BenchArgs) -> Result<(), Failure> {
    if args.size == 0 {
        return Err(Failure::input(anyhow::anyhow!("--size must be at least 1")));
    }
    let n = args.size;
    let samples = (n * n) as f64;
    println!(
        "(a) 2D fBm, 8 octaves, persistence 0.5, lacunarity 2, {n}x{n} grid, one thread; median of {}",
        args.repeat
    );
    println!("{:<28} {:>12} {:>10}", "contender", "Msamples/s", "ratio");
    let mut rows: Vec<(String, f64)> = Vec::new();
    #[cfg(feature = "peers")]
    {
        let t = median_seconds(args.repeat, || {
            std::hint::black_box(crate::peers::noise_rs_grid(n, &bench_settings()));
        });
        rows.push(("noise 0.9 Fbm<Perlin>".into(), samples / t / 1e6));
        let t = median_seconds(args.repeat, || {
            std::hint::black_box(crate::peers::libnoise_grid(n, &bench_settings()));
        });
        rows.push(("libnoise 1.2 improved fBm".into(), samples / t / 1e6));
    }
    let base_name = if cfg!(feature = "peers") {
        "libnoise"
    } else {
        "landform grid (scalar)"
    };
    for kernel in Kernel::available() {
        let t = median_seconds(args.repeat, || {
            std::hint::black_box(landform_grid(n, kernel));
        });
        rows.push((
            format!("landform grid ({})", kernel.name()),
            samples / t / 1e6,
        ));
        let t = median_seconds(args.repeat, || {
            std::hint::black_box(landform_rows(n, kernel));
        });
        rows.push((
            format!("landform rows ({})", kernel.name()),
            samples / t / 1e6,
        ));
    }
    let base = rows[if cfg!(feature = "peers") { 1 } else { 0 }].1;
    for (name, rate) in &rows {
        println!("{name:<28} {rate:>12.1} {:>9.2}x", rate / base);
    }
    println!("(ratio: against {base_name})");
    if !cfg!(feature = "peers") {
        println!(
            "(the peer libraries are not built in: `cargo run --release --features peers -- bench`)"
        );
    }

    let world = World::new(&WorldConfig::preset("default").map_err(Failure::other)?)
        .map_err(Failure::other)?;
    let threads = rayon::current_num_threads();
    // A world takes a few tens of milliseconds: the median of at least 15, as for the chunk
    // below, so that one slow run on a shared machine does not set the figure.
    let t = median_seconds(args.repeat.max(5) * 3, || {
        std::hint::black_box(default_world_grid(&world, n));
    });
    let ns = t * 1e9 / samples;
    println!(
        "\n(b) default world, {n}x{n} samples, {threads} threads: {:.1} ms, {ns:.1} ns per point, {:.1} ns per point per core",
        t * 1e3,
        ns * threads as f64
    );

    let droplets = (n * n) as u64;
    let (config, field) = erosion_field(n);
    // The port with the same brush as the config's droplets, side by side.
    let baseline = crate::erosion_baseline::LagueErosion::new(
        n,
        crate::erosion_baseline::LagueParams {
            radius: config.erosion.radius as _,
            ..Default::default()
        },
    );
    let repeat = args.repeat.min(3);
    let t_base = median_seconds(repeat, || {
        std::hint::black_box(baseline_erosion(&baseline, &field, &config, droplets));
    });
    let t_ours = median_seconds(repeat, || {
        std::hint::black_box(landform_erosion(&field, &config, droplets));
    });
    println!(
        "\n(c) hydraulic erosion, {droplets} droplets on {n}x{n}, brush radius {} cells; median of {repeat}",
        config.erosion.radius
    );
    println!("{:<44} {:>12} {:>8}", "contender", "droplets/s", "ratio");
    let base_rate = droplets as f64 / t_base;
    println!(
        "{:<44} {:>12.0} {:>7.2}x",
        "port of Erosion.cs (per-node brush, 1 thread)", base_rate, 1.0
    );
    let ours = droplets as f64 / t_ours;
    println!(
        "{:<44} {:>12.0} {:>7.2}x",
        format!("landform ({threads} threads)"),
        ours,
        ours / base_rate
    );

    // The fluvial pass on a field twice as wide, against one droplet a cell on the same field.
    let big = 2 * n;
    let (config, field) = erosion_field(big);
    let t_fluvial = median_seconds(repeat, || {
        std::hint::black_box(landform_fluvial(&field, &config));
    });
    let cells = (big * big) as u64;
    let t_drops = median_seconds(repeat.min(2), || {
        std::hint::black_box(landform_erosion(&field, &config, cells));
    });
    let f = &config.erosion.fluvial;
    println!(
        "\n(c2) fluvial pass on {big}x{big} ({} m grid, {} steps): {:.0} ms; \
         {cells} droplets on the same field ({threads} threads): {:.0} ms; ratio {:.2}",
        f.cell,
        f.steps,
        t_fluvial * 1e3,
        t_drops * 1e3,
        t_fluvial / t_drops
    );

    let m = n + 1;
    let (grid, colours) = mesh_grid(m);
    let t_mesh = median_seconds(args.repeat, || {
        std::hint::black_box(build_mesh(&grid, &colours));
    });
    let mesh = build_mesh(&grid, &colours);
    let path = std::env::temp_dir().join(format!("landform-bench-{}.glb", std::process::id()));
    let t_glb = median_seconds(args.repeat, || {
        landform_io::write_glb(&path, &mesh, "bench").expect("temporary file");
    });
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let _ = std::fs::remove_file(&path);
    println!(
        "\n(d) mesh of {m}x{m} samples ({threads} threads): {:.1} ms; GLB of {:.1} MB written in {:.1} ms, {:.0} MB/s",
        t_mesh * 1e3,
        bytes as f64 / 1e6,
        t_glb * 1e3,
        bytes as f64 / 1e6 / t_glb
    );
    chunks(args.repeat);
    uplift(args.repeat);
    Ok(())
}

/// (f) the uplift biomes' steady state: the solver alone on a 1024x1024 lattice of 32 m (the
/// `ranges` preset's settings, an uplift pattern of fBm in 0.35 to 1 times 700 m), against the
/// fluvial pass's stream-power solver run to its own 200 000 years on the same lattice.
fn uplift(repeat: usize) {
    use landform::erosion::fluvial::{stream_power, FluvialGrid, FluvialInputs};
    use landform::erosion::uplift::{steady_state, UpliftGrid, UpliftParams};
    let config = WorldConfig::preset("ranges").expect("embedded preset");
    let (n, cell) = (1024usize, config.uplift.cell);
    let fbm = Fbm::new(
        &NoiseSettings {
            octaves: 5,
            scale: 5000.0,
            ..NoiseSettings::default()
        },
        7,
    );
    let cells = n * n;
    let uplift: Vec<f64> = (0..cells)
        .map(|k| {
            let (x, z) = ((k % n) as f64 * cell, (k / n) as f64 * cell);
            700.0 * (0.35 + 0.65 * f64::from(fbm.sample(x, z)).clamp(0.0, 1.0))
        })
        .collect();
    let jitter: Vec<f64> = (0..cells as u64)
        .map(|k| landform::seed::unit_f64(landform::seed::mix64(k)) * 2.0 - 1.0)
        .collect();
    let (base, outlet) = (vec![0.0; cells], vec![false; cells]);
    let grid = UpliftGrid {
        w: n,
        h: n,
        cell,
        uplift: &uplift,
        base: &base,
        outlet: &outlet,
        jitter: &jitter,
    };
    let u = &config.uplift;
    let params = UpliftParams::new(u);
    let repeat = repeat.min(3);
    let t_steady = median_seconds(repeat, || {
        std::hint::black_box(steady_state(&grid, &params));
    });
    let top = steady_state(&grid, &params)
        .heights
        .iter()
        .copied()
        .fold(f64::MIN, f64::max);
    let t_fluvial = median_seconds(repeat.min(2), || {
        let mut g = FluvialGrid {
            w: n,
            h: n,
            cell,
            heights: uplift.clone(),
        };
        std::hint::black_box(stream_power(
            &mut g,
            &config.erosion.fluvial,
            &FluvialInputs::default(),
        ));
    });
    println!(
        "\n(f) uplift steady state of {n}x{n} nodes of {cell} m ({} rounds, one thread): \
         {:.2} s, highest {top:.0} m; the fluvial pass's solver on the same lattice \
         ({} steps): {:.2} s; ratio {:.2}",
        u.rounds,
        t_steady,
        config.erosion.fluvial.steps,
        t_fluvial,
        t_steady / t_fluvial
    );
}
