//! Shared pieces of the sweep tests: a small sweep file, the binary, and
//! byte-level comparisons of output directories.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use assert_cmd::Command;

pub fn axlebox() -> Command {
    Command::cargo_bin("axlebox").unwrap()
}

/// A small sweep: healthy and outer race (two sizes) at two SNRs, two
/// replicates: 2 × 2 + 2 × 2 × 2 = 12 records of 0.5 s at 51.2 kHz,
/// 1800 rpm (15 revolutions, enough for the order analysis), analysed under
/// the true speed and tracked.
pub const SMALL: &str = r#"
id = "small"
title = "A small sweep for the tests"

[simulation]
bearing = "crh-axlebox"
fault = "none"
fault_size_mm = 1.0
speed = { profile = "constant", speed_rpm = 1800.0 }
duration_s = 0.5
fs_hz = 51200.0
seed = 5

[axes]
fault = ["none", "outer"]
fault_size_mm = [0.5, 1.0]
snr_db = [10.0, 0.0]
replicates = 2

[analysis]
orders = "true-speed"
tracker = "on"
healthy_band_rms_m_s2 = 1e-4
"#;

/// Tasks of [`SMALL`].
pub const SMALL_TASKS: usize = 12;

/// Writes `text` as `<dir>/<id>.toml` and returns its path.
pub fn write_sweep(dir: &Path, id: &str, text: &str) -> PathBuf {
    let path = dir.join(format!("{id}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Every file under `dir` (relative path → bytes), sorted.
pub fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// Names of the entries of `dir`, sorted (none when it does not exist).
pub fn names(dir: &Path) -> Vec<String> {
    let Ok(read) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut v: Vec<String> = read
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `axlebox sweep run FILE --out DIR ARGS… --quiet` and returns its
/// exit code and stderr.
pub fn run(file: &Path, out: &Path, args: &[&str]) -> (i32, String) {
    let output = axlebox()
        .args(["sweep", "run"])
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(args)
        .arg("--quiet")
        .output()
        .unwrap();
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// Runs `axlebox sweep merge DIR` and returns the manifest's bytes.
pub fn merged_manifest(out: &Path) -> Vec<u8> {
    axlebox()
        .args(["sweep", "merge"])
        .arg(out)
        .assert()
        .success();
    std::fs::read(out.join("manifest.csv")).unwrap()
}
