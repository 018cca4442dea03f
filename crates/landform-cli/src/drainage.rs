//! `landform analyze`'s drainage and relief report: the same measures for a world (the whole
//! map and each biome) and for a real DEM, printed as a table and written to `analyze.json`.

use std::fmt::Write;

use landform::analyze::drainage::{
    Drainage, DrainageFigures, CHANNEL_AREA, SLOPE_REACH, STREAM_AREA,
};
use landform::analyze::relief::{
    peak_figures, peaks, spectrum, PeakFigures, Spectrum, MIN_PROMINENCE,
};
use serde_json::{json, Value};

/// Bytes a sample the routing needs (filled heights, receivers, order, area, length), and
/// `water.png`'s depth, lake marks and 16-bit values besides.
pub const ROUTING_BYTES_PER_SAMPLE: usize = 8 + 4 + 4 + 8 + 8 + 4 + 2 + 2;

/// Bytes a sample the measures need besides the heights: the routing's planes, χ's two planes,
/// and the peaks' order and merge planes.
pub const BYTES_PER_SAMPLE: usize = ROUTING_BYTES_PER_SAMPLE + 16 + 8 + 4 + 4 + 1 + 8;

/// A biome's cells: where its weight is at least this.
pub const BIOME_WEIGHT: f32 = 0.5;

/// The figures of one set of cells.
pub struct Measured {
    /// `map` or a biome's name.
    pub name: String,
    /// Drainage.
    pub drainage: DrainageFigures,
    /// Peaks.
    pub peaks: PeakFigures,
}

/// Everything the report says.
pub struct Report {
    /// The whole field first, then each set of cells asked for.
    pub rows: Vec<Measured>,
    /// The whole field's spectrum.
    pub spectrum: Option<Spectrum>,
}

/// Measures the `w x h` `heights` of `cell` metres, over the whole field and over each named
/// mask.
#[must_use]
pub fn measure(
    heights: &[f32],
    w: usize,
    h: usize,
    cell: f64,
    sea_level: Option<f32>,
    masks: &[(String, Vec<bool>)],
) -> Report {
    let drainage = Drainage::route(heights, w, h, cell, sea_level);
    let found = peaks(heights, w, h, cell);
    let land: Option<Vec<bool>> = sea_level.map(|sea| heights.iter().map(|&z| z > sea).collect());
    // The whole field (its land, where there is a sea), then each mask on land.
    let mut names = vec!["map".to_string()];
    let mut planes: Vec<Option<Vec<bool>>> = vec![land.clone()];
    for (name, mask) in masks {
        names.push(name.clone());
        planes.push(Some(match &land {
            Some(land) => mask.iter().zip(land).map(|(&m, &l)| m && l).collect(),
            None => mask.clone(),
        }));
    }
    let views: Vec<Option<&[bool]>> = planes.iter().map(Option::as_deref).collect();
    let rows = names
        .into_iter()
        .zip(drainage.figures_of(heights, &views))
        .zip(&views)
        .map(|((name, figures), &mask)| Measured {
            name,
            peaks: peak_figures(&found, mask, w, figures.cells, cell),
            drainage: figures,
        })
        .collect();
    Report {
        rows,
        spectrum: spectrum(heights, w, h),
    }
}

fn number(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

/// The printed table.
#[must_use]
pub fn table(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "drainage (D8 over the Priority-Flood filled surface; channels: at least {:.0} m² \
         upstream; slope over {SLOPE_REACH} cells downstream; peaks: at least {MIN_PROMINENCE} m \
         prominence)",
        CHANNEL_AREA
    );
    let _ = writeln!(
        s,
        "{:<14} {:>9} {:>6} {:>13} {:>11} {:>8} {:>8} {:>6} {:>8} {:>15} {:>14}",
        "",
        "cells",
        "Hack h",
        "concavity θ",
        "χ θ (R²)",
        "≥1 km²",
        "km/km²",
        "HI",
        "peaks",
        "prominence p50",
        "isolation p50"
    );
    for row in &report.rows {
        let d = &row.drainage;
        let _ = writeln!(
            s,
            "{:<14} {:>9} {:>6} {:>13} {:>11} {:>7}% {:>8} {:>6} {:>8} {:>14}m {:>13}m",
            row.name,
            d.cells,
            number(d.hack.map(|f| f.slope), 2),
            match d.slope_area {
                Some(f) => format!("{:.2} ({:.2})", -f.slope, f.r2),
                None => "-".into(),
            },
            match d.chi {
                Some((t, r2)) => format!("{t:.2} ({r2:.2})"),
                None => "-".into(),
            },
            number(Some(100.0 * d.stream_share), 1),
            number(Some(d.drainage_density), 2),
            number(Some(d.hypsometric_integral), 2),
            row.peaks.count,
            number(Some(row.peaks.prominence[0]), 0),
            number(Some(row.peaks.isolation[0]), 0),
        );
    }
    match report.spectrum {
        Some(sp) => {
            let _ = writeln!(
                s,
                "spectrum: P(k) ~ k^-{:.2} (R² {:.2}) over wavelengths from {} cells down to 4, on \
                 the centred {}x{} square",
                sp.exponent,
                sp.r2,
                sp.side / 2,
                sp.side,
                sp.side
            );
        }
        None => {
            let _ = writeln!(s, "spectrum: - (the field is under 32 samples a side)");
        }
    }
    let _ = writeln!(
        s,
        "(concavity: the slope-area law S ~ A^-θ in channels, R² in brackets; ≥1 km²: cells \
         with {STREAM_AREA:.0} m² upstream; HI: hypsometric integral)"
    );
    s
}

/// `analyze.json`'s `drainage` object.
#[must_use]
pub fn json(report: &Report) -> Value {
    let fit = |f: Option<landform::analyze::drainage::Fit>| {
        f.map(|f| json!({"exponent": f.slope, "r2": f.r2, "points": f.points}))
    };
    let finite = |v: f64| v.is_finite().then_some(v);
    let rows: Vec<Value> = report
        .rows
        .iter()
        .map(|r| {
            let d = &r.drainage;
            json!({
                "name": r.name,
                "cells": d.cells,
                "hack": fit(d.hack),
                "slope_area": d.slope_area.map(|f| json!({
                    "concavity": -f.slope, "steepness_log10": f.intercept, "r2": f.r2,
                    "points": f.points,
                })),
                "chi": d.chi.map(|(theta, r2)| json!({"concavity": theta, "r2": r2})),
                "stream_share": finite(d.stream_share),
                "drainage_density_km_per_km2": finite(d.drainage_density),
                "hypsometric_integral": finite(d.hypsometric_integral),
                "peaks": {
                    "count": r.peaks.count,
                    "per_km2": finite(r.peaks.per_km2),
                    "prominence_m_p50_p90": r.peaks.prominence.map(finite),
                    "isolation_m_p50_p90": r.peaks.isolation.map(finite),
                },
            })
        })
        .collect();
    json!({
        "channel_area_m2": CHANNEL_AREA,
        "stream_area_m2": STREAM_AREA,
        "slope_reach_cells": SLOPE_REACH,
        "min_prominence_m": MIN_PROMINENCE,
        "rows": rows,
        "spectrum": report.spectrum.map(|s| json!({
            "exponent": s.exponent, "r2": s.r2, "side": s.side,
        })),
    })
}
