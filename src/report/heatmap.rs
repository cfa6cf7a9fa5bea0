//! A 2-D map on a uniform grid (orders on x, Hz on y) with a colour bar.

use plotters::prelude::*;

use super::axes::{self, GridLines, XAxis};
use super::png::{self, Area};
use super::style::{self, Frame, AXIS_LABEL_PX, TICK_PX};
use super::ReportError;

const CHART: &str = "heatmap";

/// How values map to colour.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ColourScale {
    /// Linear from the grid's minimum to its maximum.
    #[default]
    Linear,
    /// 20·log10(value / max), dB re the grid's maximum, over the top
    /// `range_db` dB; lower values and values ≤ 0 show as the bottom colour.
    Decibel {
        /// Dynamic range shown, dB (> 0; 40–60 dB suits vibration maps).
        range_db: f64,
    },
}

/// A grid of values, row-major: `values[row * columns + column]`, row 0 at
/// the bottom (lowest y), column 0 at the left (lowest x).
#[derive(Debug, Clone, Copy)]
pub struct Grid<'a> {
    /// Cell values, `rows × columns` of them.
    pub values: &'a [f64],
    /// Cells along x.
    pub columns: usize,
    /// Cells along y.
    pub rows: usize,
}

/// Parameters of a heatmap.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeatmapChart {
    /// Title, axis labels with units (`"order"`, `"frequency, Hz"`), size.
    pub frame: Frame,
    /// x of the grid's left and right edges, in the x axis' unit.
    pub x_range: (f64, f64),
    /// y of the grid's bottom and top edges, in the y axis' unit.
    pub y_range: (f64, f64),
    /// Colour-bar label with the unit of the *scaled* value: `"amplitude,
    /// m/s²"` for [`ColourScale::Linear`], `"amplitude, dB re max"` for
    /// [`ColourScale::Decibel`].
    pub colour_label: String,
    /// Value-to-colour mapping.
    pub scale: ColourScale,
}

/// Width of the colour-bar panel (bar, ticks and label), px.
const COLOUR_BAR_PANEL_PX: u32 = 120;

/// Renders the map; returns PNG bytes. Cost is one colour lookup per plot
/// pixel whatever the grid size (each pixel shows the cell under its centre).
pub fn heatmap(params: &HeatmapChart, grid: Grid<'_>) -> Result<Vec<u8>, ReportError> {
    validate(params, grid)?;
    let (lo, hi) = colour_limits(params.scale, grid.values);
    png::render(CHART, params.frame.size, |root| {
        draw(root, params, grid, (lo, hi))
    })
}

fn validate(params: &HeatmapChart, grid: Grid<'_>) -> Result<(), ReportError> {
    if grid.columns == 0 || grid.rows == 0 || grid.values.len() != grid.columns * grid.rows {
        return Err(ReportError::invalid(
            CHART,
            "grid",
            format!(
                "{} values for {} rows × {} columns",
                grid.values.len(),
                grid.rows,
                grid.columns
            ),
        ));
    }
    style::check_finite(CHART, "grid.values", grid.values)?;
    for (name, (a, b)) in [("x_range", params.x_range), ("y_range", params.y_range)] {
        if !(a.is_finite() && b.is_finite() && a < b) {
            return Err(ReportError::invalid(
                CHART,
                name,
                format!("needs finite low < high, got {a} .. {b}"),
            ));
        }
    }
    if let ColourScale::Decibel { range_db } = params.scale {
        if !(range_db.is_finite() && range_db > 0.0) {
            return Err(ReportError::invalid(
                CHART,
                "scale.range_db",
                "must be finite and > 0 dB",
            ));
        }
    }
    Ok(())
}

/// The scaled value of a cell (identity, or dB re `max`).
fn scaled(scale: ColourScale, max: f64, v: f64) -> f64 {
    match scale {
        ColourScale::Linear => v,
        ColourScale::Decibel { range_db } => {
            if v > 0.0 && max > 0.0 {
                (20.0 * (v / max).log10()).max(-range_db)
            } else {
                -range_db
            }
        }
    }
}

fn colour_limits(scale: ColourScale, values: &[f64]) -> (f64, f64) {
    let (lo, hi) = style::extent(values.iter().copied()).unwrap_or((0.0, 1.0));
    match scale {
        ColourScale::Linear if hi > lo => (lo, hi),
        ColourScale::Linear => style::padded(lo, hi, 0.5),
        ColourScale::Decibel { range_db } => (-range_db, 0.0),
    }
}

