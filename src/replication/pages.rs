//! HTML pages: one self-contained page per case, and the index.

use std::path::Path;

use super::outcome::{run_label, CaseOutcome, SummaryCheck};
use super::ReplicationError;
use crate::bearing::{fault_name, Family};
use crate::case::{Case, CheckKind, Metric};
use crate::model::Variant;
use crate::report::html::{index_page, write_html, Heading, Page, ResultRow, SearchCells, Status};
use crate::report::{
    sweep, write_png, Frame, LegendPosition, Marker, Series, Stroke, SweepChart, SweepSeries,
};

fn report_err(e: crate::report::ReportError) -> ReplicationError {
    ReplicationError::Report(e.to_string())
}

/// Five decimals, or four significant digits in scientific notation for
/// levels far from 1 (band RMS of 1e-8 m/s² would read 0.00000).
fn number(v: f64) -> String {
    if !v.is_finite() {
        "—".into()
    } else if v != 0.0 && !(1e-2..1e5).contains(&v.abs()) {
        format!("{v:.4e}")
    } else {
        format!("{v:.5}")
    }
}

/// A line check's window (orders, and relative to k × theory), measured
/// SNR and significance threshold.
fn search_cells(c: &SummaryCheck) -> Option<SearchCells> {
    let window = c.window_orders?;
    let db = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:.1} dB"));
    Some(SearchCells {
        window: format!(
            "±{window:.4} orders (±{:.2} %)",
            100.0 * window / c.expected
        ),
        snr: db(c.snr_db),
        threshold: db(c.threshold_snr_db),
    })
}

fn rows(case: &CaseOutcome, link: Option<&str>) -> Vec<ResultRow> {
    case.checks
        .iter()
        .map(|c| &c.summary)
        .map(|c: &SummaryCheck| ResultRow {
            case: format!(
                "{}: {}{}",
                case.id,
                c.name,
                if c.kind == CheckKind::Claim {
                    " [claim]"
                } else {
                    ""
                }
            ),
            link: link.map(String::from),
            paper_figure: case.paper.clone(),
            theory: number(c.expected),
            paper_value: c.paper_value.map_or("—".into(), number),
            ours: number(c.found),
            error: if c.rel_error.is_finite() {
                format!("{:.4} %", 100.0 * c.rel_error)
            } else {
                "—".into()
            },
            bound: if c.bound.is_finite() {
                format!("{}", c.bound)
            } else {
                "—".into()
            },
            search: search_cells(c),
            status: match (c.kind, c.passed) {
                (_, true) => Status::Pass,
                (CheckKind::Gated, false) => Status::Fail,
                (CheckKind::Claim, false) => Status::Skipped,
            },
            why: c.failure.clone(),
        })
        .collect()
}

/// One variant's sweep: fault sizes, ACSF and peak acceleration.
struct SweepData {
    variant: Variant,
    size_mm: Vec<f64>,
    acsf: Vec<f64>,
    peak_m_s2: Vec<f64>,
}

/// ACSF (upper) and peak acceleration (lower) against fault size, per variant.
fn sweep_chart(case: &Case, outcome: &CaseOutcome) -> Result<Option<Vec<u8>>, ReplicationError> {
    if case.sweep.fault_sizes_mm.len() < 2 {
        return Ok(None);
    }
    let family = case.simulation.fault.unwrap_or(Family::Outer);
    let data: Vec<SweepData> = [Variant::Paper, Variant::Consistent]
        .into_iter()
        .map(|variant| {
            let runs: Vec<_> = outcome
                .runs
                .iter()
                .filter(|r| r.variant == variant)
                .collect();
            SweepData {
                variant,
                size_mm: runs.iter().map(|r| r.fault_size_mm).collect(),
                acsf: runs
                    .iter()
                    .map(|r| super::checks::metric_of(r, family, Metric::Acsf))
                    .collect(),
                peak_m_s2: runs.iter().map(|r| r.peak_accel_m_s2).collect(),
            }
        })
        .filter(|d| !d.size_mm.is_empty())
        .collect();
    let names: Vec<String> = data.iter().map(|d| d.variant.name().to_string()).collect();
    // One series per variant: circles for the first, squares for the next;
    // ACSF solid above, peak acceleration dashed below.
    let series = |y: fn(&SweepData) -> &[f64], stroke: Stroke| -> Vec<SweepSeries> {
        data.iter()
            .zip(&names)
            .enumerate()
            .map(|(i, (d, n))| SweepSeries {
                line: Series {
                    name: n,
                    x: &d.size_mm,
                    y: y(d),
                    stroke,
                },
                marker: if i == 0 {
                    Marker::Circle
                } else {
                    Marker::Square
                },
                colour: i + 1,
            })
            .collect()
    };
    let upper = series(|d| &d.acsf, Stroke::Solid);
    let lower = series(|d| &d.peak_m_s2, Stroke::Dashed);
    let png = sweep(
        &SweepChart {
            frame: Frame::new(
                &format!(
                    "{}: amplitude at the fault order against fault size",
                    case.id
                ),
                "fault width L0, mm",
                "ACSF (normalised)",
            ),
            lower_y_label: "peak |a|, m/s²".into(),
            legend: LegendPosition::LowerRight,
        },
        &upper,
        &lower,
    )
    .map_err(report_err)?;
    Ok(Some(png))
}

