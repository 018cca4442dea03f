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
    /// The cells' size on the ground, where the file says it (a GeoTIFF's pixel scale).
    pub cells: Option<GroundCells>,
}

/// The size of a DEM's cells on the ground, from a GeoTIFF's tags: its pixel scale in a
/// projection's metres or feet, or in degrees of latitude and longitude turned into metres on
/// the WGS 84 ellipsoid at the DEM's middle row.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundCells {
    /// Metres between columns.
    pub x: f64,
    /// Metres between rows.
    pub y: f64,
    /// What the tags said, for people: `30 m (projected)` or `1" x 1" at 36.6° N`.
    pub source: String,
}

/// Largest difference between a cell's sides, as a share, that counts as square.
const SQUARE_TOLERANCE: f64 = 1e-3;

impl Dem {
    /// The DEM on square cells and their side in metres: as it is where its cells are square
    /// (within a tenth of a per cent, the mean side), else with the axis of the longer spacing
    /// resampled linearly to the shorter one (a 1" DEM at 36.6° N, 24.9 m x 30.9 m: rows every
    /// 24.9 m). `None` without [`Self::cells`].
    ///
    /// # Errors
    /// The resampled field would be larger than [`MAX_DEM_SAMPLES`].
    pub fn on_square_cells(&self) -> Option<Result<(Dem, f64), String>> {
        let cells = self.cells.as_ref()?;
        let (x, y) = (cells.x, cells.y);
        if ((x - y) / x.min(y)).abs() <= SQUARE_TOLERANCE {
            return Some(Ok((self.clone(), 0.5 * (x + y))));
        }
        let side = x.min(y);
        let square = GroundCells {
            x: side,
            y: side,
            source: cells.source.clone(),
        };
        // The axis of the longer spacing is resampled: the rows where they lie further apart
        // than the columns, else the columns.
        let rows = y > x;
        let (old, spacing) = if rows {
            (self.height, y)
        } else {
            (self.width, x)
        };
        if old < 2 {
            // One sample across: nothing to resample.
            let dem = Dem {
                cells: Some(square),
                ..self.clone()
            };
            return Some(Ok((dem, side)));
        }
        let new = ((old - 1) as f64 * spacing / side).round() as usize + 1;
        let (w, h) = if rows {
            (self.width, new)
        } else {
            (new, self.height)
        };
        if let Err(e) = check_samples(w, h) {
            return Some(Err(format!("on square cells of {side:.2} m: {e}")));
        }
        // Position `k` of the new axis in samples of the old one: the sample before it and the
        // share of the way to the next.
        let at = |k: usize| {
            let t = (k as f64 * side / spacing).min((old - 1) as f64);
            let i = (t.floor() as usize).min(old - 2);
            (i, (t - i as f64) as f32)
        };
        let z = |c: usize, r: usize| self.heights[r * self.width + c];
        let mut heights = Vec::with_capacity(w * h);
        for r in 0..h {
            for c in 0..w {
                heights.push(if rows {
                    let (i, f) = at(r);
                    z(c, i) + f * (z(c, i + 1) - z(c, i))
                } else {
                    let (i, f) = at(c);
                    z(i, r) + f * (z(i + 1, r) - z(i, r))
                });
            }
        }
        let dem = Dem {
            width: w,
            height: h,
            heights,
            missing: self.missing,
            cells: Some(square),
        };
        Some(Ok((dem, side)))
    }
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
    let extension = extension(path);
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
        "tif" | "tiff" => return read_tiff(&bytes, range).map_err(format),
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
        cells: None,
    })
}

/// `path`'s extension, lower case ("" without one): what [`read_dem`] reads it as.
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}

/// Whether [`read_dem`] reads `path` in a format that can give its cells' size (a GeoTIFF's
/// tags, [`Dem::cells`]); the others need it from the user.
#[must_use]
pub fn may_give_cell_size(path: &Path) -> bool {
    matches!(extension(path).as_str(), "tif" | "tiff")
}

/// A single-band TIFF (a GeoTIFF DEM) as metres: unsigned samples mapped by `range` where
/// given (0 to the type's largest value), else taken as metres; signed and float samples as
/// metres; the file's GDAL nodata value matched on the samples as stored; the cells' size from
/// its GeoTIFF tags where they give one.
fn read_tiff(bytes: &[u8], range: Option<HeightRange>) -> Result<Dem, String> {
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
    let cells = ground_cells(&mut decoder, h);
    Ok(Dem {
        width: w,
        height: h,
        heights,
        missing,
        cells,
    })
}

