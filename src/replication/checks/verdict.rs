//! `diagnosis` checks: the analysis's verdict, with the case's level gate.

use super::{no_analysis, outcome, Context};
use crate::bearing::{fault_name, Family};
use crate::case::{CheckKind, SpeedSource};
use crate::model::Variant;
use crate::replication::outcome::{CheckOutcome, LevelGate};

pub(super) fn rows(
    ctx: &Context,
    kind: CheckKind,
    variant: Variant,
    want: Option<Family>,
    source: SpeedSource,
) -> Vec<CheckOutcome> {
    ctx.of_variant(variant)
        .map(|r| {
            let name = format!("verdict ({})", ctx.label(r, Some(source)));
            let Some(sa) = r.analysis(source) else {
                return no_analysis(name, kind, source, r.unanalysed_reason(source));
            };
            let d = &sa.analysis.diagnosis;
            let band_rms = sa.analysis.signal.evidence.band_rms;
            let mut o = outcome(name, kind);
            o.summary.found = band_rms;
            let gate = match &sa.level_gate {
                Some(g) => {
                    o.summary.expected = g.limit_band_rms_m_s2().unwrap_or(f64::NAN);
                    if let LevelGate::Control { margin_db, .. } = g {
                        o.summary.bound = *margin_db;
                    }
                    format!("level gate: {}", g.describe())
                }
                None => "no level gate".into(),
            };
            let missing = matches!(sa.level_gate, Some(LevelGate::Missing { .. }));
            o.summary.passed = d.kind == want && !missing;
            o.summary.failure = if missing {
                Some("no healthy control run".into())
            } else if d.kind != want {
                Some(format!("verdict `{}`", fault_name(d.kind)))
            } else {
                None
            };
            o.evidence = format!(
                "expected `{}`, found `{}` (confidence {:.2}): {}; band level {band_rms:.3e} m/s²; {gate}",
                fault_name(want),
                fault_name(d.kind),
                d.confidence,
                d.reason
            );
            o
        })
        .collect()
}
