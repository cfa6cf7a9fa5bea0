//! A table of coloured cells over two categorical axes, each cell with its
//! text: confusion matrices (counts), and maps of a result over two swept
//! parameters (accuracy per SNR and fault size).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::heatmap::viridis;
use super::png::{self, Area};
use super::style::{self, Frame, AXIS_LABEL_PX, TICK_PX};
use super::ReportError;

const CHART: &str = "matrix";

/// Colour of a cell with no value (NaN): light grey, outside viridis.
const EMPTY_CELL: RGBColor = RGBColor(0xe6, 0xe6, 0xe6);
/// Width of the colour-bar panel, px.
const BAR_PANEL_PX: i32 = 130;
/// Width of the colour bar itself, px.
const BAR_PX: i32 = 22;
/// Blank border, px.
const MARGIN_PX: i32 = 12;
/// Gap between a label and the cells, px.
const LABEL_GAP_PX: i32 = 8;
/// Ticks on the colour bar (both ends included).
const BAR_TICKS: usize = 5;
/// Viridis position below which a cell is dark enough for white text.
const DARK_CELL: f64 = 0.55;

/// Parameters of a matrix chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MatrixChart {
    /// Title, the column axis' label (below), the row axis' label (left),
    /// size.
    pub frame: Frame,
    /// Colour-bar label with the unit of the values.
    pub colour_label: String,
    /// Values mapped to the bottom and top of the colour scale (values
    /// outside are clamped), so that maps of one quantity compare.
    pub colour_range: (f64, f64),
}

/// The cells: `values[row * columns.len() + column]`, row 0 at the top,
/// column 0 at the left; NaN is an empty cell (drawn grey).
#[derive(Debug, Clone, Copy)]
pub struct Cells<'a> {
    /// Column labels, left to right.
    pub columns: &'a [String],
    /// Row labels, top to bottom.
    pub rows: &'a [String],
    /// One value per cell.
    pub values: &'a [f64],
    /// One text per cell, drawn at its centre (may be empty).
    pub text: &'a [String],
}

/// Renders the matrix; returns PNG bytes.
pub fn matrix(params: &MatrixChart, cells: Cells<'_>) -> Result<Vec<u8>, ReportError> {
    validate(params, cells)?;
    png::render(CHART, params.frame.size, |root| draw(root, params, cells))
}

fn validate(params: &MatrixChart, cells: Cells<'_>) -> Result<(), ReportError> {
    let n = cells.columns.len() * cells.rows.len();
    if n == 0 {
        return Err(ReportError::invalid(
            CHART,
            "cells",
            "needs at least one row and one column",
        ));
    }
    for (field, len) in [("values", cells.values.len()), ("text", cells.text.len())] {
        if len != n {
            return Err(ReportError::invalid(
                CHART,
                format!("cells.{field}"),
                format!(
                    "{len} entries for {} rows × {} columns",
                    cells.rows.len(),
                    cells.columns.len()
                ),
            ));
        }
    }
    if let Some(i) = cells.values.iter().position(|v| v.is_infinite()) {
        return Err(ReportError::invalid(
            CHART,
            format!("cells.values[{i}]"),
            "must be finite, or NaN for an empty cell",
        ));
    }
    let (lo, hi) = params.colour_range;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(ReportError::invalid(
            CHART,
            "colour_range",
            format!("needs finite low < high, got {lo} .. {hi}"),
        ));
    }
    Ok(())
}

fn draw(root: &Area<'_>, params: &MatrixChart, cells: Cells<'_>) -> Result<(), ReportError> {
    let err = ReportError::draw(CHART);
    let body = super::axes::titled(root, &params.frame.title, CHART)?;
    let tick = style::text(TICK_PX)?;
    let label = style::text(AXIS_LABEL_PX)?;
    let text_px = |t: &str, s: &TextStyle| -> Result<(i32, i32), ReportError> {
        let (w, h) = body
            .estimate_text_size(t, s)
            .map_err(ReportError::draw(CHART))?;
        Ok((w as i32, h as i32))
    };
    let mut row_label_px = 0;
    for r in cells.rows {
        row_label_px = row_label_px.max(text_px(r, &tick)?.0);
    }
    let (_, tick_h) = text_px("Ag", &tick)?;
    let (_, label_h) = text_px("Ag", &label)?;
    let (w, h) = body.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    // Left to right: axis label, row labels, cells, colour bar.
    let left = MARGIN_PX + label_h + LABEL_GAP_PX + row_label_px + LABEL_GAP_PX;
    let right = w - BAR_PANEL_PX;
    let top = MARGIN_PX;
    let bottom = h - (MARGIN_PX + label_h + LABEL_GAP_PX + tick_h + LABEL_GAP_PX);
    if right - left < cells.columns.len() as i32 || bottom - top < cells.rows.len() as i32 {
        return Err(ReportError::invalid(
            CHART,
            "frame.size",
            "too small for the labels and one pixel per cell",
        ));
    }
    let (n_cols, n_rows) = (cells.columns.len() as i32, cells.rows.len() as i32);
    let x_of = |c: i32| left + (right - left) * c / n_cols;
    let y_of = |r: i32| top + (bottom - top) * r / n_rows;
    let (lo, hi) = params.colour_range;
    let position = |v: f64| ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
    for r in 0..n_rows {
        for c in 0..n_cols {
            let i = (r * n_cols + c) as usize;
            let v = cells.values[i];
            let (fill, ink) = if v.is_nan() {
                (EMPTY_CELL, BLACK)
            } else {
                let t = position(v);
                (viridis(t), if t < DARK_CELL { WHITE } else { BLACK })
            };
            let (x0, x1, y0, y1) = (x_of(c), x_of(c + 1), y_of(r), y_of(r + 1));
            body.draw(&Rectangle::new([(x0, y0), (x1, y1)], fill.filled()))
                .map_err(&err)?;
            body.draw(&Rectangle::new([(x0, y0), (x1, y1)], WHITE.stroke_width(1)))
                .map_err(&err)?;
            let centre = ((x0 + x1) / 2, (y0 + y1) / 2);
            let ink = tick.color(&ink);
            put_text(
                &body,
                &cells.text[i],
                centre,
                &ink,
                (HPos::Center, VPos::Center),
            )?;
        }
    }
    for (c, name) in cells.columns.iter().enumerate() {
        let x = (x_of(c as i32) + x_of(c as i32 + 1)) / 2;
        let at = (x, bottom + LABEL_GAP_PX);
        put_text(&body, name, at, &tick, (HPos::Center, VPos::Top))?;
    }
    for (r, name) in cells.rows.iter().enumerate() {
        let y = (y_of(r as i32) + y_of(r as i32 + 1)) / 2;
        let at = (left - LABEL_GAP_PX, y);
        put_text(&body, name, at, &tick, (HPos::Right, VPos::Center))?;
    }
    let below = ((left + right) / 2, h - MARGIN_PX);
    put_text(
        &body,
        &params.frame.x_label,
        below,
        &label,
        (HPos::Center, VPos::Bottom),
    )?;
    let rotated = label.transform(FontTransform::Rotate270);
    let beside = (MARGIN_PX, (top + bottom) / 2);
    put_text(
        &body,
        &params.frame.y_label,
        beside,
        &rotated,
        (HPos::Center, VPos::Top),
    )?;
    draw_colour_bar(
        &body,
        params,
        (right + 2 * LABEL_GAP_PX, top, bottom),
        &tick,
    )
}

