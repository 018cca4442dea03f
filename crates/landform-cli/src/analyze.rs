//! `landform analyze`: how a config's biome borders behave, in numbers and a picture.

use std::path::Path;

use anyhow::anyhow;
use landform::analyze::{borders, largest_step, BorderClass, Borders};
use landform::World;
use serde_json::json;

use crate::args::AnalyzeArgs;
use crate::Failure;

/// Samples along each row the continuity check reads, and the step between two readings.
const CONTINUITY_SAMPLES: usize = 2000;
const CONTINUITY_STEP_M: f64 = 1e-3;

/// Runs `landform analyze`.
///
/// # Errors
/// Bad input (exit code 2) or a failed write (exit code 1).
pub fn run(args: &AnalyzeArgs) -> Result<(), Failure> {
    if let Some(dem) = &args.dem {
        return run_dem(args, dem);
    }
    let mut config = args.world.config()?;
    if let Some(method) = &args.method {
        config.blend.method =
            landform::config::BlendMethod::from_name(method).ok_or_else(|| {
                Failure::input(anyhow!(
                    "--method: unknown blending method `{method}` (one of: {})",
                    landform::config::BlendMethod::ALL
                        .map(|m| m.name())
                        .join(", ")
                ))
            })?;
    }
    let erosion_bytes = if args.erosion {
        crate::generate::erosion_bytes_per_sample(&config, args.world.cell_of(&config))
    } else {
        0
    };
    let region = args.world.region_with(
        &config,
        crate::args::bytes_per_sample(config.biomes.len())
            + 12
            + crate::drainage::BYTES_PER_SAMPLE
            + erosion_bytes,
    )?;
    let world = World::new(&config).map_err(|e| Failure::input(anyhow!("config: {e}")))?;
    if args.erosion {
        crate::budget::check_erosion_budgets(&config.erosion, &region, args.world.force)?;
    }
    let out = args
        .out
        .as_ref()
        .map(|dir| landform_io::OutputDir::create(dir, args.overwrite).map_err(Failure::io))
        .transpose()?;
    let mut grid = world.generate(&region);
    if args.erosion {
        world
            .erode(&mut grid, &|_| {})
            .map_err(|e| Failure::input(anyhow!("{e}")))?;
    }
    let (w, h) = (region.width(), region.height());
    let report = borders(grid.heights(), grid.weights(), w, h, region.cell());
    let names: Vec<&str> = config.biomes.iter().map(|b| b.name.as_str()).collect();
    // Continuity through each worst place: a row of a hundred metres, read every 5 cm and
    // 1 mm further on.
    let steps: Vec<f32> = report
        .worst
        .iter()
        .map(|p| {
            let x = region.x_at(p.cell.0);
            let z = region.z_at(p.cell.1);
            largest_step(
                &world,
                [x - 50.0, x + 50.0],
                z,
                CONTINUITY_SAMPLES,
                CONTINUITY_STEP_M,
            )
        })
        .collect();
    let jump = steps.iter().copied().fold(0.0f32, f32::max);
    print!("{}", table(&report, &names, &region, jump));
    let masks: Vec<(String, Vec<bool>)> = names
        .iter()
        .zip(grid.weights())
        .map(|(name, weights)| {
            let mask = weights
                .iter()
                .map(|&v| v >= crate::drainage::BIOME_WEIGHT)
                .collect();
            ((*name).to_string(), mask)
        })
        .collect();
    let sea = config.sea_level.map(|s| s as f32);
    let drainage = crate::drainage::measure(grid.heights(), w, h, region.cell(), sea, &masks);
    print!("{}", crate::drainage::table(&drainage));
    if let Some(out) = out {
        let mut meta = report_json(&report, &names, &region, jump, &config);
        meta["eroded"] = json!(args.erosion);
        meta["drainage"] = crate::drainage::json(&drainage);
        std::fs::write(
            out.file("analyze.json"),
            serde_json::to_string_pretty(&meta).expect("json") + "\n",
        )
        .map_err(|e| Failure::other(anyhow!("analyze.json: {e}")))?;
        write_picture(&out.file("borders.png"), &grid, &config, &report)?;
        let target = out.commit().map_err(Failure::io)?;
        eprintln!("wrote analyze.json and borders.png to {}", target.display());
    }
    Ok(())
}

