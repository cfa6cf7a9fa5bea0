//! Tabulated speed, `time_s,speed_rpm`, interpolated by a monotone cubic.
//!
//! Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson, SIAM J.
//! Numer. Anal. 17 (1980) 238–246, with the harmonic-mean slopes of Fritsch &
//! Butland as in SciPy's `PchipInterpolator`): smooth (C¹), never overshoots
//! the data, so a non-negative table never gives a negative speed. The angle
//! integrates each cubic in closed form. Before the first row the first speed
//! is held, after the last row the last.

use crate::rule::{ensure, positive, Broken};
use std::path::Path;

use super::SpeedError;
use crate::io::InputFileError;

/// Rows per second of a table built from a speed channel
/// ([`Tabulated::from_channel`]): a 2000 rpm shaft turns 12° in one, and a
/// 10 s record still makes only 10 000 rows.
pub const CHANNEL_ROW_RATE_HZ: f64 = 1000.0;

/// A tabulated speed profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    time_s: Vec<f64>,
    speed_rpm: Vec<f64>,
    /// dω/dt at each knot, rpm/s.
    slope: Vec<f64>,
    /// ∫ rpm dt from t = 0 to each knot, rpm·s.
    area: Vec<f64>,
}

impl Tabulated {
    /// Builds the interpolant; `time_s` must increase strictly, speeds be
    /// finite and non-negative, and there must be at least two rows.
    pub fn new(time_s: Vec<f64>, speed_rpm: Vec<f64>) -> Result<Self, SpeedError> {
        let invalid = |field, rule: String| SpeedError::Invalid(Broken { field, rule });
        if time_s.len() != speed_rpm.len() {
            return Err(invalid("speed_rpm", "needs one value per time".into()));
        }
        if time_s.len() < 2 {
            return Err(invalid("time_s", "needs at least two rows".into()));
        }
        for (i, (&t, &w)) in time_s.iter().zip(&speed_rpm).enumerate() {
            if !t.is_finite() || t < 0.0 {
                return Err(invalid(
                    "time_s",
                    format!("row {}: must be finite and ≥ 0", i + 1),
                ));
            }
            if !w.is_finite() {
                return Err(invalid(
                    "speed_rpm",
                    format!("row {}: must be finite", i + 1),
                ));
            }
            if w < 0.0 {
                return Err(SpeedError::Negative {
                    time_s: t,
                    speed_rpm: w,
                });
            }
            if i > 0 && t <= time_s[i - 1] {
                return Err(invalid(
                    "time_s",
                    format!("row {}: times must increase strictly", i + 1),
                ));
            }
        }
        let slope = pchip_slopes(&time_s, &speed_rpm);
        let mut table = Self {
            time_s,
            speed_rpm,
            slope,
            area: Vec::new(),
        };
        // Area before the first knot: the first speed held from t = 0.
        let mut area = vec![table.speed_rpm[0] * table.time_s[0]];
        for i in 0..table.time_s.len() - 1 {
            let h = table.time_s[i + 1] - table.time_s[i];
            area.push(area[i] + table.segment(i, h).2);
        }
        table.area = area;
        Ok(table)
    }

