//! Depression filling by Priority-Flood with an epsilon gradient (Barnes, Lehman and Mulla,
//! 2014): the field's edge cells (and the sea, where there is one) are the outlets; cells are taken lowest first from a priority
//! queue seeded with the edge, and each neighbour not yet taken is raised to at least the
//! height of the cell it was reached from plus `epsilon`, then queued. Afterwards every cell has
//! a path to the edge that never climbs (strictly descending by at least `epsilon` a step
//! through filled ground), so no cell is lower than all its neighbours: droplets and D8 flow
//! drain to the edge instead of ending in pits. O(n log n); ties are broken by cell index, so
//! the result does not depend on anything but the heights.

use std::collections::BinaryHeap;

use super::queue::{Lowest, NEIGHBOURS};

/// Fills the depressions of the `w x h` row-major `heights` (metres) so that every cell drains
/// to the edge, raising cells by the least that does it plus `epsilon` metres a cell along the
/// way out. Never lowers a cell. Returns how many cells were raised.
pub fn fill_depressions(heights: &mut [f32], w: usize, h: usize, epsilon: f32) -> usize {
    fill_depressions_to(heights, w, h, epsilon, None)
}

/// [`fill_depressions`] with a sea: cells at or below `sea_level` are outlets like the edge,
/// so the sea floor stays as it is and land drains to the coast.
pub fn fill_depressions_to(
    heights: &mut [f32],
    w: usize,
    h: usize,
    epsilon: f32,
    sea_level: Option<f32>,
) -> usize {
    debug_assert_eq!(heights.len(), w * h);
    if w < 3 || h < 3 {
        return 0;
    }
    let sea = sea_level.unwrap_or(f32::NEG_INFINITY);
    let (mut taken, mut queue) = seeded(w, h, |i| heights[i] <= sea, |i| f64::from(heights[i]));
    let mut raised = 0;
    while let Some(Lowest(level, i)) = queue.pop() {
        let level = level as f32;
        for n in neighbours(i, w, h) {
            if taken[n] {
                continue;
            }
            taken[n] = true;
            // At least the next representable height above the level (where epsilon is below
            // f32's precision there), so the path out still descends.
            let floor = (level + epsilon).max(level.next_up());
            if heights[n] < floor {
                heights[n] = floor;
                raised += 1;
            }
            queue.push(Lowest(f64::from(heights[n]), n));
        }
    }
    raised
}

