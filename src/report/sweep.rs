//! A parameter sweep: y vs x with points joined by lines for several series
//! (e.g. ACSF vs fault size, outer/inner race, paper vs ours), optionally
//! with a second panel below sharing x (e.g. the absolute level).

use plotters::prelude::*;

use super::axes::{self, LegendPosition, XAxis};
use super::lines;
use super::png::{self, Area};
use super::style::{self, Frame};
use super::ReportError;

const CHART: &str = "sweep";

/// Point marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Marker {
    /// Filled circle.
    #[default]
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle.
    Triangle,
    /// Diagonal cross.
    Cross,
}

/// One series of a sweep.
#[derive(Debug, Clone, Copy)]
pub struct SweepSeries<'a> {
    /// The points and the line joining them: legend entry (`"outer race,
    /// ours"`, empty for none), swept parameter values in the x axis' unit,
    /// results in the panel's y unit, stroke.
    pub line: lines::Series<'a>,
    /// Marker at each point.
    pub marker: Marker,
    /// Colour index into [`super::PALETTE`]: give "paper" and "ours" of one
    /// case the same colour and different strokes/markers.
    pub colour: usize,
}

/// Parameters of a sweep chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepChart {
    /// Title, x label with unit, y label of the upper panel, size.
    pub frame: Frame,
    /// y label with unit of the lower panel (used only when the lower panel
    /// has series).
    pub lower_y_label: String,
    /// Where the legends go (both panels).
    pub legend: LegendPosition,
}

/// Marker radius, px.
const MARKER_PX: i32 = 5;
/// Share of the plot height given to the upper panel when there are two.
const UPPER_SHARE: f64 = 0.6;

/// Renders the sweep; `lower` empty means one panel. Returns PNG bytes.
pub fn sweep(
    params: &SweepChart,
    upper: &[SweepSeries<'_>],
    lower: &[SweepSeries<'_>],
) -> Result<Vec<u8>, ReportError> {
    let upper_ranges = ranges(upper)?;
    let lower_ranges = if lower.is_empty() {
        None
    } else {
        Some(ranges(lower)?)
    };
    // One x range for both panels.
    let (x_lo, x_hi) = match lower_ranges {
        Some((x, _)) => (upper_ranges.0 .0.min(x.0), upper_ranges.0 .1.max(x.1)),
        None => upper_ranges.0,
    };
    let x_range = style::padded(x_lo, x_hi, 0.05);
    png::render(CHART, params.frame.size, |root| {
        let body = axes::titled(root, &params.frame.title, CHART)?;
        let frame = &params.frame;
        match lower_ranges {
            None => draw_panel(
                &body,
                params,
                upper,
                x_range,
                upper_ranges.1,
                &frame.y_label,
                XAxis::Labelled,
            ),
            Some((_, lower_y)) => {
                let (_, h) = body.dim_in_pixel();
                let plot_h = h as f64 - axes::X_LABEL_AREA_PX as f64;
                let (top, bottom) = body.split_vertically((plot_h * UPPER_SHARE) as i32);
                draw_panel(
                    &top,
                    params,
                    upper,
                    x_range,
                    upper_ranges.1,
                    &frame.y_label,
                    XAxis::Shared,
                )?;
                draw_panel(
                    &bottom,
                    params,
                    lower,
                    x_range,
                    lower_y,
                    &params.lower_y_label,
                    XAxis::Labelled,
                )
            }
        }
    })
}

fn ranges(series: &[SweepSeries<'_>]) -> Result<lines::Ranges, ReportError> {
    let as_lines: Vec<lines::Series<'_>> = series.iter().map(|s| s.line).collect();
    let (x, y) = lines::validate_series(CHART, &as_lines)?;
    // Sweeps are read against zero (a ratio, a level): include it when the
    // data are all of one sign and not far from it.
    let y = if y.0 > 0.0 && y.0 < 0.5 * y.1 {
        (0.0, y.1)
    } else {
        y
    };
    Ok((x, style::padded(y.0, y.1, 0.08)))
}

/// Draws a series' markers and, if it is named, its legend entry (line
/// sample with the marker on it). A macro because each marker shape is a
/// different element type and plotters' legends want one concrete type.
macro_rules! markers_and_legend {
    ($chart:expr, $s:expr, $colour:expr, $shape:expr) => {{
        let shape = $shape;
        let points = $s.line.x.iter().copied().zip($s.line.y.iter().copied());
        $chart
            .draw_series(points.map(|p| EmptyElement::at(p) + shape((0, 0))))
            .map_err(ReportError::draw(CHART))?;
        if !$s.line.name.is_empty() {
            let (g0, g1) = lines::legend_gap($s.line.stroke);
            let line = $colour.stroke_width(lines::LINE_PX);
            let end = lines::LEGEND_LINE_PX;
            $chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(ReportError::draw(CHART))?
                .label($s.line.name)
                .legend(move |xy| {
                    EmptyElement::at(xy)
                        + PathElement::new(vec![(0, 0), (g0, 0)], line)
                        + PathElement::new(vec![(g1, 0), (end, 0)], line)
                        + shape((end / 2, 0))
                });
        }
    }};
}

fn draw_panel(
    area: &Area<'_>,
    params: &SweepChart,
    series: &[SweepSeries<'_>],
    x_range: (f64, f64),
    y_range: (f64, f64),
    y_label: &str,
    x_axis: XAxis,
) -> Result<(), ReportError> {
    let labels = (params.frame.x_label.as_str(), y_label);
    let mut chart = axes::gridded(area, (x_range, y_range), labels, x_axis, CHART)?;
    let r = MARKER_PX;
    for s in series {
        let colour = style::colour(s.colour);
        lines::draw_one(&mut chart, &s.line, colour, x_range)?;
        let fill = colour.filled();
        let thick = colour.stroke_width(2);
        match s.marker {
            Marker::Circle => {
                markers_and_legend!(chart, s, colour, move |c| Circle::new(c, r, fill))
            }
            Marker::Square => markers_and_legend!(chart, s, colour, move |(x, y): (i32, i32)| {
                Rectangle::new([(x - r + 1, y - r + 1), (x + r - 1, y + r - 1)], fill)
            }),
            Marker::Triangle => markers_and_legend!(chart, s, colour, move |(x, y): (i32, i32)| {
                Polygon::new(
                    vec![(x, y - r - 1), (x - r, y + r - 1), (x + r, y + r - 1)],
                    fill,
                )
            }),
            // One path through the centre draws both strokes of the cross.
            Marker::Cross => markers_and_legend!(chart, s, colour, move |(x, y): (i32, i32)| {
                PathElement::new(
                    vec![
                        (x - r, y - r),
                        (x + r, y + r),
                        (x, y),
                        (x - r, y + r),
                        (x + r, y - r),
                    ],
                    thick,
                )
            }),
        }
    }
    if series.iter().any(|s| !s.line.name.is_empty()) {
        axes::draw_legend(&mut chart, params.legend, CHART)?;
    }
    Ok(())
}