    /// Reads a CSV with a header naming `time_s` and `speed_rpm` (or `rpm`);
    /// other columns are ignored. Errors name the file and line.
    pub fn from_csv(path: &Path) -> Result<Self, SpeedError> {
        let table_err = |line: u64, rule: String| SpeedError::Table {
            path: path.to_path_buf(),
            line,
            rule,
        };
        let file = std::fs::File::open(path).map_err(InputFileError::read(path, "speed table"))?;
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(file);
        let headers = reader
            .headers()
            .map_err(|e| table_err(1, format!("unreadable header: {e}")))?
            .clone();
        let column = |names: &[&str]| headers.iter().position(|h| names.contains(&h));
        let t_col = column(&["time_s"])
            .ok_or_else(|| table_err(1, "header has no `time_s` column".into()))?;
        let w_col = column(&["speed_rpm", "rpm"])
            .ok_or_else(|| table_err(1, "header has no `speed_rpm` column".into()))?;
        let (mut times, mut speeds) = (Vec::new(), Vec::new());
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                table_err(line, format!("malformed row: {e}"))
            })?;
            let line = record.position().map_or(0, |p| p.line());
            let cell = |col: usize, name: &str| -> Result<f64, SpeedError> {
                let text = record.get(col).unwrap_or("");
                let v: f64 = text
                    .parse()
                    .map_err(|_| table_err(line, format!("`{name}` = `{text}` is not a number")))?;
                if !v.is_finite() {
                    return Err(table_err(
                        line,
                        format!("`{name}` = `{text}` is not finite"),
                    ));
                }
                Ok(v)
            };
            let t = cell(t_col, "time_s")?;
            let w = cell(w_col, "speed_rpm")?;
            if w < 0.0 {
                return Err(table_err(line, format!("speed {w} rpm is negative")));
            }
            if let Some(&last) = times.last() {
                if t <= last {
                    return Err(table_err(line, format!("time {t} s does not increase")));
                }
            }
            times.push(t);
            speeds.push(w);
        }
        if times.len() < 2 {
            return Err(table_err(1, "needs at least two data rows".into()));
        }
        Self::new(times, speeds)
    }

    /// A table from a recorded speed channel, rpm at `fs_hz` (a DAQ's speed
    /// output, the simulator's `shaft_speed_rpm`): one row per block of
    /// 1/[`CHANNEL_ROW_RATE_HZ`] s, the block's mean speed at its centre
    /// time, which for a ramp is exact and for a noisy channel averages the
    /// noise rather than aliasing it.
    pub fn from_channel(speed_rpm: &[f64], fs_hz: f64) -> Result<Self, SpeedError> {
        ensure(
            positive(fs_hz),
            "fs_hz",
            format_args!("is {fs_hz}; must be positive"),
        )?;
        let block = ((fs_hz / CHANNEL_ROW_RATE_HZ).round() as usize).max(1);
        let (mut times, mut speeds) = (Vec::new(), Vec::new());
        for (k, chunk) in speed_rpm.chunks(block).enumerate() {
            let first = k * block;
            times.push((first as f64 + 0.5 * (chunk.len() - 1) as f64) / fs_hz);
            speeds.push(chunk.iter().sum::<f64>() / chunk.len() as f64);
        }
        Self::new(times, speeds)
    }

    /// The table's knots, s and rpm.
    pub fn knots(&self) -> (&[f64], &[f64]) {
        (&self.time_s, &self.speed_rpm)
    }

    /// (rpm, rpm/s, ∫ from the knot) on segment `i` at offset `s` into it.
    #[inline]
    fn segment(&self, i: usize, s: f64) -> (f64, f64, f64) {
        let h = self.time_s[i + 1] - self.time_s[i];
        let (y0, y1) = (self.speed_rpm[i], self.speed_rpm[i + 1]);
        let (m0, m1) = (self.slope[i] * h, self.slope[i + 1] * h);
        let u = s / h;
        let (u2, u3) = (u * u, u * u * u);
        let value = (2.0 * u3 - 3.0 * u2 + 1.0) * y0
            + (u3 - 2.0 * u2 + u) * m0
            + (-2.0 * u3 + 3.0 * u2) * y1
            + (u3 - u2) * m1;
        let deriv = ((6.0 * u2 - 6.0 * u) * y0
            + (3.0 * u2 - 4.0 * u + 1.0) * m0
            + (-6.0 * u2 + 6.0 * u) * y1
            + (3.0 * u2 - 2.0 * u) * m1)
            / h;
        let u4 = u2 * u2;
        let integral = h
            * ((0.5 * u4 - u3 + u) * y0
                + (0.25 * u4 - 2.0 / 3.0 * u3 + 0.5 * u2) * m0
                + (-0.5 * u4 + u3) * y1
                + (0.25 * u4 - u3 / 3.0) * m1);
        (value, deriv, integral)
    }

    /// (rpm, rpm/s, ∫ rpm dt in rpm·s) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.time_s.len();
        if t <= self.time_s[0] {
            return (self.speed_rpm[0], 0.0, self.speed_rpm[0] * t.max(0.0));
        }
        if t >= self.time_s[n - 1] {
            let w = self.speed_rpm[n - 1];
            return (w, 0.0, self.area[n - 1] + w * (t - self.time_s[n - 1]));
        }
        let i = self.time_s.partition_point(|&k| k <= t) - 1;
        let (w, dw, a) = self.segment(i, t - self.time_s[i]);
        (w, dw, self.area[i] + a)
    }
}

/// PCHIP knot slopes: zero at local extrema, weighted harmonic mean elsewhere,
/// three-point end conditions limited to keep monotonicity.
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    if n == 2 {
        return vec![delta[0]; 2];
    }
    let mut m = vec![0.0; n];
    for i in 1..n - 1 {
        if delta[i - 1] * delta[i] > 0.0 {
            let w1 = 2.0 * h[i] + h[i - 1];
            let w2 = h[i] + 2.0 * h[i - 1];
            m[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
        }
    }
    m[0] = end_slope(h[0], h[1], delta[0], delta[1]);
    m[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
    m
}

fn end_slope(h0: f64, h1: f64, d0: f64, d1: f64) -> f64 {
    let m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if m.signum() != d0.signum() {
        0.0
    } else if d0.signum() != d1.signum() && m.abs() > 3.0 * d0.abs() {
        3.0 * d0
    } else {
        m
    }
}
