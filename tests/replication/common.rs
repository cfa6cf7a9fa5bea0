//! What the `replicate` CLI tests share: running it on a case directory
//! and reading what it wrote.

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

/// The shipped case files, shortened so that `replicate all` on them runs
/// in seconds and still writes every kind of row and label the full run
/// does: the Eq. 25 runs last 2 s (the tracker needs 10 revolutions above
/// 20 % of top speed), the quartic-speed runs 6 s, and the fault-size
/// sweeps run two sizes (labels name L0 only where a case has several).
/// The checks are the shipped ones; at these lengths some fail, which is
/// not what the callers test.
pub fn shortened_shipped_cases(dir: &Path) {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut count = 0;
    for entry in std::fs::read_dir(&shipped).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let short: String = text
            .lines()
            .map(|l| match l {
                "duration_s = 7.5" => "duration_s = 2.0",
                "duration_s = 60.0" => "duration_s = 6.0",
                l if l.starts_with("fault_sizes_mm = ") => "fault_sizes_mm = [0.5, 1.0]",
                l => l,
            })
            .map(|l| format!("{l}\n"))
            .collect();
        assert!(
            !short.contains("duration_s = 7.5\n") && short.contains("duration_s = "),
            "{}: a shipped duration the shortening does not know",
            path.display()
        );
        std::fs::write(dir.join(path.file_name().unwrap()), short).unwrap();
        count += 1;
    }
    assert!(count >= 8, "{count} shipped cases");
}

/// Units whose symbols mix cases and are not Rust names.
const MIXED_CASE_UNITS: [&str; 2] = ["dB", "kHz"];

/// The words of a report or JSON file that read as Rust identifiers (a
/// lower-case letter followed by an upper-case one, as in `PeakAccel` or
/// `snrDb`), units aside. Style sheets and embedded images (`data:` URIs,
/// which end at the attribute's closing quote) are skipped: they are not
/// words.
pub fn rust_identifiers(text: &str) -> Vec<String> {
    let text = without(text, "<style>", "</style>");
    let text = without(&text, "data:", "\"");
    text.split(|c: char| !c.is_ascii_alphanumeric() && c != '_')
        .filter(|w| {
            w.as_bytes()
                .windows(2)
                .any(|p| p[0].is_ascii_lowercase() && p[1].is_ascii_uppercase())
        })
        .filter(|w| !MIXED_CASE_UNITS.contains(w))
        .map(str::to_string)
        .collect()
}

/// `text` with every span from `open` up to (not including) the next
/// `close` removed.
fn without(text: &str, open: &str, close: &str) -> String {
    let mut kept = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(open) {
        kept.push_str(&rest[..at]);
        let after = &rest[at + open.len()..];
        rest = &after[after.find(close).unwrap_or(after.len())..];
    }
    kept.push_str(rest);
    kept
}
