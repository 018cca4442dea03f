//! A plain height field: row-major heights in metres on a square grid (what erosion works on).

/// Heights in metres, row-major, `width x height` samples `cell` metres apart.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightField {
    width: usize,
    height: usize,
    cell: f64,
    data: Vec<f32>,
}

impl HeightField {
    /// A field from row-major `data`.
    ///
    /// # Panics
    /// If `data.len() != width * height` (a programming error, not user input).
    #[must_use]
    pub fn new(width: usize, height: usize, cell: f64, data: Vec<f32>) -> Self {
        assert_eq!(data.len(), width * height, "one height per sample");
        Self {
            width,
            height,
            cell,
            data,
        }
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

    /// Metres between samples.
    #[must_use]
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// The heights.
    #[must_use]
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// The heights, to change in place.
    #[must_use]
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// The height at column `c`, row `r`.
    #[must_use]
    pub fn get(&self, c: usize, r: usize) -> f32 {
        self.data[r * self.width + c]
    }

    /// The field's heights, consuming it.
    #[must_use]
    pub fn into_data(self) -> Vec<f32> {
        self.data
    }

    /// Sum of all heights times the cell area: the volume above 0 m, in cubic metres.
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.data.iter().map(|&h| f64::from(h)).sum::<f64>() * self.cell * self.cell
    }
}