fn draw_colour_bar(
    area: &Area<'_>,
    params: &MatrixChart,
    (x0, top, bottom): (i32, i32, i32),
    tick: &TextStyle,
) -> Result<(), ReportError> {
    let err = ReportError::draw(CHART);
    let span = (bottom - top).max(1);
    for py in top..bottom {
        let t = f64::from(bottom - 1 - py) / f64::from(span - 1).max(1.0);
        area.draw(&Rectangle::new(
            [(x0, py), (x0 + BAR_PX, py + 1)],
            viridis(t).filled(),
        ))
        .map_err(&err)?;
    }
    let (lo, hi) = params.colour_range;
    for k in 0..BAR_TICKS {
        let f = k as f64 / (BAR_TICKS - 1) as f64;
        let y = bottom - (f * f64::from(span)).round() as i32;
        let value = super::axes::tick_label(lo + f * (hi - lo));
        put_text(
            area,
            &value,
            (x0 + BAR_PX + 6, y),
            tick,
            (HPos::Left, VPos::Center),
        )?;
    }
    let rotated = tick.transform(FontTransform::Rotate90);
    let beside = (x0 + BAR_PANEL_PX - 2 * LABEL_GAP_PX - 4, (top + bottom) / 2);
    put_text(
        area,
        &params.colour_label,
        beside,
        &rotated,
        (HPos::Center, VPos::Top),
    )
}

/// Draws `text` at `at` (px) in `style`, anchored at `at` by its (`h`, `v`) point.
fn put_text(
    area: &Area<'_>,
    text: &str,
    at: (i32, i32),
    style: &TextStyle<'_>,
    (h, v): (HPos, VPos),
) -> Result<(), ReportError> {
    let style = style.pos(Pos::new(h, v));
    area.draw(&Text::new(text, at, style))
        .map_err(ReportError::draw(CHART))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(names: &[&str]) -> Vec<String> {
        names.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn draws_a_png_of_the_frame_size_and_refuses_mismatched_cells() {
        let (columns, rows) = (labels(&["20", "10"]), labels(&["outer", "inner", "none"]));
        let values = [1.0, 0.5, f64::NAN, 0.0, 0.25, 0.75];
        let text = labels(&["6/6", "3/6", "", "0/6", "1/4", "3/4"]);
        let params = MatrixChart {
            frame: Frame::new("accuracy", "SNR, dB", "fault").with_size(500, 300),
            colour_label: "fraction correct".into(),
            colour_range: (0.0, 1.0),
        };
        let cells = Cells {
            columns: &columns,
            rows: &rows,
            values: &values,
            text: &text,
        };
        let png = matrix(&params, cells).unwrap();
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (500, 300));
        // The empty cell is grey, a full one viridis' top colour.
        let pixels: Vec<_> = img.pixels().map(|p| (p[0], p[1], p[2])).collect();
        assert!(pixels.contains(&(0xe6, 0xe6, 0xe6)));
        assert!(pixels.contains(&(0xfd, 0xe7, 0x25)));

        let short = Cells {
            values: &values[..5],
            ..cells
        };
        let err = matrix(&params, short).unwrap_err().to_string();
        assert!(
            err.contains("cells.values") && err.contains("5 entries"),
            "{err}"
        );
        let flat = MatrixChart {
            colour_range: (1.0, 1.0),
            ..params.clone()
        };
        let err = matrix(&flat, cells).unwrap_err().to_string();
        assert!(err.contains("colour_range"), "{err}");
    }
}
