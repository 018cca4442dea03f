//! Water the drainage implies: lakes where the routing fills a closed basin (at its spill
//! level) and rivers where enough area drains through a channel, as a plane of water depth and
//! a list of lakes. The sea is not here: it is the config's `sea_level`.
//!
//! Rivers follow hydraulic geometry (Leopold and Maddock 1953): with discharge proportional to
//! the area upstream, width grows as `Q^0.5` and depth as `Q^0.4`, from
//! [`RIVER_WIDTH`] and [`RIVER_DEPTH`] at [`RIVER_AREA`].

use std::collections::VecDeque;

use super::drainage::Drainage;
use super::neighbours_within;

/// Least upstream area of a river, square metres (a square kilometre).
pub const RIVER_AREA: f64 = 1e6;

/// A river's width where [`RIVER_AREA`] drains through it, metres.
pub const RIVER_WIDTH: f64 = 3.0;

/// A river's depth where [`RIVER_AREA`] drains through it, metres.
pub const RIVER_DEPTH: f64 = 0.3;

/// Shallowest water that makes a cell part of a lake, metres: shallower fill is a flat, not a
/// lake.
pub const LAKE_MIN_DEPTH: f64 = 0.1;

/// Fewest cells of a lake; smaller hollows are puddles and left dry.
pub const LAKE_MIN_CELLS: usize = 8;

/// The largest share of its catchment a lake covers where water is balanced
/// ([`water_balanced`]): a basin whose lake at its spill level would cover more loses more to
/// evaporation than its catchment brings, and holds a terminal lake of that share at a lower
/// level. (Lakes fed through the year cover a few per cent of their catchments: Geneva 7 %,
/// Constance 4 %; a tenth is a humid climate's bound.)
pub const LAKE_CATCHMENT_SHARE: f64 = 0.1;

/// One lake: a closed basin of the heights, filled to where it spills.
#[derive(Debug, Clone, PartialEq)]
pub struct Lake {
    /// The water surface, metres.
    pub level: f64,
    /// Cells under water.
    pub cells: usize,
    /// The deepest water, metres.
    pub max_depth: f64,
    /// Cubic metres of water.
    pub volume: f64,
    /// The cell of its deepest water, `(column, row)`.
    pub deepest: (usize, usize),
    /// Square metres that drain into it.
    pub catchment: f64,
    /// Whether it does not reach its basin's spill level (a terminal lake: its catchment cannot
    /// keep the basin full; only with [`water_balanced`]).
    pub terminal: bool,
}

/// The water of a height field.
#[derive(Debug, Clone, PartialEq)]
pub struct Water {
    /// Metres of water over each cell (0: dry), row-major.
    pub depth: Vec<f32>,
    /// The lakes, largest first.
    pub lakes: Vec<Lake>,
    /// Whether each cell lies in a lake (the rest of the water is rivers), row-major.
    pub lake: Vec<bool>,
    /// Cells a river runs through.
    pub river_cells: usize,
}

/// Lakes and rivers of the `w x h` row-major `heights` of `cell` metres, with the sea (cells at
/// or below `sea_level`) as an outlet. Each lake's surface is its basin's spill level; each
/// river cell is painted as a disc of its width, with its depth, where no lake is deeper.
///
/// # Panics
/// If `heights` does not hold `w * h` values.
#[must_use]
pub fn water(heights: &[f32], w: usize, h: usize, cell: f64, sea_level: Option<f32>) -> Water {
    water_with(heights, (w, h), cell, sea_level, None)
}

/// [`water`] with water balanced against evaporation: a basin whose lake at its spill level
/// would cover more than `share` of the area draining into it (`share(i)` at the basin's
/// lowest cell `i`: for example [`LAKE_CATCHMENT_SHARE`] times the humidity there, so that
/// dry land keeps small lakes) holds a terminal lake instead, its lowest cells up to that share, at the level of
/// the highest of them; a basin whose share is under [`LAKE_MIN_CELLS`] cells is dry. Rivers
/// end where the spill-level lake would begin. For un-eroded or noise terrain, whose closed
/// basins are many and deep: filled to spill, they drown much of the land.
///
/// # Panics
/// If `heights` does not hold `w * h` values.
#[must_use]
pub fn water_balanced(
    heights: &[f32],
    (w, h): (usize, usize),
    cell: f64,
    sea_level: Option<f32>,
    share: &dyn Fn(usize) -> f64,
) -> Water {
    water_with(heights, (w, h), cell, sea_level, Some(share))
}

