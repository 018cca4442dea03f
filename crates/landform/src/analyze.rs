//! Terrain measurements over a height field: curvature (|Laplacian|), pits, D8 drainage and
//! percentiles. They say in numbers what a picture shows (erosion that pits flat ground, borders
//! steeper than the biomes they join) and the tests hold them.

use crate::grid::HeightField;

/// The 99th percentile of `values` (NaN for none).
#[must_use]
pub fn p99(mut v: Vec<f32>) -> f32 {
    if v.is_empty() {
        return f32::NAN;
    }
    v.sort_by(f32::total_cmp);
    v[(v.len() - 1) * 99 / 100]
}

/// |Laplacian| in 1/m at every cell (0 on the field's border).
#[must_use]
pub fn laplacian(field: &HeightField) -> Vec<f32> {
    let (h, w, cell) = (
        field.data(),
        field.region().width(),
        field.region().cell() as f32,
    );
    let n = h.len() / w;
    let mut out = vec![0.0; h.len()];
    for r in 1..n - 1 {
        for c in 1..w - 1 {
            let i = r * w + c;
            let l = h[i - 1] + h[i + 1] + h[i - w] + h[i + w] - 4.0 * h[i];
            out[i] = (l / (cell * cell)).abs();
        }
    }
    out
}

/// Cells lower than all eight neighbours (never on the border).
#[must_use]
pub fn pits(field: &HeightField) -> Vec<bool> {
    let (h, w) = (field.data(), field.region().width());
    let n = h.len() / w;
    let mut out = vec![false; h.len()];
    for r in 1..n - 1 {
        for c in 1..w - 1 {
            let i = r * w + c;
            out[i] = (-1i64..=1)
                .flat_map(|dr| (-1i64..=1).map(move |dc| (dr, dc)))
                .filter(|&d| d != (0, 0))
                .all(|(dr, dc)| h[(i as i64 + dr * w as i64 + dc) as usize] > h[i]);
        }
    }
    out
}

/// D8 drainage: each cell drains to its steepest lower neighbour (border cells drain off the
/// field). Returns the flow accumulation (cells draining through each cell, itself included)
/// and whether each cell's path ends at the field's border rather than in a pit.
#[must_use]
pub fn d8(field: &HeightField) -> (Vec<u32>, Vec<bool>) {
    let (h, w) = (field.data(), field.region().width());
    let n = h.len() / w;
    let mut down = vec![usize::MAX; h.len()];
    for r in 0..n {
        for c in 0..w {
            let i = r * w + c;
            if r == 0 || c == 0 || r == n - 1 || c == w - 1 {
                continue; // edge cells drain off the map
            }
            let mut best = (0.0f32, usize::MAX);
            for (dr, dc) in [
                (-1i64, -1i64),
                (-1, 0),
                (-1, 1),
                (0, -1),
                (0, 1),
                (1, -1),
                (1, 0),
                (1, 1),
            ] {
                let j = (i as i64 + dr * w as i64 + dc) as usize;
                let drop = (h[i] - h[j]) / if dr != 0 && dc != 0 { 2f32.sqrt() } else { 1.0 };
                if drop > best.0 {
                    best = (drop, j);
                }
            }
            down[i] = best.1;
        }
    }
    let mut order: Vec<usize> = (0..h.len()).collect();
    order.sort_by(|&a, &b| h[b].total_cmp(&h[a]));
    let mut acc = vec![1u32; h.len()];
    for &i in &order {
        if down[i] != usize::MAX {
            acc[down[i]] += acc[i];
        }
    }
    // A cell reaches the edge if its path does: resolve from low to high.
    let mut edge = vec![false; h.len()];
    for &i in order.iter().rev() {
        let (r, c) = (i / w, i % w);
        edge[i] = if r == 0 || c == 0 || r == n - 1 || c == w - 1 {
            true
        } else if down[i] == usize::MAX {
            false
        } else {
            edge[down[i]]
        };
    }
    (acc, edge)
}

/// Highest upstream area [`rivers_png`] encodes: 10^12 m² (a million square kilometres).
pub const RIVERS_LOG10_MAX: f64 = 12.0;

/// Upstream area of every cell in square metres: the D8 flow accumulation ([`d8`]) times a
/// cell's area. On a field whose cells all drain to its edge (the default erosion leaves one)
/// this is the river network: a cell with a square kilometre upstream carries a stream.
#[must_use]
pub fn upstream_area(field: &HeightField) -> Vec<f64> {
    let cell = field.region().cell();
    d8(field)
        .0
        .iter()
        .map(|&a| f64::from(a) * cell * cell)
        .collect()
}

/// `rivers.png`'s 16-bit values: `round(65535 · log10(area m²) / 12)`, so a value `v` is
/// `10^(12 v / 65535)` square metres upstream (one 4 m cell, 16 m², is 6,576; a square
/// kilometre 32,768); 0 in the sea (`heights` at or below `sea_level`).
#[must_use]
pub fn rivers_png(area: &[f64], heights: &[f32], sea_level: Option<f32>) -> Vec<u16> {
    let sea = sea_level.unwrap_or(f32::NEG_INFINITY);
    area.iter()
        .zip(heights)
        .map(|(&a, &h)| {
            if h <= sea {
                0
            } else {
                (65535.0 * (a.max(1.0).log10() / RIVERS_LOG10_MAX).clamp(0.0, 1.0)).round() as u16
            }
        })
        .collect()
}

/// Wetness for splat maps, 8-bit: `log10(area m²)` from 2 (100 m² upstream: dry) to 6
/// (a square kilometre: a stream) as 0 to 255; 255 in the sea.
#[must_use]
pub fn wetness(area: &[f64], heights: &[f32], sea_level: Option<f32>) -> Vec<u8> {
    let sea = sea_level.unwrap_or(f32::NEG_INFINITY);
    area.iter()
        .zip(heights)
        .map(|(&a, &h)| {
            if h <= sea {
                255
            } else {
                (255.0 * ((a.max(1.0).log10() - 2.0) / 4.0).clamp(0.0, 1.0)).round() as u8
            }
        })
        .collect()
}
