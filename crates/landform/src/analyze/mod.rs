//! Terrain measurements over a height field: curvature (|Laplacian|), pits, D8 drainage and
//! percentiles here; drainage as geomorphologists measure it ([`drainage`]: Hack's law, the
//! slope-area law, χ, stream share, drainage density, hypsometry) and relief ([`relief`]:
//! spectrum, peak prominence and isolation), the same on a world and on a real DEM. They say in
//! numbers what a picture shows (erosion that pits flat ground, borders steeper than the biomes
//! they join, drainage unlike real land's) and the tests hold them.

pub mod drainage;
pub mod relief;
pub mod water;

use crate::grid::HeightField;

/// A cell's eight neighbours, column and row offsets, in the order [`d8`] and
/// [`upstream_area`] visit them (row above first, west to east; the same order as erosion's
/// Priority-Flood, which this layer may not import).
const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// The neighbours of cell `i` of a row-major `w x h` field that lie inside it, in
/// [`NEIGHBOURS`]' order.
fn neighbours_within(i: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (c, r) = ((i % w) as isize, (i / w) as isize);
    NEIGHBOURS.into_iter().filter_map(move |(dc, dr)| {
        let (nc, nr) = (c + dc, r + dr);
        (nc >= 0 && nr >= 0 && nc < w as isize && nr < h as isize)
            .then(|| nr as usize * w + nc as usize)
    })
}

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
            for (dc, dr) in NEIGHBOURS {
                let j = (i as isize + dr * w as isize + dc) as usize;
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

/// How strongly [`upstream_area`] favours the steepest way down: a cell's water splits among
/// its lower neighbours in proportion to `slope^p` (Freeman 1991's multiple flow direction, with
/// his exponent).
pub const MFD_EXPONENT: f64 = 1.1;

/// Upstream area of every cell in square metres, by multiple flow directions: each cell passes
/// its own area and all it receives to its lower neighbours (of eight) in proportion to
/// `slope^`[`MFD_EXPONENT`], diagonals at `sqrt 2` cells; border cells and cells with no lower
/// neighbour keep theirs. On a field whose cells all drain to its edge (the default erosion
/// leaves one) this is the river network: a cell with a square kilometre upstream carries a
/// stream. Unlike [`d8`]'s single direction, water on an even slope spreads as a sheet rather
/// than in parallel lines a cell wide, and gathers only where the ground converges.
#[must_use]
pub fn upstream_area(field: &HeightField) -> Vec<f64> {
    let (h, w) = (field.data(), field.region().width());
    let n = h.len() / w;
    let cell = field.region().cell();
    let mut area = vec![cell * cell; h.len()];
    // Highest first, ties by index (a stable sort): a cell's share is passed on once all its
    // higher neighbours have passed theirs to it.
    let mut order: Vec<usize> = (0..h.len()).collect();
    order.sort_by(|&a, &b| h[b].total_cmp(&h[a]));
    for &i in &order {
        let (r, c) = (i / w, i % w);
        if r == 0 || c == 0 || r == n - 1 || c == w - 1 {
            continue; // border cells drain off the field
        }
        let mut shares = [(0usize, 0.0f64); 8];
        let mut total = 0.0;
        for (k, (dc, dr)) in NEIGHBOURS.into_iter().enumerate() {
            let j = (i as isize + dr * w as isize + dc) as usize;
            let distance = if dr != 0 && dc != 0 {
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
            let drop = f64::from(h[i] - h[j]) / distance;
            if drop > 0.0 {
                let share = drop.powf(MFD_EXPONENT);
                shares[k] = (j, share);
                total += share;
            }
        }
        if total > 0.0 {
            let passed = area[i];
            for &(j, share) in &shares {
                if share > 0.0 {
                    area[j] += passed * share / total;
                }
            }
        }
    }
    area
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

/// Slope in degrees at every cell, from central differences of the heights (one-sided at the
/// field's border).
#[must_use]
pub fn slope_degrees(heights: &[f32], w: usize, h: usize, cell: f64) -> Vec<f32> {
    let cell = cell as f32;
    let mut out = Vec::with_capacity(w * h);
    for r in 0..h {
        for c in 0..w {
            let (c0, c1) = (c.saturating_sub(1), (c + 1).min(w - 1));
            let (r0, r1) = (r.saturating_sub(1), (r + 1).min(h - 1));
            let dx = (heights[r * w + c1] - heights[r * w + c0]) / (cell * (c1 - c0).max(1) as f32);
            let dz = (heights[r1 * w + c] - heights[r0 * w + c]) / (cell * (r1 - r0).max(1) as f32);
            out.push(dx.hypot(dz).atan().to_degrees());
        }
    }
    out
}

/// Where on the biome map a cell lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BorderClass {
    /// Inside biome `b`: its weight is at least [`INTERIOR_WEIGHT`].
    Interior(usize),
    /// In the blend zone of biomes `a < b`, the two heaviest: the largest weight is below
    /// [`ZONE_WEIGHT`] and no third biome weighs [`JUNCTION_WEIGHT`] or more.
    Zone(usize, usize),
    /// Where three or more biomes meet: the largest weight is below [`ZONE_WEIGHT`] and a third
    /// biome weighs at least [`JUNCTION_WEIGHT`]. Its cells are scored each against the rougher
    /// interior of every biome weighing that much there (a cell where the mountains fade out is
    /// held to the mountains' slopes, not to the two heavier biomes').
    Junction,
    /// Neither (largest weight between the two thresholds).
    Edge,
}

/// A biome's weight from which a cell is inside it.
pub const INTERIOR_WEIGHT: f32 = 0.99;
/// The largest weight below which a cell is in a blend zone.
pub const ZONE_WEIGHT: f32 = 0.9;
/// The weight from which a third biome makes a zone cell a [`BorderClass::Junction`]: any
/// weight that is not rounding dust, because a biome fading out shapes the ground through the
/// change of its weight (height difference times weight gradient), however small the weight.
pub const JUNCTION_WEIGHT: f32 = 1e-3;
/// Cells a class needs for its figures to count.
pub const MIN_CLASS_CELLS: usize = 200;

/// The class of cell `i` from the weight planes.
#[must_use]
pub fn border_class(weights: &[Vec<f32>], i: usize) -> BorderClass {
    let (first, second, third) = heaviest(weights, i);
    if first.1 >= INTERIOR_WEIGHT {
        BorderClass::Interior(first.0)
    } else if first.1 < ZONE_WEIGHT && third >= JUNCTION_WEIGHT {
        BorderClass::Junction
    } else if first.1 < ZONE_WEIGHT && second.0 != usize::MAX {
        BorderClass::Zone(first.0.min(second.0), first.0.max(second.0))
    } else {
        BorderClass::Edge
    }
}

/// Figures of one class of cells.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClassFigures {
    /// Cells in the class.
    pub cells: usize,
    /// Slope p99, degrees.
    pub slope_p99: f32,
    /// Steepest slope, degrees.
    pub slope_max: f32,
    /// |Laplacian| p99, 1/m.
    pub laplacian_p99: f32,
}

impl ClassFigures {
    fn of(cells: &[usize], slope: &[f32], lap: &[f32]) -> Self {
        Self {
            cells: cells.len(),
            slope_p99: p99(cells.iter().map(|&i| slope[i]).collect()),
            slope_max: cells.iter().map(|&i| slope[i]).fold(f32::NAN, f32::max),
            laplacian_p99: p99(cells.iter().map(|&i| lap[i]).collect()),
        }
    }

    /// Whether the class has enough cells for its figures to count.
    #[must_use]
    pub fn counts(&self) -> bool {
        self.cells >= MIN_CLASS_CELLS
    }
}

/// The border of two biomes: its blend zone's figures against their interiors'.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairFigures {
    /// Biome indices, `a < b`.
    pub a: usize,
    /// See `a`.
    pub b: usize,
    /// The blend zone.
    pub zone: ClassFigures,
    /// Slope p99 of the rougher interior (the larger of the two with enough cells), degrees;
    /// NaN when neither has enough.
    pub rougher_slope_p99: f32,
    /// Zone slope p99 over the rougher interior's (the larger of the two); NaN when the zone
    /// or both interiors have too few cells.
    pub slope_score: f32,
    /// The same for |Laplacian| p99.
    pub laplacian_score: f32,
}

