//! Per-frame confidence and range flags of the ridge.
//!
//! Each frame's likelihood is turned into a robust z-score across all
//! candidate speeds (median and MAD), so "how far the ridge stands above the
//! other candidates" means the same in every frame whatever the signal level.
//! Measured (`tracker_noise.rs`, `tracker_synthetic.rs`, 0 dB SNR): on pure
//! Gaussian noise the ridge's z has median 2.6 and 90th percentile 3.3–3.7;
//! on tracked fault records median 6–9 and 10th percentile 4.2–6.
//!
//! Whether the shaft has left `[min_rpm, max_rpm]` is decided by a second
//! ridge over the guarded grid: where that unconstrained ridge leaves the
//! range with confident evidence at least as strong as the in-range ridge's,
//! the in-range ridge is following a sub- or super-harmonic and is flagged.

use super::{RowFlag, SpeedTrack, TrackerOptions};

/// Fraction of flagged rows above which the whole track gets a warning.
const WARN_FRACTION: f64 = 0.2;

/// Ridge z-score of pure noise's upper tail (its 90th percentile is ≤ 3.7):
/// confidence is zero at and below it.
pub(crate) const Z_NOISE: f64 = 4.0;
/// Ridge z-score at which confidence reaches one: a comb of several lines
/// clearly above the floor (tracked records' median is 6–9).
pub(crate) const Z_SURE: f64 = 6.0;
/// Ridge z-score at which a frame is confident (confidence reaches
/// [`super::CONFIDENT`]): the frames that vouch for the speed where the
/// estimate is resampled, where jumps are located and where the record
/// has an estimate at all. Noise reaches it in about 1 % of frames (its
/// 90th percentile is 3.7–4.0 in `tracker_noise.rs`).
pub(crate) const Z_EVIDENT: f64 = Z_NOISE + super::CONFIDENT * (Z_SURE - Z_NOISE);
/// MAD → standard deviation for Gaussian data.
const MAD_TO_SIGMA: f64 = 1.4826;

/// Replaces each row of `lik` (rows of `row_len`) by its robust z-score.
pub(crate) fn zscore_rows(lik: &mut [f32], row_len: usize) {
    let mut scratch = vec![0.0f32; row_len];
    for row in lik.chunks_exact_mut(row_len) {
        scratch.copy_from_slice(row);
        let mid = row_len / 2;
        let (_, median, _) = scratch.select_nth_unstable_by(mid, f32::total_cmp);
        let median = *median;
        for v in scratch.iter_mut() {
            *v = (*v - median).abs();
        }
        let (_, mad, _) = scratch.select_nth_unstable_by(mid, f32::total_cmp);
        let sigma = (MAD_TO_SIGMA as f32 * *mad).max(f32::EPSILON);
        for v in row.iter_mut() {
            *v = (*v - median) / sigma;
        }
    }
}

/// Confidence in [0, 1] of a ridge z-score.
pub(crate) fn confidence_of(z: f64) -> f64 {
    ((z - Z_NOISE) / (Z_SURE - Z_NOISE)).clamp(0.0, 1.0)
}

/// Range verdict of one frame, from the in-range ridge and the ridge over
/// the whole guarded grid.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RangeCheck {
    /// Index of the first and last in-range grid point.
    pub core: (usize, usize),
}

impl RangeCheck {
    /// Out of range, when the free ridge (`free`, the best path over the
    /// whole guarded grid) leaves the range with evidence above noise and
    /// above the in-range ridge's (`ridge`) in this frame's z-scores `row`:
    /// the in-range ridge then follows a sub- or super-harmonic.
    pub(crate) fn outside(&self, row: &[f32], ridge: usize, free: usize) -> Option<RowFlag> {
        let (lo, hi) = self.core;
        let outside_wins = row[free] > row[ridge] && row[free] as f64 > Z_NOISE;
        if free < lo && outside_wins {
            Some(RowFlag::BelowRange)
        } else if free > hi && outside_wins {
            Some(RowFlag::AboveRange)
        } else {
            None
        }
    }

