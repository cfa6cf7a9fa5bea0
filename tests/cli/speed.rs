//! `axlebox speed` as a black box.

use std::path::Path;

use crate::common::{Recipe, FS_HZ};
use assert_cmd::Command;
use axlebox::bearing::Preset;
use axlebox::io::WavSink;
use axlebox::speed::{SpeedProfile, Tabulated};

/// The contract: at least 100 rows per second of record.
const MIN_ROWS_PER_S: f64 = 100.0;

fn write_wav(path: &Path, x: &[f64]) {
    let mut sink = WavSink::create(path, FS_HZ as u32, 1).unwrap();
    for &v in x {
        sink.write_frame(&[v as f32]).unwrap();
    }
    sink.finish().unwrap();
}

/// An outer-fault record on a 900 → 1800 rpm ramp over 6 s, as `run.wav`
/// in `dir`; returns its path and duration, s.
fn ramp_record(dir: &Path) -> (std::path::PathBuf, f64) {
    let o = Preset::CrhAxlebox.geometry().orders();
    let duration = 6.0;
    let profile =
        SpeedProfile::Tabulated(Tabulated::new(vec![0.0, duration], vec![900.0, 1800.0]).unwrap());
    let r = Recipe::new(profile, duration, o.bpfo);
    let wav = dir.join("run.wav");
    write_wav(&wav, &r.samples());
    (wav, duration)
}

