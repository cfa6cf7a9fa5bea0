//! Order spectrum: amplitude vs order, with the theoretical fault orders and
//! their harmonics marked, and the peaks an analysis found labelled.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{self, XAxis};
use super::envelope;
use super::png::{self, Area};
use super::style::{self, Frame, ANNOTATION_PX};
use super::ReportError;

const CHART: &str = "order spectrum";

/// A theoretical order and how many of its harmonics to mark.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderFamily {
    /// Short name (`"BPFO"`); harmonics are labelled `"2×BPFO"`, ...
    pub name: String,
    /// Fundamental order, cycles per shaft revolution.
    pub order: f64,
    /// Number of multiples to mark, the fundamental included (≥ 1).
    pub harmonics: u32,
}

/// A peak found in the spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Order of the peak, cycles per revolution.
    pub order: f64,
    /// Its amplitude, in the y axis' unit.
    pub amplitude: f64,
}

/// Parameters of an order-spectrum chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpectrumChart {
    /// Title, axis labels (x is normally `"order"`), size.
    pub frame: Frame,
    /// Orders to show, (low, high); `None` for the whole spectrum.
    pub order_range: Option<(f64, f64)>,
    /// Theoretical orders to mark, each family in its own colour.
    pub families: Vec<OrderFamily>,
}

/// Vertical space per row of marker labels, px.
const LABEL_ROW_PX: i32 = 15;
/// Horizontal clearance between two labels on a row, px.
const LABEL_GAP_PX: i32 = 4;
/// Rows of marker labels before giving up on avoiding overlaps.
const MAX_LABEL_ROWS: usize = 4;
/// Colour of the spectrum trace: dark grey, so the coloured markers stand out.
const TRACE: RGBColor = RGBColor(50, 50, 60);
/// Colour of found-peak markers and their labels: the palette's first
/// colour (blue), which no family uses.
const PEAK: RGBColor = super::style::PALETTE[0];

/// Renders the spectrum; returns PNG bytes. `orders` must be increasing.
pub fn order_spectrum(
    params: &SpectrumChart,
    orders: &[f64],
    amplitude: &[f64],
    peaks: &[Peak],
) -> Result<Vec<u8>, ReportError> {
    let x_range = validate(params, orders, amplitude, peaks)?;
    png::render(CHART, params.frame.size, |root| {
        draw(root, params, orders, amplitude, peaks, x_range)
    })
}

fn validate(
    params: &SpectrumChart,
    orders: &[f64],
    amplitude: &[f64],
    peaks: &[Peak],
) -> Result<(f64, f64), ReportError> {
    if orders.len() != amplitude.len() || orders.len() < 2 {
        return Err(ReportError::invalid(
            CHART,
            "orders, amplitude",
            format!(
                "need equal lengths ≥ 2, got {} and {}",
                orders.len(),
                amplitude.len()
            ),
        ));
    }
    style::check_finite(CHART, "orders", orders)?;
    style::check_finite(CHART, "amplitude", amplitude)?;
    if let Some(i) = orders.windows(2).position(|w| w[1] <= w[0]) {
        return Err(ReportError::invalid(
            CHART,
            format!("orders[{}]", i + 1),
            "orders must be strictly increasing",
        ));
    }
    for (i, f) in params.families.iter().enumerate() {
        if !(f.order.is_finite() && f.order > 0.0) || f.harmonics == 0 {
            return Err(ReportError::invalid(
                CHART,
                format!("families[{i}] ({})", f.name),
                "needs a finite order > 0 and at least 1 harmonic",
            ));
        }
    }
    if let Some(i) = peaks
        .iter()
        .position(|p| !(p.order.is_finite() && p.amplitude.is_finite()))
    {
        return Err(ReportError::invalid(
            CHART,
            format!("peaks[{i}]"),
            "must be finite",
        ));
    }
    let range = params
        .order_range
        .unwrap_or((orders[0], orders[orders.len() - 1]));
    if !(range.0.is_finite() && range.1.is_finite() && range.0 < range.1) {
        return Err(ReportError::invalid(
            CHART,
            "order_range",
            format!("needs finite low < high, got {} to {}", range.0, range.1),
        ));
    }
    Ok(range)
}