fn water_with(
    heights: &[f32],
    (w, h): (usize, usize),
    cell: f64,
    sea_level: Option<f32>,
    share: Option<&dyn Fn(usize) -> f64>,
) -> Water {
    let drainage = Drainage::route(heights, w, h, cell, sea_level);
    let filled = drainage.filled();
    let n = w * h;
    let mut depth = vec![0.0f32; n];
    let flooded = |i: usize| filled[i] - f64::from(heights[i]) >= LAKE_MIN_DEPTH;
    let mut seen = vec![false; n];
    let mut queue = VecDeque::new();
    // The basins big enough for a lake, each its flooded cells, breadth first.
    const NONE: u32 = u32::MAX;
    let mut label = vec![NONE; n];
    let mut basins: Vec<Vec<usize>> = Vec::new();
    for start in 0..n {
        if seen[start] || !flooded(start) {
            continue;
        }
        let mut members = Vec::new();
        seen[start] = true;
        queue.push_back(start);
        while let Some(i) = queue.pop_front() {
            members.push(i);
            for j in neighbours_within(i, w, h) {
                if !seen[j] && flooded(j) {
                    seen[j] = true;
                    queue.push_back(j);
                }
            }
        }
        if members.len() >= LAKE_MIN_CELLS {
            for &i in &members {
                label[i] = basins.len() as u32;
            }
            basins.push(members);
        }
    }
    // Each basin's catchment: the cells whose flow reaches it first, by their receivers (each
    // path walked once, then remembered).
    let receivers = drainage.receivers();
    let mut reach = vec![NONE - 1; n];
    let mut path = Vec::new();
    let mut catchment = vec![0.0f64; basins.len()];
    for i in 0..n {
        let mut at = i;
        let found = loop {
            if label[at] != NONE {
                break label[at];
            }
            if reach[at] != NONE - 1 {
                break reach[at];
            }
            path.push(at);
            let next = receivers[at] as usize;
            if next == at {
                break NONE;
            }
            at = next;
        };
        for &p in &path {
            reach[p] = found;
        }
        path.clear();
        let own = if label[i] != NONE { label[i] } else { found };
        if own != NONE {
            catchment[own as usize] += cell * cell;
        }
    }
    let in_basin: Vec<bool> = label.iter().map(|&l| l != NONE).collect();
    let mut lakes = Vec::new();
    for (b, mut members) in basins.into_iter().enumerate() {
        // The filled surface rises by a hair a cell towards the spill point: its highest cell
        // in the basin is the level.
        let mut level = members.iter().map(|&i| filled[i]).fold(f64::MIN, f64::max);
        let catchment = catchment[b];
        let mut terminal = false;
        if let Some(share) = share {
            let lowest = members
                .iter()
                .copied()
                .min_by(|&a, &b| heights[a].total_cmp(&heights[b]))
                .expect("a basin has cells");
            let cells = (share(lowest).max(0.0) * catchment / (cell * cell)).floor() as usize;
            if cells < members.len() {
                terminal = true;
                if cells < LAKE_MIN_CELLS {
                    continue;
                }
                // The lowest `cells` cells hold the water, up to the highest of them.
                let mut floor: Vec<f32> = members.iter().map(|&i| heights[i]).collect();
                floor.sort_unstable_by(f32::total_cmp);
                level = f64::from(floor[cells - 1]) + LAKE_MIN_DEPTH;
                members.retain(|&i| level - f64::from(heights[i]) >= LAKE_MIN_DEPTH);
                if members.len() < LAKE_MIN_CELLS {
                    continue;
                }
            }
        }
        let (mut volume, mut deepest, mut max_depth) = (0.0, members[0], 0.0f64);
        for &i in &members {
            let d = level - f64::from(heights[i]);
            depth[i] = d as f32;
            volume += d * cell * cell;
            if d > max_depth {
                (max_depth, deepest) = (d, i);
            }
        }
        lakes.push(Lake {
            level,
            cells: members.len(),
            max_depth,
            volume,
            deepest: (deepest % w, deepest / w),
            catchment,
            terminal,
        });
    }
    lakes.sort_by(|a, b| b.cells.cmp(&a.cells).then(a.deepest.cmp(&b.deepest)));
    let sea = sea_level.map_or(f64::NEG_INFINITY, f64::from);
    // Rivers do not run across a lake, nor across a basin's spill-level flat (which leads to
    // the spill point, not into a terminal lake).
    let lake: Vec<bool> = depth.iter().map(|&d| d > 0.0).collect();
    let in_lake: Vec<bool> = lake.iter().zip(&in_basin).map(|(&l, &b)| l || b).collect();
    let mut river_cells = 0;
    for i in 0..n {
        let area = drainage.area()[i];
        if area < RIVER_AREA || in_lake[i] || f64::from(heights[i]) <= sea {
            continue;
        }
        river_cells += 1;
        let ratio = area / RIVER_AREA;
        let (width, d) = (
            RIVER_WIDTH * ratio.sqrt(),
            (RIVER_DEPTH * ratio.powf(0.4)) as f32,
        );
        // A disc of the river's width, at least its own cell.
        let radius = (width / 2.0 / cell).round() as isize;
        let (c, r) = ((i % w) as isize, (i / w) as isize);
        for dr in -radius..=radius {
            for dc in -radius..=radius {
                let (x, y) = (c + dc, r + dr);
                if x < 0 || y < 0 || x >= w as isize || y >= h as isize {
                    continue;
                }
                if (dc * dc + dr * dr) as f64 > (radius * radius) as f64 + 0.5 {
                    continue;
                }
                let j = y as usize * w + x as usize;
                if f64::from(heights[j]) > sea && depth[j] < d {
                    depth[j] = d;
                }
            }
        }
    }
    Water {
        depth,
        lakes,
        lake,
        river_cells,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane tilted east with a bowl 4 m deep in it, whose rim is lowest on its east side.
    fn bowl(w: usize, h: usize) -> Vec<f32> {
        (0..w * h)
            .map(|i| {
                let (c, r) = ((i % w) as f32, (i / w) as f32);
                let (dx, dy) = (c - 10.0, r - 10.0);
                let hollow = (4.0 - (dx * dx + dy * dy).sqrt() * 0.8).max(0.0);
                20.0 - 0.1 * c - hollow
            })
            .collect()
    }

    #[test]
    fn a_bowl_holds_a_lake_at_its_spill_level() {
        let (w, h) = (21, 21);
        let heights = bowl(w, h);
        let water = water(&heights, w, h, 10.0, None);
        assert_eq!(water.lakes.len(), 1, "{:?}", water.lakes);
        let lake = &water.lakes[0];
        assert_eq!(lake.deepest, (10, 10));
        // The basin spills over its rim's lowest point, east of the centre.
        let centre = f64::from(heights[10 * w + 10]);
        assert!(
            lake.level > centre + 2.0 && lake.level < 20.0 - 1.0,
            "{lake:?}"
        );
        assert!((f64::from(water.depth[10 * w + 10]) - (lake.level - centre)).abs() < 1e-4);
        assert_eq!(water.depth[0], 0.0, "the plane is dry");
    }

    /// Balanced against evaporation, a basin whose catchment is small for its lake holds a
    /// terminal lake of a tenth of its catchment, lower than its spill level; one whose
    /// catchment is large keeps the spill-level lake.
    #[test]
    fn a_basin_with_too_small_a_catchment_holds_a_lower_terminal_lake() {
        let (w, h) = (21, 21);
        let heights = bowl(w, h);
        let full = water(&heights, w, h, 10.0, None);
        let balanced = water_balanced(&heights, (w, h), 10.0, None, &|_| LAKE_CATCHMENT_SHARE);
        let (f, b) = (&full.lakes[0], &balanced.lakes[0]);
        assert!(!f.terminal && b.terminal, "{f:?} {b:?}");
        assert!(b.level < f.level && b.cells < f.cells, "{f:?} {b:?}");
        let area = b.cells as f64 * 100.0;
        assert!(area <= LAKE_CATCHMENT_SHARE * b.catchment + 1e-6, "{b:?}");
        // With all the catchment's water kept (a share of 1), the lake is the spill-level one.
        let wet = water_balanced(&heights, (w, h), 10.0, None, &|_| 1.0);
        assert_eq!(wet.lakes[0].level, f.level);
        assert!(!wet.lakes[0].terminal);
    }

    #[test]
    fn a_valley_carries_a_river_that_widens_downstream() {
        // A V valley 1 km across falling south: the river starts where a km² drains, and is
        // more than a cell wide once about 11 km² do.
        let (w, h) = (101, 1500);
        let heights: Vec<f32> = (0..w * h)
            .map(|i| {
                let (c, r) = ((i % w) as f32, (i / w) as f32);
                (c - 50.0).abs() * 1.0 + (h as f32 - r) * 0.2
            })
            .collect();
        let water = water(&heights, w, h, 10.0, None);
        assert!(water.lakes.is_empty());
        assert!(water.river_cells > 100);
        let wet = |r: usize| (0..w).filter(|&c| water.depth[r * w + c] > 0.0).count();
        assert_eq!(wet(20), 0, "near the head no river yet");
        assert!(
            wet(1450) > wet(300),
            "{} cells wide at 1450, {} at 300",
            wet(1450),
            wet(300)
        );
        assert!(water.depth[1450 * w + 50] > water.depth[300 * w + 50]);
    }
}
