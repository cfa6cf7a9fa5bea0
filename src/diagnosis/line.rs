//! One harmonic measured on its own, for a check that must be able to fail.
//!
//! The verdict's search ([`super::find_harmonics`]) anchors a family's
//! harmonics on its strongest main line and looks for the others within a
//! few bins of multiples of it: right for naming a family under slip, but a
//! check of the 2× or 3× line measured that way restates the anchor, since
//! its window is narrower than most bounds. Here harmonic k is searched
//! around k × theory alone, within ±max(`min_search_bins` bins,
//! `window_fraction` × k × theory): the spectrum's resolution and the slip
//! (or speed error) the caller expects, never another line's position.
//! Significance and shaft lines follow the verdict's rules; a line of
//! another family is one the verdict's leading family explains (its
//! significant lines and their ±1..3 shaft-order sidebands).

use crate::signal::OrderSpectrum;

use super::harmonics::{measure, threshold_ratio};
use super::verdict::{explaining_orders, leader};
use super::{DiagnosisOptions, Explanation, FaultFinding, HarmonicPeak};
use crate::bearing::Family;

/// One harmonic's search and what it found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LineSearch {
    /// Harmonic number.
    pub k: usize,
    /// k × the family's theoretical order.
    pub expected_order: f64,
    /// Half-width of the search window, orders.
    pub half_width_orders: f64,
    /// Peak-over-floor ratio, dB, at which a peak in this window is
    /// significant (false-alarm probability = the significance level).
    pub threshold_snr_db: f64,
    /// The window's largest peak; `None` when the window holds no peak
    /// (only a neighbour's flank) or lies beyond the analysed orders.
    pub peak: Option<HarmonicPeak>,
}

/// Searches harmonic `k` of `kind` (fundamental `theory_order`) around
/// k × theory in `spectrum`, whose families the verdict found as
/// `findings` (for the lines another family explains).
pub fn search_line(
    spectrum: &OrderSpectrum,
    findings: &[FaultFinding],
    kind: Family,
    k: usize,
    theory_order: f64,
    window_fraction: f64,
    opts: &DiagnosisOptions,
) -> LineSearch {
    let res = spectrum.resolution_orders;
    let expected = k as f64 * theory_order;
    let half = (opts.min_search_bins * res).max(window_fraction * expected);
    let top = spectrum.order.last().copied().unwrap_or(0.0);
    let (mut peak, window) = measure(spectrum, k, expected, expected, half, opts);
    let threshold_snr_db =
        20.0 * threshold_ratio(window.independent_bins, opts.harmonic_alpha).log10();
    let found = window.has_peak && expected + half < top;
    if found && peak.explained_by.is_none() {
        peak.explained_by = explained_by_leader(findings, kind, peak.found_order, res, opts);
    }
    LineSearch {
        k,
        expected_order: expected,
        half_width_orders: half,
        threshold_snr_db,
        peak: found.then_some(peak),
    }
}