/// Viridis (van der Walt & Smith, matplotlib 2015): perceptually uniform,
/// readable in grey and by most colour-blind readers. Nine stops at
/// 0, 1/8, ..., 1, interpolated linearly in RGB.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2d, 0x7b),
    (0x3b, 0x52, 0x8b),
    (0x2c, 0x72, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x28, 0xae, 0x80),
    (0x5e, 0xc9, 0x62),
    (0xad, 0xdc, 0x30),
    (0xfd, 0xe7, 0x25),
];

/// Colour of `t` in [0, 1] (clamped).
pub fn viridis(t: f64) -> RGBColor {
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw(
    root: &Area<'_>,
    params: &HeatmapChart,
    grid: Grid<'_>,
    (lo, hi): (f64, f64),
) -> Result<(), ReportError> {
    let body = axes::titled(root, &params.frame.title, CHART)?;
    let (width, _) = body.dim_in_pixel();
    let (map_area, bar_area) = body.split_horizontally(width.saturating_sub(COLOUR_BAR_PANEL_PX));
    let mut chart = axes::build(
        &map_area,
        params.x_range,
        params.y_range,
        XAxis::Labelled,
        CHART,
    )?;
    let frame = &params.frame;

    let max = grid
        .values
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let plot = chart.plotting_area().strip_coord_spec();
    let (w_px, h_px) = plot.dim_in_pixel();
    for py in 0..h_px {
        // Pixel row 0 is the top: the highest grid row.
        let row = ((h_px - 1 - py) as f64 + 0.5) / h_px as f64 * grid.rows as f64;
        let row = (row as usize).min(grid.rows - 1);
        for px in 0..w_px {
            let column = ((px as f64 + 0.5) / w_px as f64 * grid.columns as f64) as usize;
            let v = grid.values[row * grid.columns + column.min(grid.columns - 1)];
            let t = (scaled(params.scale, max, v) - lo) / (hi - lo);
            plot.draw_pixel((px as i32, py as i32), &viridis(t))
                .map_err(ReportError::draw(CHART))?;
        }
    }
    axes::draw_mesh(
        &mut chart,
        (&frame.x_label, &frame.y_label),
        XAxis::Labelled,
        GridLines::Hidden,
        CHART,
    )?;
    draw_colour_bar(&bar_area, params, (lo, hi))
}

fn draw_colour_bar(
    area: &Area<'_>,
    params: &HeatmapChart,
    (lo, hi): (f64, f64),
) -> Result<(), ReportError> {
    // Same vertical margins as the map so the bar spans the plot's height.
    let mut bar = ChartBuilder::on(area)
        .margin_top(axes::MARGIN_PX)
        .margin_bottom(axes::MARGIN_PX + axes::X_LABEL_AREA_PX)
        .margin_left(8)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(ReportError::draw(CHART))?;
    let (_, h_px) = bar.plotting_area().dim_in_pixel();
    let steps = h_px.max(2) as usize;
    let cells = (0..steps).map(|i| {
        let a = lo + (hi - lo) * i as f64 / steps as f64;
        let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
        let t = (i as f64 + 0.5) / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], viridis(t).filled())
    });
    bar.draw_series(cells).map_err(ReportError::draw(CHART))?;
    bar.configure_mesh()
        .disable_mesh()
        .set_tick_mark_size(LabelAreaPosition::Right, 6)
        .disable_x_axis()
        .label_style(style::text(TICK_PX)?)
        .axis_desc_style(style::text(AXIS_LABEL_PX)?)
        .y_labels(8)
        .y_label_formatter(&|v| axes::tick_label(*v))
        .y_desc(params.colour_label.as_str())
        .draw()
        .map_err(ReportError::draw(CHART))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_hits_its_stops() {
        assert_eq!(viridis(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(viridis(0.5), RGBColor(0x21, 0x91, 0x8c));
        assert_eq!(viridis(1.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(viridis(7.0), viridis(1.0));
    }

    #[test]
    fn decibels_are_relative_to_max_and_floored() {
        let scale = ColourScale::Decibel { range_db: 60.0 };
        assert_eq!(scaled(scale, 10.0, 10.0), 0.0);
        assert!((scaled(scale, 10.0, 1.0) + 20.0).abs() < 1e-12);
        assert_eq!(scaled(scale, 10.0, 1e-9), -60.0);
        assert_eq!(scaled(scale, 10.0, 0.0), -60.0);
    }
}
