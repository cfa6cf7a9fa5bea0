//! Min/max envelope per pixel column: how to draw a million samples on a
//! thousand pixels without losing a single peak.
//!
//! Decimating (keeping every k-th sample) aliases and drops impacts; drawing
//! all segments is slow and gives the same picture. The envelope keeps, for
//! each pixel column, the extreme values of the samples that fall in it, plus
//! its first and last sample so that consecutive columns join exactly as the
//! full polyline would. One pass, O(n).
//!
//! # References
//! The technique is the "min/max decimation" of digital oscilloscope displays
//! (peak-detect acquisition mode), e.g. Tektronix, *XYZs of Oscilloscopes*.

use plotters::prelude::*;

use super::axes::Chart;
use super::ReportError;

/// What one pixel column holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Smallest sample in the column.
    pub min: f64,
    /// Largest sample in the column.
    pub max: f64,
    /// The column's first sample (in input order).
    pub first: f64,
    /// The column's last sample (in input order).
    pub last: f64,
}

impl Column {
    fn new(v: f64) -> Self {
        Self {
            min: v,
            max: v,
            first: v,
            last: v,
        }
    }

    fn push(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        self.last = v;
    }
}

fn accumulate(out: &mut [Option<Column>], column: usize, v: f64) {
    match &mut out[column] {
        Some(c) => c.push(v),
        slot @ None => *slot = Some(Column::new(v)),
    }
}

/// Envelope of uniformly spaced samples over `columns` columns: sample `i` of
/// `n` falls in column ⌊i·columns/n⌋, so every column is non-empty when
/// `n ≥ columns`. Samples must be finite.
pub fn reduce_uniform(samples: &[f64], columns: usize) -> Vec<Option<Column>> {
    let mut out = vec![None; columns];
    let n = samples.len() as u128;
    if columns == 0 {
        return out;
    }
    for (i, &v) in samples.iter().enumerate() {
        // u128: i·columns overflows u64 only past 10^15 samples, but the
        // cost is nil next to the memory traffic.
        let column = (i as u128 * columns as u128 / n) as usize;
        accumulate(&mut out, column, v);
    }
    out
}

/// Envelope of points (x, y) over `columns` equal columns spanning
/// [`x_min`, `x_max`]; points outside are ignored, `x_max` itself falls in
/// the last column. `x` and `y` must be finite and of equal length.
pub fn reduce_by_x(
    x: &[f64],
    y: &[f64],
    x_min: f64,
    x_max: f64,
    columns: usize,
) -> Vec<Option<Column>> {
    let mut out = vec![None; columns];
    let span = x_max - x_min;
    if columns == 0 || span <= 0.0 {
        return out;
    }
    let scale = columns as f64 / span;
    for (&xi, &yi) in x.iter().zip(y) {
        if xi < x_min || xi > x_max {
            continue;
        }
        let column = (((xi - x_min) * scale) as usize).min(columns - 1);
        accumulate(&mut out, column, yi);
    }
    out
}