/// Whether scores (NaN: not measured) say no steeper and no rougher than what is joined.
fn within_goal(slope_score: f32, laplacian_score: f32) -> bool {
    !(slope_score > 1.0 || laplacian_score > 1.0)
}

impl PairFigures {
    /// Whether the zone is no steeper and no rougher than the rougher biome it joins.
    #[must_use]
    pub fn meets_goal(&self) -> bool {
        within_goal(self.slope_score, self.laplacian_score)
    }
}

/// The figures of the cells where three or more biomes meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JunctionFigures {
    /// Slope and curvature over the junction's cells.
    pub zone: ClassFigures,
    /// p99 over the cells of each cell's slope against the rougher slope p99 of the interiors
    /// of the biomes weighing at least [`JUNCTION_WEIGHT`] there; NaN with too few cells.
    pub slope_score: f32,
    /// The same for |Laplacian|.
    pub laplacian_score: f32,
}

impl JunctionFigures {
    /// Whether the junctions are no steeper and no rougher than the biomes meeting there.
    #[must_use]
    pub fn meets_goal(&self) -> bool {
        within_goal(self.slope_score, self.laplacian_score)
    }
}

/// A place in a blend zone where the ground is steepest against the biomes it joins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstPlace {
    /// Column and row of the cell.
    pub cell: (usize, usize),
    /// The pair (at a junction, its two heaviest biomes).
    pub pair: (usize, usize),
    /// Whether the place is where three or more biomes meet ([`BorderClass::Junction`]).
    pub junction: bool,
    /// Slope there, degrees.
    pub slope: f32,
    /// Slope over the rougher interior's p99.
    pub score: f32,
}

