//! Compares the blending methods (issue 13, `docs/guide/src/borders.md`): for each world and method, the
//! border scores of `landform analyze` (every pair's blend zone and the junctions against the
//! rougher interior they join), the biome cores kept, the biomes' own looks on the cores every
//! method shares, and the cost of a grid sample and of a point.
//!
//! `cargo run --release -p landform --example blend_methods [SIZE]` (default 1024). Set
//! `BLEND=radius=600,relief=20` to override `[blend]` fields for every method.

#[path = "common/mod.rs"]
mod common;

use std::time::Instant;

use landform::analyze::{borders, laplacian, p99, slope_degrees, Borders, INTERIOR_WEIGHT};
use landform::config::BlendMethod;
use landform::seed::SplitMix64;
use landform::{HeightField, Region, World, WorldConfig, WorldGrid};

struct Measured {
    grid: WorldGrid,
    report: Borders,
    grid_ns: f64,
    point_ns: f64,
    sampler_ns: f64,
}

fn measure(config: &WorldConfig, region: &Region) -> Result<Measured, Box<dyn std::error::Error>> {
    let world = World::new(config)?;
    let start = Instant::now();
    let grid = world.generate(region);
    let threads = rayon::current_num_threads() as f64;
    let grid_ns = start.elapsed().as_secs_f64() * 1e9 * threads / grid.heights().len() as f64;
    let mut rng = SplitMix64::new(5);
    let points = 20_000;
    let start = Instant::now();
    let mut sink = 0.0f32;
    for _ in 0..points {
        sink += world.height_at(rng.next_f64() * 4096.0, rng.next_f64() * 4096.0);
    }
    let point_ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(points);
    // The same points through one sampler over the area (as scatter reads them).
    let sampler = world.sampler([0.0, 4096.0], [0.0, 4096.0]);
    let mut rng = SplitMix64::new(5);
    let start = Instant::now();
    for _ in 0..points {
        sink += sampler.height_at(rng.next_f64() * 4096.0, rng.next_f64() * 4096.0);
    }
    let sampler_ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(points);
    assert!(sink.is_finite());
    let (w, h) = (region.width(), region.height());
    let report = borders(grid.heights(), grid.weights(), w, h, region.cell());
    Ok(Measured {
        grid,
        report,
        grid_ns,
        point_ns,
        sampler_ns,
    })
}

/// The largest relative change of a biome interior's slope p99 and of its |Laplacian| p99
/// (signed: the one furthest from 0) against `base`'s interiors, each on its own method's cells.
fn interiors(m: &Measured, base: &Measured) -> (f32, f32) {
    let furthest = |a: f32, b: f32| if b.abs() > a.abs() { b } else { a };
    let mut worst = (0.0f32, 0.0f32);
    for (a, z) in m.report.interiors.iter().zip(&base.report.interiors) {
        if a.counts() && z.counts() {
            worst.0 = furthest(worst.0, a.slope_p99 / z.slope_p99 - 1.0);
            worst.1 = furthest(worst.1, a.laplacian_p99 / z.laplacian_p99 - 1.0);
        }
    }
    worst
}

