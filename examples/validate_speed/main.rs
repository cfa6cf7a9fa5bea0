//! Regenerates the tables of `docs/validation_speed.md` ("Every record"):
//! the tacholess tracker on every run of every shipped case, on the Eq. 25
//! fault records at 51.2 kHz with 0 dB of noise, and on every file of
//! `../shared/realdata` (skipped, and said so, when absent), each run as
//! `axlebox speed` does by default and again told the record's fault
//! family; then the comparison tracker's figures beside them, read from
//! `docs/validation_speed/rota.csv` (written by `rota_speed.py`, which
//! reads the records this writes to `target/validate_speed/`).
//!
//! `cargo run --release --example validate_speed`
//!
//! Besides the records, `target/validate_speed/` gets `records.csv` (what
//! the script reads), each axlebox track (`tracks/`) and its scores
//! (`axlebox.csv`), which the script scores again by its own
//! implementation of the rule and compares.
//!
//! Prints the generated markdown and writes it between the markers of
//! `docs/validation_speed.md`. With an argument, only the records whose
//! name contains it are run, and the markdown is printed only (nothing is
//! written).

#[path = "../validate_realdata/realdata.rs"]
mod realdata;
mod records;
mod rows;
mod score;

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use axlebox::io::AtomicFile;
use axlebox::signal::kurtogram::{fast_kurtogram, KurtogramLimits};
use axlebox::tracker::{track, Family, RowFlag, TrackerOptions};

use records::{family_order, RecordPlan};
use rows::{family_key, ResultRow};
use score::score_speed_track;

/// Marker lines of the generated block in `docs/validation_speed.md`.
const BEGIN: &str = "<!-- validate_speed: begin -->";
const END: &str = "<!-- validate_speed: end -->";

/// Narrowest band the kurtogram may pick for the comparison tracker's
/// envelope, Hz: a resonance with 5 % damping at 15 kHz is 1.5 kHz wide
/// (Table 3).
const ROTA_MIN_BAND_HZ: f64 = 1500.0;
/// Deepest kurtogram level for that band (the analysis's own limit).
const ROTA_KURTOGRAM_LEVELS: usize = 10;

