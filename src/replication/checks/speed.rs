//! `speed-estimate` and `speed-fit` checks: the tracker's speed and its
//! polynomial fit against the simulated speed.

use super::{outcome, Context};
use crate::case::{Check, SpeedSource};
use crate::replication::outcome::{CheckOutcome, SpeedComparison};
use crate::tracker::score::{JUMP_GUARD_S, SCORED_EDGE_FRACTION, SCORED_MIN_SPEED_FRACTION};

pub(super) fn rows(ctx: &Context, check: &Check) -> Vec<CheckOutcome> {
    let (kind, variant, bound, is_fit) = match check {
        Check::SpeedEstimate {
            kind,
            variant,
            bound,
        } => (*kind, *variant, *bound, false),
        Check::SpeedFit {
            kind,
            variant,
            bound,
        } => (*kind, *variant, *bound, true),
        _ => unreachable!("called for speed checks"),
    };
    let what = if is_fit {
        "fitted speed"
    } else {
        "estimated speed"
    };
    ctx.of_variant(variant)
        .map(|r| {
            let name = format!("{what} vs input ({})", ctx.label(r, None));
            let speed = r.estimated_speed();
            let score = speed.map_or(f64::NAN, |s| {
                if is_fit {
                    s.fit_rel_rms
                } else {
                    s.estimate_rel_rms
                }
            });
            let mut o = outcome(name, kind);
            let row = &mut o.summary;
            (row.expected, row.found, row.rel_error, row.bound) = (0.0, score, score, bound);
            row.passed = score <= bound;
            row.failure = match (speed, row.passed) {
                (_, true) => None,
                (None, false) => Some("no estimated speed".into()),
                (Some(_), false) if score.is_nan() => Some("no estimate".into()),
                (Some(_), false) => Some("outside bound".into()),
            };
            o.evidence = match (speed, r.unanalysed_reason(SpeedSource::Estimated)) {
                (None, Some(reason)) => format!("no estimated speed: {reason}"),
                _ => evidence(score, speed),
            };
            if let (true, Some(s)) = (is_fit, speed) {
                o.evidence.push_str(&format!("; fit {}", s.fit_formula));
            }
            o
        })
        .collect()
}

/// The check's evidence in words: the score and how it was taken, the share
/// of confident rows and where each jump of the true speed was found.
fn evidence(score: f64, speed: Option<&SpeedComparison>) -> String {
    let value = if score.is_nan() {
        "no row has an estimate".to_string()
    } else {
        format!("{:.3} %", 100.0 * score)
    };
    let mut text = format!(
        "relative RMS over the rows above {:.0} % of top speed, first/last {:.0} % and \
         {:.0} ms either side of a speed jump excluded: {value}",
        100.0 * SCORED_MIN_SPEED_FRACTION,
        100.0 * SCORED_EDGE_FRACTION,
        1e3 * JUMP_GUARD_S,
    );
    if let Some(s) = speed {
        text.push_str(&format!(
            "; {:.0} % of those rows confident",
            100.0 * s.confident_share
        ));
        for e in &s.jump_errors_s {
            match e {
                Some(e) => text.push_str(&format!("; speed jump located {:+.1} ms", 1e3 * e)),
                None => text.push_str("; speed jump not found"),
            }
        }
    }
    text
}