/// `landform analyze --dem FILE`: the drainage and relief of a height field from a file.
fn run_dem(args: &AnalyzeArgs, path: &Path) -> Result<(), Failure> {
    let no_cell = |why: &str| {
        Failure::input(anyhow!(
            "--cell: give the DEM's metres between samples (a 3-arc-second DEM: about 90){why}"
        ))
    };
    // Only a GeoTIFF can say its own cell size.
    if args.world.cell.is_none() && !landform_io::may_give_cell_size(path) {
        return Err(no_cell(""));
    }
    if let Some(cell) = args.world.cell {
        if !(cell.is_finite() && cell > 0.0) {
            return Err(Failure::input(anyhow!(
                "--cell: metres between samples must be above 0, got {cell}"
            )));
        }
    }
    let range = args
        .height_range
        .as_deref()
        .map(|text| {
            let [min, max] = landform_io::options::parse_numbers::<2>(text, "--height-range")
                .map_err(|e| Failure::input(anyhow!("{e}")))?;
            if !(min.is_finite() && max.is_finite() && min < max) {
                return Err(Failure::input(anyhow!(
                    "--height-range: `{}` must be two finite metres, the lower first",
                    text.escape_debug()
                )));
            }
            Ok(landform_io::HeightRange {
                min: min as f32,
                max: max as f32,
            })
        })
        .transpose()?;
    let out = args
        .out
        .as_ref()
        .map(|dir| landform_io::OutputDir::create(dir, args.overwrite).map_err(Failure::io))
        .transpose()?;
    let dem = landform_io::read_dem(path, args.dem_size.map(|(w, h)| [w, h]), range)
        .map_err(|e| Failure::input(anyhow!("--dem {e}")))?;
    let (dem, cell) = match args.world.cell {
        Some(cell) => (dem, cell),
        None => match dem.on_square_cells() {
            Some(Ok((square, side))) => {
                let cells = dem.cells.as_ref().expect("a DEM on square cells has cells");
                let resampled = if (square.width, square.height) == (dem.width, dem.height) {
                    String::new()
                } else {
                    format!(
                        ", resampled from {}x{} to square cells of {side:.1} m",
                        dem.width, dem.height
                    )
                };
                println!(
                    "cells from the GeoTIFF's tags: {}, {:.1} m x {:.1} m{resampled}",
                    cells.source, cells.x, cells.y
                );
                (square, side)
            }
            Some(Err(e)) => return Err(Failure::input(anyhow!("--dem {}: {e}", path.display()))),
            None => return Err(no_cell(", which its GeoTIFF tags do not give in metres")),
        },
    };
    let bytes = (dem.width * dem.height) as u64 * (4 + crate::drainage::BYTES_PER_SAMPLE) as u64;
    crate::budget::check_memory("measuring the DEM", bytes, args.world.force)?;
    println!(
        "{}: {}x{} samples of {cell} m ({:.1} km x {:.1} km), heights {:.1} to {:.1} m",
        path.display(),
        dem.width,
        dem.height,
        dem.width as f64 * cell / 1e3,
        dem.height as f64 * cell / 1e3,
        dem.heights.iter().copied().fold(f32::INFINITY, f32::min),
        dem.heights
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max),
    );
    if dem.missing > 0 {
        println!(
            "{} cells hold no data: given the lowest height of the rest, they drain like the sea",
            dem.missing
        );
    }
    let report = crate::drainage::measure(&dem.heights, dem.width, dem.height, cell, None, &[]);
    print!("{}", crate::drainage::table(&report));
    if let Some(out) = out {
        let meta = json!({
            "generator": format!("landform {}", env!("CARGO_PKG_VERSION")),
            "dem": path.display().to_string(),
            "size": [dem.width, dem.height],
            "cell": cell,
            "missing_cells": dem.missing,
            "drainage": crate::drainage::json(&report),
        });
        std::fs::write(
            out.file("analyze.json"),
            serde_json::to_string_pretty(&meta).expect("json") + "\n",
        )
        .map_err(|e| Failure::other(anyhow!("analyze.json: {e}")))?;
        let target = out.commit().map_err(Failure::io)?;
        eprintln!("wrote analyze.json to {}", target.display());
    }
    Ok(())
}