/// The largest relative change (signed) of a biome core's slope p99 and of its |Laplacian| p99
/// against `base`, on the cells that are inside the biome under both.
fn looks(m: &Measured, base: &Measured, region: &Region) -> (f32, f32) {
    let (w, h, cell) = (region.width(), region.height(), region.cell());
    let field = |g: &WorldGrid| HeightField::new(*region, g.heights().to_vec()).expect("field");
    let (lap_m, lap_b) = (laplacian(&field(&m.grid)), laplacian(&field(&base.grid)));
    let (slope_m, slope_b) = (
        slope_degrees(m.grid.heights(), w, h, cell),
        slope_degrees(base.grid.heights(), w, h, cell),
    );
    let furthest = |a: f32, b: f32| if b.abs() > a.abs() { b } else { a };
    let mut worst = [0.0f32; 2];
    for b in 0..m.grid.weights().len() {
        let core: Vec<usize> = (0..w * h)
            .filter(|&i| {
                let (c, r) = (i % w, i / w);
                c > 0
                    && r > 0
                    && c + 1 < w
                    && r + 1 < h
                    && m.grid.weight(b)[i] >= INTERIOR_WEIGHT
                    && base.grid.weight(b)[i] >= INTERIOR_WEIGHT
            })
            .collect();
        if core.len() < landform::analyze::MIN_CLASS_CELLS {
            continue;
        }
        for (k, (a, z)) in [(&slope_m, &slope_b), (&lap_m, &lap_b)]
            .into_iter()
            .enumerate()
        {
            let (pa, pz) = (
                p99(core.iter().map(|&i| a[i]).collect()),
                p99(core.iter().map(|&i| z[i]).collect()),
            );
            if pz > 0.0 {
                worst[k] = furthest(worst[k], pa / pz - 1.0);
            }
        }
    }
    (worst[0], worst[1])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size: usize = common::first_arg(1024)?;
    let worlds: [(&str, &str, Option<u64>); 4] = [
        ("default", "default", None),
        ("default, seed 1", "default", Some(1)),
        ("default, seed 2", "default", Some(2)),
        ("islands", "islands", None),
    ];
    println!(
        "| world | method | worst pair: slope x / \\|Lap\\| x | junctions: slope x / \\|Lap\\| x \
         | zones meeting the goal | interior cells | interiors' slope / \\|Lap\\| p99 against \
         heights' | the same on the cores both share | ns per grid sample and core | ns per point, alone / through a sampler |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (label, preset, seed) in worlds {
        let mut config = WorldConfig::preset(preset)?;
        if let Some(seed) = seed {
            config.seed = seed;
        }
        if let Ok(overrides) = std::env::var("BLEND") {
            for kv in overrides.split(',') {
                let (k, v) = kv.split_once('=').ok_or("BLEND=key=value,...")?;
                match k {
                    "radius" => config.blend.radius = v.parse()?,
                    "relief" => config.blend.relief = v.parse()?,
                    "factor" => config.blend.factor = v.parse()?,
                    _ => return Err(format!("BLEND: unknown key {k}").into()),
                }
            }
        }
        let region = Region::new([0.0, 0.0], config.cell, size, size)?;
        let mut base: Option<Measured> = None;
        for method in BlendMethod::ALL {
            config.blend.method = method;
            let m = measure(&config, &region)?;
            let r = &m.report;
            // Zones scored against interiors; without interiors (every cell mixes biomes) the
            // scores are undefined and the zones' own slope p99 is printed instead.
            let counted: Vec<_> = r
                .pairs
                .iter()
                .filter(|p| p.zone.counts() && !p.slope_score.is_nan())
                .collect();
            let worst_slope = counted.iter().map(|p| p.slope_score).fold(0.0, f32::max);
            let worst_lap = counted
                .iter()
                .map(|p| p.laplacian_score)
                .fold(0.0, f32::max);
            let pairs = if counted.is_empty() {
                let steepest = r
                    .pairs
                    .iter()
                    .filter(|p| p.zone.counts())
                    .map(|p| p.zone.slope_p99)
                    .fold(f32::NAN, f32::max);
                if steepest.is_nan() {
                    "no interiors, no pair zones".to_string()
                } else {
                    format!("no interiors; zones' slope p99 {steepest:.1}°")
                }
            } else {
                format!("{worst_slope:.2} / {worst_lap:.2}")
            };
            let (junction, junction_ok) = r.junction.map_or(("-".into(), true), |j| {
                if j.slope_score.is_nan() {
                    (format!("slope p99 {:.1}°", j.zone.slope_p99), false)
                } else {
                    (
                        format!("{:.2} / {:.2}", j.slope_score, j.laplacian_score),
                        j.meets_goal(),
                    )
                }
            });
            let meeting = counted.iter().filter(|p| p.meets_goal()).count();
            let cores: usize = r.interiors.iter().map(|c| c.cells).sum();
            let (kept, against, look) = match &base {
                Some(b) if cores > 0 => {
                    let base_cores: usize = b.report.interiors.iter().map(|c| c.cells).sum();
                    let (s, l) = interiors(&m, b);
                    (
                        if base_cores > 0 {
                            format!("{:.0} %", 100.0 * cores as f64 / base_cores as f64)
                        } else {
                            "none".into()
                        },
                        format!("{:+.0} % / {:+.0} %", 100.0 * s, 100.0 * l),
                        {
                            let (s, l) = looks(&m, b, &region);
                            format!("{:+.0} % / {:+.0} %", 100.0 * s, 100.0 * l)
                        },
                    )
                }
                _ => (
                    if cores > 0 { "100 %" } else { "none" }.into(),
                    "-".into(),
                    "-".into(),
                ),
            };
            println!(
                "| {label} | {} | {pairs} | {junction} | {meeting} of \
                 {}{} | {kept} | {against} | {look} | {:.0} | {:.0} / {:.0} |",
                method.name(),
                counted.len(),
                if junction_ok { " and junctions" } else { "" },
                m.grid_ns,
                m.point_ns,
                m.sampler_ns
            );
            if base.is_none() {
                base = Some(m);
            }
        }
    }
    Ok(())
}
