//! Time waveform of one or more channels, stacked, each drawn as its min/max
//! envelope per pixel column (see [`super::envelope`]).

use plotters::prelude::*;

use super::axes::{self, XAxis};
use super::envelope;
use super::png::{self, Area};
use super::style::{self, Frame, ANNOTATION_PX};
use super::ReportError;

const CHART: &str = "waveform";

/// Parameters of a waveform chart.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveformChart {
    /// Title, axis labels (the y label is shared by every panel, e.g.
    /// `"acceleration, m/s²"`) and size. With several channels the height is
    /// split evenly between them.
    pub frame: Frame,
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sampling rate, Hz.
    pub fs_hz: f64,
}

/// One channel: a name (shown inside its panel; empty for none) and its
/// uniformly sampled values.
#[derive(Debug, Clone, Copy)]
pub struct Channel<'a> {
    /// Name shown in the panel's top-left corner (`"x, outer ring"`).
    pub name: &'a str,
    /// Samples, one per 1/`fs_hz` s; all channels have the same length.
    pub samples: &'a [f64],
}

/// Renders the channels as stacked panels sharing the time axis; returns PNG
/// bytes. Millions of samples cost one O(n) pass per channel.
pub fn waveform(params: &WaveformChart, channels: &[Channel<'_>]) -> Result<Vec<u8>, ReportError> {
    validate(params, channels)?;
    png::render(CHART, params.frame.size, |root| {
        draw(root, params, channels)
    })
}

fn validate(params: &WaveformChart, channels: &[Channel<'_>]) -> Result<(), ReportError> {
    if !(params.fs_hz.is_finite() && params.fs_hz > 0.0) {
        return Err(ReportError::invalid(
            CHART,
            "fs_hz",
            format!("must be finite and > 0 Hz, got {}", params.fs_hz),
        ));
    }
    if !params.start_s.is_finite() {
        return Err(ReportError::invalid(CHART, "start_s", "must be finite"));
    }
    let Some(first) = channels.first() else {
        return Err(ReportError::invalid(
            CHART,
            "channels",
            "at least one channel is needed",
        ));
    };
    let n = first.samples.len();
    if n < 2 {
        return Err(ReportError::invalid(
            CHART,
            "channels[0].samples",
            format!("needs at least 2 samples, got {n}"),
        ));
    }
    for (i, c) in channels.iter().enumerate() {
        if c.samples.len() != n {
            return Err(ReportError::invalid(
                CHART,
                format!("channels[{i}].samples"),
                format!("has {} samples, channel 0 has {n}", c.samples.len()),
            ));
        }
        style::check_finite(CHART, &format!("channels[{i}].samples"), c.samples)?;
    }
    Ok(())
}

fn draw(
    root: &Area<'_>,
    params: &WaveformChart,
    channels: &[Channel<'_>],
) -> Result<(), ReportError> {
    let body = axes::titled(root, &params.frame.title, CHART)?;
    let n = channels[0].samples.len();
    let duration_s = n as f64 / params.fs_hz;
    let x_range = (params.start_s, params.start_s + duration_s);
    let panels = split_panels(&body, channels.len());
    for (i, (panel, channel)) in panels.iter().zip(channels).enumerate() {
        let x_axis = if i + 1 == channels.len() {
            XAxis::Labelled
        } else {
            XAxis::Shared
        };
        draw_panel(panel, params, channel, x_range, x_axis)?;
    }
    Ok(())
}

/// Splits vertically into `k` panels; the bottom one also holds the x-axis
/// labels, so it gets that much extra height to keep plot heights equal.
fn split_panels<'b>(area: &Area<'b>, k: usize) -> Vec<Area<'b>> {
    let (_, height) = area.dim_in_pixel();
    let plot_px = (height as i32 - axes::X_LABEL_AREA_PX as i32) / k as i32;
    let breaks: Vec<i32> = (1..k as i32).map(|i| i * plot_px).collect();
    area.split_by_breakpoints::<i32, i32, _, _>(Vec::<i32>::new(), breaks)
}

fn draw_panel(
    panel: &Area<'_>,
    params: &WaveformChart,
    channel: &Channel<'_>,
    x_range: (f64, f64),
    x_axis: XAxis,
) -> Result<(), ReportError> {
    // Provisional axes only to learn the plot width in pixels; nothing drawn.
    let probe = axes::build(panel, x_range, (0.0, 1.0), x_axis, CHART)?;
    let width_px = probe.plotting_area().dim_in_pixel().0.max(1) as usize;
    drop(probe);

    let samples = channel.samples;
    let columns = envelope::reduce_uniform(samples, width_px);
    let (lo, hi) = style::extent(columns.iter().flatten().flat_map(|c| [c.min, c.max]))
        .expect("validated: at least 2 samples");
    let y_range = style::padded(lo, hi, 0.05);

    let frame = &params.frame;
    let labels = (frame.x_label.as_str(), frame.y_label.as_str());
    let mut chart = axes::gridded(panel, (x_range, y_range), labels, x_axis, CHART)?;
    let line = style::colour(0).stroke_width(1);
    if samples.len() <= 2 * width_px {
        // Sparse enough to draw every segment.
        let points = samples
            .iter()
            .enumerate()
            .map(|(i, &v)| (params.start_s + i as f64 / params.fs_hz, v));
        chart
            .draw_series(LineSeries::new(points, line))
            .map_err(ReportError::draw(CHART))?;
    } else {
        let column_s = (x_range.1 - x_range.0) / width_px as f64;
        let x_of = |k: usize| x_range.0 + (k as f64 + 0.5) * column_s;
        envelope::draw(&mut chart, &columns, x_of, line, CHART)?;
    }
    if !channel.name.is_empty() {
        let area = chart.plotting_area().strip_coord_spec();
        let font = style::text(ANNOTATION_PX + 1.0)?.color(&BLACK);
        let (w, h) = area
            .estimate_text_size(channel.name, &font)
            .map_err(ReportError::draw(CHART))?;
        area.draw(&Rectangle::new(
            [(4, 4), (w as i32 + 12, h as i32 + 10)],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(ReportError::draw(CHART))?;
        area.draw(&Text::new(channel.name.to_string(), (8, 7), font))
            .map_err(ReportError::draw(CHART))?;
    }
    Ok(())
}
