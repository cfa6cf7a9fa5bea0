//! Whether the evidence fixes the speed or only a fault comb's frequency.
//!
//! The fault families are scale copies of one another: the BPFI comb at
//! speed s is the 2×BSF comb at s·BPFI/(2·BSF), the BPFO comb at
//! s·BPFI/BPFO, the BSF comb at s·BPFI/BSF, line for line and half order
//! for half order. The comb tells those readings apart only through lines
//! that belong to one speed and not the other: the shaft harmonics of the
//! raw signal and of the envelope (unbalance, load-zone modulation of an
//! inner-race fault), present on every real record we have. A record with
//! a single unmodulated comb and no shaft line (the paper's literal model
//! variant: its inner-race and roller rules move all rollers at the fault's
//! rate and its one-way coupling keeps the shaft out of the bearing) scores
//! the same at every reading, and the ridge picks one by noise.
//!
//! This module measures, along the confident ridge, how far the ridge's
//! likelihood stands above the same frame's likelihood at each scale copy
//! that lies inside the speed range, and how much shaft-line evidence sits
//! at the ridge. The speed counts as determined when either is clear; when
//! neither is (mean margin below [`MIN_SCALE_MARGIN`] and shaft evidence
//! below [`MIN_SHAFT_EVIDENCE`]) the record fixes only the comb's
//! frequency, and the track is flagged.

use crate::bearing::CharacteristicOrders;

use super::comb::{envelope_shaft_credit, Family, SpeedGrid};
use super::RowFlag;

/// Smallest mean z-score margin of the ridge over its strongest scale copy
/// for the speed to count as determined.
///
/// Measured mean margins (`tracker_synthetic.rs`, `tracker_realdata.rs`,
/// `tracker_simulated.rs`; a z unit is one robust standard deviation of the
/// frame's likelihood across candidates, per-frame spread 0.4–2.5):
/// synthetic records (shaft 1× at 5 % of the impacts, 0 dB SNR) 2.9–4.7;
/// gated real records 2.2–7.9 except CWRU OR007@12 (0.34, but its shaft
/// lines are clear, see [`MIN_SHAFT_EVIDENCE`]); the paper-variant
/// simulator output of the inner-race quartic (one comb, no shaft line)
/// 0.26.
pub(crate) const MIN_SCALE_MARGIN: f64 = 1.0;
/// Smallest mean shaft evidence at the confident ridge (raw 1×–3× plus the
/// envelope's, capped by the raw, in the comb's whitened log-power units:
/// zero-mean, about one unit of spread per frame on noise) for the shaft
/// lines alone to fix the speed. Measured: gated real records 1.07–6.5
/// (CWRU OR007@12: 3.3), synthetic records 2.0–5.2, the paper-variant
/// inner-race quartic 0.04 (its one-way coupling keeps the shaft out of the
/// bearing).
pub(crate) const MIN_SHAFT_EVIDENCE: f64 = 0.6;
/// Search half-width around a scale copy, grid points: the copy's peak
/// moves by the ridge's sub-bin error times the order ratio (≤ 1.8).
const COPY_HALF_WIDTH: usize = 2;
/// Fewest confident frames with a scale copy in range for the margin to be
/// measured; fewer means the range alone rules the copies out.
const MIN_FRAMES: usize = 5;

/// The strongest scale copy of the ridge.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ScaleRival {
    /// The fault family whose comb would explain the same lines.
    pub family: Family,
    /// Median over the compared frames of that reading's speed over the
    /// ridge's (o_ridge's family / o_rival).
    pub speed_ratio: f64,
    /// Mean z-score margin of the ridge over the rival along the confident
    /// ridge.
    pub margin_z: f64,
    /// Standard deviation of the per-frame margins.
    pub margin_sd_z: f64,
    /// Frames compared.
    pub frames: usize,
}

/// Inputs of [`strongest_rival`].
pub(crate) struct ScaleInput<'a> {
    /// z-scored likelihood, frames × grid.
    pub lik: &'a [f32],
    pub grid: &'a SpeedGrid,
    /// Ridge, as grid indices over the whole grid, per frame.
    pub ridge: &'a [usize],
    /// The fault family whose comb explains the ridge, per frame.
    pub ridge_family: &'a [Family],
    pub flags: &'a [RowFlag],
    /// In-range grid indices, first and last.
    pub core: (usize, usize),
    pub orders: &'a CharacteristicOrders,
    /// The fault families the comb chose from.
    pub families: &'a [Family],
}