#[test]
fn speed_writes_csv_json_and_report() {
    let dir = tempfile::tempdir().unwrap();
    let (wav, duration) = ramp_record(dir.path());
    let truth = dir.path().join("truth.csv");
    std::fs::write(&truth, "time_s,speed_rpm\n0,900\n6,1800\n").unwrap();
    let csv = dir.path().join("speed.csv");
    let json = dir.path().join("speed.json");
    let report = dir.path().join("report");
    let run = Command::cargo_bin("axlebox")
        .unwrap()
        .args(["speed", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--fit-degree", "1", "--out", csv.to_str().unwrap()])
        .args([
            "--json",
            json.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ])
        .args(["--truth-csv", truth.to_str().unwrap()])
        .assert()
        .success();
    let stdout = String::from_utf8(run.get_output().stdout.clone()).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,speed_rpm,confidence,fitted_rpm"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert!(rows.iter().all(|r| r.len() == 4));
    assert!(rows.len() as f64 >= MIN_ROWS_PER_S * duration);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["source"], "estimated");
    let coeffs = doc["fit"]["coefficients_rpm"].as_array().unwrap();
    assert_eq!(coeffs.len(), 2);
    // The ramp is 150 rpm/s from 900 rpm.
    let slope = coeffs[0].as_f64().unwrap();
    assert!((slope - 150.0).abs() < 1.5, "fitted slope {slope}");
    assert!(doc["comparison"]["rel_rms_error"].as_f64().unwrap() < 0.01);
    // The summary line names the strongest family as the JSON does.
    let family = doc["dominant_family"].as_str().unwrap();
    assert!(
        stdout.contains(&format!("strongest family {family}\n")),
        "{stdout}"
    );
    assert!(report.join("speed.png").exists());
    assert!(report.join("confidence.png").exists());
}

#[test]
fn speed_without_fit_has_three_columns() {
    let dir = tempfile::tempdir().unwrap();
    let o = Preset::CrhAxlebox.geometry().orders();
    let r = Recipe::new(SpeedProfile::Constant { speed_rpm: 1200.0 }, 3.0, o.bpfi);
    let wav = dir.path().join("const.wav");
    write_wav(&wav, &r.samples());
    let csv = dir.path().join("speed.csv");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["speed", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--out", csv.to_str().unwrap()])
        .assert()
        .success();
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().next(), Some("time_s,speed_rpm,confidence"));
    assert!(text.lines().count() as f64 - 1.0 >= MIN_ROWS_PER_S * 3.0);
}

#[test]
fn bad_range_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let wav = dir.path().join("x.wav");
    write_wav(&wav, &vec![0.0; 51_200]);
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["speed", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--min-rpm", "500", "--max-rpm", "400", "--out"])
        .arg(dir.path().join("s.csv"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("max_rpm"));
    // A fit beyond the highest degree is refused before the tracking, not
    // reported as a warning after it; no CSV is written.
    let csv = dir.path().join("fit.csv");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["speed", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--fit-degree", "9", "--out"])
        .arg(&csv)
        .assert()
        .code(2)
        .stderr(predicates::str::contains("fit_degree"));
    assert!(!csv.exists());
}

/// `analyze` with no speed option tracks the speed itself, with the same
/// tracker flags as `speed` (range and known fault family).
#[test]
fn analyze_estimates_speed_with_the_tracker_flags() {
    let dir = tempfile::tempdir().unwrap();
    let (wav, _) = ramp_record(dir.path());
    let json = dir.path().join("a.json");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["analyze", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args([
            "--min-rpm",
            "300",
            "--max-rpm",
            "3000",
            "--known-fault",
            "outer",
        ])
        .args(["--json", json.to_str().unwrap()])
        .assert()
        .success();
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["speed"]["source"], "estimated");
    let confident = doc["speed"]["confident_fraction"].as_f64().unwrap();
    assert!(confident > 0.0 && confident <= 1.0, "{confident}");
    assert!(doc["speed"]["warnings"].is_array());
    assert_eq!(doc["diagnosis"]["kind"], "outer");
    let max_rpm = doc["speed"]["max_rpm"].as_f64().unwrap();
    assert!(
        (max_rpm - 1800.0).abs() < 0.02 * 1800.0,
        "max speed {max_rpm}"
    );
}

/// A dead channel (every sample 0) gets no speed curve and no verdict: one
/// line naming the cause and exit status 2, from `speed`, from `analyze`
/// without a speed, and from `analyze` given one.
#[test]
fn a_constant_record_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let wav = dir.path().join("dead.wav");
    write_wav(&wav, &vec![0.0; 3 * FS_HZ as usize]);
    let wav = wav.to_str().unwrap();
    let runs: [&[&str]; 3] = [
        &["speed", wav, "--bearing", "crh-axlebox", "--out", "s.csv"],
        &["analyze", wav, "--bearing", "crh-axlebox"],
        &[
            "analyze",
            wav,
            "--bearing",
            "crh-axlebox",
            "--speed-rpm",
            "1500",
        ],
    ];
    for args in runs {
        let out = Command::cargo_bin("axlebox")
            .unwrap()
            .current_dir(dir.path())
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("every sample is 0"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    assert!(!dir.path().join("s.csv").exists());
}

/// A 3 Hz square wave for 3 s as `square.wav` in `dir`: odd harmonics
/// only, no comb of a bearing family or of the shaft (measured: none of its
/// 601 rows confident), so the tracker's curve follows nothing.
fn square_wave_record(dir: &Path) -> std::path::PathBuf {
    let wav = dir.join("square.wav");
    let x: Vec<f64> = (0..3 * FS_HZ as usize)
        .map(|i| {
            (std::f64::consts::TAU * 3.0 * i as f64 / FS_HZ)
                .sin()
                .signum()
        })
        .collect();
    write_wav(&wav, &x);
    wav
}

/// `analyze` refuses to build a verdict on an estimate with no confident
/// row.
#[test]
fn analyze_refuses_an_estimate_with_no_confident_row() {
    let dir = tempfile::tempdir().unwrap();
    let wav = square_wave_record(dir.path());
    let json = dir.path().join("a.json");
    let out = Command::cargo_bin("axlebox")
        .unwrap()
        .args(["analyze", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--json", json.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("rows is confident"), "{err}");
    assert!(err.contains("--speed-rpm"), "{err}");
    assert!(!json.exists());
}

/// Against a reference, an estimate with no confident row has no error to
/// state: null in the JSON and said in words, never a perfect 0 %.
#[test]
fn speed_states_no_error_without_a_confident_row() {
    let dir = tempfile::tempdir().unwrap();
    let wav = square_wave_record(dir.path());
    let truth = dir.path().join("truth.csv");
    std::fs::write(&truth, "time_s,speed_rpm\n0,1000\n3,1000\n").unwrap();
    let json = dir.path().join("s.json");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["speed", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--truth-csv", truth.to_str().unwrap(), "--json"])
        .arg(&json)
        .arg("--out")
        .arg(dir.path().join("s.csv"))
        .assert()
        .success()
        .stdout(predicates::str::contains("no confident row to compare"));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(doc["comparison"]["rel_rms_error"].is_null());
    assert_eq!(doc["comparison"]["rows_compared"], 0);
}
