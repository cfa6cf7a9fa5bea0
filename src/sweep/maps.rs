//! The numbers behind the report's charts: records grouped by map cell,
//! the confusion counts, medians, and chart sizes that fit the cells.

use crate::bearing::{fault_name, Family, FAULTS_OR_NONE};
use crate::report::{matrix, Cells, Frame, MatrixChart};

use super::report::MapAxes;
use super::{Axis, OrdersOutcome, RecordDoc, SweepError};

/// Pixels per map cell across and down (the page scales wider charts).
const CELL_WIDTH_PX: u32 = 110;
const CELL_HEIGHT_PX: u32 = 56;
/// Room around the cells for labels, title and colour bar, px.
const CHART_FRAME_WIDTH_PX: u32 = 330;
const CHART_FRAME_HEIGHT_PX: u32 = 150;
/// Smallest chart, px: below this the title and colour bar crowd.
const MIN_CHART_PX: (u32, u32) = (560, 320);
/// Speed errors at or above this many percent share the colour scale's
/// top: beyond it the tracker has lost the shaft.
pub(super) const SPEED_ERROR_SCALE_TOP_PERCENT: f64 = 10.0;

/// Values of `axis` among `docs`, in plan order of first appearance
/// (which is the order the sweep file lists them in).
pub(super) fn categories(docs: &[&RecordDoc], axis: Axis) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for d in docs {
        let v = axis.label(&d.parameters);
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

fn chart_frame(title: &str, x: &str, y: &str, columns: usize, rows: usize) -> Frame {
    let w = (CHART_FRAME_WIDTH_PX + CELL_WIDTH_PX * columns as u32).max(MIN_CHART_PX.0);
    let h = (CHART_FRAME_HEIGHT_PX + CELL_HEIGHT_PX * rows as u32).max(MIN_CHART_PX.1);
    Frame::new(title, x, y).with_size(
        w.min(crate::report::MAX_SIDE_PX),
        h.min(crate::report::MAX_SIDE_PX),
    )
}

/// A map over `axes` (`xs` across, `ys` down) of `items` grouped by cell,
/// each cell's value and text given by `cell` from the cell's items,
/// coloured on `scale`: (label, value range).
pub(super) fn map<'a, T>(
    title: &str,
    (colour_label, colour_range): (&str, (f64, f64)),
    (axes, xs, ys): (MapAxes, &[String], &[String]),
    items: impl Iterator<Item = (&'a RecordDoc, T)>,
    cell: impl Fn(&[T]) -> (f64, String),
) -> Result<Vec<u8>, SweepError> {
    let (values, text): (Vec<f64>, Vec<String>) =
        grid(xs, ys, axes, items).iter().map(|c| cell(c)).unzip();
    let params = MatrixChart {
        frame: chart_frame(title, axes.x.name(), axes.y.name(), xs.len(), ys.len()),
        colour_label: colour_label.into(),
        colour_range,
    };
    let cells = Cells {
        columns: xs,
        rows: ys,
        values: &values,
        text: &text,
    };
    Ok(matrix(&params, cells)?)
}

pub(super) fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    })
}

/// The values of `items` grouped by cell, `ys` top to bottom and `xs` left
/// to right.
fn grid<'a, T>(
    xs: &[String],
    ys: &[String],
    axes: MapAxes,
    items: impl Iterator<Item = (&'a RecordDoc, T)>,
) -> Vec<Vec<T>> {
    let mut cells: Vec<Vec<T>> = (0..xs.len() * ys.len()).map(|_| Vec::new()).collect();
    for (doc, v) in items {
        let x = xs.iter().position(|c| *c == axes.x.label(&doc.parameters));
        let y = ys.iter().position(|c| *c == axes.y.label(&doc.parameters));
        if let (Some(x), Some(y)) = (x, y) {
            cells[y * xs.len() + x].push(v);
        }
    }
    cells
}

pub(super) fn confusion(orders: &[(&RecordDoc, &OrdersOutcome)]) -> Result<Vec<u8>, SweepError> {
    let labels: Vec<Option<Family>> = FAULTS_OR_NONE
        .into_iter()
        .filter(|k| orders.iter().any(|(d, _)| d.labels.verdict == *k))
        .collect();
    // A verdict cell: `None` where the analysis refused.
    let mut verdicts: Vec<Option<Option<Family>>> = FAULTS_OR_NONE.into_iter().map(Some).collect();
    if orders.iter().any(|(_, o)| o.verdict.is_none()) {
        verdicts.push(None);
    }
    let mut values = Vec::new();
    let mut text = Vec::new();
    for l in &labels {
        let row: Vec<_> = orders
            .iter()
            .filter(|(d, _)| d.labels.verdict == *l)
            .collect();
        for v in &verdicts {
            let k = row.iter().filter(|(_, o)| o.verdict == *v).count();
            values.push(k as f64 / row.len().max(1) as f64);
            text.push(k.to_string());
        }
    }
    let columns: Vec<String> = verdicts.iter().map(|v| super::verdict_text(*v)).collect();
    let rows: Vec<String> = labels.iter().map(|l| fault_name(*l).to_string()).collect();
    let params = MatrixChart {
        frame: chart_frame(
            "Verdict by label",
            "verdict",
            "label",
            columns.len(),
            rows.len(),
        ),
        colour_label: "share of the label's records".into(),
        colour_range: (0.0, 1.0),
    };
    Ok(matrix(
        &params,
        Cells {
            columns: &columns,
            rows: &rows,
            values: &values,
            text: &text,
        },
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_of_odd_and_even_counts_and_of_nothing() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&mut []), None);
    }
}
