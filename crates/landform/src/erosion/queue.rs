//! What the Priority-Flood passes share: the priority queue entry (a cell's level and index,
//! popped lowest level first, then lowest index, so ties never depend on anything but the
//! heights) and the order in which a cell's eight neighbours are visited.

use std::cmp::Ordering;

/// A queued cell: its level in metres (f32 heights widen to f64 exactly) and its index.
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct Lowest(pub f64, pub usize);

impl Eq for Lowest {}

impl Ord for Lowest {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap pops the greatest: reverse both keys.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Lowest {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The eight neighbours of a cell, column and row offsets, in the order they are visited.
pub(crate) const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];
