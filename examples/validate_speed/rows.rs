//! Result rows and the markdown block they make.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use axlebox::tracker::Family;

use crate::records::{Record, RecordPlan};
use crate::score::{SpeedScore, JUMP_EXCLUSION_S, SCORED_EDGE_FRACTION, SCORED_MIN_SPEED_FRACTION};

/// Errors at or below this are shown in bold: the 1 % bound the Eq. 25
/// records and the 60 s cases are held to.
const SPEED_BOUND: f64 = 0.01;

/// The `fault given` key of a run (also the column of `rota.csv`).
pub fn family_key(f: Option<Family>) -> &'static str {
    match f {
        None => "none",
        Some(Family::Outer) => "outer",
        Some(Family::Inner) => "inner",
        Some(Family::RollerBothRaces) => "roller",
        Some(Family::RollerSpin) => "roller-spin",
        Some(Family::Shaft | Family::ShaftEnvelope) => "shaft",
    }
}

/// The same, as the table shows it.
fn family_label(key: &str) -> &'static str {
    match key {
        "none" => "–",
        "outer" => "outer (BPFO)",
        "inner" => "inner (BPFI)",
        "roller" => "roller (2×BSF)",
        "roller-spin" => "roller (BSF)",
        _ => "shaft",
    }
}

/// One tracker run on one record.
pub struct ResultRow {
    pub record: String,
    pub fault: &'static str,
    pub duration_s: f64,
    pub fs_hz: f64,
    pub reference: String,
    pub outcome: Result<(SpeedScore, f64), String>,
}

impl ResultRow {
    /// The row of one run of `plan`'s record: its score and wall time, or
    /// the tracker's error.
    pub fn new(
        plan: &RecordPlan,
        rec: &Record,
        known: Option<Family>,
        duration_s: f64,
        outcome: Result<(SpeedScore, f64), String>,
    ) -> Self {
        Self {
            record: plan.name.clone(),
            fault: family_key(known),
            duration_s,
            fs_hz: rec.fs_hz,
            reference: rec.reference.clone(),
            outcome,
        }
    }

    /// The error, or why there is none, for the progress lines.
    pub fn error_text(&self) -> String {
        match &self.outcome {
            Ok((s, _)) => format!(
                "speed RMS error {}, {} confident",
                pct(s.rel_rms),
                share(s.confident_share)
            ),
            Err(e) => format!("error: {e}"),
        }
    }
}

/// A relative error as the tables print it.
fn pct(v: f64) -> String {
    if !v.is_finite() {
        "–".into()
    } else if v >= 0.1 {
        format!("{:.1} %", 100.0 * v)
    } else if v >= 0.01 {
        format!("{:.2} %", 100.0 * v)
    } else {
        format!("{:.3} %", 100.0 * v)
    }
}

fn share(v: f64) -> String {
    if v.is_finite() && v < 0.1 {
        format!("{:.1} %", 100.0 * v)
    } else if v.is_finite() {
        format!("{:.0} %", 100.0 * v)
    } else {
        "–".into()
    }
}

/// One row of `rota.csv`: (speed RMS error, confident share, RMS over the
/// confident rows, wall time in s), or the error it gave.
pub type RotaRow = Result<(f64, f64, f64, f64), String>;

/// `rota.csv` by (record, fault given), with its `#` header lines.
pub struct RotaTable {
    pub header: Vec<String>,
    pub rows: HashMap<(String, String), RotaRow>,
}

/// Reads `rota.csv`; None when it is absent or unreadable (the block then
/// says so).
pub fn read_rota(path: &Path) -> Option<RotaTable> {
    let text = std::fs::read_to_string(path).ok()?;
    let header: Vec<String> = text
        .lines()
        .filter_map(|l| l.strip_prefix('#').map(|h| h.trim().to_string()))
        .collect();
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let cols = reader.headers().ok()?.clone();
    let col = |name: &str| cols.iter().position(|h| h == name);
    let (c_rec, c_fault) = (col("record")?, col("fault_given")?);
    let (c_rms, c_conf, c_rmsc, c_wall, c_err) = (
        col("rel_rms")?,
        col("confident_share")?,
        col("rel_rms_confident")?,
        col("wall_s")?,
        col("error")?,
    );
    let mut rows = HashMap::new();
    for r in reader.records() {
        let r = r.ok()?;
        let num = |c: usize| r[c].parse::<f64>().unwrap_or(f64::NAN);
        let value = if r[c_err].is_empty() {
            Ok((num(c_rms), num(c_conf), num(c_rmsc), num(c_wall)))
        } else {
            Err(r[c_err].to_string())
        };
        rows.insert((r[c_rec].to_string(), r[c_fault].to_string()), value);
    }
    Some(RotaTable { header, rows })
}

/// What the figures were measured under.
pub struct Conditions {
    pub machine: String,
    pub load: String,
    pub commit: String,
    pub realdata: Option<PathBuf>,
}

