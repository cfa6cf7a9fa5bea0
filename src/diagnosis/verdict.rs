//! The verdict: which family, if any, and how sure.

use super::{main_harmonics, DiagnosisOptions, Explanation, FaultFinding};
use crate::bearing::Family;
use crate::signal::BandEvidence;

/// Shaft-order sidebands of a winning line that explain other lines.
const SIDEBANDS: i32 = 3;

/// The verdict.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Diagnosis {
    /// Fault family, or `none`.
    #[serde(with = "crate::bearing::or_none")]
    pub kind: Option<Family>,
    /// 0..1: see `docs/analysis.md` ("Confidence").
    pub confidence: f64,
    /// One sentence saying why.
    pub reason: String,
}

/// The strongest family (largest joint evidence): the one whose lines
/// explain the others'.
pub(super) fn leader(findings: &[FaultFinding]) -> Option<usize> {
    findings
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.evidence.total_cmp(&b.1.evidence))
        .map(|(i, _)| i)
}

/// The orders a family's lines explain in other families: each of its
/// significant, unexplained lines and their ±1..=3 shaft-order sidebands.
pub(super) fn explaining_orders(finding: &FaultFinding) -> Vec<f64> {
    finding
        .harmonics
        .iter()
        .filter(|h| h.significant && h.explained_by.is_none())
        .flat_map(|h| (-SIDEBANDS..=SIDEBANDS).map(move |n| h.found_order + n as f64))
        .collect()
}

/// Names the family with significant harmonics, or `none`.
///
/// A family qualifies when its main line is significant and its joint
/// evidence reaches `opts.min_evidence`; the strongest qualifying family
/// wins, provided the band is (if asked) impulsive and loud enough.
///
/// Lines claimed by two families: once the strongest family is known, the
/// other families' harmonics that sit within `min_search_bins` bins of one
/// of its significant lines, or of their shaft-order sidebands (± 1..=3
/// orders: an inner-race fault turning through the load zone is modulated
/// at shaft speed), are marked as explained by it and their evidence
/// recounted (so `findings` is updated in place).
pub fn diagnose(
    findings: &mut [FaultFinding],
    band: BandEvidence,
    resolution_orders: f64,
    opts: &DiagnosisOptions,
) -> Diagnosis {
    // The main line must itself be significant: the fundamental, or for a
    // roller 1×BSF or 2×BSF (a defect striking both races shows at 2×BSF,
    // `docs/paper-notes.md`, "Fault kinematics"). Higher harmonics alone are as likely
    // sidebands of something else.
    let qualifies = |f: &FaultFinding| {
        let main_k = main_harmonics(f.kind);
        f.evidence >= opts.min_evidence
            && f.harmonics
                .iter()
                .any(|h| h.k <= main_k && h.significant && h.explained_by.is_none())
    };
    if let Some(w) = leader(findings) {
        let kind = findings[w].kind;
        let lines = explaining_orders(&findings[w]);
        let tol = opts.min_search_bins * resolution_orders;
        for (i, f) in findings.iter_mut().enumerate() {
            if i == w {
                continue;
            }
            for h in &mut f.harmonics {
                if h.explained_by.is_none()
                    && lines.iter().any(|&o| (o - h.found_order).abs() <= tol)
                {
                    h.explained_by = Some(Explanation::from(kind));
                }
            }
            f.recount();
        }
    }
    let mut ranked: Vec<&FaultFinding> = findings.iter().collect();
    ranked.sort_by(|a, b| b.evidence.total_cmp(&a.evidence));
    let Some(best) = ranked.iter().copied().find(|f| qualifies(f)) else {
        // How close the strongest main line came to qualifying.
        let strongest = findings
            .iter()
            .flat_map(|f| {
                let main_k = main_harmonics(f.kind);
                f.harmonics
                    .iter()
                    .filter(move |h| h.k <= main_k && h.explained_by.is_none())
                    .map(|h| h.evidence)
            })
            .fold(0.0, f64::max);
        return Diagnosis {
            kind: None,
            confidence: 1.0 - 10f64.powf(-(opts.min_evidence - strongest).max(0.0)),
            reason: format!(
                "no family has a significant main line with evidence ≥ {:.1} (strongest \
                 main line {strongest:.1})",
                opts.min_evidence
            ),
        };
    };
    let not_impulsive = gate(band.impulsiveness, opts.min_impulsiveness, |min_k| {
        format!(
            "{} lines are significant (evidence {:.1}) but the band is not \
             impulsive (kurtosis {:.2} < {min_k:.2})",
            best.kind.name(),
            best.evidence,
            band.impulsiveness,
        )
    });
    let too_quiet = gate(band.band_rms, opts.min_band_rms, |min_rms| {
        format!(
            "{} lines are significant but the band level {:.4e} is below the \
             healthy limit {:.4e}",
            best.kind.name(),
            band.band_rms,
            min_rms
        )
    });
    if let Some(healthy) = not_impulsive.or(too_quiet) {
        return healthy;
    }
    let second = ranked
        .iter()
        .find(|f| f.kind != best.kind)
        .map_or(0.0, |f| f.evidence);
    let e1 = best.evidence;
    let confidence = (1.0 - 10f64.powf(-e1)) * e1 / (e1 + second).max(f64::MIN_POSITIVE);
    let level = match opts.min_band_rms {
        Some(limit) => format!(
            "band level {:.3e} ≥ healthy limit {limit:.3e}",
            band.band_rms
        ),
        None => "level not checked (no healthy limit given)".to_string(),
    };
    let significant: Vec<String> = best
        .harmonics
        .iter()
        .filter(|h| h.significant && h.explained_by.is_none())
        .map(|h| format!("{}x ({:.1} dB)", h.k, h.snr_db))
        .collect();
    Diagnosis {
        kind: Some(best.kind),
        confidence,
        reason: format!(
            "{} harmonics {} significant (evidence {:.1}, next family {:.1}); {level}",
            best.kind.name(),
            significant.join(", "),
            e1,
            second,
        ),
    }
}