/// Writes `out_dir/<case>/index.html` (+ PNGs) for every case and
/// `out_dir/index.html`.
pub fn write_pages(
    cases: &[Case],
    outcomes: &[CaseOutcome],
    out_dir: &Path,
) -> Result<(), ReplicationError> {
    let mut index_rows = Vec::new();
    for (case, o) in cases.iter().zip(outcomes) {
        let dir = out_dir.join(&o.id);
        let mut page = Page::new(&format!("{} — {}", o.id, o.title));
        page.key_values(&[
            ("replicates", o.paper.as_str()),
            (
                "status",
                if o.passed {
                    "all gated checks passed"
                } else {
                    "a gated check FAILED"
                },
            ),
            ("runs", &o.runs.len().to_string()),
            (
                "wall time (summed over runs)",
                &format!("{:.1} s", o.wall_s),
            ),
        ]);
        if let Some(notes) = &o.notes {
            page.paragraph(notes);
        }
        page.paragraph(
            "Gated checks must hold for the run to pass; claims are statements of the paper (or of \
             `docs/paper-notes.md`) reported as reproduced (pass) or not reproduced (skipped), never gating. \
             Theory orders are Eqs. 22-24 from Table 1 with Eq. 24's sign corrected; \
             'paper' is the value the paper prints. An order check searches its line on its own \
             around k x theory in the window shown; it passes only when the line is significant \
             over its local floor (SNR above the threshold shown), explained by nothing else and \
             within the bound. docs/gate.md says what each check proves.",
        );
        page.heading(Heading::Section, "Checks");
        page.results(&rows(o, None)).map_err(report_err)?;
        page.heading(Heading::Subsection, "What each check read");
        for c in &o.checks {
            page.paragraph(&format!("{}: {}", c.summary.name, c.evidence));
        }
        if let Some(png) = sweep_chart(case, o)? {
            write_png(&dir.join("sweep.png"), &png).map_err(report_err)?;
            page.image_png(
                "ACSF and peak acceleration against fault size (Fig. 11)",
                &png,
            );
        }
        for (i, run) in o.runs.iter().enumerate() {
            page.heading(
                Heading::Subsection,
                &run_label(run.variant, run.fault_size_mm),
            );
            for sa in &run.analyses {
                let a = &sa.analysis;
                page.paragraph(&format!(
                    "{} speed: band {:.0}-{:.0} Hz ({}); {:.1} revolutions analysed; verdict `{}`: {}{}",
                    sa.speed_source.name(),
                    a.signal.band_hz.0,
                    a.signal.band_hz.1,
                    a.signal.method.name(),
                    a.signal.revolutions,
                    fault_name(a.diagnosis.kind),
                    a.diagnosis.reason,
                    sa.level_gate.as_ref().map_or(String::new(), |g| format!(
                        " (level gate: {})",
                        g.describe()
                    )),
                ));
            }
            for (j, chart) in run.charts.iter().enumerate() {
                write_png(&dir.join(format!("run{i}-{j}.png")), &chart.png).map_err(report_err)?;
                page.image_png(&chart.caption, &chart.png);
            }
        }
        write_html(&dir.join("index.html"), &page.render()).map_err(report_err)?;
        index_rows.extend(rows(o, Some(&format!("{}/index.html", o.id))));
    }
    let html = index_page(
        "axlebox: replication of Liu, Wang, Zhang & Yang",
        "Every paper experiment as a case; gated checks must hold, claims are reported.",
        &index_rows,
    )
    .map_err(report_err)?;
    write_html(&out_dir.join("index.html"), &html).map_err(report_err)?;
    Ok(())
}