fn pair_name(names: &[&str], a: usize, b: usize) -> String {
    format!("{}-{}", names[a], names[b])
}

fn figure(v: f32, digits: usize) -> String {
    if v.is_nan() {
        "-".into()
    } else {
        format!("{v:.digits$}")
    }
}

/// One row of the table's zones: figures, scores and verdict.
fn zone_row(
    s: &mut String,
    name: &str,
    zone: &landform::analyze::ClassFigures,
    (slope, laplacian): (f32, f32),
    meets_goal: bool,
) {
    use std::fmt::Write;
    let _ = writeln!(
        s,
        "{:<24} {:>9} {:>10}° {:>10}° {:>11} {:>8} {:>8}{}",
        name,
        zone.cells,
        figure(zone.slope_p99, 1),
        figure(zone.slope_max, 1),
        figure(zone.laplacian_p99, 3),
        figure(slope, 2),
        figure(laplacian, 2),
        verdict(slope, meets_goal),
    );
}

/// What the table says after a zone's scores.
fn verdict(score: f32, meets_goal: bool) -> &'static str {
    if score.is_nan() {
        "  (too few cells)"
    } else if meets_goal {
        ""
    } else {
        "  steeper or rougher than the biomes it joins"
    }
}

/// The printed report.
fn table(r: &Borders, names: &[&str], region: &landform::Region, jump: f32) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "borders of {}x{} samples of {} m at {},{} (interior: weight >= 0.99; blend zone: \
         largest weight < 0.9; p99 over the class's cells)",
        region.width(),
        region.height(),
        region.cell(),
        region.origin()[0],
        region.origin()[1]
    );
    let _ = writeln!(
        s,
        "{:<24} {:>9} {:>11} {:>11} {:>11}",
        "interior", "cells", "slope p99", "slope max", "|Lap| p99"
    );
    for (b, f) in r.interiors.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:<24} {:>9} {:>10}° {:>10}° {:>11}",
            names[b],
            f.cells,
            figure(f.slope_p99, 1),
            figure(f.slope_max, 1),
            figure(f.laplacian_p99, 3)
        );
    }
    let _ = writeln!(
        s,
        "{:<24} {:>9} {:>11} {:>11} {:>11} {:>8} {:>8}",
        "blend zone", "cells", "slope p99", "slope max", "|Lap| p99", "slope x", "|Lap| x"
    );
    for p in &r.pairs {
        zone_row(
            &mut s,
            &pair_name(names, p.a, p.b),
            &p.zone,
            (p.slope_score, p.laplacian_score),
            p.meets_goal(),
        );
    }
    if let Some(j) = &r.junction {
        zone_row(
            &mut s,
            "junctions (3+ biomes)",
            &j.zone,
            (j.slope_score, j.laplacian_score),
            j.meets_goal(),
        );
    }
    let _ = writeln!(
        s,
        "(x: the zone's p99 over the rougher interior's; at junctions, the p99 of each cell's \
         figure over the roughest interior of the biomes with weight there; above 1, \
         the border is a wall)"
    );
    for (k, p) in r.worst.iter().enumerate() {
        let _ = writeln!(
            s,
            "worst {}: {:.0},{:.0} m ({}{}), slope {:.1}°, {:.2}x",
            k + 1,
            region.x_at(p.cell.0),
            region.z_at(p.cell.1),
            if p.junction { "junction, mostly " } else { "" },
            pair_name(names, p.pair.0, p.pair.1),
            p.slope,
            p.score
        );
    }
    let _ = writeln!(
        s,
        "continuity: largest change over 1 mm on rows through the worst places: {jump:.2e} m"
    );
    s
}