    /// For a ridge without enough evidence: hugging an end of the range
    /// means the shaft is beyond it (or at rest).
    pub(crate) fn at_end(&self, ridge: usize) -> Option<RowFlag> {
        let (lo, hi) = self.core;
        if ridge <= lo + 1 {
            Some(RowFlag::BelowRange)
        } else if ridge + 1 >= hi {
            Some(RowFlag::AboveRange)
        } else {
            None
        }
    }

    /// Flag for a frame whose z-scores over the guarded grid are `row`, whose
    /// in-range ridge sits at grid index `ridge` with confidence `conf`, and
    /// whose unconstrained ridge sits at `free`.
    pub(crate) fn flag(&self, row: &[f32], ridge: usize, free: usize, conf: f64) -> RowFlag {
        if let Some(f) = self.outside(row, ridge, free) {
            f
        } else if conf < super::CONFIDENT {
            self.at_end(ridge).unwrap_or(RowFlag::LowConfidence)
        } else {
            RowFlag::Confident
        }
    }
}

/// Warnings about the whole track.
pub(crate) fn track_warnings(track: &SpeedTrack, opts: &TrackerOptions) -> Vec<String> {
    let n = track.flags.len().max(1) as f64;
    let share = |flag: RowFlag| track.flags.iter().filter(|f| **f == flag).count() as f64 / n;
    let mut out = Vec::new();
    let confident = track.confident_fraction();
    if confident == 0.0 {
        out.push(
            "no speed ridge stands above the noise anywhere in the record: \
             the estimate is not usable (pure noise, no rotating machine, \
             or a speed outside the range)"
                .to_string(),
        );
    } else if 1.0 - confident > WARN_FRACTION {
        out.push(format!(
            "{:.0} % of the record has low confidence or is out of range; \
             those rows are flagged",
            100.0 * (1.0 - confident)
        ));
    }
    // Rows out of range, each side: its flag, its words, its option.
    let sides = [
        (
            RowFlag::BelowRange,
            "slower than the lowest",
            "min_rpm",
            opts.min_rpm,
            ", or at rest",
        ),
        (
            RowFlag::AboveRange,
            "faster than the highest",
            "max_rpm",
            opts.max_rpm,
            "",
        ),
    ];
    for (flag, looks, key, limit_rpm, also) in sides {
        let part = share(flag);
        if part > 0.0 {
            out.push(format!(
                "{:.0} % of the record looks {looks} speed looked for (`{key}` = {limit_rpm} rpm){also}",
                100.0 * part
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zscore_of_a_row_is_centred_and_scaled() {
        // Values 0..101: median 50, MAD 25.
        let mut row: Vec<f32> = (0..101).map(|v| v as f32).collect();
        zscore_rows(&mut row, 101);
        assert_eq!(row[50], 0.0);
        let sigma = 1.4826 * 25.0;
        assert!((row[100] as f64 - 50.0 / sigma).abs() < 1e-5);
    }

    #[test]
    fn stronger_evidence_outside_the_range_is_flagged() {
        let check = RangeCheck { core: (10, 19) };
        let mut row = vec![0.0f32; 30];
        row[15] = 6.0;
        row[25] = 20.0;
        row[3] = 8.0;
        assert_eq!(check.flag(&row, 15, 25, 1.0), RowFlag::AboveRange);
        assert_eq!(check.flag(&row, 15, 3, 1.0), RowFlag::BelowRange);
        // Weak evidence outside the range (noise) does not count.
        row[25] = 3.5;
        assert_eq!(check.flag(&row, 15, 25, 0.2), RowFlag::LowConfidence);
        assert_eq!(check.flag(&row, 15, 15, 1.0), RowFlag::Confident);
        assert_eq!(check.flag(&row, 10, 10, 0.1), RowFlag::BelowRange);
    }
}
