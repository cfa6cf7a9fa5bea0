//! `axlebox analyze` as a black box: a synthetic WAV written here, the JSON
//! shape it documents, and one-line errors for bad input.

use std::path::Path;

use assert_cmd::Command;
use axlebox::bearing::Preset;
use axlebox::speed::SpeedProfile;
use axlebox::synth::{synthesize, ImpulseTrain, NoiseLevel, SynthSpec};
use predicates::prelude::*;

const FS_HZ: u32 = 25_600;
const RPM: f64 = 1_500.0;

/// An outer-race fault of the CWRU bearing at constant speed, 0 dB SNR.
fn write_wav(dir: &Path) -> std::path::PathBuf {
    let bpfo = Preset::Skf6205.geometry().orders().bpfo;
    let spec = SynthSpec {
        fs_hz: FS_HZ as f64,
        duration_s: 4.0,
        impulses: vec![ImpulseTrain {
            order: bpfo,
            slip_fraction: 0.01,
            resonance_hz: 5_000.0,
            damping_ratio: 0.05,
            amplitude: 1.0,
            speed_exponent: 0.0,
            reference_rpm: RPM,
            modulation: None,
        }],
        shaft_harmonics: Vec::new(),
        noise: NoiseLevel::SnrDb { snr_db: 0.0 },
        seed: 5,
    };
    let rec = synthesize(&spec, &SpeedProfile::Constant { speed_rpm: RPM }).unwrap();
    let path = dir.join("outer.wav");
    let mut w = hound::WavWriter::create(
        &path,
        hound::WavSpec {
            channels: 1,
            sample_rate: FS_HZ,
            bits_per_sample: 32,
            sample_format: hound::SampleFormat::Float,
        },
    )
    .unwrap();
    for v in rec.samples {
        w.write_sample(v as f32).unwrap();
    }
    w.finalize().unwrap();
    path
}

