//! A plain height field: row-major heights in metres over a region (what erosion works on).

use super::region::Region;
use super::world_grid::PlaneSizeError;

/// Heights in metres, row-major, one per sample of its region.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightField {
    region: Region,
    data: Vec<f32>,
}

impl HeightField {
    /// A field over `region` from row-major `data`.
    ///
    /// # Errors
    /// If `data` does not hold one height per sample of the region.
    pub fn new(region: Region, data: Vec<f32>) -> Result<Self, PlaneSizeError> {
        if data.len() == region.len() {
            Ok(Self { region, data })
        } else {
            Err(PlaneSizeError {
                plane: "heights".into(),
                got: data.len(),
                expected: region.len(),
            })
        }
    }

    /// Where the samples lie: size, cell and origin.
    #[must_use]
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// The heights.
    #[must_use]
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// The heights, to change in place (the length stays the region's).
    #[must_use]
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// The height at column `c`, row `r`.
    #[must_use]
    pub fn get(&self, c: usize, r: usize) -> f32 {
        self.data[r * self.region.width() + c]
    }

    /// The field's heights, consuming it.
    #[must_use]
    pub fn into_data(self) -> Vec<f32> {
        self.data
    }

    /// Sum of all heights times the cell area: the volume above 0 m, in cubic metres.
    #[must_use]
    pub fn volume(&self) -> f64 {
        let cell = self.region.cell();
        self.data.iter().map(|&h| f64::from(h)).sum::<f64>() * cell * cell
    }
}
