//! `order` and `absent` checks: one harmonic of a family, searched on its
//! own around k × theory ([`crate::diagnosis::search_line`]).
//!
//! An `order` check passes when the line is found, significant over its
//! local floor, explained by nothing else (a shaft line, or a line of the
//! verdict's leading family), and within the bound; a harmonic above the
//! family's main lines (k = 1; for a roller 1 or 2) also needs a main line
//! that passes, since a higher harmonic alone is as likely another line's
//! (the verdict's rule). An `absent` check passes when the family is not
//! there: no significant, unexplained line in the window (above the main
//! lines: or no main line present either).

use super::{no_analysis, outcome, Context};
use crate::analysis::Analysis;
use crate::bearing::Family;
use crate::case::{CaseKind, LineCheck};
use crate::diagnosis::{search_line, Explanation, LineSearch};
use crate::reference::PaperValues;
use crate::replication::outcome::CheckOutcome;

/// What one harmonic's search came to against a bound.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Line {
    /// No peak in the window (only a neighbour's flank), or the window
    /// lies beyond the analysed orders.
    Absent,
    /// The window's largest peak is not significant over its floor.
    NotSignificant,
    /// Significant, but a shaft line or another family's.
    Explained(Explanation),
    /// Significant and unexplained, outside the bound.
    OutsideBound,
    /// Significant, unexplained and within the bound.
    Within,
}

impl Line {
    fn of(search: &LineSearch, bound: f64) -> Self {
        match &search.peak {
            None => Line::Absent,
            Some(p) if !p.significant => Line::NotSignificant,
            Some(p) => match p.explained_by {
                Some(e) => Line::Explained(e),
                None if p.rel_error.abs() <= bound => Line::Within,
                None => Line::OutsideBound,
            },
        }
    }

    /// A significant line nothing else explains.
    fn present(self) -> bool {
        matches!(self, Line::OutsideBound | Line::Within)
    }

    /// The words a failed `order` row gives.
    fn failure(self) -> String {
        match self {
            Line::Absent => "absent".into(),
            Line::NotSignificant => "not significant".into(),
            Line::Explained(e) => format!("explained by {}", explanation(e)),
            Line::OutsideBound => "outside bound".into(),
            Line::Within => "within bound".into(),
        }
    }
}

fn explanation(e: Explanation) -> String {
    match e {
        Explanation::Shaft => "a shaft line".into(),
        family => format!("the {} family", family.name()),
    }
}

/// The searches of harmonic `k` and of the family's main lines in one
/// analysis, judged against `line.bound`.
struct Judged {
    search: LineSearch,
    state: Line,
    /// The main lines' states, when k is above them.
    mains: Vec<(usize, Line)>,
}

fn judge(
    a: &Analysis,
    line: &LineCheck,
    window: f64,
    opts: &crate::diagnosis::DiagnosisOptions,
) -> Option<Judged> {
    let kind = line.family;
    let finding = a.faults.iter().find(|f| f.kind == kind)?;
    let search_k = |k: usize| {
        search_line(
            &a.signal.spectrum,
            &a.faults,
            kind,
            k,
            finding.theory_order,
            window,
            opts,
        )
    };
    let k = line.k as usize;
    let search = search_k(k);
    let state = Line::of(&search, line.bound);
    let main_k = crate::diagnosis::main_harmonics(kind);
    let mains = if k > main_k {
        (1..=main_k)
            .map(|j| (j, Line::of(&search_k(j), line.bound)))
            .collect()
    } else {
        Vec::new()
    };
    Some(Judged {
        search,
        state,
        mains,
    })
}

/// The numbers of a search in the row and in words.
fn fill(o: &mut CheckOutcome, j: &Judged, resolution_orders: f64) {
    let s = &j.search;
    o.summary.expected = s.expected_order;
    o.summary.window_orders = Some(s.half_width_orders);
    o.summary.threshold_snr_db = Some(s.threshold_snr_db);
    let window = format!(
        "window ±{:.4} orders (±{:.2} %), significant above {:.1} dB, resolution {:.4} orders",
        s.half_width_orders,
        100.0 * s.half_width_orders / s.expected_order,
        s.threshold_snr_db,
        resolution_orders
    );
    o.evidence = match &s.peak {
        Some(p) => {
            o.summary.found = p.found_order;
            o.summary.rel_error = p.rel_error.abs();
            o.summary.snr_db = Some(p.snr_db);
            format!(
                "found {:.5} ({:+.4} %), amplitude {:.3}, {:.1} dB over the local floor; {window}",
                p.found_order,
                100.0 * p.rel_error,
                p.amplitude,
                p.snr_db
            )
        }
        None => format!("no peak in the window; {window}"),
    };
    for (jk, state) in &j.mains {
        o.evidence += &format!("; main line {jk}x: {}", state.failure());
    }
}

