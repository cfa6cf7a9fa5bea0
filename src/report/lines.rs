//! Several named series y(x) on shared axes, with a legend and optional
//! shaded spans (e.g. where a speed estimate has low confidence).

use plotters::prelude::*;

use super::axes::{self, LegendPosition, XAxis};
use super::envelope;
use super::png::{self, Area};
use super::style::{self, Frame};
use super::ReportError;

const CHART: &str = "lines";

/// How a series' line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stroke {
    /// Continuous line.
    #[default]
    Solid,
    /// Dashed line (a fit or a reference drawn over measured data).
    Dashed,
}

/// One named series.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// Legend entry (`"estimated"`); empty for none.
    pub name: &'a str,
    /// Abscissae, in the x axis' unit.
    pub x: &'a [f64],
    /// Ordinates, in the y axis' unit; same length as `x`.
    pub y: &'a [f64],
    /// Line style.
    pub stroke: Stroke,
}

/// An interval of x to shade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Start, in the x axis' unit.
    pub start: f64,
    /// End, in the x axis' unit (≥ `start`).
    pub end: f64,
}

/// Parameters of a line chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinesChart {
    /// Title, axis labels with units, size.
    pub frame: Frame,
    /// Spans of x to shade grey, drawn under the series.
    pub shaded: Vec<Span>,
    /// Legend entry for the shading (`"low confidence"`); empty for none.
    pub shaded_label: String,
    /// Where the legend goes.
    pub legend: LegendPosition,
}

/// Fill of shaded spans.
const SHADE: RGBColor = RGBColor(225, 225, 225);
/// Width of solid strokes, px.
pub(crate) const LINE_PX: u32 = 2;
/// Dash length and gap, px.
const DASH_PX: (u32, u32) = (8, 5);