/// GeoTIFF keys (GeoTIFF 1.1, OGC 19-008r4) and values this reader uses.
const MODEL_TYPE_KEY: u16 = 1024;
const PROJECTED_LINEAR_UNITS_KEY: u16 = 3076;
const GEOGRAPHIC_ANGULAR_UNITS_KEY: u16 = 2054;
const MODEL_PROJECTED: u16 = 1;
const MODEL_GEOGRAPHIC: u16 = 2;
const UNIT_DEGREE: u16 = 9102;

/// The cells' size from a GeoTIFF's pixel scale and keys: `None` where the file has no pixel
/// scale (or only a transformation matrix), no model type, or units this reader does not know.
fn ground_cells<R: std::io::Read + std::io::Seek>(
    decoder: &mut tiff::decoder::Decoder<R>,
    rows: usize,
) -> Option<GroundCells> {
    use tiff::tags::Tag;
    let scale = decoder.get_tag_f64_vec(Tag::ModelPixelScaleTag).ok()?;
    let (sx, sy) = (scale.first()?.abs(), scale.get(1)?.abs());
    if !(sx.is_finite() && sy.is_finite() && sx > 0.0 && sy > 0.0) {
        return None;
    }
    let directory = decoder.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).ok()?;
    // A header of four shorts, then four a key: id, where the value is (0: in the key), count,
    // value.
    let key = |id: u16| {
        directory
            .get(4..)?
            .chunks_exact(4)
            .find(|k| k[0] == id && k[1] == 0)
            .map(|k| k[3])
    };
    match key(MODEL_TYPE_KEY)? {
        MODEL_PROJECTED => {
            let (metres, unit) = match key(PROJECTED_LINEAR_UNITS_KEY) {
                Some(9001) | None => (1.0, "m"),
                Some(9002) => (0.3048, "ft"),
                Some(9003) => (1200.0 / 3937.0, "US survey ft"),
                Some(_) => return None,
            };
            let source = if (sx - sy).abs() <= SQUARE_TOLERANCE * sx.min(sy) {
                format!("{sx} {unit} (projected)")
            } else {
                format!("{sx} x {sy} {unit} (projected)")
            };
            Some(GroundCells {
                x: sx * metres,
                y: sy * metres,
                source,
            })
        }
        MODEL_GEOGRAPHIC => {
            if key(GEOGRAPHIC_ANGULAR_UNITS_KEY).is_some_and(|u| u != UNIT_DEGREE) {
                return None;
            }
            // The tie point: raster (i, j) at longitude x, latitude y; rows run south.
            let tie = decoder.get_tag_f64_vec(Tag::ModelTiepointTag).ok()?;
            let (j, lat0) = (*tie.get(1)?, *tie.get(4)?);
            let lat = lat0 - ((rows as f64 - 1.0) / 2.0 - j) * sy;
            if !(lat.is_finite() && lat.abs() < 89.0) {
                return None;
            }
            let (x, y) = metres_per_degree(lat);
            let arc = |d: f64| {
                let seconds = d * 3600.0;
                if (seconds - seconds.round()).abs() < 1e-6 {
                    format!("{}\"", seconds.round())
                } else {
                    format!("{d}°")
                }
            };
            let hemisphere = if lat >= 0.0 { 'N' } else { 'S' };
            Some(GroundCells {
                x: sx * x,
                y: sy * y,
                source: format!(
                    "{} x {} at {:.1}° {hemisphere}",
                    arc(sx),
                    arc(sy),
                    lat.abs()
                ),
            })
        }
        _ => None,
    }
}