/// Border figures of a field: per biome interior, per pair's blend zone, and the worst places.
#[derive(Debug, Clone, PartialEq)]
pub struct Borders {
    /// Per biome, its interior's figures.
    pub interiors: Vec<ClassFigures>,
    /// Per pair with a blend zone, sorted by pair.
    pub pairs: Vec<PairFigures>,
    /// Where three or more biomes meet (none where no cell is a junction).
    pub junction: Option<JunctionFigures>,
    /// Up to [`WORST_PLACES`] steepest zone cells against their pair's rougher interior, at
    /// least [`WORST_SPACING`] cells apart, worst first.
    pub worst: Vec<WorstPlace>,
    /// Per cell, its class.
    pub classes: Vec<BorderClass>,
    /// Per cell, slope in degrees.
    pub slope: Vec<f32>,
    /// Per zone or junction cell, its slope over the rougher interior slope p99 it is held to
    /// (above 1: steeper than the biomes it joins); NaN elsewhere and where no interior counts.
    pub score: Vec<f32>,
}

/// How many worst places [`borders`] keeps.
pub const WORST_PLACES: usize = 8;
/// Least distance between two worst places, cells.
pub const WORST_SPACING: usize = 16;

/// Measures the borders of a `w x h` field of `cell` metres with biome `weights` planes.
///
/// # Panics
/// If a plane's length is not `w * h`.
#[must_use]
pub fn borders(heights: &[f32], weights: &[Vec<f32>], w: usize, h: usize, cell: f64) -> Borders {
    assert!(weights.iter().all(|p| p.len() == w * h) && heights.len() == w * h);
    let region = crate::Region::new([0.0, 0.0], cell, w, h).expect("a valid field");
    let field = HeightField::new(region, heights.to_vec()).expect("one height a cell");
    let lap = laplacian(&field);
    let slope = slope_degrees(heights, w, h, cell);
    let classes: Vec<BorderClass> = (0..w * h).map(|i| border_class(weights, i)).collect();
    let mut members: std::collections::BTreeMap<BorderClass, Vec<usize>> = Default::default();
    for (i, &class) in classes.iter().enumerate() {
        // The field's border has no Laplacian: leave it out.
        let (c, r) = (i % w, i / w);
        if c > 0 && r > 0 && c + 1 < w && r + 1 < h {
            members.entry(class).or_default().push(i);
        }
    }
    let interiors: Vec<ClassFigures> = (0..weights.len())
        .map(|b| {
            members
                .get(&BorderClass::Interior(b))
                .map_or_else(ClassFigures::default, |m| ClassFigures::of(m, &slope, &lap))
        })
        .collect();
    let rougher = |a: usize, b: usize, f: fn(&ClassFigures) -> f32| {
        [interiors[a], interiors[b]]
            .iter()
            .filter(|c| c.counts())
            .map(f)
            .fold(f32::NAN, f32::max)
    };
    let mut pairs = Vec::new();
    let mut candidates = Vec::new();
    let mut score = vec![f32::NAN; w * h];
    for (class, cells) in &members {
        let BorderClass::Zone(a, b) = *class else {
            continue;
        };
        let zone = ClassFigures::of(cells, &slope, &lap);
        let (s, l) = (
            rougher(a, b, |c| c.slope_p99),
            rougher(a, b, |c| c.laplacian_p99),
        );
        let counts = zone.counts();
        pairs.push(PairFigures {
            a,
            b,
            zone,
            rougher_slope_p99: s,
            slope_score: if counts { zone.slope_p99 / s } else { f32::NAN },
            laplacian_score: if counts {
                zone.laplacian_p99 / l
            } else {
                f32::NAN
            },
        });
        if s > 0.0 {
            for &i in cells {
                score[i] = slope[i] / s;
                candidates.push((score[i], i, (a, b)));
            }
        }
    }
    let junction = members.get(&BorderClass::Junction).map(|cells| {
        // Per cell, the rougher interior figures of the biomes weighing enough there.
        let reference = |i: usize, f: fn(&ClassFigures) -> f32| {
            (0..weights.len())
                .filter(|&b| weights[b][i] >= JUNCTION_WEIGHT && interiors[b].counts())
                .map(|b| f(&interiors[b]))
                .fold(f32::NAN, f32::max)
        };
        let zone = ClassFigures::of(cells, &slope, &lap);
        let mut slope_ratio = Vec::with_capacity(cells.len());
        let mut lap_ratio = Vec::with_capacity(cells.len());
        for &i in cells {
            let (s, l) = (
                reference(i, |c| c.slope_p99),
                reference(i, |c| c.laplacian_p99),
            );
            if s > 0.0 {
                score[i] = slope[i] / s;
                slope_ratio.push(score[i]);
                candidates.push((score[i], i, heaviest_two(weights, i)));
            }
            if l > 0.0 {
                lap_ratio.push(lap[i] / l);
            }
        }
        let counts = zone.counts() && !slope_ratio.is_empty();
        JunctionFigures {
            zone,
            slope_score: if counts { p99(slope_ratio) } else { f32::NAN },
            laplacian_score: if counts && !lap_ratio.is_empty() {
                p99(lap_ratio)
            } else {
                f32::NAN
            },
        }
    });
    candidates.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut worst: Vec<WorstPlace> = Vec::new();
    for (score, i, pair) in candidates {
        if worst.len() == WORST_PLACES {
            break;
        }
        let cell = (i % w, i / w);
        let near = worst
            .iter()
            .any(|p| p.cell.0.abs_diff(cell.0).max(p.cell.1.abs_diff(cell.1)) < WORST_SPACING);
        if !near {
            worst.push(WorstPlace {
                cell,
                pair,
                junction: classes[i] == BorderClass::Junction,
                slope: slope[i],
                score,
            });
        }
    }
    Borders {
        interiors,
        pairs,
        junction,
        worst,
        classes,
        slope,
        score,
    }
}

