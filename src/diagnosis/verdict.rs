//! The verdict: which family, if any, and how sure.

use super::{DiagnosisOptions, Explanation, FaultFinding, FaultKind};

/// Properties of the band signal that are not in the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Evidence {
    /// Kurtosis of the z-scored squared envelope, E[e²]/E[e]² − 2.
    pub impulsiveness: f64,
    /// RMS of the band-passed signal over the analysed span, input units.
    pub band_rms: f64,
}

/// The verdict.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Diagnosis {
    /// Fault family, or `none`.
    pub kind: FaultKind,
    /// 0..1: see `docs/analysis.md` ("Confidence").
    pub confidence: f64,
    /// One sentence saying why.
    pub reason: String,
}

/// Names the family with significant harmonics, or `none`.
///
/// A family qualifies when its main line is significant and its joint
/// evidence reaches `opts.min_evidence`; the strongest qualifying family
/// wins, provided the band is (if asked) impulsive and loud enough.
///
/// Lines claimed by two families: once the strongest family is known, the
/// other families' harmonics that sit within `min_search_bins` bins of one
/// of its significant lines are marked as explained by it and their
/// evidence recounted (so `findings` is updated in place).
pub fn diagnose(
    findings: &mut [FaultFinding],
    band: Evidence,
    resolution_orders: f64,
    opts: &DiagnosisOptions,
) -> Diagnosis {
    // The main line must itself be significant: the fundamental, or for a
    // roller 1×BSF or 2×BSF (a defect striking both races shows at 2×BSF,
    // NOTES.md "Fault kinematics"). Higher harmonics alone are as likely
    // sidebands of something else.
    let qualifies = |f: &FaultFinding| {
        let main_k = if f.kind == FaultKind::Roller { 2 } else { 1 };
        f.evidence >= opts.min_evidence
            && f.harmonics
                .iter()
                .any(|h| h.k <= main_k && h.significant && h.explained_by.is_none())
    };
    let leader = findings
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.evidence.total_cmp(&b.1.evidence))
        .map(|(i, _)| i);
    if let Some(w) = leader {
        let kind = findings[w].kind;
        let lines: Vec<f64> = findings[w]
            .harmonics
            .iter()
            .filter(|h| h.significant && h.explained_by.is_none())
            .map(|h| h.found_order)
            .collect();
        let tol = opts.min_search_bins * resolution_orders;
        for (i, f) in findings.iter_mut().enumerate() {
            if i == w {
                continue;
            }
            for h in &mut f.harmonics {
                if h.explained_by.is_none()
                    && lines.iter().any(|&o| (o - h.found_order).abs() <= tol)
                {
                    h.explained_by = Some(Explanation::family(kind));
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
                let main_k = if f.kind == FaultKind::Roller { 2 } else { 1 };
                f.harmonics
                    .iter()
                    .filter(move |h| h.k <= main_k && h.explained_by.is_none())
                    .map(|h| h.evidence)
            })
            .fold(0.0, f64::max);
        return Diagnosis {
            kind: FaultKind::None,
            confidence: 1.0 - 10f64.powf(-(opts.min_evidence - strongest).max(0.0)),
            reason: format!(
                "no family has a significant main line with evidence ≥ {:.1} (strongest \
                 main line {strongest:.1})",
                opts.min_evidence
            ),
        };
    };
    if let Some(min_k) = opts.min_impulsiveness {
        if band.impulsiveness < min_k {
            return Diagnosis {
                kind: FaultKind::None,
                confidence: (1.0 - band.impulsiveness / min_k).clamp(0.0, 1.0),
                reason: format!(
                    "{} lines are significant (evidence {:.1}) but the band is not \
                     impulsive (kurtosis {:.2} < {min_k:.2})",
                    best.kind.name(),
                    best.evidence,
                    band.impulsiveness,
                ),
            };
        }
    }
    if let Some(min_rms) = opts.min_band_rms {
        if band.band_rms < min_rms {
            return Diagnosis {
                kind: FaultKind::None,
                confidence: (1.0 - band.band_rms / min_rms).clamp(0.0, 1.0),
                reason: format!(
                    "{} lines are significant but the band level {:.4e} is below the \
                     healthy limit {:.4e}",
                    best.kind.name(),
                    band.band_rms,
                    min_rms
                ),
            };
        }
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
        kind: best.kind,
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
