//! The rules on a record and on [`TrackerOptions`], checked before any
//! work.

use super::{fit, TrackerError, TrackerOptions};
use crate::rule::{ensure, positive};

/// Shortest record, s: a few frames at the shortest hop.
const MIN_DURATION_S: f64 = 0.25;

/// Refuses a record or options the tracker cannot honour.
pub(crate) fn validate(
    samples: &[f64],
    fs_hz: f64,
    opts: &TrackerOptions,
) -> Result<(), TrackerError> {
    ensure(positive(fs_hz), "fs_hz", "must be a positive number")?;
    ensure(positive(opts.min_rpm), "min_rpm", "must be positive")?;
    ensure(
        opts.max_rpm.is_finite() && opts.max_rpm > opts.min_rpm * 1.5,
        "max_rpm",
        "must exceed 1.5 × min_rpm",
    )?;
    ensure(
        positive(opts.max_accel_rpm_per_s),
        "max_accel_rpm_per_s",
        "must be positive",
    )?;
    ensure(
        opts.window_revolutions.is_finite() && opts.window_revolutions >= 1.0,
        "window_revolutions",
        "must be at least 1",
    )?;
    ensure(
        positive(opts.hop_s) && opts.hop_s <= 1.0,
        "hop_s",
        "must be in (0, 1] s",
    )?;
    ensure(
        opts.output_rate_hz.is_finite() && opts.output_rate_hz >= 1.0,
        "output_rate_hz",
        "must be at least 1 Hz",
    )?;
    // Refused here, before the work, not as a warning after it: the fit
    // is what the caller asked for.
    if let Some(degree) = opts.fit_degree {
        fit::check_degree(degree)?;
    }
    if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
        return Err(TrackerError::NonFinite { index });
    }
    let duration_s = samples.len() as f64 / fs_hz;
    let needed_s = MIN_DURATION_S.max(4.0 * opts.hop_s);
    if duration_s < needed_s {
        return Err(TrackerError::TooShort {
            duration_s,
            needed_s,
        });
    }
    if let Some(&value) = samples
        .first()
        .filter(|&&v| samples.iter().all(|&x| x == v))
    {
        return Err(TrackerError::Constant { value });
    }
    Ok(())
}