/// Draws an envelope as one polyline visiting first → min → max → last in
/// each column (all at the column's centre `x_of(k)`), then on to the next
/// non-empty column: a vertical stroke per column, joined like the original.
pub(crate) fn draw(
    chart: &mut Chart<'_, '_>,
    columns: &[Option<Column>],
    x_of: impl Fn(usize) -> f64,
    style: ShapeStyle,
    chart_name: &'static str,
) -> Result<(), ReportError> {
    let points = columns.iter().enumerate().flat_map(|(k, c)| {
        let x = x_of(k);
        c.iter().flat_map(move |c| {
            // Going to the nearer extreme first keeps the stroke inside
            // [min, max]: no back-and-forth beyond the column's range.
            let (a, b) = if (c.first - c.min).abs() <= (c.first - c.max).abs() {
                (c.min, c.max)
            } else {
                (c.max, c.min)
            };
            [(x, c.first), (x, a), (x, b), (x, c.last)]
        })
    });
    chart
        .draw_series(std::iter::once(PathElement::new(
            points.collect::<Vec<_>>(),
            style,
        )))
        .map_err(ReportError::draw(chart_name))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: for each column, scan every sample and keep those whose
    /// column index (computed independently, in floating point on the
    /// column's boundaries) is that column.
    fn oracle_uniform(samples: &[f64], columns: usize) -> Vec<Option<Column>> {
        let n = samples.len();
        (0..columns)
            .map(|k| {
                let members: Vec<f64> = (0..n)
                    .filter(|&i| i * columns >= k * n && i * columns < (k + 1) * n)
                    .map(|i| samples[i])
                    .collect();
                let (&first, &last) = (members.first()?, members.last()?);
                Some(Column {
                    min: members.iter().copied().fold(f64::INFINITY, f64::min),
                    max: members.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    first,
                    last,
                })
            })
            .collect()
    }

    /// A deterministic, irregular test signal (no RNG needed).
    fn signal(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64;
                (0.37 * t).sin() + 0.5 * (2.9 * t).cos() + if i % 97 == 0 { 3.0 } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn uniform_matches_brute_force() {
        for (n, columns) in [
            (1000, 7),
            (1000, 1000),
            (999, 1000),
            (50, 300),
            (12345, 640),
        ] {
            let s = signal(n);
            assert_eq!(
                reduce_uniform(&s, columns),
                oracle_uniform(&s, columns),
                "n={n} columns={columns}"
            );
        }
    }

    #[test]
    fn uniform_keeps_every_column_when_dense() {
        let s = signal(10_007);
        assert!(reduce_uniform(&s, 997).iter().all(Option::is_some));
    }

    #[test]
    fn uniform_keeps_an_isolated_impact() {
        // One spike among a million zeros must survive as some column's max.
        let mut s = vec![0.0; 1_000_000];
        s[654_321] = 5.0;
        let cols = reduce_uniform(&s, 800);
        let hits: Vec<_> = cols
            .iter()
            .enumerate()
            .filter(|(_, c)| c.unwrap().max == 5.0)
            .collect();
        assert_eq!(hits.len(), 1);
        assert_eq!(hits[0].0, 654_321 * 800 / 1_000_000);
    }

    #[test]
    fn by_x_matches_brute_force() {
        // Dyadic spacing and column width: every boundary comparison below is
        // exact, so the oracle needs no floor() and shares no rounding.
        const WIDTH: f64 = 0.25;
        let n = 5000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 / 8.0).collect();
        let y = signal(n);
        let (x_min, columns) = (3.0, 333);
        let x_max = x_min + columns as f64 * WIDTH;
        let got = reduce_by_x(&x, &y, x_min, x_max, columns);
        for (k, c) in got.iter().enumerate() {
            let lo = x_min + k as f64 * WIDTH;
            let hi = lo + WIDTH;
            let last_column = k == columns - 1;
            let members: Vec<f64> = (0..n)
                .filter(|&i| x[i] >= lo && (x[i] < hi || (last_column && x[i] == hi)))
                .map(|i| y[i])
                .collect();
            let c = c.unwrap_or_else(|| panic!("column {k} at {lo} empty"));
            assert_eq!(c.first, members[0]);
            assert_eq!(c.last, *members.last().unwrap());
            assert_eq!(c.min, members.iter().copied().fold(f64::INFINITY, f64::min));
            assert_eq!(
                c.max,
                members.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            );
        }
    }

    #[test]
    fn by_x_ignores_points_outside_and_degenerate_range() {
        let x = [-1.0, 0.0, 0.5, 1.0, 2.0];
        let y = [9.0, 1.0, 2.0, 3.0, 9.0];
        let cols = reduce_by_x(&x, &y, 0.0, 1.0, 2);
        assert_eq!(cols[0].unwrap().max, 1.0);
        assert_eq!(cols[1].unwrap().min, 2.0);
        assert_eq!(cols[1].unwrap().max, 3.0);
        assert!(reduce_by_x(&x, &y, 1.0, 1.0, 4).iter().all(Option::is_none));
    }
}