/// Fills only the shallow depressions: [`fill_depressions_to`] is worked out on a copy, and a
/// depression (8-connected cells the full filling raises) takes its filled heights only when
/// none of its cells rises more than `max_depth` metres. Hollows deeper than that (a dune
/// field's interdune basins, a crater) keep their shape; the small pits erosion leaves drain.
/// Returns how many cells were raised.
pub fn fill_shallow(
    heights: &mut [f32],
    w: usize,
    h: usize,
    epsilon: f32,
    sea_level: Option<f32>,
    max_depth: f32,
) -> usize {
    let mut filled = heights.to_vec();
    if fill_depressions_to(&mut filled, w, h, epsilon, sea_level) == 0 {
        return 0;
    }
    let mut seen = vec![false; w * h];
    let mut cells = Vec::new();
    let mut stack = Vec::new();
    let mut raised = 0;
    for start in 0..w * h {
        if seen[start] || filled[start] <= heights[start] {
            continue;
        }
        // One depression: every raised cell 8-connected to `start`, in index order.
        cells.clear();
        stack.push(start);
        seen[start] = true;
        let mut deepest = 0.0f32;
        while let Some(i) = stack.pop() {
            cells.push(i);
            deepest = deepest.max(filled[i] - heights[i]);
            for n in neighbours(i, w, h) {
                if !seen[n] && filled[n] > heights[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        if deepest <= max_depth {
            for &i in &cells {
                heights[i] = filled[i];
            }
            raised += cells.len();
        }
    }
    raised
}

/// Breaches closed basins instead of filling them (after Soille 2004, with the depth limit of
/// Lindsay 2016): a Priority-Flood from the outlets (the edge and `outlet` cells) where a pit
/// (a cell no neighbour of which is lower) reached below the cell it was reached from lowers
/// that cell's path back towards the outlets, each step `epsilon` metres below the one
/// upstream, until the path meets ground already lower. A basin drains through the valley so
/// cut in its rim; no cell of the path is cut below `lowest` (per cell, metres), so a basin
/// that needs more keeps what is left below its lowered sill (a lake's bed). Never raises a
/// cell; ties are broken by cell index, so the result depends only on the inputs. Returns how
/// many cells were lowered.
///
/// # Panics
/// If `outlet` or `lowest` is not `w * h` long.
pub fn breach_depressions(
    heights: &mut [f64],
    w: usize,
    h: usize,
    outlet: &[bool],
    lowest: &[f64],
    epsilon: f64,
) -> usize {
    const NONE: usize = usize::MAX;
    let n = w * h;
    assert_eq!(heights.len(), n, "heights are the lattice's");
    assert_eq!(outlet.len(), n, "outlets are the lattice's");
    assert_eq!(lowest.len(), n, "the floors are the lattice's");
    if w < 3 || h < 3 {
        return 0;
    }
    let original = heights.to_vec();
    let mut parent = vec![NONE; n];
    let (mut taken, mut queue) = seeded(w, h, |i| outlet[i], |i| heights[i]);
    while let Some(Lowest(_, i)) = queue.pop() {
        for k in neighbours(i, w, h) {
            if taken[k] {
                continue;
            }
            taken[k] = true;
            parent[k] = i;
            if heights[k] < heights[i] && is_pit(heights, w, h, k) {
                // A pit: the path out from `i` must fall below it. (Cells of a basin that are
                // not pits drain downhill to one, and through its cut.) The path ends at an
                // outlet, the flood's seed, which is cut too where it stands higher: water
                // leaves at the edge's own height.
                let (mut q, mut target) = (i, heights[k]);
                loop {
                    if heights[q] < target {
                        break;
                    }
                    // No deeper than the limit: the rest of the sill stays, a lake behind it.
                    target = (target - epsilon).max(lowest[q]);
                    heights[q] = heights[q].min(target);
                    if parent[q] == NONE {
                        break;
                    }
                    q = parent[q];
                }
            }
            queue.push(Lowest(heights[k], k));
        }
    }
    heights.iter().zip(&original).filter(|(a, b)| a < b).count()
}

/// Whether no neighbour of cell `i` is lower than it (the first cell of a flat floor the
/// flood reaches from above is a pit; the rest of the floor drains across it).
fn is_pit(heights: &[f64], w: usize, h: usize, i: usize) -> bool {
    neighbours(i, w, h).all(|k| heights[k] >= heights[i])
}

/// A Priority-Flood's start on a `w x h` lattice: the cells on its edge or where `outlet`
/// holds, taken and queued at `level`.
fn seeded(
    w: usize,
    h: usize,
    outlet: impl Fn(usize) -> bool,
    level: impl Fn(usize) -> f64,
) -> (Vec<bool>, BinaryHeap<Lowest>) {
    let mut queue = BinaryHeap::with_capacity(2 * (w + h));
    let taken: Vec<bool> = (0..w * h)
        .map(|i| {
            let (c, r) = (i % w, i / w);
            let seed = c == 0 || r == 0 || c == w - 1 || r == h - 1 || outlet(i);
            if seed {
                queue.push(Lowest(level(i), i));
            }
            seed
        })
        .collect();
    (taken, queue)
}

/// The neighbours of cell `i` inside a `w x h` lattice, in [`NEIGHBOURS`] order.
fn neighbours(i: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (c, r) = ((i % w) as isize, (i / w) as isize);
    NEIGHBOURS.iter().filter_map(move |&(dc, dr)| {
        let (nc, nr) = (c + dc, r + dr);
        (nc >= 0 && nr >= 0 && nc < w as isize && nr < h as isize)
            .then(|| nr as usize * w + nc as usize)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`breach_depressions`] on a 41x41 lattice with no outlets but its edge, cutting no cell
    /// more than `depth` below `before`.
    fn breach_41(heights: &mut [f64], before: &[f64], depth: f64) -> usize {
        breach_depressions(
            heights,
            41,
            41,
            &[false; 41 * 41],
            &floors(before, depth),
            1e-3,
        )
    }

    /// Each cell's height less `depth`: the lowest a breach may cut it.
    fn floors(heights: &[f64], depth: f64) -> Vec<f64> {
        heights.iter().map(|h| h - depth).collect()
    }

    /// Whether every cell has a path to the edge that never climbs: a Priority-Flood from the
    /// edge reaches no cell below the level it floods at.
    fn drains(heights: &[f64], w: usize, h: usize) -> bool {
        flooded(heights, w, h)
            .iter()
            .zip(heights)
            .all(|(l, h)| l <= h)
    }

    /// The level each cell is flooded to from the edge (its height, or its basin's spill).
    fn flooded(heights: &[f64], w: usize, h: usize) -> Vec<f64> {
        let mut level = heights.to_vec();
        let (mut taken, mut queue) = seeded(w, h, |_| false, |i| heights[i]);
        while let Some(Lowest(at, i)) = queue.pop() {
            for k in neighbours(i, w, h) {
                if !taken[k] {
                    taken[k] = true;
                    level[k] = level[k].max(at);
                    queue.push(Lowest(level[k], k));
                }
            }
        }
        level
    }

    /// A 41x41 bowl: a ring of rim `rim` metres around a floor at 0, on ground sloping to the
    /// edge outside it.
    fn bowl(rim: f64) -> Vec<f64> {
        let (w, c) = (41usize, 20.0f64);
        (0..w * w)
            .map(|i| {
                let d = (((i % w) as f64 - c).powi(2) + ((i / w) as f64 - c).powi(2)).sqrt();
                if d < 10.0 {
                    0.1 * d
                } else if d < 13.0 {
                    rim
                } else {
                    rim * 0.5 * (20.0 - d.min(20.0)) / 7.0
                }
            })
            .collect()
    }

    #[test]
    fn a_shallow_basin_drains_through_a_valley_cut_in_its_rim() {
        let before = bowl(8.0);
        let mut heights = before.clone();
        assert!(!drains(&heights, 41, 41));
        let lowered = breach_41(&mut heights, &before, 30.0);
        assert!(lowered > 0);
        assert!(
            drains(&heights, 41, 41),
            "every cell drains after the breach"
        );
        assert!(
            heights.iter().zip(&before).all(|(a, b)| a <= b),
            "never raises"
        );
        // Only a valley through the rim: the floor and most of the rim untouched.
        let rim: Vec<usize> = (0..41 * 41).filter(|&i| before[i] == 8.0).collect();
        let cut = rim.iter().filter(|&&i| heights[i] < 7.0).count();
        assert!(
            cut > 0 && cut * 5 < rim.len(),
            "{cut} of {} rim cells cut",
            rim.len()
        );
        // The basin's floor keeps its shape (its lowest cell within the path's fall).
        let floor = (0..41 * 41).filter(|&i| before[i] < 1.0);
        assert!(floor.clone().all(|i| before[i] - heights[i] < 1.0));
        assert!((heights[20 * 41 + 20] - before[20 * 41 + 20]).abs() < 0.05);
        let same = breach_41(&mut before.clone(), &before, 30.0);
        assert_eq!(same, lowered, "deterministic");
    }

    #[test]
    fn a_basin_deeper_than_the_limit_keeps_a_lake_behind_a_sill_cut_that_deep() {
        let before = bowl(40.0);
        let mut heights = before.clone();
        breach_41(&mut heights, &before, 30.0);
        assert!(
            !drains(&heights, 41, 41),
            "a 40 m rim is more than a 30 m cut"
        );
        // The lake's level: the rim less the limit (less the path's fall), not the rim.
        let level = flooded(&heights, 41, 41)[20 * 41 + 20];
        assert!((9.9..=10.0).contains(&level), "spill at {level} m");
        // With a limit above the rim, it drains.
        let mut open = before.clone();
        breach_41(&mut open, &before, 100.0);
        assert!(drains(&open, 41, 41));
    }

    #[test]
    fn ground_that_drains_is_left_as_it_is() {
        let plane: Vec<f64> = (0..30 * 20).map(|i| (i % 30) as f64 * 0.5 + 1.0).collect();
        let mut heights = plane.clone();
        assert_eq!(
            breach_depressions(
                &mut heights,
                30,
                20,
                &[false; 600],
                &floors(&plane, 30.0),
                1e-3
            ),
            0
        );
        assert_eq!(heights, plane);
    }
}
