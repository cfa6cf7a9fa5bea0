//! Black-box tests of `axlebox orders`.

use assert_cmd::Command;
use predicates::prelude::*;

fn axlebox() -> Command {
    Command::cargo_bin("axlebox").unwrap()
}

/// Eqs. 22–24 by hand for Table 1 agree to the 4th decimal.
const ORDER_TOL: f64 = 1e-4;

#[test]
fn crh_axlebox_json_has_exactly_the_four_keys_and_the_paper_orders() {
    let out = axlebox()
        .args(["orders", "--bearing", "crh-axlebox", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let obj = v.as_object().unwrap();
    let mut keys: Vec<_> = obj.keys().cloned().collect();
    keys.sort();
    assert_eq!(keys, ["bpfi", "bpfo", "bsf", "ftf"]);
    for (key, expected) in [("bpfo", 7.0803), ("bpfi", 9.9197), ("bsf", 2.8659)] {
        let got = obj[key].as_f64().unwrap();
        assert!((got - expected).abs() < ORDER_TOL, "{key}: {got}");
    }
}

#[test]
fn every_preset_prints_a_table() {
    for preset in [
        "crh-axlebox",
        "skf-6205",
        "nice-mfpt",
        "rexnord-za2115",
        "er16k",
    ] {
        axlebox()
            .args(["orders", "--bearing", preset])
            .assert()
            .success()
            .stdout(predicate::str::contains("BPFO"));
    }
}

#[test]
fn bearing_file_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("b.toml");
    std::fs::write(
        &path,
        "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\npitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n",
    )
    .unwrap();
    let out = axlebox()
        .args(["orders", "--json", "--bearing"])
        .arg(&path)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["bpfo"].as_f64().unwrap() - 3.5848).abs() < ORDER_TOL);
}

#[test]
fn unknown_preset_and_bad_file_fail_with_one_line() {
    let assert = axlebox()
        .args(["orders", "--bearing", "nope"])
        .assert()
        .failure()
        .code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("unknown bearing `nope`"));

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "[geometry]\nrollers = 2\nroller_diameter_mm = 7.94\npitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n").unwrap();
    let assert = axlebox()
        .args(["orders", "--bearing"])
        .arg(&path)
        .assert()
        .failure();
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("rollers") && stderr.contains("bad.toml"),
        "{stderr}"
    );
}