/// One theoretical marker: where, what it says, and its family's colour.
struct Marker {
    order: f64,
    label: String,
    colour: RGBColor,
}

fn markers(families: &[OrderFamily], x_range: (f64, f64)) -> Vec<Marker> {
    let mut out = Vec::new();
    for (i, family) in families.iter().enumerate() {
        // Colour 0 is kept for nothing here (the trace is grey), so families
        // start at the palette's second colour: orange, green, red, ...
        let colour = style::colour(i + 1);
        for k in 1..=family.harmonics {
            let order = k as f64 * family.order;
            if order < x_range.0 || order > x_range.1 {
                continue;
            }
            let label = if k == 1 {
                family.name.clone()
            } else {
                format!("{k}×{}", family.name)
            };
            out.push(Marker {
                order,
                label,
                colour,
            });
        }
    }
    out.sort_by(|a, b| a.order.total_cmp(&b.order));
    out
}

/// Greedy interval packing: each label (sorted by x) goes on the first row
/// where it does not overlap the previous label of that row. Returns the row
/// of each label and the number of rows used.
fn assign_rows(extents_px: &[(i32, i32)]) -> (Vec<usize>, usize) {
    let mut row_end: Vec<i32> = Vec::new();
    let rows = extents_px
        .iter()
        .map(|&(left, right)| {
            let row = row_end
                .iter()
                .position(|&end| left >= end + LABEL_GAP_PX)
                .unwrap_or_else(|| {
                    if row_end.len() < MAX_LABEL_ROWS {
                        row_end.push(i32::MIN / 2);
                        row_end.len() - 1
                    } else {
                        // Out of rows: reuse the one that frees up first.
                        (0..row_end.len()).min_by_key(|&r| row_end[r]).unwrap_or(0)
                    }
                });
            row_end[row] = right;
            row
        })
        .collect();
    (rows, row_end.len())
}

