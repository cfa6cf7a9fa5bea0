//! Evaluating a case's checks against its runs (and other cases' runs).
//! `docs/gate.md` says what each kind proves and what it cannot.

mod levels;
mod lines;
mod speed;
mod verdict;

pub use levels::metric_of;

use super::outcome::{CheckOutcome, RunOutcome, SummaryCheck};
use crate::case::{Case, Check, CheckKind, SpeedSource};
use crate::model::Variant;
use crate::reference::PaperValues;
use lines::Expect;

/// Results of every case, by id, for checks that look at other cases.
pub struct Results<'a> {
    /// (case, its runs) in run order.
    pub cases: Vec<(&'a Case, &'a [RunOutcome])>,
}

impl<'a> Results<'a> {
    fn runs_of(&self, id: &str) -> Option<(&'a Case, &'a [RunOutcome])> {
        self.cases.iter().find(|(c, _)| c.id == id).copied()
    }
}

/// What the checks of one case share: the case, its runs and how a run is
/// named in a row.
struct Context<'a> {
    case: &'a Case,
    runs: &'a [RunOutcome],
}

impl<'a> Context<'a> {
    fn of_variant(&self, v: Variant) -> impl Iterator<Item = &'a RunOutcome> + 'a {
        self.runs.iter().filter(move |r| r.variant == v)
    }

    /// "paper", "paper, L0 = 0.5 mm", and ", estimated speed" after it when
    /// the case analyses each run under more than one speed source.
    fn label(&self, r: &RunOutcome, source: Option<SpeedSource>) -> String {
        let mut s = r.variant.name().to_string();
        if self.case.sweep.fault_sizes_mm.len() > 1 {
            s += &format!(", L0 = {} mm", r.fault_size_mm);
        }
        if let (true, Some(source)) = (self.case.analysis.speed.is_several(), source) {
            s += &format!(", {} speed", source.name());
        }
        s
    }

    /// The speed source a check reads (its own, else the case's first).
    fn source(&self, check: &Check) -> SpeedSource {
        check
            .speed()
            .unwrap_or_else(|| self.case.analysis.speed.first())
    }
}

/// A row with nothing measured yet: values NaN, not passed.
fn outcome(name: String, kind: CheckKind) -> CheckOutcome {
    CheckOutcome {
        summary: SummaryCheck {
            name,
            kind,
            expected: f64::NAN,
            found: f64::NAN,
            rel_error: f64::NAN,
            bound: f64::NAN,
            paper_value: None,
            passed: false,
            failure: None,
            window_orders: None,
            threshold_snr_db: None,
            snr_db: None,
        },
        evidence: String::new(),
    }
}

/// A row for a run that has no analysis under the source a check reads.
fn no_analysis(
    name: String,
    kind: CheckKind,
    source: SpeedSource,
    reason: Option<&str>,
) -> CheckOutcome {
    let mut o = outcome(name, kind);
    o.summary.failure = Some(format!("no analysis under the {} speed", source.name()));
    o.evidence = format!("the run was not analysed under the {} speed", source.name());
    if let Some(reason) = reason {
        o.evidence.push_str(&format!(": {reason}"));
    }
    o
}

/// Evaluates every check of `case`.
pub fn evaluate(
    case: &Case,
    runs: &[RunOutcome],
    all: &Results,
    paper: &PaperValues,
) -> Vec<CheckOutcome> {
    let ctx = Context { case, runs };
    let mut out = Vec::new();
    for check in &case.checks {
        match check {
            Check::Order(line) => out.extend(lines::rows(&ctx, line, Expect::Present, paper)),
            Check::Absent(line) => out.extend(lines::rows(&ctx, line, Expect::Absent, paper)),
            Check::Diagnosis {
                kind,
                variant,
                expected,
                ..
            } => out.extend(verdict::rows(
                &ctx,
                *kind,
                *variant,
                *expected,
                ctx.source(check),
            )),
            Check::BeatsControl { .. } => out.extend(levels::beats_control_rows(&ctx, check, all)),
            Check::AboveOther { .. } => out.extend(levels::above_other_rows(&ctx, check, all)),
            Check::GrowsWithSize { .. } => out.extend(levels::grows_rows(&ctx, check)),
            Check::SpeedEstimate { .. } | Check::SpeedFit { .. } => {
                out.extend(speed::rows(&ctx, check))
            }
        }
    }
    // A passing row says nothing failed; a claim not reproduced says so.
    for o in &mut out {
        if o.summary.passed {
            o.summary.failure = None;
        } else if o.summary.failure.is_none() && o.summary.kind == CheckKind::Claim {
            o.summary.failure = Some("not reproduced".into());
        }
    }
    out
}
