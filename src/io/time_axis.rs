//! Sample rate from a `time_s` column of a text recording.

use std::path::Path;

use super::csv_in::text_error;
use super::RecordingError;

/// Largest allowed deviation of any `time_s` step from the median step, as
/// a fraction of the median step. A dropped or repeated sample deviates by
/// 100 %; timestamps printed with only a few digits (12 kHz steps of
/// 83.333 µs written to 1 µs) deviate by up to ~1.2 %. 5 % separates the
/// two with margin on both sides.
pub const TIME_STEP_REL_TOL: f64 = 0.05;

/// Relative disagreement allowed between `fs_hz` and the rate derived
/// from the `time_s` column (`(n-1) / (t_last - t_first)`): that estimate is
/// limited by the printed precision of two timestamps, 0.1 % is met by
/// timestamps with 4 or more significant digits over the record.
pub const TIME_RATE_REL_TOL: f64 = 1e-3;

/// Sample rate from a `time_s` column, refusing non-uniform spacing.
///
/// Each step is compared with the median step, so one gap is reported
/// where it is rather than shifting a mean; the rate is `(n-1)` over the
/// whole time span, which averages out the rounding of printed timestamps.
pub(super) fn rate_from_times(
    path: &Path,
    times: &[f64],
    lines: &[usize],
) -> Result<f64, RecordingError> {
    let n = times.len();
    if n < 2 {
        return Err(RecordingError::MissingSampleRate {
            path: path.to_path_buf(),
            reason: "a time_s column with a single row gives no time step".into(),
        });
    }
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let median_step_s = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    if median_step_s <= 0.0 {
        return Err(text_error(
            path,
            lines[1],
            None,
            format!("time_s does not increase (median step {median_step_s} s)"),
        ));
    }
    for k in 1..n {
        let step_s = times[k] - times[k - 1];
        if (step_s - median_step_s).abs() > TIME_STEP_REL_TOL * median_step_s {
            return Err(RecordingError::NonUniformTime {
                path: path.to_path_buf(),
                line: lines[k],
                step_s,
                median_step_s,
                tolerance_percent: TIME_STEP_REL_TOL * 100.0,
            });
        }
    }
    Ok((n - 1) as f64 / (times[n - 1] - times[0]))
}