/// A gate on the band: `value` below `min` gives no fault verdict, the
/// more confidently the further below it falls; `None` when there is no
/// gate or `value` passes it. `reason(min)` says why.
fn gate(value: f64, min: Option<f64>, reason: impl FnOnce(f64) -> String) -> Option<Diagnosis> {
    let min = min.filter(|&min| value < min)?;
    Some(Diagnosis {
        kind: None,
        confidence: (1.0 - value / min).clamp(0.0, 1.0),
        reason: reason(min),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnosis::find_harmonics;
    use crate::signal::{OrderMethod, OrderSpectrum};

    const RES: f64 = 0.005;

    /// A Rayleigh-like floor (deterministic) with lines of `amp` at `orders`.
    fn spectrum(lines: &[(f64, f64)]) -> OrderSpectrum {
        let n = (40.0 / RES) as usize;
        let mut state = 12345u64;
        let mut amplitude: Vec<f64> = (0..n)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = ((state >> 11) as f64 / (1u64 << 53) as f64).max(1e-12);
                0.01 * (-2.0 * u.ln()).sqrt()
            })
            .collect();
        for &(o, a) in lines {
            amplitude[(o / RES).round() as usize] = a;
        }
        OrderSpectrum {
            order: (0..n).map(|k| k as f64 * RES).collect(),
            amplitude,
            resolution_orders: RES,
            method: OrderMethod::ComputedOrderTracking,
        }
    }

    fn verdict(s: &OrderSpectrum) -> (Diagnosis, Vec<FaultFinding>) {
        let opts = DiagnosisOptions::default();
        let mut f: Vec<FaultFinding> = [
            (Family::Outer, 3.5848),
            (Family::Inner, 5.4152),
            (Family::Roller, 2.3568),
        ]
        .into_iter()
        .map(|(k, o)| find_harmonics(s, k, o, &opts))
        .collect();
        let band = BandEvidence {
            impulsiveness: 5.0,
            band_rms: 1.0,
        };
        (diagnose(&mut f, band, RES, &opts), f)
    }

    #[test]
    fn a_family_with_strong_harmonics_wins_and_explains_shared_lines() {
        // Inner 1×, 2×, 3×; its 2× (10.83) also lies in outer's 3× window.
        let s = spectrum(&[(5.415, 1.0), (10.83, 0.6), (16.245, 0.4)]);
        let (d, f) = verdict(&s);
        assert_eq!(d.kind, Some(Family::Inner), "{}", d.reason);
        assert!(d.confidence > 0.99);
        let outer3 = &f[0].harmonics[2];
        assert_eq!(outer3.explained_by, Some(Explanation::Inner));
    }

    #[test]
    fn noise_alone_and_lone_high_harmonics_give_none() {
        let (d, _) = verdict(&spectrum(&[]));
        assert_eq!(d.kind, None, "{}", d.reason);
        // Only outer's 3× present: higher harmonics alone do not qualify.
        let (d, _) = verdict(&spectrum(&[(10.754, 1.0)]));
        assert_eq!(d.kind, None, "{}", d.reason);
    }

    #[test]
    fn a_roller_striking_both_races_is_found_at_two_bsf_past_a_weak_sideband() {
        // No line at BSF = 2.3568; 2×BSF strong, and a weak but significant
        // sideband 1.7 % below BSF inside the wide 1× window. Anchoring on
        // that sideband would search 2× around 4.633 and miss 4.7136.
        let bsf = 2.3568;
        let s = spectrum(&[(2.0 * bsf, 1.0), (0.983 * bsf, 0.1)]);
        let (d, f) = verdict(&s);
        assert_eq!(d.kind, Some(Family::Roller), "{}", d.reason);
        let two = &f[2].harmonics[1];
        assert!(
            (two.found_order - 2.0 * bsf).abs() <= RES,
            "2x found at {}",
            two.found_order
        );
        // The 1× is then looked for at half the located 2× (±3 bins, plus
        // up to a bin of peak refinement), where there is only floor.
        let one = &f[2].harmonics[0];
        assert!(
            (one.found_order - bsf).abs() <= 4.0 * RES,
            "1x at {}",
            one.found_order
        );
        assert!(!one.significant);
    }

    #[test]
    fn shaft_harmonics_are_not_fault_lines() {
        // 7.0 is a whole order inside the roller's 3×BSF window (7.07 ± 2 %)
        // and 2.0 … 4.0 are shaft lines too.
        let s = spectrum(&[(2.0, 1.0), (3.0, 1.0), (4.0, 1.0), (7.0, 1.0)]);
        let (d, f) = verdict(&s);
        assert_eq!(d.kind, None, "{}", d.reason);
        assert_eq!(f[2].harmonics[2].explained_by, Some(Explanation::Shaft));
    }

    #[test]
    fn the_level_gate_names_no_fault_below_the_healthy_limit() {
        let s = spectrum(&[(3.585, 1.0), (7.17, 0.6), (10.754, 0.4)]);
        let opts = DiagnosisOptions {
            min_band_rms: Some(2.0),
            ..DiagnosisOptions::default()
        };
        let mut f: Vec<FaultFinding> = vec![find_harmonics(&s, Family::Outer, 3.5848, &opts)];
        let band = BandEvidence {
            impulsiveness: 5.0,
            band_rms: 1.0,
        };
        let d = diagnose(&mut f, band, RES, &opts);
        assert_eq!(d.kind, None);
        assert!(d.reason.contains("healthy limit"));
    }
}