/// Metres per degree of longitude and of latitude at `lat` degrees on the WGS 84 ellipsoid
/// (the radii of curvature in the prime vertical and the meridian).
fn metres_per_degree(lat: f64) -> (f64, f64) {
    const A: f64 = 6_378_137.0;
    const E2: f64 = 6.694_379_990_14e-3;
    let phi = lat.to_radians();
    let w = 1.0 - E2 * phi.sin().powi(2);
    let prime = A / w.sqrt();
    let meridian = A * (1.0 - E2) / (w * w.sqrt());
    let radian = std::f64::consts::PI / 180.0;
    (prime * phi.cos() * radian, meridian * radian)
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

    /// Writes a `w x h` float GeoTIFF of `values` with a pixel scale, a tie point and GeoTIFF
    /// keys (`(id, value)` pairs), each where given.
    fn write_geotiff(
        path: &Path,
        (w, h): (u32, u32),
        values: &[f32],
        scale: Option<[f64; 3]>,
        tie: Option<[f64; 6]>,
        keys: &[(u16, u16)],
    ) {
        use tiff::tags::Tag;
        let file = std::fs::File::create(path).unwrap();
        let mut tiff = TiffEncoder::new(file).unwrap();
        let mut image = tiff.new_image::<colortype::Gray32Float>(w, h).unwrap();
        if let Some(scale) = scale {
            image
                .encoder()
                .write_tag(Tag::ModelPixelScaleTag, &scale[..])
                .unwrap();
        }
        if let Some(tie) = tie {
            image
                .encoder()
                .write_tag(Tag::ModelTiepointTag, &tie[..])
                .unwrap();
        }
        if !keys.is_empty() {
            let mut directory = vec![1u16, 1, 0, keys.len() as u16];
            for &(id, value) in keys {
                directory.extend([id, 0, 1, value]);
            }
            image
                .encoder()
                .write_tag(Tag::GeoKeyDirectoryTag, &directory[..])
                .unwrap();
        }
        image.write_data(values).unwrap();
    }

    /// A GeoTIFF's tags give its cells: projected metres and feet as they are; 3 arc-seconds
    /// at 36.6° N as 74.6 m by 92.5 m (the lengths of a degree on WGS 84 there), resampled to
    /// rows 74.6 m apart by linear interpolation; without a pixel scale or a model type, none.
    #[test]
    fn a_geotiffs_tags_give_its_cells_on_the_ground() {
        let dir = std::env::temp_dir().join(format!("landform-geotiff-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("dem.tif");
        let (w, h) = (3u32, 5u32);
        // Heights 10 m a row.
        let values: Vec<f32> = (0..w * h).map(|i| (i / w) as f32 * 10.0).collect();
        let projected = [
            (MODEL_TYPE_KEY, MODEL_PROJECTED),
            (PROJECTED_LINEAR_UNITS_KEY, 9001),
        ];
        write_geotiff(
            &path,
            (w, h),
            &values,
            Some([30.0, 30.0, 0.0]),
            None,
            &projected,
        );
        let dem = read_dem(&path, None, None).unwrap();
        let cells = dem.cells.clone().expect("cells");
        assert_eq!((cells.x, cells.y), (30.0, 30.0));
        assert_eq!(cells.source, "30 m (projected)");
        let (square, side) = dem.on_square_cells().unwrap().unwrap();
        assert_eq!((side, square.heights.clone()), (30.0, dem.heights));
        let feet = [
            (MODEL_TYPE_KEY, MODEL_PROJECTED),
            (PROJECTED_LINEAR_UNITS_KEY, 9002),
        ];
        write_geotiff(
            &path,
            (w, h),
            &values,
            Some([100.0, 100.0, 0.0]),
            None,
            &feet,
        );
        let cells = read_dem(&path, None, None).unwrap().cells.expect("cells");
        assert!((cells.x - 30.48).abs() < 1e-9 && (cells.y - 30.48).abs() < 1e-9);
        // Geographic: the middle row (2) at 36.6° N.
        let arc = 1.0 / 1200.0;
        let tie = [0.0, 0.0, 0.0, -84.2, 36.6 + 2.0 * arc, 0.0];
        let geographic = [
            (MODEL_TYPE_KEY, MODEL_GEOGRAPHIC),
            (GEOGRAPHIC_ANGULAR_UNITS_KEY, UNIT_DEGREE),
        ];
        write_geotiff(
            &path,
            (w, h),
            &values,
            Some([arc, arc, 0.0]),
            Some(tie),
            &geographic,
        );
        let dem = read_dem(&path, None, None).unwrap();
        let cells = dem.cells.clone().expect("cells");
        assert_eq!(cells.source, "3\" x 3\" at 36.6° N");
        assert!((cells.x - 74.6).abs() < 0.1, "{}", cells.x);
        assert!((cells.y - 92.5).abs() < 0.1, "{}", cells.y);
        let (square, side) = dem.on_square_cells().unwrap().unwrap();
        assert_eq!(side, cells.x);
        // 4 rows of 92.5 m are 4.96 of 74.6 m: 6 rows, the last clamped to the old last.
        assert_eq!((square.width, square.height), (3, 6));
        for r in 0..6 {
            let want = ((r as f64 * cells.x / cells.y).min(4.0) * 10.0) as f32;
            let got = square.heights[r * 3 + 1];
            assert!((got - want).abs() < 1e-3, "row {r}: {got} against {want}");
        }
        // No pixel scale, or no model type: no cells.
        write_geotiff(&path, (w, h), &values, None, None, &projected);
        assert_eq!(read_dem(&path, None, None).unwrap().cells, None);
        write_geotiff(&path, (w, h), &values, Some([30.0, 30.0, 0.0]), None, &[]);
        let dem = read_dem(&path, None, None).unwrap();
        assert!(dem.cells.is_none() && dem.on_square_cells().is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
