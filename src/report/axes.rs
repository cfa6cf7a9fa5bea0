//! Cartesian axes as every chart draws them: same fonts, grid and legend.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::png::Area;
use super::style::{self, AXIS_LABEL_PX, TICK_PX, TITLE_PX};
use super::ReportError;

/// A chart with linear f64 axes on the in-memory canvas.
pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Room for tick labels plus the axis label, px.
pub(crate) const X_LABEL_AREA_PX: u32 = 48;
pub(crate) const Y_LABEL_AREA_PX: u32 = 78;
/// Blank border around the axes, px.
pub(crate) const MARGIN_PX: u32 = 12;

/// Draws the title (if any) and returns the area left below it.
pub(crate) fn titled<'b>(
    root: &Area<'b>,
    title: &str,
    chart: &'static str,
) -> Result<Area<'b>, ReportError> {
    if title.is_empty() {
        return Ok(root.clone());
    }
    root.titled(title, style::text(TITLE_PX)?)
        .map_err(ReportError::draw(chart))
}

/// Which tick labels and axis descriptions a panel shows.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum XAxis {
    /// Ticks and label (a lone chart, or the bottom panel of a stack).
    Labelled,
    /// Grid only: a panel above another that shares its x axis.
    Shared,
}

/// Builds axes over `x` × `y` on `area` (no drawing yet).
pub(crate) fn build<'a, 'b>(
    area: &'a Area<'b>,
    x: (f64, f64),
    y: (f64, f64),
    x_axis: XAxis,
    chart: &'static str,
) -> Result<Chart<'a, 'b>, ReportError> {
    let x_area = match x_axis {
        XAxis::Labelled => X_LABEL_AREA_PX,
        XAxis::Shared => 4,
    };
    ChartBuilder::on(area)
        .margin(MARGIN_PX)
        .margin_right(MARGIN_PX + 8)
        .x_label_area_size(x_area)
        .y_label_area_size(Y_LABEL_AREA_PX)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(ReportError::draw(chart))
}

/// Whether grid lines are drawn across the plot.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum GridLines {
    /// Light grid behind line charts.
    Shown,
    /// None: over an image (a heatmap) grid lines only add noise.
    Hidden,
}

/// Draws grid, ticks and axis labels in the report's fonts.
pub(crate) fn draw_mesh(
    chart: &mut Chart<'_, '_>,
    (x_label, y_label): (&str, &str),
    x_axis: XAxis,
    grid: GridLines,
    name: &'static str,
) -> Result<(), ReportError> {
    let tick = style::text(TICK_PX)?;
    let desc = style::text(AXIS_LABEL_PX)?;
    let mut mesh = chart.configure_mesh();
    mesh.label_style(tick)
        .axis_desc_style(desc)
        .y_desc(y_label)
        .x_labels(10)
        .y_labels(8)
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205));
    if grid == GridLines::Hidden {
        mesh.disable_mesh();
    }
    match x_axis {
        XAxis::Labelled => {
            mesh.x_desc(x_label);
        }
        XAxis::Shared => {
            mesh.x_label_formatter(&|_| String::new());
        }
    }
    mesh.draw().map_err(ReportError::draw(name))
}

/// Builds axes over `x` × `y` on `area` and draws their light grid, ticks
/// and `labels` (x, y): what every line chart starts from.
pub(crate) fn gridded<'a, 'b>(
    area: &'a Area<'b>,
    (x, y): ((f64, f64), (f64, f64)),
    labels: (&str, &str),
    x_axis: XAxis,
    chart: &'static str,
) -> Result<Chart<'a, 'b>, ReportError> {
    let mut axes = build(area, x, y, x_axis, chart)?;
    draw_mesh(&mut axes, labels, x_axis, GridLines::Shown, chart)?;
    Ok(axes)
}

/// Where a legend goes inside the plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// Top left corner.
    UpperLeft,
    /// Top right corner.
    #[default]
    UpperRight,
    /// Bottom left corner.
    LowerLeft,
    /// Bottom right corner.
    LowerRight,
}

/// Draws the legend of every series that was given a label.
pub(crate) fn draw_legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    position: LegendPosition,
    name: &'static str,
) -> Result<(), ReportError> {
    let position = match position {
        LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
        LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
        LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
        LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
    };
    chart
        .configure_series_labels()
        .position(position)
        .label_font(style::text(TICK_PX)?)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .margin(8)
        .draw()
        .map_err(ReportError::draw(name))
}

/// Tick text: plain decimals for ordinary magnitudes, scientific notation for
/// very large or small ones, and no float noise (0.30000000000000004).
pub(crate) fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".to_string();
    }
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.1e}");
        return s.replace(".0e", "e");
    }
    // Six significant digits, then trailing zeros trimmed.
    let decimals = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::tick_label;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.1 + 0.2), "0.3");
        assert_eq!(tick_label(2500.0), "2500");
        assert_eq!(tick_label(-1.5), "-1.5");
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(2e-5), "2e-5");
        assert_eq!(tick_label(1.5e6), "1.5e6");
        assert_eq!(tick_label(0.004), "0.004");
    }
}
