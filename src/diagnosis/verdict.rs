//! The verdict: which family, if any, and how sure.

use super::{DiagnosisOptions, FaultFinding, FaultKind};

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
/// A family qualifies when at least one harmonic is significant and its
/// joint evidence reaches `opts.min_evidence`; the strongest qualifying
/// family wins, provided the band is impulsive and (if asked) loud enough.
pub fn diagnose(findings: &[FaultFinding], band: Evidence, opts: &DiagnosisOptions) -> Diagnosis {
    let mut ranked: Vec<&FaultFinding> = findings.iter().collect();
    ranked.sort_by(|a, b| b.evidence.total_cmp(&a.evidence));
    let qualifies = |f: &FaultFinding| {
        f.evidence >= opts.min_evidence && f.harmonics.iter().any(|h| h.significant)
    };
    let Some(best) = ranked.iter().copied().find(|f| qualifies(f)) else {
        let strongest = ranked.first().map_or(0.0, |f| f.evidence);
        return Diagnosis {
            kind: FaultKind::None,
            confidence: 1.0 - 10f64.powf(-(opts.min_evidence - strongest).max(0.0)),
            reason: format!(
                "no family has significant harmonics (strongest evidence {strongest:.1} < {:.1})",
                opts.min_evidence
            ),
        };
    };
    if band.impulsiveness < opts.min_impulsiveness {
        return Diagnosis {
            kind: FaultKind::None,
            confidence: (1.0 - band.impulsiveness / opts.min_impulsiveness).clamp(0.0, 1.0),
            reason: format!(
                "{} lines are significant (evidence {:.1}) but the band is not impulsive \
                 (kurtosis {:.2} < {:.2}): a smooth modulation such as rollers passing the \
                 load zone, not impacts",
                best.kind.name(),
                best.evidence,
                band.impulsiveness,
                opts.min_impulsiveness
            ),
        };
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
    let significant: Vec<String> = best
        .harmonics
        .iter()
        .filter(|h| h.significant)
        .map(|h| format!("{}x ({:.1} dB)", h.k, h.snr_db))
        .collect();
    Diagnosis {
        kind: best.kind,
        confidence,
        reason: format!(
            "{} harmonics {} significant (evidence {:.1}, next family {:.1}); band kurtosis {:.2}",
            best.kind.name(),
            significant.join(", "),
            e1,
            second,
            band.impulsiveness
        ),
    }
}