/// The heaviest and second heaviest biomes at cell `i` with their weights (ties to the lower
/// index; the second is `usize::MAX` with one biome), and the third heaviest weight.
fn heaviest(weights: &[Vec<f32>], i: usize) -> ((usize, f32), (usize, f32), f32) {
    let (mut first, mut second, mut third) = ((0usize, f32::MIN), (usize::MAX, f32::MIN), f32::MIN);
    for (b, plane) in weights.iter().enumerate() {
        let w = plane[i];
        if w > first.1 {
            third = second.1;
            second = first;
            first = (b, w);
        } else if w > second.1 {
            third = second.1;
            second = (b, w);
        } else if w > third {
            third = w;
        }
    }
    (first, second, third)
}

/// The two heaviest biomes at cell `i`, lower index first.
fn heaviest_two(weights: &[Vec<f32>], i: usize) -> (usize, usize) {
    let ((a, _), (b, _), _) = heaviest(weights, i);
    let b = if b == usize::MAX { a } else { b };
    (a.min(b), a.max(b))
}

/// The largest change in height over `step` metres (1 mm in the tests) at `samples` points
/// of a row through `(x0, z)`..`(x1, z)`: a jump shows as a change far above what the slope
/// gives over that step.
#[must_use]
pub fn largest_step(
    world: &crate::World,
    [x0, x1]: [f64; 2],
    z: f64,
    samples: usize,
    step: f64,
) -> f32 {
    (0..samples)
        .map(|k| {
            let x = x0 + (x1 - x0) * k as f64 / samples.max(1) as f64;
            (world.height_at(x + step, z) - world.height_at(x, z)).abs()
        })
        .fold(0.0, f32::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Region;
    use crate::seed::SplitMix64;

    /// A plane falling 0.5 m a cell southward and 0.2 m eastward, with centimetres of noise.
    fn tilted(w: usize, h: usize) -> HeightField {
        let mut rng = SplitMix64::new(3);
        let heights = (0..w * h)
            .map(|i| {
                let (c, r) = ((i % w) as f32, (i / w) as f32);
                100.0 - 0.5 * r - 0.2 * c + 0.02 * rng.next_f64() as f32
            })
            .collect();
        HeightField::new(Region::new([0.0, 0.0], 2.0, w, h).unwrap(), heights).unwrap()
    }

    #[test]
    fn water_leaves_by_the_border_or_stays_in_pits_and_none_is_lost() {
        let field = tilted(60, 50);
        let area = upstream_area(&field);
        let (w, h) = (60, 50);
        // Border cells, and cells with no lower neighbour (pits among them), keep their water.
        let lower = |i: usize| {
            let (r, c) = (i / w, i % w);
            (r == 0 || c == 0 || r == h - 1 || c == w - 1)
                || (-1..=1)
                    .flat_map(|dr| (-1..=1).map(move |dc| (dr, dc)))
                    .all(|(dr, dc)| {
                        let j = (i as i64 + dr * w as i64 + dc) as usize;
                        field.data()[j] >= field.data()[i]
                    })
        };
        let kept: f64 = (0..w * h).filter(|&i| lower(i)).map(|i| area[i]).sum();
        let rain = (w * h) as f64 * 4.0;
        assert!((kept / rain - 1.0).abs() < 1e-9, "{kept} of {rain} m2");
        assert!(area.iter().all(|&a| a >= 4.0));
    }

    #[test]
    fn water_on_an_even_slope_spreads_as_a_sheet_not_in_lines() {
        // D8 sends each cell's water one way, so the noise gathers it into lines a cell wide
        // with dry cells between; spread over the lower neighbours, it stays an even sheet.
        let field = tilted(120, 120);
        let row = |area: &[f64]| -> (f64, f64) {
            let along: Vec<f64> = (40..80).map(|c| area[100 * 120 + c]).collect();
            let mean = along.iter().sum::<f64>() / along.len() as f64;
            (along.iter().copied().fold(0.0, f64::max) / mean, mean)
        };
        let (mfd_peak, _) = row(&upstream_area(&field));
        let d8_area: Vec<f64> = d8(&field).0.iter().map(|&a| f64::from(a) * 4.0).collect();
        let (d8_peak, _) = row(&d8_area);
        assert!(
            mfd_peak < 1.5,
            "multiple directions: peak {mfd_peak}x the row's mean"
        );
        assert!(d8_peak > 3.0, "D8: peak {d8_peak}x the row's mean");
    }
}
