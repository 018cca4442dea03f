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
    /// Cells the file marks as holding no data (a GeoTIFF's GDAL nodata value, or NaN), given
    /// the lowest height of the rest: they drain like the sea.
    pub missing: usize,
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

/// Reads `path` as heights: a greyscale PNG (16 or 8 bits), a RAW `.r16` / `.raw` (16-bit
/// little-endian, square unless `size` gives `[width, height]`) or a single-band GeoTIFF
/// (`.tif`: 8, 16 or 32-bit integers or floats; its GDAL nodata cells get the lowest height of
/// the rest). An unsigned value `v` of `max` (65535 or 255) is `range.min + v / max *
/// (range.max - range.min)` metres; without a range, the `height_range` of a `world.json`,
/// `terrain.json` or `manifest.json` beside the file where there is one (not for TIFF), else
/// the value itself in metres (DEMs stored as metres). Signed and float samples are metres.
///
/// # Errors
/// [`DemError`] naming the file: unreadable, not an image this reader knows, not a single band,
/// a RAW file not of the size given, or larger than [`MAX_DEM_SAMPLES`].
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
            let not_png = |e: image::ImageError| format(format!("not a PNG image: {e}"));
            // The size from the header, before any pixel is decoded.
            let (w, h) = image::ImageReader::with_format(
                std::io::Cursor::new(&bytes),
                image::ImageFormat::Png,
            )
            .into_dimensions()
            .map_err(not_png)?;
            let (w, h) = (w as usize, h as usize);
            check_samples(w, h).map_err(format)?;
            let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
                .map_err(not_png)?;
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
            let (w, h, heights, missing) = read_tiff(&bytes, range).map_err(format)?;
            return Ok(Dem {
                width: w,
                height: h,
                heights,
                missing,
            });
        }
        other => {
            return Err(format(format!(
                "unknown DEM format `.{}` (a greyscale PNG, .r16, .raw or a GeoTIFF .tif)",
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
        missing: 0,
    })
}

/// A single-band TIFF (a GeoTIFF DEM) as metres: unsigned samples mapped by `range` where
/// given (0 to the type's largest value), else taken as metres; signed and float samples as
/// metres; the file's GDAL nodata value matched on the samples as stored.
/// Returns the size, the heights and how many cells held no data.
fn read_tiff(
    bytes: &[u8],
    range: Option<HeightRange>,
) -> Result<(usize, usize, Vec<f32>, usize), String> {
    use tiff::decoder::{Decoder, DecodingResult};
    let bad = |e: tiff::TiffError| format!("not a TIFF this reader knows: {e}");
    let mut decoder = Decoder::new(std::io::Cursor::new(bytes)).map_err(bad)?;
    let (w, h) = decoder.dimensions().map_err(bad)?;
    let (w, h) = (w as usize, h as usize);
    check_samples(w, h)?;
    match decoder.colortype().map_err(bad)? {
        tiff::ColorType::Gray(_) => {}
        other => {
            return Err(format!(
                "a DEM has one band of heights, this TIFF is {other:?}"
            ))
        }
    }
    let nodata: Option<f64> = decoder
        .get_tag_ascii_string(tiff::tags::Tag::GdalNodata)
        .ok()
        .and_then(|s| s.trim().trim_end_matches('\0').parse().ok());
    // The samples as the file holds them, and the largest value of an unsigned type, which
    // `range` maps to its top; nodata is the file's own value, so it is matched before scaling.
    let (values, unsigned_max): (Vec<f64>, Option<f64>) = match decoder.read_image().map_err(bad)? {
        DecodingResult::U8(v) => (v.into_iter().map(f64::from).collect(), Some(255.0)),
        DecodingResult::U16(v) => (v.into_iter().map(f64::from).collect(), Some(65535.0)),
        DecodingResult::I16(v) => (v.into_iter().map(f64::from).collect(), None),
        DecodingResult::I32(v) => (v.into_iter().map(f64::from).collect(), None),
        DecodingResult::F32(v) => (v.into_iter().map(f64::from).collect(), None),
        DecodingResult::F64(v) => (v, None),
        _ => return Err("the TIFF's sample type is not one a DEM uses".into()),
    };
    if values.len() != w * h {
        return Err(format!(
            "{} samples, not the {w}x{h} of its header",
            values.len()
        ));
    }
    let metres = |v: f64| match (range, unsigned_max) {
        (Some(r), Some(max)) => f64::from(r.min) + v / max * f64::from(r.max - r.min),
        _ => v,
    };
    let is_missing = |v: f64| !v.is_finite() || nodata == Some(v);
    let lowest = values
        .iter()
        .copied()
        .filter(|&v| !is_missing(v))
        .map(metres)
        .fold(f64::INFINITY, f64::min);
    if !lowest.is_finite() {
        return Err("every sample is marked as holding no data".into());
    }
    let missing = values.iter().filter(|&&v| is_missing(v)).count();
    let heights = values
        .into_iter()
        .map(|v| if is_missing(v) { lowest } else { metres(v) } as f32)
        .collect();
    Ok((w, h, heights, missing))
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

#[cfg(test)]
mod tests {
    use super::*;
    use tiff::encoder::{colortype, TiffEncoder};

    /// A 3x2 float GeoTIFF with one nodata cell reads back as metres, the nodata cell given
    /// the lowest height of the rest.
    #[test]
    fn a_float_geotiff_reads_as_metres_with_its_nodata_filled() {
        let dir = std::env::temp_dir().join(format!("landform-dem-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("dem.tif");
        let values = [120.5f32, 130.0, -9999.0, 110.25, 140.0, 150.0];
        {
            let file = std::fs::File::create(&path).unwrap();
            let mut tiff = TiffEncoder::new(file).unwrap();
            let mut image = tiff.new_image::<colortype::Gray32Float>(3, 2).unwrap();
            image
                .encoder()
                .write_tag(tiff::tags::Tag::GdalNodata, "-9999")
                .unwrap();
            image.write_data(&values).unwrap();
        }
        let dem = read_dem(&path, None, None).unwrap();
        assert_eq!((dem.width, dem.height, dem.missing), (3, 2, 1));
        assert_eq!(
            dem.heights,
            vec![120.5, 130.0, 110.25, 110.25, 140.0, 150.0]
        );
        // A 16-bit file with a range: nodata is the stored value, matched before scaling.
        {
            let file = std::fs::File::create(&path).unwrap();
            let mut tiff = TiffEncoder::new(file).unwrap();
            let mut image = tiff.new_image::<colortype::Gray16>(3, 1).unwrap();
            image
                .encoder()
                .write_tag(tiff::tags::Tag::GdalNodata, "0")
                .unwrap();
            image.write_data(&[0u16, 65535, 13107]).unwrap();
        }
        let range = HeightRange {
            min: 100.0,
            max: 200.0,
        };
        let dem = read_dem(&path, None, Some(range)).unwrap();
        assert_eq!(dem.missing, 1);
        assert_eq!(dem.heights, vec![120.0, 200.0, 120.0]);
        // An RGB TIFF is not a DEM.
        {
            let file = std::fs::File::create(&path).unwrap();
            let mut tiff = TiffEncoder::new(file).unwrap();
            tiff.write_image::<colortype::RGB8>(1, 1, &[1, 2, 3])
                .unwrap();
        }
        let err = read_dem(&path, None, None).unwrap_err().to_string();
        assert!(err.contains("one band"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
