//! `sweep report`: robustness maps of the analysis over a sweep, on one
//! self-contained HTML page drawn with the report layer's charts: the
//! verdict confusion matrix, and the verdict accuracy and tracker speed
//! error over two chosen axes.

use std::path::Path;

use crate::report::html::{write_html, Heading, Page};

use super::maps::{categories, confusion, map, median, SPEED_ERROR_SCALE_TOP_PERCENT};
use super::status::{Status, TaskState};
use super::{Axis, RecordDoc, Sweep, SweepError};

/// The two axes of the maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapAxes {
    /// Across.
    pub x: Axis,
    /// Up and down.
    pub y: Axis,
}

/// The map axes the user named (`--x`, `--y`), or by default the last two
/// axes the sweep varies besides the replicates (fault × SNR for the
/// shipped example).
pub fn choose_axes(sweep: &Sweep, x: Option<&str>, y: Option<&str>) -> Result<MapAxes, SweepError> {
    let parse = |field: &'static str, name: &str| {
        Axis::parse(name).ok_or_else(|| SweepError::Selection {
            field,
            value: name.to_string(),
            rule: format!(
                "not an axis; the axes are {}",
                Axis::ALL.map(Axis::name).join(", ")
            ),
        })
    };
    let varied: Vec<Axis> = sweep
        .file
        .axes
        .varied()
        .into_iter()
        .filter(|a| *a != Axis::Replicate)
        .collect();
    let (default_y, default_x) = match varied.as_slice() {
        [.., y, x] => (*y, *x),
        [Axis::Fault] => (Axis::Replicate, Axis::Fault),
        [x] => (Axis::Fault, *x),
        [] => (Axis::Fault, Axis::Replicate),
    };
    let axes = MapAxes {
        x: x.map(|n| parse("x", n)).transpose()?.unwrap_or(default_x),
        y: y.map(|n| parse("y", n)).transpose()?.unwrap_or(default_y),
    };
    if axes.x == axes.y {
        return Err(SweepError::Selection {
            field: "y",
            value: axes.y.name().into(),
            rule: "is the x axis too: the maps need two different axes".into(),
        });
    }
    Ok(axes)
}