#[test]
fn json_has_the_documented_shape() {
    let dir = tempfile::tempdir().unwrap();
    let wav = write_wav(dir.path());
    let out = dir.path().join("out.json");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["analyze", wav.to_str().unwrap(), "--bearing", "skf-6205"])
        .args(["--speed-rpm", "1500", "--json", out.to_str().unwrap()])
        .args(["--report", dir.path().join("report").to_str().unwrap()])
        .assert()
        .success()
        .stdout(predicate::str::contains("diagnosis: outer"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["input"]["channel"], "0");
    assert_eq!(v["input"]["fs_hz"], 25_600.0);
    assert_eq!(v["input"]["samples"], 4 * 25_600);
    assert!(v["input"]["path"].as_str().unwrap().ends_with("outer.wav"));
    assert_eq!(v["speed"]["source"], "constant");
    assert!(v["speed"]["confident_fraction"].is_null());
    assert_eq!(v["speed"]["warnings"], serde_json::json!([]));
    assert_eq!(v["speed"]["min_rpm"], 1500.0);
    assert_eq!(v["speed"]["max_rpm"], 1500.0);
    assert!((v["speed"]["revolutions"].as_f64().unwrap() - 100.0).abs() < 0.1);
    let band = v["band_hz"].as_array().unwrap();
    assert_eq!(band.len(), 2);
    assert!(band[0].as_f64().unwrap() < 5_000.0 && 5_000.0 < band[1].as_f64().unwrap());
    let faults = v["faults"].as_array().unwrap();
    let kinds: Vec<&str> = faults.iter().map(|f| f["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["outer", "inner", "roller"]);
    for f in faults {
        assert!(f["theory_order"].is_f64());
        let h = f["harmonics"].as_array().unwrap();
        assert_eq!(
            h.iter()
                .map(|h| h["k"].as_u64().unwrap())
                .collect::<Vec<_>>(),
            [1, 2, 3]
        );
        for field in [
            "expected_order",
            "found_order",
            "rel_error",
            "amplitude",
            "snr_db",
        ] {
            assert!(h[0][field].is_f64(), "{field}");
        }
    }
    assert_eq!(v["diagnosis"]["kind"], "outer");
    let c = v["diagnosis"]["confidence"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&c));
    let png = dir.path().join("report/outer_order_spectrum.png");
    assert!(std::fs::read(png).unwrap().starts_with(b"\x89PNG"));
}

#[test]
fn bad_input_fails_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let wav = write_wav(dir.path());
    let missing = dir.path().join("missing.wav");
    // analyze of `input` with bearing and speed, plus `extra`.
    let args = |input: &Path, bearing: &str, speed_rpm: &str, extra: &[&str]| -> Vec<String> {
        let mut v = vec![
            "analyze".to_string(),
            input.display().to_string(),
            "--bearing".into(),
            bearing.into(),
            "--speed-rpm".into(),
            speed_rpm.into(),
        ];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let cases = [
        args(&missing, "skf-6205", "1500", &[]),
        args(&wav, "nope", "1500", &[]),
        args(&wav, "skf-6205", "1500", &["--band-hz", "4000,2000"]),
        args(&wav, "skf-6205", "1500", &["--band-hz", "abc"]),
        args(&wav, "skf-6205", "-5", &[]),
    ];
    for args in cases {
        let out = Command::cargo_bin("axlebox")
            .unwrap()
            .args(&args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("axlebox: "), "{err}");
    }
}

/// A reading option the library refuses is named by the flag the user
/// wrote, not by the library's field name.
#[test]
fn a_refused_reading_option_names_its_flag() {
    let dir = tempfile::tempdir().unwrap();
    let wav = write_wav(dir.path());
    let csv = dir.path().join("headerless.csv");
    std::fs::write(&csv, "1\n2\n3\n").unwrap();
    let cases: [(&Path, &[&str], &str); 3] = [
        (&csv, &[], "sample rate unknown: "),
        (
            &wav,
            &["--var", "x"],
            "--var does not apply to WAV files (use --channel)",
        ),
        (
            &wav,
            &["--fs-hz", "1000"],
            "--fs-hz 1000 contradicts the file's",
        ),
    ];
    for (file, extra, says) in cases {
        let out = Command::cargo_bin("axlebox")
            .unwrap()
            .arg("analyze")
            .arg(file)
            .args(["--bearing", "skf-6205", "--speed-rpm", "1500"])
            .args(extra)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{extra:?} succeeded");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(says), "{extra:?}: {err}");
        assert!(err.contains("--"), "{extra:?} names no flag: {err}");
        assert!(!err.contains("`fs_hz`") && !err.contains("`var`"), "{err}");
    }
}

/// `--speed-channel` reads the shaft speed from another channel of the same
/// file: here the simulator's own `shaft_speed_rpm` beside an outer-fault
/// record (1 s at 1500 rpm, 51.2 kHz), whose BPFO it must find within
/// 0.1 %; a channel whose stated unit is not rpm is refused.
#[test]
fn speed_channel_reads_the_speed_beside_the_vibration() {
    /// The fault line under the true speed: the simulator's roller slip is
    /// nil, so only the spectrum's resolution (1/25 revolutions) stands
    /// between it and theory.
    const TRUE_SPEED_ORDER_REL_TOL: f64 = 1e-3;
    let dir = tempfile::tempdir().unwrap();
    let wav = dir.path().join("sim.wav");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args([
            "simulate",
            "--quiet",
            "--fault",
            "outer",
            "--speed",
            "const:1500",
        ])
        .args(["--duration-s", "1", "--fs-hz", "51200", "--out"])
        .arg(&wav)
        .assert()
        .success();
    let json = dir.path().join("a.json");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["analyze", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--channel", "right_outer_y_m_s2"])
        .args(["--speed-channel", "shaft_speed_rpm", "--json"])
        .arg(&json)
        .assert()
        .success()
        .stdout(predicate::str::contains("diagnosis: outer"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["speed"]["source"], "channel");
    assert!((v["speed"]["min_rpm"].as_f64().unwrap() - 1500.0).abs() < 1e-3);
    let outer = &v["faults"][0]["harmonics"][0];
    let err = outer["rel_error"].as_f64().unwrap();
    assert!(err.abs() < TRUE_SPEED_ORDER_REL_TOL, "BPFO off by {err}");
    Command::cargo_bin("axlebox")
        .unwrap()
        .args(["analyze", wav.to_str().unwrap(), "--bearing", "crh-axlebox"])
        .args(["--speed-channel", "right_outer_x_m_s2"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("must be in rpm"));
}
