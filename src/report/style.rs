//! What every chart shares: its frame (title, axis labels, size), the colour
//! cycle and the font sizes.

use plotters::style::{RGBColor, TextStyle};

use super::{font, ReportError};

/// Smallest canvas a chart accepts: below this the axes, labels and legend
/// cannot all fit.
pub const MIN_SIZE_PX: SizePx = SizePx {
    width_px: 240,
    height_px: 160,
};
/// Largest canvas a chart accepts: 8000 px is four 4K screens wide, and caps
/// the RGB buffer at 192 MB whatever a caller passes.
pub const MAX_SIDE_PX: u32 = 8000;

/// Size of a chart, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SizePx {
    /// Width, px.
    pub width_px: u32,
    /// Height, px.
    pub height_px: u32,
}

impl Default for SizePx {
    /// 1000 × 500 px: readable embedded in a report page at full width.
    fn default() -> Self {
        Self {
            width_px: 1000,
            height_px: 500,
        }
    }
}

impl SizePx {
    pub(crate) fn validate(self, chart: &'static str) -> Result<(), ReportError> {
        let ok = |v: u32, min: u32| (min..=MAX_SIDE_PX).contains(&v);
        if !ok(self.width_px, MIN_SIZE_PX.width_px) || !ok(self.height_px, MIN_SIZE_PX.height_px) {
            return Err(ReportError::invalid(
                chart,
                "size",
                format!(
                    "{} × {} px is outside {} ..= {MAX_SIDE_PX} × {} ..= {MAX_SIDE_PX} px",
                    self.width_px, self.height_px, MIN_SIZE_PX.width_px, MIN_SIZE_PX.height_px
                ),
            ));
        }
        Ok(())
    }

    pub(crate) fn pair(self) -> (u32, u32) {
        (self.width_px, self.height_px)
    }
}

/// Title, axis labels and size: the part of every chart's parameters that is
/// not data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Frame {
    /// Caption drawn above the plot; empty for none.
    pub title: String,
    /// Horizontal axis label, with its unit (`"time, s"`).
    pub x_label: String,
    /// Vertical axis label, with its unit (`"acceleration, m/s²"`).
    pub y_label: String,
    /// Canvas size.
    pub size: SizePx,
}

impl Frame {
    /// A frame of the default size.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            size: SizePx::default(),
        }
    }

    /// The same frame at another size.
    pub fn with_size(mut self, width_px: u32, height_px: u32) -> Self {
        self.size = SizePx {
            width_px,
            height_px,
        };
        self
    }
}

/// Font sizes, px. Chosen so that ticks stay readable when a 1000 px chart
/// is shown at ~70 % in a report page.
pub(crate) const TITLE_PX: f64 = 22.0;
pub(crate) const AXIS_LABEL_PX: f64 = 16.0;
pub(crate) const TICK_PX: f64 = 13.0;
pub(crate) const ANNOTATION_PX: f64 = 12.0;

pub(crate) fn text(size_px: f64) -> Result<TextStyle<'static>, ReportError> {
    Ok(TextStyle::from((font::family()?, size_px)))
}

/// Colour cycle for series: the Tableau 10 palette (matplotlib's default),
/// distinguishable on white and mostly robust to colour-vision deficiency.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];

/// The `i`-th colour of the cycle.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Background of every chart.
pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);

/// Checks that every value is finite, naming the first that is not.
pub(crate) fn check_finite(
    chart: &'static str,
    field: &str,
    values: &[f64],
) -> Result<(), ReportError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ReportError::invalid(
            chart,
            format!("{field}[{i}]"),
            format!("must be finite, got {}", values[i]),
        )),
        None => Ok(()),
    }
}

/// A value range padded by `fraction` of its span on each side; a flat range
/// is widened to ±`fraction`·max(|v|, 1) so that plotters gets a real axis.
pub(crate) fn padded(min: f64, max: f64, fraction: f64) -> (f64, f64) {
    let span = max - min;
    if span > 0.0 {
        (min - fraction * span, max + fraction * span)
    } else {
        let half = fraction * min.abs().max(1.0);
        (min - half, max + half)
    }
}

/// Min and max of finite values (None for an empty iterator).
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}
