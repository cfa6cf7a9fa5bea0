//! What the `replicate` CLI tests share: running it on a case directory
//! and reading what it wrote.
#![allow(dead_code)] // each test binary uses part of it

use std::path::Path;

use assert_cmd::assert::Assert;
use assert_cmd::Command;

/// `axlebox replicate CASE --quiet --cases-dir CASES [--out OUT]`, run.
pub fn replicate(case: &str, cases: &Path, out: Option<&Path>) -> Assert {
    let mut cmd = Command::cargo_bin("axlebox").unwrap();
    cmd.args(["replicate", case, "--quiet", "--cases-dir"])
        .arg(cases);
    if let Some(out) = out {
        cmd.arg("--out").arg(out);
    }
    cmd.assert()
}

/// A JSON file `replicate` wrote, parsed.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// One line of stderr: the error a refused run printed.
pub fn one_line_error(assert: &Assert) -> String {
    let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    err
}