/// The verdict's leading family, when it is another family and one of its
/// explaining orders lies within `min_search_bins` bins of `order`.
fn explained_by_leader(
    findings: &[FaultFinding],
    kind: Family,
    order: f64,
    res: f64,
    opts: &DiagnosisOptions,
) -> Option<Explanation> {
    let lead = &findings[leader(findings)?];
    if lead.kind == kind {
        return None;
    }
    let tol = opts.min_search_bins * res;
    explaining_orders(lead)
        .iter()
        .any(|&o| (o - order).abs() <= tol)
        .then(|| Explanation::from(lead.kind))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnosis::find_harmonics;
    use crate::signal::OrderMethod;

    const RES: f64 = 0.005;

    /// A flat floor of 0.01 with a three-bin line (Hann main lobe) of
    /// `amp` at each of `lines`.
    fn spectrum(lines: &[(f64, f64)]) -> OrderSpectrum {
        let n = (40.0 / RES) as usize;
        let mut amplitude: Vec<f64> = (0..n)
            .map(|i| 0.01 * (1.0 + 0.3 * ((i * 7919) % 13) as f64 / 13.0))
            .collect();
        for &(o, a) in lines {
            let b = (o / RES).round() as usize;
            amplitude[b] = a;
            amplitude[b - 1] = 0.5 * a;
            amplitude[b + 1] = 0.5 * a;
        }
        OrderSpectrum {
            order: (0..n).map(|k| k as f64 * RES).collect(),
            amplitude,
            resolution_orders: RES,
            method: OrderMethod::ComputedOrderTracking,
        }
    }

    #[test]
    fn each_harmonic_is_found_around_its_own_theory_not_the_anchor() {
        // 1× exactly at theory, 2× 1 % high: the anchored search looks
        // around 2 × the 1× line (±3 bins = ±0.1 %) and reports its
        // window's flank; the independent one finds the line 1 % off.
        let theory = 3.5;
        let s = spectrum(&[(theory, 1.0), (2.0 * theory * 1.01, 1.0)]);
        let opts = DiagnosisOptions::default();
        let f = vec![find_harmonics(&s, Family::Outer, theory, &opts)];
        let two = search_line(&s, &f, Family::Outer, 2, theory, 0.03, &opts);
        let p = two.peak.expect("a line in the window");
        assert!(
            ((p.found_order - 7.07) / 7.07).abs() < 1e-3,
            "{}",
            p.found_order
        );
        assert!(p.significant && p.snr_db > two.threshold_snr_db);
        assert!((two.half_width_orders - 0.21).abs() < 1e-12);
        // The anchored search stays within a few bins of 7.0 and misses it.
        let anchored = &f[0].harmonics[1];
        assert!(
            (anchored.found_order - 7.0).abs() <= 4.0 * RES,
            "{}",
            anchored.found_order
        );
    }

    #[test]
    fn a_window_on_a_flank_or_past_the_spectrum_holds_no_line() {
        // One line at 10.0 and amplitudes falling away from it on both
        // sides: a window at 10.5 holds only its flank.
        let n = (40.0 / RES) as usize;
        let s = OrderSpectrum {
            order: (0..n).map(|k| k as f64 * RES).collect(),
            amplitude: (0..n)
                .map(|i| 1.0 / (1.0 + (i as f64 - 2000.0).abs()))
                .collect(),
            resolution_orders: RES,
            method: OrderMethod::ComputedOrderTracking,
        };
        let opts = DiagnosisOptions::default();
        let flank = search_line(&s, &[], Family::Outer, 1, 10.5, 0.0, &opts);
        assert!(flank.peak.is_none(), "{:?}", flank.peak);
        let at_line = search_line(&s, &[], Family::Outer, 1, 10.0, 0.0, &opts);
        assert!(at_line.peak.is_some());
        let beyond = search_line(&s, &[], Family::Outer, 1, 39.99, 0.0, &opts);
        assert!(beyond.peak.is_none());
    }

    #[test]
    fn the_threshold_is_where_the_window_false_alarm_meets_the_level() {
        // n = 3 independent bins at α = 1e-3: r² = log2(3000) = 11.55.
        let r = threshold_ratio(3.0, 1e-3);
        assert!((r * r - 3000f64.log2()).abs() < 1e-9);
    }

    #[test]
    fn a_line_of_the_leading_family_explains_a_coincident_search() {
        // Inner leads with 1×..3×; outer's 3× window holds inner's 2×.
        let s = spectrum(&[(5.415, 1.0), (10.83, 0.6), (16.245, 0.4)]);
        let opts = DiagnosisOptions::default();
        let f: Vec<FaultFinding> = [(Family::Outer, 3.5848), (Family::Inner, 5.4152)]
            .into_iter()
            .map(|(k, o)| find_harmonics(&s, k, o, &opts))
            .collect();
        let outer3 = search_line(&s, &f, Family::Outer, 3, 3.5848, 0.01, &opts);
        let p = outer3.peak.expect("inner's 2× is in the window");
        assert_eq!(p.explained_by, Some(Explanation::Inner));
        let inner2 = search_line(&s, &f, Family::Inner, 2, 5.4152, 0.01, &opts);
        assert_eq!(inner2.peak.expect("own line").explained_by, None);
    }
}