fn main() -> ExitCode {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out_dir = repo.join("target/validate_speed");
    if let Err(e) = std::fs::create_dir_all(&out_dir) {
        eprintln!("validate_speed: {}: {e}", out_dir.display());
        return ExitCode::from(2);
    }
    let realdata_dir = realdata::realdata_dir();
    let realdata = realdata_dir
        .join("manifest.csv")
        .exists()
        .then_some(realdata_dir.as_path());
    if realdata.is_none() {
        eprintln!(
            "validate_speed: {} not found: real recordings skipped (set AXLEBOX_REALDATA)",
            realdata_dir.display()
        );
    }
    let filter = std::env::args().nth(1);
    let plans = match records::plans(&repo.join("cases"), realdata) {
        Ok(p) => p
            .into_iter()
            .filter(|p| filter.as_ref().is_none_or(|f| p.name.contains(f.as_str())))
            .collect::<Vec<_>>(),
        Err(e) => {
            eprintln!("validate_speed: {e}");
            return ExitCode::from(2);
        }
    };
    let load_before = load_average();
    let mut rows = Vec::new();
    let mut list = String::from(
        "record,wav,channel,truth_channel,reference_rpm,fs_hz,duration_s,family,family_order,band_lo_hz,band_hi_hz\n",
    );
    let mut scores =
        String::from("record,fault_given,track,rows,rel_rms,confident_share,rel_rms_confident\n");
    for plan in &plans {
        match run_record(plan, &out_dir, &repo, &mut rows, &mut scores) {
            Ok(line) => list.push_str(&line),
            Err(e) => {
                eprintln!("validate_speed: {}: {e}", plan.name);
                return ExitCode::from(1);
            }
        }
    }
    let load_after = load_average();
    let rota = rows::read_rota(&repo.join("docs/validation_speed/rota.csv"));
    let block = rows::markdown(
        &rows,
        rota.as_ref(),
        &rows::Conditions {
            machine: machine(),
            load: format!("{load_before} before, {load_after} after"),
            commit: commit(&repo),
            realdata: realdata.map(Path::to_path_buf),
        },
    );
    print!("{block}");
    if filter.is_some() {
        return ExitCode::SUCCESS;
    }
    if let Err(e) = write_file(&out_dir.join("records.csv"), &list)
        .and_then(|()| write_file(&out_dir.join("axlebox.csv"), &scores))
    {
        eprintln!("validate_speed: {e}");
        return ExitCode::from(1);
    }
    let doc_path = repo.join("docs/validation_speed.md");
    match splice(&doc_path, &block) {
        Ok(()) => {
            eprintln!("validate_speed: wrote {}", doc_path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("validate_speed: {e}");
            ExitCode::from(1)
        }
    }
}

/// Tracks one record blind and, when its family is known, told it; pushes
/// the rows and returns the record's line of `records.csv`.
fn run_record(
    plan: &RecordPlan,
    out_dir: &Path,
    repo: &Path,
    rows: &mut Vec<ResultRow>,
    scores: &mut String,
) -> Result<String, String> {
    let rec = records::load(plan, out_dir, repo)?;
    let duration_s = rec.samples.len() as f64 / rec.fs_hz;
    let mut runs: Vec<Option<Family>> = vec![None];
    runs.extend(plan.known.map(Some));
    for known in runs {
        let opts = TrackerOptions {
            known_fault: known,
            ..TrackerOptions::default()
        };
        let started = Instant::now();
        let est = track(&rec.samples, rec.fs_hz, &rec.orders, &opts);
        let wall_s = started.elapsed().as_secs_f64();
        let outcome = match est {
            Ok(est) => {
                let confident: Vec<bool> =
                    est.flags.iter().map(|f| *f == RowFlag::Confident).collect();
                let s = score_speed_track(
                    &est.time_s,
                    &est.speed_rpm,
                    &confident,
                    &rec.truth,
                    duration_s,
                );
                let path = write_track(
                    out_dir,
                    &plan.name,
                    known,
                    &est.time_s,
                    &est.speed_rpm,
                    &confident,
                )?;
                let _ = writeln!(
                    scores,
                    "{},{},{},{},{},{},{}",
                    plan.name,
                    family_key(known),
                    path.strip_prefix(repo).unwrap_or(&path).display(),
                    s.rows,
                    s.rel_rms,
                    s.confident_share,
                    s.rel_rms_confident
                );
                Ok((s, wall_s))
            }
            Err(e) => Err(e.to_string()),
        };
        let row = ResultRow::new(plan, &rec, known, duration_s, outcome);
        eprintln!(
            "{} [{}]: {} ({:.2} s{})",
            plan.name,
            family_key(known),
            row.error_text(),
            wall_s,
            if rec.simulated_now { ", simulated" } else { "" }
        );
        rows.push(row);
    }
    // The comparison tracker's envelope band: the fast kurtogram's
    // (`axlebox::signal`, not the tracker's, so it does not move when the
    // tracker changes).
    let (family, order, band) = match plan.known {
        Some(f) => {
            let kg = fast_kurtogram(
                &rec.samples,
                rec.fs_hz,
                KurtogramLimits {
                    min_bandwidth_hz: ROTA_MIN_BAND_HZ,
                    max_level: ROTA_KURTOGRAM_LEVELS,
                },
            );
            let (lo, hi) = kg.best_band_hz();
            (
                family_key(Some(f)),
                format!("{}", family_order(f, &rec.orders)),
                (format!("{lo}"), format!("{hi}")),
            )
        }
        None => ("none", String::new(), (String::new(), String::new())),
    };
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let optu = |v: Option<usize>| v.map_or(String::new(), |v| format!("{v}"));
    Ok(format!(
        "{},{},{},{},{},{},{},{family},{order},{},{}\n",
        plan.name,
        rec.wav.display(),
        rec.channel,
        optu(rec.truth_channel),
        opt(rec.reference_rpm),
        rec.fs_hz,
        duration_s,
        band.0,
        band.1
    ))
}

/// Writes a track as `tracks/<record>__<fault given>.csv` under
/// `out_dir` (`time_s,speed_rpm,confident`, full precision), for the
/// comparison script's check that its scoring rule gives the same scores.
fn write_track(
    out_dir: &Path,
    record: &str,
    known: Option<Family>,
    time_s: &[f64],
    speed_rpm: &[f64],
    confident: &[bool],
) -> Result<PathBuf, String> {
    let dir = out_dir.join("tracks");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(format!(
        "{}__{}.csv",
        record.replace(' ', "_"),
        family_key(known)
    ));
    let mut text = String::from("time_s,speed_rpm,confident\n");
    for ((t, v), c) in time_s.iter().zip(speed_rpm).zip(confident) {
        let _ = writeln!(text, "{t},{v},{}", u8::from(*c));
    }
    write_file(&path, &text)?;
    Ok(path)
}

/// Replaces the block between [`BEGIN`] and [`END`] in `doc`.
fn splice(doc: &Path, block: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(doc).map_err(|e| format!("{}: {e}", doc.display()))?;
    let (Some(b), Some(e)) = (text.find(BEGIN), text.find(END)) else {
        return Err(format!(
            "{}: no `{BEGIN}` … `{END}` lines to write the tables between",
            doc.display()
        ));
    };
    if e < b {
        return Err(format!("{}: `{END}` comes before `{BEGIN}`", doc.display()));
    }
    let mut out = String::with_capacity(text.len() + block.len());
    out.push_str(&text[..b + BEGIN.len()]);
    out.push('\n');
    out.push_str(block);
    out.push_str(&text[e..]);
    write_file(doc, &out)
}

fn write_file(path: &Path, text: &str) -> Result<(), String> {
    let mut f = AtomicFile::create(path).map_err(|e| e.to_string())?;
    f.write_all(text.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    f.commit().map_err(|e| e.to_string())
}

/// The 1-minute load average, as `/proc/loadavg` states it.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into())
}

/// CPU model and core count.
fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, usize::from);
    let mut s = String::new();
    let _ = write!(s, "{model}, {cores} cores");
    s
}

/// The last commit that changed `src/` (the tracker measured), with a
/// note when `src/` has changes not committed.
fn commit(repo: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(repo)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(head) = git(&["log", "-1", "--format=%h", "--", "src"]) else {
        return "unknown".into();
    };
    match git(&["status", "--porcelain", "--untracked-files=no", "--", "src"]) {
        Some(s) if !s.is_empty() => format!("{head} + uncommitted changes in src/"),
        _ => head,
    }
}
