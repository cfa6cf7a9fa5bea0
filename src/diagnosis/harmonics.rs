//! Locating a fault family's harmonics and measuring their significance.
//!
//! Significance: the peak bin's amplitude over the median amplitude of the
//! neighbouring bins (outside the search window). Where only noise is
//! present, bin amplitudes of a Hann-windowed spectrum are Rayleigh
//! distributed, so P(A > a) = 2^(−(a/median)²); over a window of n
//! independent bins (Hann's equivalent noise bandwidth is 1.5 bins) the
//! chance that noise alone gives the largest peak is ≈ n·2^(−(a/median)²).
//!
//! # References
//! - F. J. Harris, *On the use of windows for harmonic analysis with the
//!   discrete Fourier transform*, Proc. IEEE 66 (1978) 51–83 (Hann ENBW).

use crate::signal::OrderSpectrum;

use super::{main_harmonics, DiagnosisOptions, FaultFinding};
use crate::bearing::Family;

/// Hann window equivalent noise bandwidth, bins (Harris 1978, Table 1).
const HANN_ENBW_BINS: f64 = 1.5;

/// Floor window half-width, at least this many bins each side: enough for
/// a stable median (≥ 50 bins in all) once the search window is cut out.
const FLOOR_MIN_BINS: f64 = 40.0;

/// Floor window half-width as a fraction of the expected order: wide
/// enough to reach past the search window, narrow enough to stay inside
/// one family's neighbourhood. Shaft-order sidebands of an inner-race
/// fault (±1 order) may fall inside it, but they are a few bins among
/// ≥ 80, which the median ignores.
const FLOOR_HALFWIDTH_FRACTION: f64 = 0.1;

/// A found line within this many bins of a whole order is taken for a
/// shaft harmonic (or a shaft-order sideband), not a fault line, unless
/// the fault's own expected order is that close to the whole order too.
const SHAFT_LINE_BINS: f64 = 1.5;

/// One harmonic as found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HarmonicPeak {
    /// Harmonic number.
    pub k: usize,
    /// k × the family's theoretical order.
    pub expected_order: f64,
    /// Interpolated order of the largest peak in the search window.
    pub found_order: f64,
    /// (found − expected)/expected.
    pub rel_error: f64,
    /// Interpolated amplitude (the paper's ACSF), spectrum units.
    pub amplitude: f64,
    /// Peak bin over the local noise floor (median), dB.
    pub snr_db: f64,
    /// Chance that noise alone gives a peak this large in the window
    /// (may underflow to 0 for very strong lines; `evidence` does not).
    pub false_alarm_probability: f64,
    /// −log10 of `false_alarm_probability` (not clipped: it ranks lines
    /// far beyond noise too).
    pub evidence: f64,
    /// `false_alarm_probability` ≤ the significance level.
    pub significant: bool,
    /// Set when the line is better explained otherwise (a shaft harmonic,
    /// or a line of the winning family); it then adds no evidence.
    pub explained_by: Option<Explanation>,
}

/// What else explains a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Explanation {
    /// A whole shaft order.
    Shaft,
    /// A harmonic of another fault family.
    Outer,
    /// A harmonic of another fault family.
    Inner,
    /// A harmonic of another fault family.
    Roller,
}

impl Explanation {
    /// The name used in JSON and reports.
    pub const fn name(self) -> &'static str {
        match self {
            Explanation::Shaft => "shaft",
            Explanation::Outer => Family::Outer.name(),
            Explanation::Inner => Family::Inner.name(),
            Explanation::Roller => Family::Roller.name(),
        }
    }
}

impl From<Family> for Explanation {
    /// The explanation "a line of family `family`".
    fn from(family: Family) -> Self {
        match family {
            Family::Outer => Explanation::Outer,
            Family::Inner => Explanation::Inner,
            Family::Roller => Explanation::Roller,
        }
    }
}

