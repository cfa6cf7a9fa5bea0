//! Evaluating a case's checks against its runs (and other cases' runs).

use super::outcome::{CheckOutcome, RunOutcome};
use crate::case::{Case, Check, CheckKind, Family, Metric};
use crate::diagnosis::FaultKind as Verdict;
use crate::model::{FaultKind, Variant};
use crate::reference::PaperValues;
use crate::signal::Analysis;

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

fn family_name(f: Family) -> &'static str {
    match f {
        Family::Outer => "outer",
        Family::Inner => "inner",
        Family::Roller => "roller",
    }
}

fn verdict_of(f: Family) -> Verdict {
    match f {
        Family::Outer => Verdict::Outer,
        Family::Inner => Verdict::Inner,
        Family::Roller => Verdict::Roller,
    }
}

/// The family a case's fault belongs to (None for a healthy case).
pub fn case_family(case: &Case) -> Option<Family> {
    match case.simulation.fault {
        FaultKind::Outer => Some(Family::Outer),
        FaultKind::Inner => Some(Family::Inner),
        FaultKind::Roller => Some(Family::Roller),
        FaultKind::None => None,
    }
}

/// The k-th harmonic of `family` in an analysis: (expected, found, amplitude, snr_db).
fn harmonic(a: &Analysis, family: Family, k: u32) -> Option<(f64, f64, f64, f64)> {
    let finding = a.faults.iter().find(|f| f.kind == verdict_of(family))?;
    let h = finding.harmonics.iter().find(|h| h.k == k as usize)?;
    Some((h.expected_order, h.found_order, h.amplitude, h.snr_db))
}

/// The value of `metric` for `run`, reading the family's 1× line.
pub fn metric_of(run: &RunOutcome, family: Family, m: Metric) -> f64 {
    metric_at(run, family, m, 1)
}

/// The value of `metric` for `run`, reading the family's k× line (levels
/// do not depend on k).
fn metric_at(run: &RunOutcome, family: Family, m: Metric, k: u32) -> f64 {
    match m {
        Metric::PeakAccel => run.peak_accel_m_s2,
        Metric::RmsAccel => run.rms_accel_m_s2,
        Metric::Acsf => harmonic(&run.analysis, family, k).map_or(f64::NAN, |h| h.2),
        Metric::SnrDb => harmonic(&run.analysis, family, k).map_or(f64::NAN, |h| h.3),
    }
}

/// Margin of `a` over `b` in dB: a level ratio for levels, a difference for
/// an SNR already in dB.
fn margin_db(a: f64, b: f64, m: Metric) -> f64 {
    match m {
        Metric::SnrDb => a - b,
        _ => 20.0 * (a / b).log10(),
    }
}

fn variant_name(v: Variant) -> &'static str {
    match v {
        Variant::Paper => "paper",
        Variant::Consistent => "consistent",
    }
}

/// The paper's printed simulated value of a 1× order, for Sec. 3.3 cases.
fn paper_simulated(case: &Case, family: Family, k: u32, paper: &PaperValues) -> Option<f64> {
    if k != 1 || !case.paper.starts_with("Sec. 3.3") {
        return None;
    }
    let p = &paper.simulated_printed;
    Some(match family {
        Family::Outer => p.outer_order,
        Family::Inner => p.inner_order,
        Family::Roller => p.roller_order,
    })
}

/// Spearman rank correlation of y against x (no ties expected).
fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let rank = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        for (pos, &i) in idx.iter().enumerate() {
            r[i] = pos as f64;
        }
        r
    };
    let (rx, ry) = (rank(x), rank(y));
    let n = x.len() as f64;
    let d2: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - b).powi(2)).sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

