//! The one font every chart uses: DejaVu Sans, compiled into the binary.
//!
//! plotters is built with its `ab_glyph` backend and without `ttf`, so it
//! never looks at the system's fonts: a family exists only once registered
//! here. That is what lets the charts render on a headless CI machine with no
//! fonts installed, and makes them look the same everywhere.

use std::sync::OnceLock;

use plotters::style::{register_font, FontFamily, FontStyle};

use super::ReportError;

/// Family name under which DejaVu Sans is registered; every chart asks for it.
pub const FAMILY: &str = "axlebox-dejavu-sans";

/// plotters' own defaults (legend text, some element examples) ask for
/// `"sans-serif"`; registering the same faces under it means nothing can fall
/// through to a missing font.
const PLOTTERS_DEFAULT_FAMILY: &str = "sans-serif";

static REGISTERED: OnceLock<Result<(), ()>> = OnceLock::new();

/// Registers the embedded faces (regular, bold, oblique) once per process.
///
/// Cheap after the first call; every chart calls it, so callers never need to.
pub fn ensure_registered() -> Result<(), ReportError> {
    REGISTERED
        .get_or_init(|| {
            let faces: [(FontStyle, &'static [u8]); 3] = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
                (FontStyle::Oblique, dejavu::sans::oblique()),
            ];
            for family in [FAMILY, PLOTTERS_DEFAULT_FAMILY] {
                for (style, bytes) in faces {
                    register_font(family, style, bytes).map_err(|_| ())?;
                }
            }
            Ok(())
        })
        .map_err(|()| ReportError::Font)
}

/// The registered family, after making sure it is registered.
pub fn family() -> Result<FontFamily<'static>, ReportError> {
    ensure_registered()?;
    Ok(FontFamily::Name(FAMILY))
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    const SIZE_PX: (u32, u32) = (240, 60);

    /// Renders `text` on a white canvas and counts pixels that are not white.
    fn inked_pixels(text: &str) -> usize {
        let family = family().expect("font registers");
        let mut buffer = vec![0u8; (SIZE_PX.0 * SIZE_PX.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, SIZE_PX).into_drawing_area();
            root.fill(&WHITE).unwrap();
            root.draw(&Text::new(
                text.to_string(),
                (10, 20),
                (family, 24.0).into_font().color(&BLACK),
            ))
            .unwrap();
            root.present().unwrap();
        }
        buffer
            .chunks_exact(3)
            .filter(|p| p != &[255, 255, 255])
            .count()
    }

    #[test]
    fn registration_is_idempotent() {
        ensure_registered().unwrap();
        ensure_registered().unwrap();
    }

    #[test]
    fn text_renders_from_embedded_font() {
        // An empty string draws nothing; a word must ink a plausible area:
        // 24 px glyphs, 5 letters, at least ~20 inked pixels per letter.
        const MIN_INK_PER_GLYPH: usize = 20;
        assert_eq!(inked_pixels(""), 0);
        let ink = inked_pixels("Axle²");
        assert!(ink > 5 * MIN_INK_PER_GLYPH, "only {ink} pixels inked");
    }

    #[test]
    fn different_text_draws_different_pixels() {
        // Real glyph outlines, not one placeholder box per character.
        assert_ne!(inked_pixels("iiiii"), inked_pixels("WWWWW"));
    }
}
