//! Ground from lattice samples: the surface a chunk's mesh shows (eroded or not), as a function
//! of world position that scatter can stand instances on.
//!
//! Heights and biome weights are bilinear between the four lattice samples around a point, and
//! the slope is that bilinear patch's gradient. Every value is computed from global lattice
//! indices and the samples' values alone, never from where the grid starts, so two grids that
//! both cover a point (two chunks' margins) give it the same ground bit for bit, and instances
//! scattered on either agree: chunks stay seamless on eroded ground too.

use crate::grid::WorldGrid;
use crate::scatter::Ground;

/// A grid on the world lattice, read as continuous ground.
#[derive(Debug, Clone)]
pub struct LatticeGround {
    grid: WorldGrid,
    first: [i64; 2],
    cell: f64,
}

/// The four samples around a point and its position between them.
struct Patch {
    /// Row-major offsets of the corners (00, 10, 01, 11) in the grid.
    corners: [usize; 4],
    tx: f64,
    tz: f64,
}

impl LatticeGround {
    /// Ground from `grid`, whose first sample is lattice sample `first` (cells of `cell`
    /// metres, the world's).
    #[must_use]
    pub fn new(grid: WorldGrid, first: [i64; 2], cell: f64) -> Self {
        Self { grid, first, cell }
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &WorldGrid {
        &self.grid
    }

    /// The patch holding `(x, z)`, clamped to the grid (callers keep their points inside).
    fn patch(&self, x: f64, z: f64) -> Patch {
        let (w, h) = (self.grid.region().width(), self.grid.region().height());
        let (gx, gz) = (x / self.cell, z / self.cell);
        let (fx, fz) = (gx.floor(), gz.floor());
        let local = |f: f64, first: i64, n: usize| {
            ((f as i64 - first).clamp(0, n.saturating_sub(2) as i64)) as usize
        };
        let (c, r) = (local(fx, self.first[0], w), local(fz, self.first[1], h));
        let i = r * w + c;
        Patch {
            corners: [i, i + 1, i + w, i + w + 1],
            tx: (gx - fx).clamp(0.0, 1.0),
            tz: (gz - fz).clamp(0.0, 1.0),
        }
    }

    fn bilinear(values: &[f32], p: &Patch) -> f64 {
        let v = p.corners.map(|i| f64::from(values[i]));
        let top = v[0] + (v[1] - v[0]) * p.tx;
        let bottom = v[2] + (v[3] - v[2]) * p.tx;
        top + (bottom - top) * p.tz
    }

    /// Height in metres at `(x, z)`.
    #[must_use]
    pub fn height(&self, x: f64, z: f64) -> f64 {
        Self::bilinear(self.grid.heights(), &self.patch(x, z))
    }
}

impl Ground for LatticeGround {
    fn height_and_weight(&self, x: f64, z: f64, biome: usize) -> (f64, f32) {
        let p = self.patch(x, z);
        (
            Self::bilinear(self.grid.heights(), &p),
            Self::bilinear(self.grid.weight(biome), &p) as f32,
        )
    }

    fn slope_degrees(&self, x: f64, z: f64) -> f64 {
        let p = self.patch(x, z);
        let v = p.corners.map(|i| f64::from(self.grid.heights()[i]));
        let dx = ((v[1] - v[0]) * (1.0 - p.tz) + (v[3] - v[2]) * p.tz) / self.cell;
        let dz = ((v[2] - v[0]) * (1.0 - p.tx) + (v[3] - v[1]) * p.tx) / self.cell;
        (dx * dx + dz * dz).sqrt().atan().to_degrees()
    }
}