fn draw(
    root: &Area<'_>,
    params: &SpectrumChart,
    orders: &[f64],
    amplitude: &[f64],
    peaks: &[Peak],
    x_range: (f64, f64),
) -> Result<(), ReportError> {
    let body = axes::titled(root, &params.frame.title, CHART)?;
    let font = style::text(ANNOTATION_PX)?;
    let markers = markers(&params.families, x_range);

    // Lay the marker labels out on provisional axes (the x mapping does not
    // depend on the y range), then leave room for their rows at the top.
    let probe = axes::build(&body, x_range, (0.0, 1.0), XAxis::Labelled, CHART)?;
    let plot_h = probe.plotting_area().dim_in_pixel().1 as f64;
    let mut extents = Vec::with_capacity(markers.len());
    for m in &markers {
        let (w, _) = body
            .estimate_text_size(&m.label, &font)
            .map_err(ReportError::draw(CHART))?;
        let centre = probe.backend_coord(&(m.order, 0.0)).0;
        extents.push((centre - w as i32 / 2, centre + w as i32 / 2));
    }
    drop(probe);
    let (rows, n_rows) = assign_rows(&extents);

    let in_range = orders
        .iter()
        .zip(amplitude)
        .filter(|(o, _)| (x_range.0..=x_range.1).contains(*o))
        .map(|(_, &a)| a);
    let peak_max = peaks
        .iter()
        .filter(|p| (x_range.0..=x_range.1).contains(&p.order))
        .map(|p| p.amplitude);
    let (lo, hi) = style::extent(in_range.chain(peak_max)).unwrap_or((0.0, 1.0));
    let y_lo = lo.min(0.0);
    // Reserved pixels: label rows, plus one peak label above the tallest peak.
    let reserved_px = (n_rows as i32 * LABEL_ROW_PX + 2 * LABEL_ROW_PX) as f64;
    let free = (1.0 - reserved_px / plot_h).max(0.3);
    let y_hi = y_lo + (hi - y_lo).max(f64::MIN_POSITIVE) / free;

    let frame = &params.frame;
    let mut chart = axes::gridded(
        &body,
        (x_range, (y_lo, y_hi)),
        (&frame.x_label, &frame.y_label),
        XAxis::Labelled,
        CHART,
    )?;

    for m in &markers {
        let dashed = DashedLineSeries::new(
            [(m.order, y_lo), (m.order, y_hi)],
            6,
            4,
            m.colour.stroke_width(1),
        );
        chart
            .draw_series(dashed)
            .map_err(ReportError::draw(CHART))?;
    }
    draw_trace(&mut chart, orders, amplitude, x_range)?;

    // Labels after all lines, each on a white box, so that no marker line
    // runs through a label.
    for ((m, &row), &(left, right)) in markers.iter().zip(&rows).zip(&extents) {
        let style = font
            .clone()
            .color(&m.colour)
            .pos(Pos::new(HPos::Center, VPos::Top));
        let dy = 3 + row as i32 * LABEL_ROW_PX;
        let half = (right - left) / 2 + 2;
        let label = EmptyElement::at((m.order, y_hi))
            + Rectangle::new(
                [(-half, dy - 1), (half, dy + LABEL_ROW_PX - 3)],
                WHITE.filled(),
            )
            + Text::new(m.label.clone(), (0, dy), style);
        chart
            .draw_series([label])
            .map_err(ReportError::draw(CHART))?;
    }

    let peak_font = font.color(&PEAK).pos(Pos::new(HPos::Center, VPos::Bottom));
    let shown = peaks
        .iter()
        .filter(|p| (x_range.0..=x_range.1).contains(&p.order));
    for p in shown {
        let text = format!("{:.2}", p.order);
        let (w, h) = body
            .estimate_text_size(&text, &peak_font)
            .map_err(ReportError::draw(CHART))?;
        let (half, h) = (w as i32 / 2 + 2, h as i32);
        let mark = EmptyElement::at((p.order, p.amplitude))
            + Circle::new((0, 0), 4, PEAK.stroke_width(2))
            + Rectangle::new([(-half, -8 - h - 1), (half, -7)], WHITE.mix(0.9).filled())
            + Text::new(text, (0, -7), peak_font.clone());
        chart
            .draw_series([mark])
            .map_err(ReportError::draw(CHART))?;
    }
    Ok(())
}

fn draw_trace(
    chart: &mut axes::Chart<'_, '_>,
    orders: &[f64],
    amplitude: &[f64],
    x_range: (f64, f64),
) -> Result<(), ReportError> {
    let width_px = chart.plotting_area().dim_in_pixel().0.max(1) as usize;
    let style = TRACE.stroke_width(1);
    let visible = orders
        .iter()
        .filter(|o| (x_range.0..=x_range.1).contains(*o))
        .count();
    if visible > 2 * width_px {
        let columns = envelope::reduce_by_x(orders, amplitude, x_range.0, x_range.1, width_px);
        let column = (x_range.1 - x_range.0) / width_px as f64;
        let x_of = |k: usize| x_range.0 + (k as f64 + 0.5) * column;
        envelope::draw(chart, &columns, x_of, style, CHART)
    } else {
        let points = orders
            .iter()
            .copied()
            .zip(amplitude.iter().copied())
            .filter(|(o, _)| (x_range.0..=x_range.1).contains(o));
        chart
            .draw_series(LineSeries::new(points, style))
            .map(|_| ())
            .map_err(ReportError::draw(CHART))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_that_overlap_go_to_new_rows() {
        // a and b overlap, c clears a's row, d overlaps c but fits b's row.
        let (rows, n) = assign_rows(&[(0, 30), (20, 50), (40, 70), (60, 90)]);
        assert_eq!(rows, [0, 1, 0, 1]);
        assert_eq!(n, 2);
    }

    #[test]
    fn harmonics_are_labelled_and_clipped_to_range() {
        let families = [OrderFamily {
            name: "BPFO".into(),
            order: 3.0,
            harmonics: 4,
        }];
        let m = markers(&families, (0.0, 10.0));
        let labels: Vec<&str> = m.iter().map(|m| m.label.as_str()).collect();
        assert_eq!(labels, ["BPFO", "2×BPFO", "3×BPFO"]);
    }
}