/// Writes the report of the records in `status` to `out`.
pub fn write_report(
    sweep: &Sweep,
    status: &Status,
    axes: MapAxes,
    out: &Path,
) -> Result<(), SweepError> {
    let Some(analysis) = &sweep.file.analysis else {
        return Err(SweepError::Directory {
            path: sweep.path.clone(),
            rule: "its sweep has no [analysis]: there are no verdicts or speed errors to map"
                .into(),
        });
    };
    let docs: Vec<&RecordDoc> = status
        .states
        .iter()
        .filter_map(|s| match s {
            TaskState::Done(d) => Some(d.as_ref()),
            _ => None,
        })
        .collect();
    if docs.is_empty() {
        return Err(SweepError::Directory {
            path: sweep.path.clone(),
            rule: "holds no whole record yet: run the sweep first".into(),
        });
    }
    let mut page = Page::new(&format!("Sweep {}", sweep.file.id));
    page.paragraph(&sweep.file.title);
    if let Some(notes) = &sweep.file.notes {
        page.paragraph(notes);
    }
    let orders: Vec<_> = docs
        .iter()
        .filter_map(|d| d.analysis.as_ref()?.orders.as_ref().map(|o| (*d, o)))
        .collect();
    let tracked: Vec<_> = docs
        .iter()
        .filter_map(|d| d.analysis.as_ref()?.tracker.as_ref().map(|t| (*d, t)))
        .collect();
    let correct = orders.iter().filter(|(_, o)| o.correct).count();
    let mut errors: Vec<f64> = tracked
        .iter()
        .filter_map(|(_, t)| t.speed_rel_rms)
        .collect();
    let verdicts = match orders.len() {
        0 => "—".to_string(),
        n => format!("{correct} of {n} ({:.0} %)", percent(correct, n)),
    };
    let tracker = match tracked.len() {
        0 => "off".to_string(),
        n => format!(
            "{} of {n} records with a confident track; median speed error {}",
            errors.len(),
            median(&mut errors).map_or_else(|| "—".into(), |m| format!("{:.2} %", 100.0 * m))
        ),
    };
    let summary = [
        ("tasks", sweep.tasks.len().to_string()),
        (
            "records",
            format!(
                "{} done, {} missing, {} failed",
                status.done(),
                status.missing(),
                status.failed()
            ),
        ),
        ("order analysis", analysis.orders.name().into()),
        ("verdicts correct", verdicts),
        ("tracker", tracker),
    ];
    let rows: Vec<(&str, &str)> = summary.iter().map(|(k, v)| (*k, v.as_str())).collect();
    page.key_values(&rows);
    let (xs, ys) = (categories(&docs, axes.x), categories(&docs, axes.y));
    let grid = (axes, xs.as_slice(), ys.as_slice());
    if !orders.is_empty() {
        page.heading(Heading::Section, "Verdicts");
        page.image_png(
            "Confusion matrix: records of each label (rows) by verdict (columns); the colour \
             is the share of the row",
            &confusion(&orders)?,
        );
        let png = map(
            "Verdict accuracy",
            ("share of verdicts correct", (0.0, 1.0)),
            grid,
            orders.iter().map(|(d, o)| (*d, o.correct)),
            |c| {
                let n = c.len();
                let k = c.iter().filter(|v| **v).count();
                if n == 0 {
                    (f64::NAN, String::new())
                } else {
                    (k as f64 / n as f64, format!("{k}/{n}"))
                }
            },
        )?;
        let reading = "correct of the records in each cell";
        page.image_png(&caption("Verdict accuracy", axes, reading), &png);
    }
    if !tracked.is_empty() {
        page.heading(Heading::Section, "Tacholess speed");
        let png = map(
            "Speed error",
            (
                "median relative RMS error, %",
                (0.0, SPEED_ERROR_SCALE_TOP_PERCENT),
            ),
            grid,
            tracked.iter().map(|(d, t)| (*d, t.speed_rel_rms)),
            |c| {
                let mut scored: Vec<f64> = c.iter().filter_map(|v| *v).collect();
                let n = c.len();
                match median(&mut scored) {
                    _ if n == 0 => (f64::NAN, String::new()),
                    None => (f64::NAN, format!("no track (0/{n})")),
                    Some(m) => (
                        100.0 * m,
                        format!("{:.2} % ({}/{n})", 100.0 * m, scored.len()),
                    ),
                }
            },
        )?;
        let reading = "median relative RMS difference from the true speed over the records \
                       with a confident track (their count of the cell's in brackets); grey \
                       where no record has one";
        page.image_png(&caption("Tracker speed error", axes, reading), &png);
    }
    let failed: Vec<(String, String)> = sweep
        .tasks
        .iter()
        .zip(&status.states)
        .filter_map(|(t, s)| match s {
            TaskState::Failed(f) => Some((
                format!("{} ({})", t.index, t.id),
                format!("{}: {}", f.stage, f.error),
            )),
            _ => None,
        })
        .collect();
    if !failed.is_empty() {
        page.heading(Heading::Section, "Failed tasks");
        let rows: Vec<(&str, &str)> = failed
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        page.key_values(&rows);
    }
    write_html(out, &page.render())?;
    Ok(())
}

/// A map's caption: `what` over the map's axes (y × x), then how to read
/// its cells.
fn caption(what: &str, axes: MapAxes, reading: &str) -> String {
    format!(
        "{what} over {} × {}: {reading}",
        axes.y.name(),
        axes.x.name()
    )
}

fn percent(k: usize, n: usize) -> f64 {
    100.0 * k as f64 / n.max(1) as f64
}
