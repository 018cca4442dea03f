//! Reading a height field back: a real DEM or a Landform heightmap, so `landform analyze --dem`
//! measures real land with the same functions as a generated world.

use std::path::{Path, PathBuf};

use crate::HeightRange;

/// Largest samples a DEM may hold (a 16k x 16k square): bounds the memory a file can ask for.
pub const MAX_DEM_SAMPLES: usize = 1 << 28;

/// A height field read from a file, metres, row-major (row 0 first in the file).
#[derive(Debug, Clone, PartialEq)]
pub struct Dem {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Heights, metres.
    pub heights: Vec<f32>,
}

/// Why a DEM could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file is not an image the reader knows, or is broken.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// Reads `path` as heights: a greyscale PNG (16 or 8 bits) or a RAW `.r16` / `.raw`
/// (16-bit little-endian, square unless `size` gives `[width, height]`). A value `v` of
/// `max` (65535 or 255) is `range.min + v / max * (range.max - range.min)` metres; without a
/// range, the `height_range` of a `world.json`, `terrain.json` or `manifest.json` beside the
/// file where there is one, else the value itself in metres (DEMs stored as whole metres).
///
/// # Errors
/// [`DemError`] naming the file: unreadable, not a greyscale PNG or a RAW file of the size
/// given, larger than [`MAX_DEM_SAMPLES`], or of another format (GeoTIFF is not read: convert
/// it to a 16-bit PNG or RAW first).
pub fn read_dem(
    path: &Path,
    size: Option<[usize; 2]>,
    range: Option<HeightRange>,
) -> Result<Dem, DemError> {
    let format = |message: String| DemError::Format {
        path: path.to_path_buf(),
        message,
    };
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let bytes = std::fs::read(path).map_err(|source| DemError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let (width, height, values, max) = match extension.as_str() {
        "png" => {
            let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
                .map_err(|e| format(format!("not a PNG image: {e}")))?;
            let (w, h) = (image.width() as usize, image.height() as usize);
            check_samples(w, h).map_err(format)?;
            match image {
                image::DynamicImage::ImageLuma16(g) => (w, h, g.into_raw(), 65535.0),
                image::DynamicImage::ImageLuma8(g) => (
                    w,
                    h,
                    g.into_raw().into_iter().map(u16::from).collect(),
                    255.0,
                ),
                other => {
                    return Err(format(format!(
                        "a DEM is a greyscale PNG (8 or 16 bits), this one is {:?}",
                        other.color()
                    )))
                }
            }
        }
        "r16" | "raw" => {
            if bytes.len() % 2 != 0 {
                return Err(format(format!(
                    "{} bytes: a 16-bit RAW file holds an even number",
                    bytes.len()
                )));
            }
            let count = bytes.len() / 2;
            let [w, h] = match size {
                Some(s) => s,
                None => {
                    let side = (count as f64).sqrt().round() as usize;
                    if side * side != count {
                        return Err(format(format!(
                            "{count} samples is not a square: give the size (--dem-size WxH)"
                        )));
                    }
                    [side, side]
                }
            };
            if w.checked_mul(h) != Some(count) {
                return Err(format(format!(
                    "{count} samples, not the {w}x{h} that --dem-size gives"
                )));
            }
            check_samples(w, h).map_err(format)?;
            let values = bytes
                .chunks_exact(2)
                .map(|b| u16::from_le_bytes([b[0], b[1]]))
                .collect();
            (w, h, values, 65535.0)
        }
        "tif" | "tiff" => {
            return Err(format(
                "GeoTIFF is not read: convert it to a 16-bit PNG or RAW first (for example \
                 `gdal_translate -of PNG -ot UInt16 in.tif out.png`) and give its --height-range"
                    .into(),
            ))
        }
        other => {
            return Err(format(format!(
                "unknown DEM format `.{}` (a 16-bit PNG, .r16 or .raw)",
                other.escape_debug()
            )))
        }
    };
    let range = range.or_else(|| range_beside(path));
    let heights = values
        .iter()
        .map(|&v| match range {
            Some(r) => r.min + f32::from(v) / max as f32 * (r.max - r.min),
            None => f32::from(v),
        })
        .collect();
    Ok(Dem {
        width,
        height,
        heights,
    })
}

fn check_samples(w: usize, h: usize) -> Result<(), String> {
    match w.checked_mul(h) {
        Some(n) if n > 0 && n <= MAX_DEM_SAMPLES => Ok(()),
        _ => Err(format!(
            "{w}x{h} samples: a DEM holds 1 to {MAX_DEM_SAMPLES} samples"
        )),
    }
}

/// The `height_range` of the Landform metadata file beside `path`, where there is one.
fn range_beside(path: &Path) -> Option<HeightRange> {
    let folder = path.parent()?;
    ["world.json", "terrain.json", "manifest.json"]
        .iter()
        .find_map(|name| {
            let text = std::fs::read_to_string(folder.join(name)).ok()?;
            let json: serde_json::Value = serde_json::from_str(&text).ok()?;
            let r = json.get("height_range")?;
            Some(HeightRange {
                min: r.get("min")?.as_f64()? as f32,
                max: r.get("max")?.as_f64()? as f32,
            })
        })
}
