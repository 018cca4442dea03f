//! 8-bit pictures.

use std::path::Path;

use crate::IoError;

fn save<P: image::Pixel<Subpixel = u8> + image::PixelWithColorType>(
    path: &Path,
    width: usize,
    height: usize,
    data: Vec<u8>,
) -> Result<(), IoError> {
    let img = image::ImageBuffer::<P, _>::from_raw(width as u32, height as u32, data)
        .expect("buffer sized to the image");
    img.save(path).map_err(|source| IoError::Image {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes an 8-bit grey PNG.
///
/// # Errors
/// If the file cannot be written.
pub fn write_gray8(path: &Path, width: usize, height: usize, data: Vec<u8>) -> Result<(), IoError> {
    save::<image::Luma<u8>>(path, width, height, data)
}

/// Writes an 8-bit RGB PNG.
///
/// # Errors
/// If the file cannot be written.
pub fn write_rgb8(path: &Path, width: usize, height: usize, data: Vec<u8>) -> Result<(), IoError> {
    save::<image::Rgb<u8>>(path, width, height, data)
}

/// Writes an 8-bit RGBA PNG.
///
/// # Errors
/// If the file cannot be written.
pub fn write_rgba8(path: &Path, width: usize, height: usize, data: Vec<u8>) -> Result<(), IoError> {
    save::<image::Rgba<u8>>(path, width, height, data)
}
