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
    let mut taken = vec![false; w * h];
    let mut queue = BinaryHeap::with_capacity(2 * (w + h));
    let sea = sea_level.unwrap_or(f32::NEG_INFINITY);
    for (i, &height) in heights.iter().enumerate() {
        let (c, r) = (i % w, i / w);
        if c == 0 || r == 0 || c == w - 1 || r == h - 1 || height <= sea {
            taken[i] = true;
            queue.push(Lowest(f64::from(height), i));
        }
    }
    let mut raised = 0;
    while let Some(Lowest(level, i)) = queue.pop() {
        let level = level as f32;
        let (c, r) = ((i % w) as isize, (i / w) as isize);
        for (dc, dr) in NEIGHBOURS {
            let (nc, nr) = (c + dc, r + dr);
            if nc < 0 || nr < 0 || nc >= w as isize || nr >= h as isize {
                continue;
            }
            let n = nr as usize * w + nc as usize;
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
            let (c, r) = ((i % w) as isize, (i / w) as isize);
            for dr in -1..=1isize {
                for dc in -1..=1isize {
                    let (nc, nr) = (c + dc, r + dr);
                    if nc < 0 || nr < 0 || nc >= w as isize || nr >= h as isize {
                        continue;
                    }
                    let n = nr as usize * w + nc as usize;
                    if !seen[n] && filled[n] > heights[n] {
                        seen[n] = true;
                        stack.push(n);
                    }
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