impl FaultFinding {
    /// Sum of the evidence of the harmonics nothing else explains.
    pub fn recount(&mut self) {
        self.evidence = self
            .harmonics
            .iter()
            .filter(|h| h.explained_by.is_none())
            .map(|h| h.evidence)
            .sum();
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

/// Searches harmonics k = 1..=`opts.harmonics` of `theory_order`.
///
/// First the family's main lines ([`main_harmonics`]: k = 1,
/// for a roller also k = 2) are each searched within ±max(`min_search_bins`
/// bins, `slip_fraction`) of theory. The strongest of them that is
/// significant (and not a shaft line) is the anchor: slip shifts all
/// harmonics of a fault by the same fraction, so a line found 1.3 % low
/// puts the others 1.3 % low too, and every other harmonic is then searched
/// within ±`min_search_bins` bins of k/k_anchor × the anchor. Anchoring on
/// the strongest main line, not on k = 1 alone, matters for a roller
/// defect striking both races: its 1×BSF is absent, and the largest peak
/// in the wide 1× window is then a weak sideband (2×BSF − 7×FTF = 2.8163
/// on the CRH bearing, 1.7 % below BSF) that would drag the 2× window
/// off the real 2×BSF line.
pub fn find_harmonics(
    spectrum: &OrderSpectrum,
    kind: Family,
    theory_order: f64,
    opts: &DiagnosisOptions,
) -> FaultFinding {
    let res = spectrum.resolution_orders;
    let slip_half = |expected: f64| (opts.min_search_bins * res).max(opts.slip_fraction * expected);
    let main_k = main_harmonics(kind).min(opts.harmonics);
    let mut harmonics: Vec<Option<HarmonicPeak>> = vec![None; opts.harmonics];
    let mut anchor: Option<(usize, f64, f64)> = None; // (k, order, evidence)
    for k in 1..=main_k {
        let expected = k as f64 * theory_order;
        let (h, _) = measure(spectrum, k, expected, expected, slip_half(expected), opts);
        if h.significant
            && h.explained_by.is_none()
            && anchor.is_none_or(|(_, _, e)| h.evidence > e)
        {
            anchor = Some((k, h.found_order, h.evidence));
        }
        harmonics[k - 1] = Some(h);
    }
    for k in 1..=opts.harmonics {
        let expected = k as f64 * theory_order;
        match anchor {
            Some((ka, fa, _)) if k != ka => {
                let centre = k as f64 * fa / ka as f64;
                let half = opts.min_search_bins * res;
                harmonics[k - 1] = Some(measure(spectrum, k, expected, centre, half, opts).0);
            }
            Some(_) => {}
            None if k > main_k => {
                harmonics[k - 1] =
                    Some(measure(spectrum, k, expected, expected, slip_half(expected), opts).0);
            }
            None => {}
        }
    }
    let mut finding = FaultFinding {
        kind,
        theory_order,
        harmonics: harmonics.into_iter().flatten().collect(),
        evidence: 0.0,
    };
    finding.recount();
    finding
}

/// What a search window held besides its largest peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Window {
    /// Independent bins in the window (its bins over Hann's ENBW, at
    /// least 1): the n of the false-alarm probability n·2^(−r²).
    pub independent_bins: f64,
    /// The window holds an interior local maximum (else its largest bin
    /// is a neighbour's flank, not a line).
    pub has_peak: bool,
}

/// Peak-over-floor ratio r at which n independent bins give the
/// false-alarm probability `alpha`: n·2^(−r²) = alpha.
pub(super) fn threshold_ratio(independent_bins: f64, alpha: f64) -> f64 {
    ((independent_bins.log10() - alpha.log10()) / std::f64::consts::LOG10_2).sqrt()
}

/// The largest peak within `centre ± half` and its significance over the
/// floor around `expected`.
pub(super) fn measure(
    spectrum: &OrderSpectrum,
    k: usize,
    expected: f64,
    centre: f64,
    half: f64,
    opts: &DiagnosisOptions,
) -> (HarmonicPeak, Window) {
    let res = spectrum.resolution_orders;
    let a = &spectrum.amplitude;
    let last = a.len().saturating_sub(2);
    let lo = spectrum.bin_of(centre - half).max(1);
    let hi = spectrum.bin_of(centre + half).min(last);
    // Largest interior local maximum; a window sitting on a neighbour's
    // flank falls back to its largest bin.
    let mut best: Option<usize> = None;
    for b in lo..=hi {
        let local_max = a[b] >= a[b - 1] && a[b] >= a[b + 1];
        if local_max && best.is_none_or(|c| a[b] > a[c]) {
            best = Some(b);
        }
    }
    let bin = best.unwrap_or_else(|| {
        (lo..=hi)
            .max_by(|&x, &y| a[x].total_cmp(&a[y]))
            .unwrap_or(lo)
    });
    let peak = spectrum.refine(bin);
    let floor_half = (FLOOR_MIN_BINS * res).max(FLOOR_HALFWIDTH_FRACTION * expected);
    let (f_lo, f_hi) = (
        spectrum.bin_of(expected - floor_half - half).max(1),
        spectrum.bin_of(expected + floor_half + half).min(last + 1),
    );
    let floor = median(
        (f_lo..=f_hi)
            .filter(|&b| b + 2 < lo || b > hi + 2)
            .map(|b| a[b])
            .collect(),
    );
    let ratio = if floor > 0.0 { a[bin] / floor } else { 0.0 };
    let independent = ((hi + 1 - lo) as f64 / HANN_ENBW_BINS).max(1.0);
    // log10 p = log10 n − r²·log10 2, kept in logs so strong lines do
    // not all underflow to the same number.
    let evidence = (ratio * ratio * std::f64::consts::LOG10_2 - independent.log10()).max(0.0);
    let p = 10f64.powf(-evidence);
    let whole = peak.order.round();
    let on_shaft_line = whole >= 1.0
        && (peak.order - whole).abs() <= SHAFT_LINE_BINS * res
        && (expected - whole).abs() > SHAFT_LINE_BINS * res;
    let window = Window {
        independent_bins: independent,
        has_peak: best.is_some(),
    };
    let peak = HarmonicPeak {
        k,
        expected_order: expected,
        found_order: peak.order,
        rel_error: (peak.order - expected) / expected,
        amplitude: peak.amplitude,
        snr_db: if ratio > 0.0 {
            20.0 * ratio.log10()
        } else {
            f64::NEG_INFINITY
        },
        false_alarm_probability: p,
        evidence,
        significant: p <= opts.harmonic_alpha,
        explained_by: on_shaft_line.then_some(Explanation::Shaft),
    };
    (peak, window)
}
