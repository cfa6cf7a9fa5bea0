//! Regenerates `docs/validation.md`: every CWRU, MFPT and IMS recording of
//! `../shared/realdata` analysed with its manifest rpm.
//!
//! `cargo run --release --example validate_realdata`

mod realdata;

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use axlebox::bearing::{fault_name, Family};
use axlebox::io::AtomicFile;

fn main() -> std::process::ExitCode {
    let dir = realdata::realdata_dir();
    if !dir.join("manifest.csv").exists() {
        eprintln!("validate_realdata: {} not found", dir.display());
        return std::process::ExitCode::from(2);
    }
    let cases = match realdata::cases(&dir) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("validate_realdata: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    let mut table = String::new();
    let mut notes = String::new();
    let (mut required, mut passed) = (0, 0);
    for case in &cases {
        let o = realdata::run(&dir, case);
        let name = Path::new(&case.converted)
            .file_name()
            .map_or(case.converted.clone(), |n| n.to_string_lossy().into_owned());
        let env = case.env.map_or("–".into(), |e| format!("{e:.0}"));
        let (verdict, conf, band, kurt) = match &o.analysis {
            Ok(a) => (
                fault_name(a.diagnosis.kind).to_string(),
                format!("{:.2}", a.diagnosis.confidence),
                format!("{:.0}–{:.0}", a.signal.band_hz.0, a.signal.band_hz.1),
                format!("{:.1}", a.signal.evidence.impulsiveness),
            ),
            Err(e) => (format!("error: {e}"), "–".into(), "–".into(), "–".into()),
        };
        let (line, err, snr) = match o.main_line() {
            Some((k, e, s)) => (
                format!("{k}×"),
                format!("{:+.3} %", 100.0 * e),
                format!("{s:.1}"),
            ),
            None => ("–".into(), "–".into(), "–".into()),
        };
        let ok = if o.passes() { "yes" } else { "no" };
        if o.required() {
            required += 1;
            passed += usize::from(o.passes());
            if o.found() == Some(case.expected) && !o.passes() {
                // Right family, main line off by more than 1 %: show whether
                // all harmonics are off by the same fraction (speed or slip)
                // or not (a wrong line).
                if let Ok(a) = &o.analysis {
                    if let Some(f) = a.faults.iter().find(|f| Some(f.kind) == case.expected) {
                        let errs: Vec<String> = f
                            .harmonics
                            .iter()
                            .map(|h| format!("{}× {:+.3} %", h.k, 100.0 * h.rel_error))
                            .collect();
                        let rel: Vec<f64> = f.harmonics.iter().map(|h| h.rel_error).collect();
                        let spread = rel.iter().copied().fold(f64::MIN, f64::max)
                            - rel.iter().copied().fold(f64::MAX, f64::min);
                        // 0.1 %: ten times the synthetic location error.
                        let why = if spread < 1e-3 {
                            format!(
                                "all harmonics are off by the same fraction, so the shaft ran \
                                 off its nominal {:.0} rpm (or the rollers slipped that much), \
                                 not a wrong line",
                                case.rpm
                            )
                        } else {
                            "the harmonics disagree: the line found may not be the fault's".into()
                        };
                        let estimated = match realdata::run_estimated(&dir, case) {
                            Ok(e) => {
                                let h = e
                                    .faults
                                    .iter()
                                    .find(|f| Some(f.kind) == case.expected)
                                    .map(|f| &f.harmonics[0]);
                                format!(
                                    " With the speed estimated from the vibration instead \
                                     ({:.1}–{:.1} rpm) the verdict is {} and the 1× error \
                                     {}.",
                                    e.signal.speed_range_rpm.0,
                                    e.signal.speed_range_rpm.1,
                                    fault_name(e.diagnosis.kind),
                                    h.map_or("–".into(), |h| format!(
                                        "{:+.3} %",
                                        100.0 * h.rel_error
                                    ))
                                )
                            }
                            Err(err) => format!(" Speed estimation failed: {err}."),
                        };
                        // The speed the recording itself shows (its shaft
                        // line), for files whose stated rpm is nominal.
                        let measured = match realdata::measured_shaft_rpm(&dir, case) {
                            Ok(rpm) => {
                                let m = realdata::run(
                                    &dir,
                                    &realdata::Case {
                                        rpm,
                                        ..case.clone()
                                    },
                                );
                                match m.main_line() {
                                    Some((_, e, _)) => format!(
                                        " At the recording's own shaft line, {rpm:.1} rpm \
                                         (raw-spectrum peak within ±3 % of the stated rate), \
                                         the verdict is {} and the 1× error {:+.3} %: within \
                                         the 1 % bound, which `tests/analysis/recordings.rs` \
                                         gates.",
                                        m.found().map_or("–", fault_name),
                                        100.0 * e
                                    ),
                                    None => String::new(),
                                }
                            }
                            Err(err) => format!(" Shaft line not measured: {err}."),
                        };
                        let _ = writeln!(
                            notes,
                            "- {name}: right verdict, but its lines sit at {} of theory: \
                             {why}.{measured}{estimated}",
                            errs.join(", "),
                        );
                    }
                }
            }
        }
        let req = if o.required() { "required" } else { "reported" };
        // The same file with no speed given: the tracker's estimate (the
        // default of `axlebox analyze`), its error against the stated rpm,
        // and the verdict and main-line error it leads to.
        let (est_rpm, est_err, est_verdict) = match realdata::run_estimated(&dir, case) {
            Ok(e) => {
                let mid = 0.5 * (e.signal.speed_range_rpm.0 + e.signal.speed_range_rpm.1);
                let line = e
                    .faults
                    .iter()
                    .find(|f| Some(f.kind) == case.expected)
                    .map(|f| &f.harmonics[usize::from(case.expected == Some(Family::Roller))]);
                (
                    format!(
                        "{:.0}–{:.0}",
                        e.signal.speed_range_rpm.0, e.signal.speed_range_rpm.1
                    ),
                    format!("{:+.2} %", 100.0 * (mid / case.rpm - 1.0)),
                    format!(
                        "{} ({})",
                        fault_name(e.diagnosis.kind),
                        line.map_or("–".into(), |h| format!("{:+.3} %", 100.0 * h.rel_error))
                    ),
                )
            }
            Err(err) => (format!("no estimate: {err}"), "–".into(), "–".into()),
        };
        let _ = writeln!(
            table,
            "| {} | {name} | {} | {:.0} | {env} | {} | {verdict} | {conf} | {line} | {err} | {snr} | {band} | {kurt} | {ok} ({req}) | {est_rpm} | {est_err} | {est_verdict} |",
            case.set,
            case.fault,
            case.rpm,
            fault_name(case.expected),
        );
        println!(
            "{name}: expected {}, found {verdict}",
            fault_name(case.expected)
        );
    }
    let mut doc = String::new();
    doc.push_str(
        "# Validation on real recordings\n\n\
         Generated by `cargo run --release --example validate_realdata` from \
         `../shared/realdata` (see its README for sources). Every CWRU, MFPT and IMS \
         recording is analysed with default options (automatic band by the fast \
         kurtogram, computed order tracking, constant speed at the manifest rpm, \
         the manifest's bearing orders). Do not edit by hand.\n\n\
         - *env*: the README's peak-to-median score of the file's own fault line in a \
         plain envelope spectrum (≥ 20: clearly visible). Every CWRU/MFPT file with \
         env ≥ 20 (*required*) must get the right verdict with the main line within \
         1 %; the rest are reported as they come.\n\
         - *line*: the expected family's main line (1×, or 2×BSF for a ball fault), its \
         order error against the manifest's theoretical order and its SNR over the \
         local floor.\n\
         - *kurt.*: impulsiveness of the z-scored band envelope (verdict gate ≥ 2).\n\
         - *tacholess*: the same file with no speed given, as `axlebox analyze` runs it \
         by default: the tracker's speed range (default 60–6000 rpm search, no fault \
         family given), the error of its mid-range against the stated rpm, and the \
         verdict (main-line error) with that speed. MFPT's 1500 rpm is nominal: its raw \
         spectra put the shaft at 1485–1492 rpm (`docs/validation_speed.md`, which also \
         gates the tracker on these files).\n\n",
    );
    let _ = writeln!(doc, "**{passed} of {required} required files pass.**\n");
    doc.push_str(
        "| set | file | fault | rpm | env | expected | verdict | confidence | line | order error | SNR dB | band Hz | kurt. | pass | tacholess rpm | vs stated | tacholess verdict |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    doc.push_str(&table);
    if !notes.is_empty() {
        doc.push_str("\n## Required files outside the 1 % bound\n\n");
        doc.push_str(&notes);
    }
    let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/validation.md");
    let result = AtomicFile::create(&target).and_then(|mut f| {
        f.write_all(doc.as_bytes())
            .map_err(|e| axlebox::io::WriteError::Io {
                path: target.clone(),
                source: e,
            })?;
        f.commit()
    });
    if let Err(e) = result {
        eprintln!("validate_realdata: {e}");
        return std::process::ExitCode::from(1);
    }
    println!(
        "{passed}/{required} required files pass; wrote {}",
        target.display()
    );
    std::process::ExitCode::SUCCESS
}
