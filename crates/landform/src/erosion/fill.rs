//! Depression filling by Priority-Flood with an epsilon gradient (Barnes, Lehman and Mulla,
//! 2014): the field's edge cells are the outlets; cells are taken lowest first from a priority
//! queue seeded with the edge, and each neighbour not yet taken is raised to at least the
//! height of the cell it was reached from plus `epsilon`, then queued. Afterwards every cell has
//! a path to the edge that never climbs (strictly descending by at least `epsilon` a step
//! through filled ground), so no cell is lower than all its neighbours: droplets and D8 flow
//! drain to the edge instead of ending in pits. O(n log n); ties are broken by cell index, so
//! the result does not depend on anything but the heights.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A queued cell: its height and index, ordered lowest height first, then lowest index.
#[derive(Clone, Copy, PartialEq)]
struct Queued(f32, usize);

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap pops the greatest: reverse both keys.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Fills the depressions of the `w x h` row-major `heights` (metres) so that every cell drains
/// to the edge, raising cells by the least that does it plus `epsilon` metres a cell along the
/// way out. Never lowers a cell. Returns how many cells were raised.
pub fn fill_depressions(heights: &mut [f32], w: usize, h: usize, epsilon: f32) -> usize {
    debug_assert_eq!(heights.len(), w * h);
    if w < 3 || h < 3 {
        return 0;
    }
    let mut taken = vec![false; w * h];
    let mut queue = BinaryHeap::with_capacity(2 * (w + h));
    for i in 0..w * h {
        let (c, r) = (i % w, i / w);
        if c == 0 || r == 0 || c == w - 1 || r == h - 1 {
            taken[i] = true;
            queue.push(Queued(heights[i], i));
        }
    }
    let mut raised = 0;
    while let Some(Queued(level, i)) = queue.pop() {
        let (c, r) = ((i % w) as isize, (i / w) as isize);
        for (dc, dr) in [
            (-1, -1),
            (0, -1),
            (1, -1),
            (-1, 0),
            (1, 0),
            (-1, 1),
            (0, 1),
            (1, 1),
        ] {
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
            queue.push(Queued(heights[n], n));
        }
    }
    raised
}
