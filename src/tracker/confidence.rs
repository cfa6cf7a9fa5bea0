//! Per-frame confidence and range flags of the ridge.
//!
//! Each frame's likelihood is turned into a robust z-score across all
//! candidate speeds (median and MAD), so "how far the ridge stands above the
//! other candidates" means the same in every frame whatever the signal level.
//! Under pure noise the ridge still picks the best of a few thousand
//! correlated candidates, which lands near z ≈ [`Z_NOISE`]; a tracked comb
//! of several lines stands at z ≈ 10–40.

use super::RowFlag;

/// Ridge z-score that pure noise reaches: measured on Gaussian-noise records
/// (the ridge's median z there is 3–4.5; see `tracker_noise.rs`). Confidence
/// is zero at and below it.
pub(crate) const Z_NOISE: f64 = 5.0;
/// Ridge z-score at which confidence reaches one: two or more comb lines
/// clearly above the floor.
pub(crate) const Z_SURE: f64 = 9.0;
/// How much stronger (in z) evidence outside [min_rpm, max_rpm] must be than
/// the ridge's before the frame is flagged out of range: a margin against the
/// guard band's own noise maxima.
pub(crate) const OUT_OF_RANGE_MARGIN_Z: f64 = 2.0;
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

/// Range verdict of one frame, from the ridge and the whole extended grid.
pub(crate) struct RangeCheck {
    /// Index of the first and last in-range grid point.
    pub core: (usize, usize),
}

impl RangeCheck {
    /// Flag for a frame whose z-scores over the extended grid are `row` and
    /// whose ridge sits at grid index `ridge` with confidence `conf`.
    pub(crate) fn flag(&self, row: &[f32], ridge: usize, conf: f64) -> RowFlag {
        let (lo, hi) = self.core;
        let z_ridge = row[ridge] as f64;
        let best_below = row[..lo].iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
        let best_above = row[hi + 1..]
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max) as f64;
        let strong = |z: f64| z > z_ridge + OUT_OF_RANGE_MARGIN_Z && z > Z_SURE;
        if strong(best_below) && best_below >= best_above {
            RowFlag::BelowRange
        } else if strong(best_above) {
            RowFlag::AboveRange
        } else if conf < super::CONFIDENT {
            // A ridge hugging the bottom of the range with no evidence means
            // the shaft is slower than the range or at rest.
            if ridge <= lo + 1 {
                RowFlag::BelowRange
            } else if ridge + 1 >= hi {
                RowFlag::AboveRange
            } else {
                RowFlag::LowConfidence
            }
        } else {
            RowFlag::Confident
        }
    }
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
    fn stronger_evidence_above_the_range_is_flagged() {
        let check = RangeCheck { core: (10, 19) };
        let mut row = vec![0.0f32; 30];
        row[15] = 6.0;
        row[25] = 20.0;
        assert_eq!(check.flag(&row, 15, 0.9), RowFlag::AboveRange);
        row[25] = 0.0;
        assert_eq!(check.flag(&row, 15, 0.9), RowFlag::Confident);
        assert_eq!(check.flag(&row, 10, 0.1), RowFlag::BelowRange);
        assert_eq!(check.flag(&row, 15, 0.1), RowFlag::LowConfidence);
    }
}
