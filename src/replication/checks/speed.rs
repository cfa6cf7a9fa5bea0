//! `speed-estimate` and `speed-fit` checks: the tracker's speed and its
//! polynomial fit against the simulated speed.

use super::{outcome, Context};
use crate::case::Check;
use crate::replication::outcome::CheckOutcome;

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
            (o.expected, o.found, o.rel_error, o.bound) = (0.0, score, score, bound);
            o.passed = score <= bound;
            o.failure = match (speed, o.passed) {
                (_, true) => None,
                (None, false) => Some("no estimated speed".into()),
                (Some(_), false) => Some("outside bound".into()),
            };
            o.evidence = format!(
                "relative RMS over the span above 20 % of top speed, first/last 5 % excluded: {:.3} %",
                100.0 * score
            );
            if let (true, Some(s)) = (is_fit, speed) {
                o.evidence.push_str(&format!("; fit {}", s.fit_formula));
            }
            o
        })
        .collect()
}