/// The scale copy with the smallest mean margin, if any was measured.
pub(crate) fn strongest_rival(input: &ScaleInput) -> Option<ScaleRival> {
    let n_grid = input.grid.speed_rpm.len();
    let peak = |row: &[f32], j: usize| {
        let lo = j.saturating_sub(COPY_HALF_WIDTH).max(input.core.0);
        let hi = (j + COPY_HALF_WIDTH).min(input.core.1);
        row[lo..=hi]
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max) as f64
    };
    input
        .families
        .iter()
        .filter_map(|&family| {
            let (mut sum, mut sum2, mut ratios) = (0.0, 0.0, Vec::new());
            let frames = input.ridge.iter().zip(input.flags).zip(input.ridge_family);
            for (f, ((&j, flag), &own)) in frames.enumerate() {
                if *flag != RowFlag::Confident || own == family {
                    continue;
                }
                let ratio = own.order(input.orders) / family.order(input.orders);
                let copy_rpm = input.grid.speed_rpm[j] * ratio;
                let jc = input.grid.index_of(copy_rpm);
                let in_range = jc > input.core.0 && jc < input.core.1;
                if !in_range {
                    continue;
                }
                let row = &input.lik[f * n_grid..(f + 1) * n_grid];
                let m = peak(row, j) - peak(row, jc);
                sum += m;
                sum2 += m * m;
                ratios.push(ratio);
            }
            let n = ratios.len();
            ratios.sort_by(f64::total_cmp);
            (n >= MIN_FRAMES).then(|| ScaleRival {
                family,
                speed_ratio: ratios[n / 2],
                margin_z: sum / n as f64,
                margin_sd_z: (sum2 / n as f64 - (sum / n as f64).powi(2)).max(0.0).sqrt(),
                frames: n,
            })
        })
        .min_by(|a, b| a.margin_z.total_cmp(&b.margin_z))
}

/// Mean shaft evidence at the confident frames of the ridge, from each
/// frame's [`super::comb::Comb::family_evidence`] there (first-pass TFRs):
/// raw shaft lines plus the envelope's, credited as the comb credits them
/// but with no sideband pairs: [`MIN_SHAFT_EVIDENCE`] was measured on shaft
/// lines alone, and the sidebands already count in the ridge's margin over
/// its scale copies. Zero without a confident frame.
pub(crate) fn shaft_corroboration(ridge_evidence: &[[f32; 6]], flags: &[RowFlag]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (ev, flag) in ridge_evidence.iter().zip(flags) {
        if *flag != RowFlag::Confident {
            continue;
        }
        sum += (ev[0] + envelope_shaft_credit(ev[1], ev[0], 0.0)) as f64;
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

/// Where the ridge neither stands above its strongest scale copy nor has
/// shaft lines to tie it to one speed, flags
/// every confident row (the evidence is real but fits two speeds) and says
/// so in a warning. Returns whether it did.
pub(crate) fn flag_if_ambiguous(
    rival: Option<&ScaleRival>,
    shaft_evidence: f64,
    dominant: Family,
    flags: &mut [RowFlag],
    confidence: &mut [f64],
    warnings: &mut Vec<String>,
) -> bool {
    if shaft_evidence >= MIN_SHAFT_EVIDENCE {
        return false;
    }
    let Some(r) = rival.filter(|r| r.margin_z < MIN_SCALE_MARGIN) else {
        return false;
    };
    for (flag, c) in flags.iter_mut().zip(confidence.iter_mut()) {
        if *flag == RowFlag::Confident {
            *flag = RowFlag::LowConfidence;
            *c = c.min(0.5 * super::CONFIDENT);
        }
    }
    warnings.push(format!(
        "the lines fit the {dominant} comb at the estimated speed and the {} comb \
         at {:.3} × that speed about equally (margin {:.2} z < {MIN_SCALE_MARGIN}) and \
         no shaft line ties them to one speed (evidence {shaft_evidence:.2} < \
         {MIN_SHAFT_EVIDENCE}): the speed is ambiguous and every row is flagged; give \
         the fault family (`known_fault`) to resolve it",
        r.family, r.speed_ratio, r.margin_z
    ));
    true
}