/// Renders the series; returns PNG bytes. Series with far more points than
/// the plot has pixel columns (and non-decreasing x) are drawn as their
/// min/max envelope, which looks the same and costs O(n).
pub fn lines(params: &LinesChart, series: &[Series<'_>]) -> Result<Vec<u8>, ReportError> {
    let ranges = validate(params, series)?;
    png::render(CHART, params.frame.size, |root| {
        draw(root, params, series, ranges)
    })
}

pub(crate) type Ranges = ((f64, f64), (f64, f64));

pub(crate) fn validate_series(
    chart: &'static str,
    series: &[Series<'_>],
) -> Result<Ranges, ReportError> {
    if series.is_empty() {
        return Err(ReportError::invalid(
            chart,
            "series",
            "at least one series is needed",
        ));
    }
    for (i, s) in series.iter().enumerate() {
        if s.x.len() != s.y.len() {
            return Err(ReportError::invalid(
                chart,
                format!("series[{i}] ({})", s.name),
                format!("x has {} values, y has {}", s.x.len(), s.y.len()),
            ));
        }
        style::check_finite(chart, &format!("series[{i}].x"), s.x)?;
        // NaN ordinates are gaps (a row with no value, e.g. no speed
        // estimate); infinities are errors.
        if let Some(k) = s.y.iter().position(|v| v.is_infinite()) {
            return Err(ReportError::invalid(
                chart,
                format!("series[{i}].y[{k}]"),
                format!("must be finite or NaN (a gap), got {}", s.y[k]),
            ));
        }
    }
    let x = style::extent(series.iter().flat_map(|s| s.x.iter().copied()));
    let y = style::extent(
        series
            .iter()
            .flat_map(|s| s.y.iter().copied().filter(|v| v.is_finite())),
    );
    match (x, y) {
        (Some(x), Some(y)) => Ok((x, y)),
        _ => Err(ReportError::invalid(
            chart,
            "series",
            "every series is empty",
        )),
    }
}

fn validate(params: &LinesChart, series: &[Series<'_>]) -> Result<Ranges, ReportError> {
    let ((x_lo, x_hi), y) = validate_series(CHART, series)?;
    for (i, span) in params.shaded.iter().enumerate() {
        if !(span.start.is_finite() && span.end.is_finite() && span.start <= span.end) {
            return Err(ReportError::invalid(
                CHART,
                format!("shaded[{i}]"),
                format!(
                    "needs finite start ≤ end, got {} .. {}",
                    span.start, span.end
                ),
            ));
        }
    }
    // x spans the data exactly (time axes start where the record starts);
    // y gets 5 % room so lines do not run along the frame.
    let x = if x_hi > x_lo {
        (x_lo, x_hi)
    } else {
        style::padded(x_lo, x_hi, 0.05)
    };
    Ok((x, style::padded(y.0, y.1, 0.05)))
}

fn draw(
    root: &Area<'_>,
    params: &LinesChart,
    series: &[Series<'_>],
    (x_range, y_range): Ranges,
) -> Result<(), ReportError> {
    let body = axes::titled(root, &params.frame.title, CHART)?;
    let frame = &params.frame;
    let mut chart = axes::gridded(
        &body,
        (x_range, y_range),
        (&frame.x_label, &frame.y_label),
        XAxis::Labelled,
        CHART,
    )?;

    if !params.shaded.is_empty() {
        let rects = params.shaded.iter().map(|s| {
            let start = s.start.clamp(x_range.0, x_range.1);
            let end = s.end.clamp(x_range.0, x_range.1);
            Rectangle::new([(start, y_range.0), (end, y_range.1)], SHADE.filled())
        });
        let drawn = chart.draw_series(rects).map_err(ReportError::draw(CHART))?;
        if !params.shaded_label.is_empty() {
            drawn
                .label(params.shaded_label.as_str())
                .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], SHADE.filled()));
        }
    }

    let mut legend = !params.shaded_label.is_empty() && !params.shaded.is_empty();
    for (i, s) in series.iter().enumerate() {
        let colour = style::colour(i);
        draw_one(&mut chart, s, colour, x_range)?;
        if !s.name.is_empty() {
            legend = true;
            // Attach the legend entry to an empty series so that it is
            // independent of how the data were drawn.
            let stroke = s.stroke;
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(ReportError::draw(CHART))?
                .label(s.name)
                .legend(move |xy| {
                    let (g0, g1) = legend_gap(stroke);
                    let style = colour.stroke_width(LINE_PX);
                    EmptyElement::at(xy)
                        + PathElement::new(vec![(0, 0), (g0, 0)], style)
                        + PathElement::new(vec![(g1, 0), (LEGEND_LINE_PX, 0)], style)
                });
        }
    }
    if legend {
        axes::draw_legend(&mut chart, params.legend, CHART)?;
    }
    Ok(())
}

/// The gap in a legend's 22 px line sample, px from its start: none for a
/// solid stroke, a dash break for a dashed one.
pub(crate) fn legend_gap(stroke: Stroke) -> (i32, i32) {
    match stroke {
        Stroke::Solid => (11, 11),
        Stroke::Dashed => (8, 14),
    }
}

/// Length of a legend's line sample, px.
pub(crate) const LEGEND_LINE_PX: i32 = 22;

pub(crate) fn draw_one(
    chart: &mut axes::Chart<'_, '_>,
    s: &Series<'_>,
    colour: RGBColor,
    x_range: (f64, f64),
) -> Result<(), ReportError> {
    let style = colour.stroke_width(LINE_PX);
    let width_px = chart.plotting_area().dim_in_pixel().0.max(1) as usize;
    let monotone = s.x.windows(2).all(|w| w[0] <= w[1]);
    if s.stroke == Stroke::Solid && monotone && s.x.len() > 4 * width_px {
        let (x, y): (Vec<f64>, Vec<f64>) =
            s.x.iter().zip(s.y).filter(|(_, y)| y.is_finite()).unzip();
        let columns = envelope::reduce_by_x(&x, &y, x_range.0, x_range.1, width_px);
        let column = (x_range.1 - x_range.0) / width_px as f64;
        let x_of = |k: usize| x_range.0 + (k as f64 + 0.5) * column;
        return envelope::draw(chart, &columns, x_of, style.stroke_width(1), CHART);
    }
    // One polyline per run of finite ordinates: a NaN is a gap.
    let mut run: Vec<(f64, f64)> = Vec::new();
    for (&x, &y) in s.x.iter().zip(s.y) {
        if y.is_finite() {
            run.push((x, y));
        } else if !run.is_empty() {
            draw_run(chart, std::mem::take(&mut run), s.stroke, style)?;
        }
    }
    if !run.is_empty() {
        draw_run(chart, run, s.stroke, style)?;
    }
    Ok(())
}

fn draw_run(
    chart: &mut axes::Chart<'_, '_>,
    points: Vec<(f64, f64)>,
    stroke: Stroke,
    style: ShapeStyle,
) -> Result<(), ReportError> {
    match stroke {
        Stroke::Solid => chart
            .draw_series(LineSeries::new(points, style))
            .map(|_| ())
            .map_err(ReportError::draw(CHART)),
        Stroke::Dashed => chart
            .draw_series(DashedLineSeries::new(points, DASH_PX.0, DASH_PX.1, style))
            .map(|_| ())
            .map_err(ReportError::draw(CHART)),
    }
}
