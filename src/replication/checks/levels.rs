//! Checks that compare a metric across runs: `beats-control`,
//! `above-other` and `grows-with-size`.

use super::{outcome, Context, Results};
use crate::analysis::Analysis;
use crate::bearing::Family;
use crate::case::{Check, Metric};
use crate::replication::outcome::{CheckOutcome, RunOutcome};
use crate::replication::rank::spearman;

/// The k-th harmonic of `family` in an analysis: (amplitude, snr_db).
fn harmonic(a: &Analysis, family: Family, k: u32) -> Option<(f64, f64)> {
    let finding = a.faults.iter().find(|f| f.kind == family)?;
    let h = finding.harmonics.iter().find(|h| h.k == k as usize)?;
    Some((h.amplitude, h.snr_db))
}

/// The value of `metric` for `run`, reading the family's 1× line.
pub fn metric_of(run: &RunOutcome, family: Family, m: Metric) -> f64 {
    metric_at(run, family, m, 1)
}

/// The value of `metric` for `run` (its first speed source's analysis),
/// reading the family's k× line (levels do not depend on k).
fn metric_at(run: &RunOutcome, family: Family, m: Metric, k: u32) -> f64 {
    let a = &run.first().analysis;
    match m {
        Metric::PeakAccel => run.peak_accel_m_s2,
        Metric::RmsAccel => run.rms_accel_m_s2,
        Metric::Acsf => harmonic(a, family, k).map_or(f64::NAN, |h| h.0),
        Metric::SnrDb => harmonic(a, family, k).map_or(f64::NAN, |h| h.1),
    }
}

/// Margin of `a` over `b` in dB: a level ratio for levels (20·log10, so
/// ±∞ when one is 0 and NaN when a level is negative or missing), a
/// difference for an SNR already in dB.
pub(crate) fn margin_db(a: f64, b: f64, m: Metric) -> f64 {
    match m {
        Metric::SnrDb => a - b,
        _ => 20.0 * (a / b).log10(),
    }
}

pub(super) fn beats_control_rows(ctx: &Context, check: &Check, all: &Results) -> Vec<CheckOutcome> {
    let Check::BeatsControl {
        kind,
        variant,
        family,
        control,
        metric: m,
        margin_db: margin,
        k,
    } = check
    else {
        unreachable!("called for beats-control checks")
    };
    let control_run = all
        .runs_of(control)
        .and_then(|(_, rs)| rs.iter().find(|r| r.variant == *variant));
    let line = match (m, k) {
        (Metric::Acsf | Metric::SnrDb, 2..) => format!(" {k}x"),
        _ => String::new(),
    };
    ctx.of_variant(*variant)
        .map(|r| {
            let name = format!(
                "{}{line} {} over {control} ({})",
                family.name(),
                m.name(),
                ctx.label(r, None)
            );
            let mut o = outcome(name, *kind);
            let row = &mut o.summary;
            row.bound = *margin;
            match control_run {
                Some(c) => {
                    let (a, b) = (metric_at(r, *family, *m, *k), metric_at(c, *family, *m, *k));
                    let got = margin_db(a, b, *m);
                    (row.expected, row.found, row.passed) = (b, a, got >= *margin);
                    row.failure = (!row.passed).then(|| "margin below the bound".into());
                    o.evidence = format!(
                        "margin {got:.1} dB (needs {margin:.1} dB): this run {a:.4e}, control {b:.4e}"
                    );
                }
                None => {
                    row.failure = Some("no control run".into());
                    o.evidence =
                        format!("control case `{control}` has no {} run", variant.name());
                }
            }
            o
        })
        .collect()
}