/// The analyses a line check reads in one run: the source's, and its
/// re-simulation's when the case ran the paper's loop.
/// A run's analysis under a check's speed source with its name suffix, or
/// why the run has none (when it says).
type RunAnalysis<'a> = Result<(&'a Analysis, String), Option<&'a str>>;

fn analyses_of<'a>(ctx: &Context<'a>, line: &LineCheck) -> Vec<(String, RunAnalysis<'a>)> {
    let source = line
        .speed
        .unwrap_or_else(|| ctx.case.analysis.speed.first());
    let mut out = Vec::new();
    for r in ctx.of_variant(line.variant) {
        let label = ctx.label(r, Some(source));
        match r.analysis(source) {
            None => out.push((label, Err(r.unanalysed_reason(source)))),
            Some(sa) => {
                out.push((label.clone(), Ok((&sa.analysis, String::new()))));
                if let Some(refit) = &sa.refit_analysis {
                    out.push((label, Ok((refit, ", re-simulated with the fit".into()))));
                }
            }
        }
    }
    out
}

fn window_of(ctx: &Context, line: &LineCheck) -> f64 {
    line.window
        .or(ctx.case.analysis.search_window)
        .expect("the loader requires a window for every line check")
}

/// Whether a line check wants the family's line there or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Expect {
    /// `order`: the line is there, within the bound.
    Present,
    /// `absent`: no line of the family is there.
    Absent,
}

/// An `order` row's outcome: the line within the bound, and (above the
/// main lines) a main line within it too.
fn order_outcome(j: &Judged) -> Option<String> {
    let main_ok = j.mains.is_empty() || j.mains.iter().any(|(_, s)| *s == Line::Within);
    match (j.state, main_ok) {
        (Line::Within, true) => None,
        (Line::Within, false) => Some("no main line".into()),
        (state, _) => Some(state.failure()),
    }
}

/// An `absent` row's outcome: no significant, unexplained line (or, above
/// the main lines, no main line present either).
fn absent_outcome(j: &Judged) -> Option<String> {
    let main_present = j.mains.is_empty() || j.mains.iter().any(|(_, s)| s.present());
    match j.state {
        _ if !(j.state.present() && main_present) => None,
        Line::Within => Some("present".into()),
        _ => Some("significant line in the window".into()),
    }
}

/// Rows of an `order` or `absent` check.
pub(super) fn rows(
    ctx: &Context,
    line: &LineCheck,
    expect: Expect,
    paper: &PaperValues,
) -> Vec<CheckOutcome> {
    let opts = crate::replication::runner::analysis_options(ctx.case).diagnosis;
    let window = window_of(ctx, line);
    let source = line
        .speed
        .unwrap_or_else(|| ctx.case.analysis.speed.first());
    let prefix = match expect {
        Expect::Present => "",
        Expect::Absent => "no ",
    };
    let mut out = Vec::new();
    for (label, analysis) in analyses_of(ctx, line) {
        let name = |suffix: &str| {
            format!(
                "{prefix}{} {}x ({label}{suffix})",
                line.family.name(),
                line.k
            )
        };
        let (a, suffix) = match analysis {
            Ok(found) => found,
            Err(reason) => {
                out.push(no_analysis(name(""), line.kind, source, reason));
                continue;
            }
        };
        let mut o = outcome(name(&suffix), line.kind);
        o.summary.bound = line.bound;
        if expect == Expect::Present {
            o.summary.paper_value = paper_simulated(ctx, line, paper);
        }
        o.summary.failure = match (judge(a, line, window, &opts), expect) {
            (None, Expect::Present) => Some("absent".into()),
            (None, Expect::Absent) => None,
            (Some(j), _) => {
                fill(&mut o, &j, a.signal.spectrum.resolution_orders);
                match expect {
                    Expect::Present => order_outcome(&j),
                    Expect::Absent => absent_outcome(&j),
                }
            }
        };
        o.summary.passed = o.summary.failure.is_none();
        if let Some(n) = &line.note {
            o.evidence = format!("{n}; {}", o.evidence);
        }
        out.push(o);
    }
    out
}

/// The paper's printed simulated value of a 1× order, for Sec. 3.3 cases.
fn paper_simulated(ctx: &Context, line: &LineCheck, paper: &PaperValues) -> Option<f64> {
    if line.k != 1 || ctx.case.kind != CaseKind::Simulation {
        return None;
    }
    let p = &paper.simulated_printed;
    Some(match line.family {
        Family::Outer => p.outer_order,
        Family::Inner => p.inner_order,
        Family::Roller => p.roller_order,
    })
}