/// Evaluates every check of `case`.
pub fn evaluate(
    case: &Case,
    runs: &[RunOutcome],
    all: &Results,
    paper: &PaperValues,
) -> Vec<CheckOutcome> {
    let mut out = Vec::new();
    let of_variant = |v: Variant| runs.iter().filter(move |r| r.variant == v);
    let sized = case.sweep.fault_sizes_mm.len() > 1;
    let label = |r: &RunOutcome| {
        if sized {
            format!("{}, L0 = {} mm", variant_name(r.variant), r.fault_size_mm)
        } else {
            variant_name(r.variant).to_string()
        }
    };
    for check in &case.checks {
        let kind = check.kind();
        let row = |name: String,
                   expected: f64,
                   found: f64,
                   rel_error: f64,
                   bound: f64,
                   passed: bool,
                   evidence: String| CheckOutcome {
            name,
            kind,
            expected,
            found,
            rel_error,
            bound,
            paper_value: None,
            passed,
            evidence,
        };
        match check {
            Check::Order {
                variant,
                family,
                k,
                bound,
                note,
                ..
            } => {
                for r in of_variant(*variant) {
                    let analyses = std::iter::once((&r.analysis, "")).chain(
                        r.refit_analysis
                            .as_ref()
                            .map(|a| (a, ", re-simulated with the fit")),
                    );
                    for (a, suffix) in analyses {
                        let name = format!("{} {k}x ({}{suffix})", family_name(*family), label(r));
                        let mut o = match harmonic(a, *family, *k) {
                            Some((expected, found, amp, snr)) => {
                                let rel = (found - expected).abs() / expected;
                                row(name, expected, found, rel, *bound, rel <= *bound,
                                    format!("amplitude {amp:.3}, {snr:.1} dB over the local floor, resolution {:.4} orders",
                                        a.spectrum.resolution_orders))
                            }
                            None => row(
                                name,
                                f64::NAN,
                                f64::NAN,
                                f64::NAN,
                                *bound,
                                false,
                                "harmonic not searched".into(),
                            ),
                        };
                        if let Some(n) = note {
                            o.evidence = format!("{n}; {}", o.evidence);
                        }
                        o.paper_value = paper_simulated(case, *family, *k, paper);
                        out.push(o);
                    }
                }
            }
            Check::Diagnosis {
                variant, expected, ..
            } => {
                for r in of_variant(*variant) {
                    let found = r.analysis.diagnosis.kind;
                    let want = match expected {
                        FaultKind::None => Verdict::None,
                        FaultKind::Outer => Verdict::Outer,
                        FaultKind::Inner => Verdict::Inner,
                        FaultKind::Roller => Verdict::Roller,
                    };
                    out.push(row(
                        format!("verdict ({})", label(r)),
                        f64::NAN,
                        r.analysis.diagnosis.confidence,
                        f64::NAN,
                        f64::NAN,
                        found == want,
                        format!(
                            "expected `{}`, found `{}` (confidence {:.2}): {}",
                            want.name(),
                            found.name(),
                            r.analysis.diagnosis.confidence,
                            r.analysis.diagnosis.reason
                        ),
                    ));
                }
            }
            Check::BeatsControl {
                variant,
                family,
                control,
                metric: m,
                margin_db: margin,
                k,
                ..
            } => {
                let control_run = all
                    .runs_of(control)
                    .and_then(|(_, rs)| rs.iter().find(|r| r.variant == *variant));
                for r in of_variant(*variant) {
                    let line = match (m, k) {
                        (Metric::Acsf | Metric::SnrDb, 2..) => format!(" {k}x"),
                        _ => String::new(),
                    };
                    let name = format!(
                        "{}{line} {:?} over {control} ({})",
                        family_name(*family),
                        m,
                        label(r)
                    );
                    match control_run {
                        Some(c) => {
                            let (a, b) =
                                (metric_at(r, *family, *m, *k), metric_at(c, *family, *m, *k));
                            let got = margin_db(a, b, *m);
                            out.push(row(name, b, a, f64::NAN, *margin, got >= *margin,
                                format!("margin {got:.1} dB (needs {margin:.1} dB): fault {a:.4e}, control {b:.4e}")));
                        }
                        None => out.push(row(
                            name,
                            f64::NAN,
                            f64::NAN,
                            f64::NAN,
                            *margin,
                            false,
                            format!(
                                "control case `{control}` has no {} run",
                                variant_name(*variant)
                            ),
                        )),
                    }
                }
            }
            Check::AboveOther {
                variant,
                other,
                metric: m,
                ..
            } => {
                let other_runs = all.runs_of(other);
                let mine = case_family(case);
                for r in of_variant(*variant) {
                    let name = format!("{:?} above {other} ({})", m, label(r));
                    let partner = other_runs.and_then(|(oc, rs)| {
                        rs.iter()
                            .find(|o| o.variant == r.variant && o.fault_size_mm == r.fault_size_mm)
                            .map(|o| (case_family(oc), o))
                    });
                    match (mine, partner) {
                        (Some(f), Some((Some(of), o))) => {
                            let (a, b) = (metric_of(r, f, *m), metric_of(o, of, *m));
                            out.push(row(
                                name,
                                b,
                                a,
                                f64::NAN,
                                f64::NAN,
                                a > b,
                                format!("{a:.4} here against {b:.4} in {other}"),
                            ));
                        }
                        _ => out.push(row(
                            name,
                            f64::NAN,
                            f64::NAN,
                            f64::NAN,
                            f64::NAN,
                            false,
                            format!("no matching run in `{other}`"),
                        )),
                    }
                }
            }
            Check::GrowsWithSize {
                variant,
                metric: m,
                min_rank_correlation,
                ..
            } => {
                let fam = case_family(case).unwrap_or(Family::Outer);
                let rs: Vec<&RunOutcome> = of_variant(*variant).collect();
                let sizes: Vec<f64> = rs.iter().map(|r| r.fault_size_mm).collect();
                let values: Vec<f64> = rs.iter().map(|r| metric_of(r, fam, *m)).collect();
                let rho = spearman(&sizes, &values);
                let grows = rho >= *min_rank_correlation && values.last() > values.first();
                let listing: Vec<String> = sizes
                    .iter()
                    .zip(&values)
                    .map(|(s, v)| format!("{s} mm: {v:.4}"))
                    .collect();
                out.push(row(
                    format!("{:?} grows with fault size ({})", m, variant_name(*variant)),
                    *min_rank_correlation,
                    rho,
                    f64::NAN,
                    *min_rank_correlation,
                    grows,
                    format!(
                        "{} (Spearman ρ = {rho:.2}); {}",
                        if grows {
                            "reproduced"
                        } else {
                            "not reproduced"
                        },
                        listing.join(", ")
                    ),
                ));
            }
            Check::SpeedEstimate { variant, bound, .. }
            | Check::SpeedFit { variant, bound, .. } => {
                let is_fit = matches!(check, Check::SpeedFit { .. });
                for r in of_variant(*variant) {
                    let what = if is_fit {
                        "fitted speed"
                    } else {
                        "estimated speed"
                    };
                    let score = r.speed.as_ref().map_or(f64::NAN, |s| {
                        if is_fit {
                            s.fit_rel_rms
                        } else {
                            s.estimate_rel_rms
                        }
                    });
                    let mut o = row(format!("{what} vs input ({})", label(r)), 0.0, score, score, *bound,
                        score <= *bound,
                        format!("relative RMS over the span above 20 % of top speed, first/last 5 % excluded: {:.3} %", 100.0 * score));
                    if is_fit {
                        if let Some(s) = &r.speed {
                            o.evidence.push_str(&format!("; fit {}", s.fit_formula));
                        }
                    }
                    out.push(o);
                }
            }
        }
    }
    // A claim is never gating; a gated check passes only with a finite value.
    for o in &mut out {
        if o.kind == CheckKind::Gated && !o.found.is_finite() && !o.name.starts_with("verdict") {
            o.passed = false;
        }
    }
    out
}
