//! From a plotters drawing to PNG bytes, and from bytes to a file that is
//! either complete or absent.

use std::io::Write;
use std::path::Path;

use image::codecs::png::PngEncoder;
use image::{ColorType, ImageEncoder};
use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, IntoDrawingArea};

use super::style::{SizePx, BACKGROUND};
use super::ReportError;
use crate::io::AtomicFile;

/// The canvas every chart draws on: an RGB buffer in memory.
pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Draws on a fresh white canvas of `size` and returns it encoded as PNG.
pub(crate) fn render(
    chart: &'static str,
    size: SizePx,
    draw: impl FnOnce(&Area<'_>) -> Result<(), ReportError>,
) -> Result<Vec<u8>, ReportError> {
    size.validate(chart)?;
    let (width_px, height_px) = size.pair();
    let mut rgb = vec![0u8; width_px as usize * height_px as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size.pair()).into_drawing_area();
        root.fill(&BACKGROUND).map_err(ReportError::draw(chart))?;
        draw(&root)?;
        root.present().map_err(ReportError::draw(chart))?;
    }
    encode_rgb(chart, &rgb, size)
}

/// Encodes a packed 8-bit RGB buffer (row-major, top row first) as PNG.
pub(crate) fn encode_rgb(
    chart: &'static str,
    rgb: &[u8],
    size: SizePx,
) -> Result<Vec<u8>, ReportError> {
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(rgb, size.width_px, size.height_px, ColorType::Rgb8)
        .map_err(|source| ReportError::Encode { chart, source })?;
    Ok(png)
}

/// Writes `bytes` to `path` atomically with [`AtomicFile`]: to a temporary
/// file in the same directory, flushed to disk, then renamed over `path`. A
/// reader sees the old file or the new one, never half of one; on failure
/// the temporary file is removed and the error names `path`.
///
/// Works for any output (PNG, HTML); the name says what it is mostly for.
pub fn write_png(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes).map_err(|e| file.io_error(e))?;
    file.commit()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn encodes_rgb_that_decodes_back() {
        let size = SizePx {
            width_px: 3,
            height_px: 2,
        };
        let rgb: Vec<u8> = (0..18).map(|i| i * 10).collect();
        let png = encode_rgb("test", &rgb, size).unwrap();
        let back = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!(back.dimensions(), (3, 2));
        assert_eq!(back.into_raw(), rgb);
    }

    #[test]
    fn write_replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("chart.png");
        write_png(&path, b"first").unwrap();
        write_png(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert_eq!(entries(dir.path()), ["chart.png"]);
    }

    #[test]
    fn failure_names_the_path_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        // A directory that does not exist is unwritable for every user
        // (root included, unlike a chmod-ed directory).
        let path = dir.path().join("missing").join("chart.png");
        let err = write_png(&path, b"x").unwrap_err();
        assert!(
            err.to_string().contains(&path.display().to_string()),
            "{err}"
        );
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn failure_on_rename_removes_the_temp_file() {
        // Renaming a file over a non-empty directory fails after the temp
        // file was written: the temp must be cleaned up.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("occupied");
        fs::create_dir(&path).unwrap();
        fs::write(path.join("inside"), b"keep").unwrap();
        let err = write_png(&path, b"x").unwrap_err();
        assert!(err.to_string().contains("occupied"), "{err}");
        assert_eq!(entries(dir.path()), ["occupied"]);
    }
}