fn report_json(
    r: &Borders,
    names: &[&str],
    region: &landform::Region,
    jump: f32,
    config: &landform::WorldConfig,
) -> serde_json::Value {
    let class = |f: &landform::analyze::ClassFigures| {
        json!({
            "cells": f.cells,
            "slope_p99_deg": f.slope_p99,
            "slope_max_deg": f.slope_max,
            "laplacian_p99_per_m": f.laplacian_p99,
        })
    };
    json!({
        "generator": format!("landform {}", env!("CARGO_PKG_VERSION")),
        "config_digest": crate::world_files::config_digest(config),
        "size": [region.width(), region.height()],
        "cell": region.cell(),
        "origin": region.origin(),
        "interior_weight": landform::analyze::INTERIOR_WEIGHT,
        "zone_weight": landform::analyze::ZONE_WEIGHT,
        "min_class_cells": landform::analyze::MIN_CLASS_CELLS,
        "interiors": r.interiors.iter().enumerate().map(|(b, f)| {
            let mut v = class(f);
            v["biome"] = json!(names[b]);
            v
        }).collect::<Vec<_>>(),
        "pairs": r.pairs.iter().map(|p| json!({
            "pair": [names[p.a], names[p.b]],
            "zone": class(&p.zone),
            "slope_score": (!p.slope_score.is_nan()).then_some(p.slope_score),
            "laplacian_score": (!p.laplacian_score.is_nan()).then_some(p.laplacian_score),
            "meets_goal": (!p.slope_score.is_nan()).then_some(p.meets_goal()),
        })).collect::<Vec<_>>(),
        "junction": r.junction.as_ref().map(|j| json!({
            "zone": class(&j.zone),
            "slope_score": (!j.slope_score.is_nan()).then_some(j.slope_score),
            "laplacian_score": (!j.laplacian_score.is_nan()).then_some(j.laplacian_score),
            "meets_goal": (!j.slope_score.is_nan()).then_some(j.meets_goal()),
        })),
        "junction_weight": landform::analyze::JUNCTION_WEIGHT,
        "blend_method": config.blend.method.name(),
        "worst": r.worst.iter().map(|p| json!({
            "x": region.x_at(p.cell.0),
            "z": region.z_at(p.cell.1),
            "pair": [names[p.pair.0], names[p.pair.1]],
            "junction": p.junction,
            "slope_deg": p.slope,
            "score": p.score,
        })).collect::<Vec<_>>(),
        "largest_change_over_1mm_m": jump,
    })
}

/// `borders.png`: the relief, blend zones and junctions tinted by how steep each cell is against
/// the rougher interior it is held to (violet at or below it, through orange to red at twice it
/// and more),
/// and the worst places ringed in white.
fn write_picture(
    path: &Path,
    grid: &landform::WorldGrid,
    config: &landform::WorldConfig,
    r: &Borders,
) -> Result<(), Failure> {
    let (w, h) = (grid.region().width(), grid.region().height());
    let colours: Vec<[u8; 3]> = config.biomes.iter().map(|b| b.color).collect();
    let mut rgb = landform_io::relief(grid, &colours, None);
    for (i, &score) in r.score.iter().enumerate() {
        if !matches!(r.classes[i], BorderClass::Zone(..) | BorderClass::Junction) {
            continue;
        }
        let (tint, strength) = if score.is_nan() || score <= 1.0 {
            ([150.0, 90.0, 220.0], 0.35)
        } else {
            let t = (score - 1.0).min(1.0);
            ([255.0, 200.0 * (1.0 - t), 40.0], 0.45 + 0.4 * t)
        };
        for k in 0..3 {
            let v = f32::from(rgb[3 * i + k]);
            rgb[3 * i + k] = (v + (tint[k] - v) * strength).round() as u8;
        }
    }
    for p in &r.worst {
        let (cx, cz) = (p.cell.0 as f64, p.cell.1 as f64);
        for k in 0..96 {
            let a = f64::from(k) / 96.0 * std::f64::consts::TAU;
            for radius in [6.0, 7.0] {
                let (x, z) = (cx + radius * a.cos(), cz + radius * a.sin());
                if x >= 0.0 && z >= 0.0 && (x as usize) < w && (z as usize) < h {
                    let i = z as usize * w + x as usize;
                    rgb[3 * i..3 * i + 3].copy_from_slice(&[255, 255, 255]);
                }
            }
        }
    }
    landform_io::write_rgb8(path, w, h, rgb).map_err(Failure::other)
}
