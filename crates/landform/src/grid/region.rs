//! A rectangle of sample points on a square grid.

use crate::limits::{CELL_RANGE, MAX_COORDINATE};

/// Why a region cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RegionError {
    /// The cell size is not a finite number of metres in [`CELL_RANGE`].
    #[error("cell: must lie in [{lo}, {hi}] m, got {0}", lo = CELL_RANGE.0, hi = CELL_RANGE.1)]
    Cell(f64),
    /// The region has no samples.
    #[error("size: must be at least 1x1, got {width}x{height}")]
    Empty {
        /// Samples per row.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// The first sample lies outside the supported coordinates.
    #[error("origin.{axis}: must lie within ±{MAX_COORDINATE:e} m, got {value}")]
    Origin {
        /// `x` or `z`.
        axis: &'static str,
        /// The coordinate, metres.
        value: f64,
    },
    /// The region reaches beyond the supported coordinates: too many samples, or too large a
    /// cell, for where it starts.
    #[error(
        "size: the region reaches {far:e} m on {axis} ({samples} samples of {cell} m from {origin}), \
         beyond ±{MAX_COORDINATE:e} m; use fewer samples or a smaller cell"
    )]
    Extent {
        /// `x` or `z`.
        axis: &'static str,
        /// Where the region starts on that axis, metres.
        origin: f64,
        /// Samples along that axis.
        samples: usize,
        /// Metres between samples.
        cell: f64,
        /// Where it would end, metres.
        far: f64,
    },
}

impl RegionError {
    /// The field or flag at fault: `cell`, `size`, `origin.x` or `origin.z`.
    #[must_use]
    pub fn field(&self) -> &'static str {
        match self {
            Self::Cell(_) => "cell",
            Self::Empty { .. } | Self::Extent { .. } => "size",
            Self::Origin { axis: "x", .. } => "origin.x",
            Self::Origin { .. } => "origin.z",
        }
    }
}

/// A rectangular grid of sample points: `width x height` samples, `cell` metres apart, the first
/// at `origin` (`[x, z]`). Sample `(c, r)` lies at [`Region::x_at`]`(c)`, [`Region::z_at`]`(r)`.
///
/// Made only by [`Region::new`] (or [`Region::lattice`]), so every region is usable: a finite
/// cell in [`CELL_RANGE`], at least one sample, and every sample within ±[`MAX_COORDINATE`].
///
/// # Example
///
/// ```
/// use landform::Region;
///
/// // 512 x 256 samples 4 m apart, the north-west corner at x = 100 m, z = -50 m
/// let region = Region::new([100.0, -50.0], 4.0, 512, 256)?;
/// assert_eq!((region.x_at(1), region.z_at(2)), (104.0, -42.0)); // rows run south (+Z)
/// assert!(Region::new([0.0, 0.0], 0.0, 8, 8).is_err());        // a cell of 0 m is refused
/// # Ok::<(), landform::RegionError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    origin: [f64; 2],
    cell: f64,
    width: usize,
    height: usize,
}

impl Region {
    /// The region of `width x height` samples `cell` metres apart from `origin` (`[x, z]`).
    ///
    /// # Errors
    /// Names the first bad value: the cell, the size, the origin, or an extent that reaches past
    /// the supported coordinates.
    pub fn new(
        origin: [f64; 2],
        cell: f64,
        width: usize,
        height: usize,
    ) -> Result<Self, RegionError> {
        if !(cell.is_finite() && (CELL_RANGE.0..=CELL_RANGE.1).contains(&cell)) {
            return Err(RegionError::Cell(cell));
        }
        if width == 0 || height == 0 {
            return Err(RegionError::Empty { width, height });
        }
        for (axis, o, n) in [("x", origin[0], width), ("z", origin[1], height)] {
            if !o.is_finite() || o.abs() > MAX_COORDINATE {
                return Err(RegionError::Origin { axis, value: o });
            }
            let far = o + n as f64 * cell;
            if !far.is_finite() || far.abs() > MAX_COORDINATE {
                return Err(RegionError::Extent {
                    axis,
                    origin: o,
                    samples: n,
                    cell,
                    far,
                });
            }
        }
        Ok(Self {
            origin,
            cell,
            width,
            height,
        })
    }

    /// The region of world lattice samples `(first[0] + c, first[1] + r)`, each at
    /// `((first[0] + c) * cell, (first[1] + r) * cell)` metres: the form chunks and tiles use.
    ///
    /// # Errors
    /// As [`Region::new`].
    pub fn lattice(
        first: [i64; 2],
        cell: f64,
        width: usize,
        height: usize,
    ) -> Result<Self, RegionError> {
        Self::new(
            [first[0] as f64 * cell, first[1] as f64 * cell],
            cell,
            width,
            height,
        )
    }

    /// World position of sample (0, 0), metres, `[x, z]`.
    #[must_use]
    pub fn origin(&self) -> [f64; 2] {
        self.origin
    }

    /// Metres between neighbouring samples.
    #[must_use]
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// Samples per row.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The x of column `c`: `origin_x + c * cell`.
    #[must_use]
    #[inline]
    pub fn x_at(&self, c: usize) -> f64 {
        self.origin[0] + c as f64 * self.cell
    }

    /// The z of row `r`: `origin_z + r * cell`.
    #[must_use]
    #[inline]
    pub fn z_at(&self, r: usize) -> f64 {
        self.origin[1] + r as f64 * self.cell
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.width * self.height
    }

    /// Whether the region has no samples (never: a region has at least one).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// This region grown by `by` samples on every side (for normals and aprons).
    ///
    /// # Errors
    /// If the grown region reaches beyond the supported coordinates.
    pub fn grown(&self, by: usize) -> Result<Self, RegionError> {
        let d = by as f64 * self.cell;
        Self::new(
            [self.origin[0] - d, self.origin[1] - d],
            self.cell,
            self.width + 2 * by,
            self.height + 2 * by,
        )
    }
}