pub(super) fn above_other_rows(ctx: &Context, check: &Check, all: &Results) -> Vec<CheckOutcome> {
    let Check::AboveOther {
        kind,
        variant,
        other,
        metric: m,
    } = check
    else {
        unreachable!("called for above-other checks")
    };
    let other_runs = all.runs_of(other);
    let mine = ctx.case.simulation.fault;
    ctx.of_variant(*variant)
        .map(|r| {
            let name = format!("{} above {other} ({})", m.name(), ctx.label(r, None));
            let mut o = outcome(name, *kind);
            let row = &mut o.summary;
            let partner = other_runs.and_then(|(oc, rs)| {
                rs.iter()
                    .find(|p| p.variant == r.variant && p.fault_size_mm == r.fault_size_mm)
                    .map(|p| (oc.simulation.fault, p))
            });
            match (mine, partner) {
                (Some(f), Some((Some(of), p))) => {
                    let (a, b) = (metric_of(r, f, *m), metric_of(p, of, *m));
                    (row.expected, row.found, row.passed) = (b, a, a > b);
                    row.failure = (!row.passed).then(|| "not above".into());
                    o.evidence = format!("{a:.4} here against {b:.4} in {other}");
                }
                _ => {
                    row.failure = Some("no matching run".into());
                    o.evidence = format!("no matching run in `{other}`");
                }
            }
            o
        })
        .collect()
}

pub(super) fn grows_rows(ctx: &Context, check: &Check) -> Vec<CheckOutcome> {
    let Check::GrowsWithSize {
        kind,
        variant,
        metric: m,
        min_rank_correlation,
    } = check
    else {
        unreachable!("called for grows-with-size checks")
    };
    let fam = ctx.case.simulation.fault.unwrap_or(Family::Outer);
    let rs: Vec<&RunOutcome> = ctx.of_variant(*variant).collect();
    let sizes: Vec<f64> = rs.iter().map(|r| r.fault_size_mm).collect();
    let values: Vec<f64> = rs.iter().map(|r| metric_of(r, fam, *m)).collect();
    let rho = spearman(&sizes, &values);
    let grows = rho >= *min_rank_correlation && values.last() > values.first();
    let listing: Vec<String> = sizes
        .iter()
        .zip(&values)
        .map(|(s, v)| format!("{s} mm: {v:.4}"))
        .collect();
    let mut o = outcome(
        format!("{} grows with fault size ({})", m.name(), variant.name()),
        *kind,
    );
    let row = &mut o.summary;
    (row.expected, row.found, row.bound, row.passed) =
        (*min_rank_correlation, rho, *min_rank_correlation, grows);
    row.failure = (!grows).then(|| "does not grow".into());
    let rho_text = if rho.is_finite() {
        format!("Spearman ρ = {rho:.2}")
    } else {
        "Spearman ρ undefined: a constant or incomplete series".into()
    };
    o.evidence = format!(
        "{} ({rho_text}); {}",
        if grows {
            "reproduced"
        } else {
            "not reproduced"
        },
        listing.join(", ")
    );
    vec![o]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_are_level_ratios_in_db_or_snr_differences() {
        assert!((margin_db(10.0, 1.0, Metric::PeakAccel) - 20.0).abs() < 1e-12);
        assert!((margin_db(1.0, 10.0, Metric::RmsAccel) + 20.0).abs() < 1e-12);
        assert!((margin_db(2.0, 1.0, Metric::Acsf) - 6.0206).abs() < 1e-4);
        // An SNR is already in dB: its margin is the difference.
        assert_eq!(margin_db(59.0, 30.0, Metric::SnrDb), 29.0);
        assert_eq!(margin_db(-3.0, 5.0, Metric::SnrDb), -8.0);
        // A silent control is beaten by any level; a silent run by none.
        assert_eq!(margin_db(1.0, 0.0, Metric::PeakAccel), f64::INFINITY);
        assert_eq!(margin_db(0.0, 1.0, Metric::PeakAccel), f64::NEG_INFINITY);
        // Missing or impossible values give no margin, so none passes.
        for (a, b) in [(f64::NAN, 1.0), (1.0, f64::NAN), (-1.0, 1.0), (0.0, 0.0)] {
            let m = margin_db(a, b, Metric::PeakAccel);
            assert!(m.is_nan(), "{a} over {b}: {m}");
        }
        assert!(margin_db(f64::NAN, 1.0, Metric::SnrDb).is_nan());
    }
}