/// The generated block: the tracker's table, then both trackers side by
/// side.
pub fn markdown(rows: &[ResultRow], rota: Option<&RotaTable>, c: &Conditions) -> String {
    let mut s = String::new();
    let defaults = axlebox::tracker::TrackerOptions::default();
    let _ = writeln!(
        s,
        "\n*Generated by `cargo run --release --example validate_speed`; do not edit \
         between the markers.* Tracker: `axlebox::tracker::track` with \
         `TrackerOptions::default()` ({:.0}–{:.0} rpm, ≤ {:.0} rpm/s: `axlebox speed` \
         without flags), once blind (*fault given* –) and once told the record's \
         fault family (`known_fault`, `--known-fault`). Scored rows: record middle \
         ({:.0} % cut at each end), true speed above {:.0} % of the top speed, farther \
         than {:.0} ms from a speed jump; error = √(Σ(estimate − truth)² / Σ truth²) \
         over them; *confident* = share of them flagged confident. Wall time: the \
         `track` call alone, one thread. axlebox `src/` at {}; {}, load average {}.\n",
        defaults.min_rpm,
        defaults.max_rpm,
        defaults.max_accel_rpm_per_s,
        100.0 * SCORED_EDGE_FRACTION,
        100.0 * SCORED_MIN_SPEED_FRACTION,
        1000.0 * JUMP_EXCLUSION_S,
        c.commit,
        c.machine,
        c.load,
    );
    match &c.realdata {
        Some(_) => s.push_str(
            "Real recordings: every vibration file of `../shared/realdata` (its README and \
             `manifest.csv`); truth: CWRU's rpm recorded with the data, MFPT's shaft line \
             (its 1500 rpm is nominal; the raw spectrum's peak within ±3 % of 25 Hz), IMS's \
             nominal 2000 rpm.\n\n",
        ),
        None => s.push_str(
            "**Real recordings skipped**: `../shared/realdata` was not found (set \
             `AXLEBOX_REALDATA`).\n\n",
        ),
    }
    s.push_str(
        "| record | fault given | duration s | rate kHz | truth | rows | speed RMS error | confident | RMS error, confident rows | wall s |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let (rows_n, rms, conf, rmsc, wall) = match &r.outcome {
            Ok((sc, wall)) => (
                sc.rows.to_string(),
                pct(sc.rel_rms),
                share(sc.confident_share),
                pct(sc.rel_rms_confident),
                format!("{wall:.2}"),
            ),
            Err(e) => (
                "–".into(),
                format!("error: {e}"),
                "–".into(),
                "–".into(),
                "–".into(),
            ),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {} | {} | {rows_n} | {rms} | {conf} | {rmsc} | {wall} |",
            r.record,
            family_label(r.fault),
            r.duration_s,
            r.fs_hz / 1000.0,
            r.reference,
        );
    }
    s.push_str("\n#### Side by side with ROTA 0.3.0\n\n");
    let Some(rota) = rota else {
        s.push_str(
            "`docs/validation_speed/rota.csv` not found: run \
             `python3 docs/validation_speed/rota_speed.py` after this example, then this \
             example again.\n\n",
        );
        return s;
    };
    let _ = writeln!(
        s,
        "ROTA figures from `docs/validation_speed/rota.csv` ({}); same records, same \
         scored rows (ROTA's frames, 20 per second). ROTA *confident*: not `at_bound` \
         and `confidence` > 0 (`rota_speed.py` says why). Bold: within the {:.0} % bound.\n",
        rota.header.join("; "),
        100.0 * SPEED_BOUND
    );
    s.push_str(
        "| record | fault given | axlebox error | axlebox confident | axlebox s | ROTA error | ROTA confident | ROTA s |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let ours = r.outcome.as_ref().ok();
        let theirs = rota.rows.get(&(r.record.clone(), r.fault.to_string()));
        let a = ours.map_or(f64::NAN, |(sc, _)| sc.rel_rms);
        let bold = |v: f64| {
            if v <= SPEED_BOUND {
                format!("**{}**", pct(v))
            } else {
                pct(v)
            }
        };
        let (ours_conf, ours_wall) = ours.map_or(("–".into(), "–".into()), |(sc, w)| {
            (share(sc.confident_share), format!("{w:.2}"))
        });
        let (rota_err, rota_conf, rota_wall) = match theirs {
            Some(Ok(v)) => (bold(v.0), share(v.1), format!("{:.2}", v.3)),
            Some(Err(e)) => (format!("error: {e}"), "–".into(), "–".into()),
            None => ("not run".into(), "–".into(), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {ours_conf} | {ours_wall} | {rota_err} | {rota_conf} | {rota_wall} |",
            r.record,
            family_label(r.fault),
            bold(a),
        );
    }
    s.push('\n');
    s
}
