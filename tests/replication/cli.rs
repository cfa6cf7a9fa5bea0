//! Black-box tests of `axlebox replicate` and `axlebox simulate` on short
//! cases (the full paper cases run in `replicate all`, not here).

use std::path::Path;

use crate::common::{json, one_line_error, replicate, rust_identifiers, shortened_shipped_cases};
use assert_cmd::Command;

fn axlebox() -> Command {
    Command::cargo_bin("axlebox").unwrap()
}

/// A short Sec. 3.3-style case: constant 1800 rpm (30 rev/s) for 1 s is 30
/// revolutions, enough to resolve BPFO's first three harmonics.
const SHORT_CASE: &str = r#"
id = "short-outer"
title = "Short outer-fault run"
paper = "test"

[simulation]
bearing = "crh-axlebox"
fault = "outer"
fault_size_mm = 1.0
speed = { profile = "constant", speed_rpm = 1800.0 }
duration_s = 1.0
fs_hz = 128000.0
seed = 3

[analysis]
speed = "true"
search_window = 0.003

[[checks]]
check = "order"
kind = "gated"
variant = "paper"
family = "outer"
k = 1
bound = 0.001
"#;

fn write_case(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
}

#[test]
fn replicate_writes_the_summary_shape_and_passes() {
    let cases = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    write_case(cases.path(), "short-outer", SHORT_CASE);
    axlebox()
        .args(["replicate", "short-outer", "--quiet", "--cases-dir"])
        .arg(cases.path())
        .arg("--out")
        .arg(out.path())
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["passed"], true);
    let case = &summary["cases"][0];
    assert_eq!(case["id"], "short-outer");
    assert!(case["wall_s"].as_f64().unwrap() > 0.0);
    let check = &case["checks"][0];
    for key in [
        "name",
        "expected",
        "found",
        "rel_error",
        "bound",
        "passed",
        "failure",
        "window_orders",
        "threshold_snr_db",
        "snr_db",
    ] {
        assert!(check.get(key).is_some(), "missing {key}: {check}");
    }
    assert!(check["rel_error"].as_f64().unwrap() <= 0.001);
    // What the check tested: its window holds 3 × the bound on each side
    // and the line stands above the significance threshold.
    let window = check["window_orders"].as_f64().unwrap();
    assert!(window >= 3.0 * 0.001 * check["expected"].as_f64().unwrap());
    assert!(check["snr_db"].as_f64().unwrap() > check["threshold_snr_db"].as_f64().unwrap());
    assert!(check["failure"].is_null(), "{check}");
    let page = std::fs::read_to_string(out.path().join("short-outer/index.html")).unwrap();
    assert!(
        page.contains("search window") && page.contains("orders (±"),
        "window column"
    );
    for file in [
        "index.html",
        "short-outer/index.html",
        "short-outer/result.json",
    ] {
        assert!(out.path().join(file).exists(), "{file}");
    }
}

#[test]
fn a_failed_gated_check_exits_1() {
    let cases = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    // Ask for the inner-race line in an outer-fault record: it is not there.
    let text = SHORT_CASE.replace("family = \"outer\"", "family = \"inner\"");
    write_case(cases.path(), "short-outer", &text);
    replicate("short-outer", cases.path(), Some(out.path())).code(1);
    let summary = json(&out.path().join("summary.json"));
    let check = &summary["cases"][0]["checks"][0];
    assert_eq!(check["passed"], false);
    assert!(check["failure"].is_string(), "{check}");
}

/// A window no wider than three bounds could not hold a failing value:
/// the case is refused when loaded, in one line naming the case file and
/// the check, before anything runs.
#[test]
fn a_window_too_narrow_for_its_bound_is_refused_at_load() {
    let cases = tempfile::tempdir().unwrap();
    let narrow = SHORT_CASE.replace("search_window = 0.003", "search_window = 0.002");
    write_case(cases.path(), "short-outer", &narrow);
    let out = cases.path().join("out");
    let err = one_line_error(&replicate("short-outer", cases.path(), Some(&out)).code(2));
    assert!(
        err.contains("short-outer.toml")
            && err.contains("checks[0].window")
            && err.contains("outer 1x, paper")
            && err.contains("cannot fail"),
        "{err}"
    );
    assert!(!out.exists(), "nothing ran");
    // No window at all is refused the same way.
    let none = SHORT_CASE.replace("search_window = 0.003\n", "");
    write_case(cases.path(), "short-outer", &none);
    let err = one_line_error(&replicate("short-outer", cases.path(), None).code(2));
    assert!(err.contains("search_window"), "{err}");
}

#[test]
fn bad_case_file_exits_2_naming_file_line_and_key() {
    let cases = tempfile::tempdir().unwrap();
    let text = SHORT_CASE.replace("duration_s = 1.0", "duration_s = 1.0\nduraton_s = 2.0");
    write_case(cases.path(), "short-outer", &text);
    let assert = axlebox()
        .args(["replicate", "short-outer", "--quiet", "--cases-dir"])
        .arg(cases.path())
        .assert()
        .code(2);
    let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("short-outer.toml") && err.contains("line") && err.contains("duraton_s"),
        "{err}"
    );
    axlebox()
        .args(["replicate", "no-such-case", "--cases-dir"])
        .arg(cases.path())
        .assert()
        .code(2);
    // Run outside the repository: the directory, not a "case file", is
    // what cannot be read, and the line says how to point at one.
    let assert = axlebox()
        .args(["replicate", "all", "--cases-dir"])
        .arg(cases.path().join("missing"))
        .assert()
        .code(2);
    let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("cannot read the case directory") && err.contains("--cases-dir"),
        "{err}"
    );
    // An output place that cannot be a directory (a file is there) fails
    // before any run. The case's own run would fail too (a 1 µm fault is
    // refused when its simulation is built), so the error shows which
    // came first.
    let narrow = SHORT_CASE.replace("fault_size_mm = 1.0", "fault_size_mm = 0.001");
    write_case(cases.path(), "short-outer", &narrow);
    let blocked = cases.path().join("blocked");
    std::fs::write(&blocked, b"").unwrap();
    let assert = axlebox()
        .args(["replicate", "short-outer", "--quiet", "--cases-dir"])
        .arg(cases.path())
        .arg("--out")
        .arg(&blocked)
        .assert()
        .code(2);
    let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains("blocked") && !err.contains("fault_size_mm"),
        "{err}"
    );
    let assert = axlebox()
        .args(["replicate", "short-outer", "--quiet", "--cases-dir"])
        .arg(cases.path())
        .arg("--out")
        .arg(cases.path().join("out"))
        .assert()
        .code(2);
    let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(err.contains("fault_size_mm"), "{err}");
    axlebox()
        .args(["replicate", "short-outer", "--jobs", "0", "--cases-dir"])
        .arg(cases.path())
        .assert()
        .code(2);
}

#[test]
fn simulate_is_deterministic_and_leaves_nothing_on_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let path = dir.path().join(name);
        axlebox()
            .args([
                "simulate",
                "--quiet",
                "--speed",
                "const:1200",
                "--duration-s",
                "0.05",
            ])
            .args(["--fs-hz", "64000", "--snr-db", "10", "--seed", "9", "--out"])
            .arg(&path)
            .assert()
            .success();
        std::fs::read(&path).unwrap()
    };
    assert_eq!(run("a.wav"), run("b.wav"), "same case and seed, same bytes");
    let sidecar: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("a.json")).unwrap()).unwrap();
    assert_eq!(sidecar["channels"].as_array().unwrap().len(), 8);
    assert!((sidecar["truth"]["expected_fault_order"].as_f64().unwrap() - 7.0803).abs() < 1e-4);

    // fs below twice the resonator (15 kHz): refused before anything is written.
    let bad = dir.path().join("bad.wav");
    let assert = axlebox()
        .args([
            "simulate",
            "--quiet",
            "--fs-hz",
            "20000",
            "--duration-s",
            "0.1",
            "--out",
        ])
        .arg(&bad)
        .assert()
        .code(2);
    let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(err.contains("fs_hz"), "{err}");
    assert!(!bad.exists());
    for args in [["--duration-s", "0"], ["--fault-size-mm", "30"]] {
        axlebox()
            .args(["simulate", "--quiet", "--out"])
            .arg(&bad)
            .args(args)
            .assert()
            .code(2);
        assert!(!bad.exists());
    }
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name())
        .collect();
    assert_eq!(leftovers.len(), 4, "{leftovers:?}");
}

/// A 10 ms simulation at 64 kHz (quick), before any extra flags.
const SHORT_SIMULATE: [&str; 6] = [
    "simulate",
    "--quiet",
    "--duration-s",
    "0.01",
    "--fs-hz",
    "64000",
];

/// Runs a short simulation with `extra` flags into `dir/name` and returns
/// the `integrator` table of its sidecar.
fn integrator_of(dir: &std::path::Path, name: &str, extra: &[&str]) -> serde_json::Value {
    let record = dir.join(name);
    axlebox()
        .args(SHORT_SIMULATE)
        .args(extra)
        .arg("--out")
        .arg(&record)
        .assert()
        .success();
    let sidecar: serde_json::Value =
        serde_json::from_slice(&std::fs::read(record.with_extension("json")).unwrap()).unwrap();
    sidecar["simulation"]["integrator"].clone()
}

#[test]
fn simulate_takes_the_cases_integrator_by_default_and_refuses_the_other_ones_flags() {
    let dir = tempfile::tempdir().unwrap();
    // Bare: the cases' Dormand–Prince.
    let method = integrator_of(dir.path(), "bare.wav", &[]);
    assert_eq!(method["method"], "dormand-prince", "{method}");
    assert_eq!(method["rtol"], 3e-4, "{method}");
    assert_eq!(method["atol"], 1e-12, "{method}");
    assert_eq!(method["max_step_s"], 2e-5, "{method}");
    // A case file's integrator is kept, and its own flag overrides it.
    let case = ["--case", "cases/eq25-outer.toml", "--rtol", "1e-5"];
    let method = integrator_of(dir.path(), "case.wav", &case);
    assert_eq!(method["method"], "dormand-prince", "{method}");
    assert_eq!(method["rtol"], 1e-5, "{method}");
    assert_eq!(method["max_step_s"], 2e-5, "{method}");
    // --integrator picks the method, with its own defaults.
    let method = integrator_of(dir.path(), "rk4.wav", &["--integrator", "rk4"]);
    assert_eq!(method["method"], "rk4", "{method}");
    assert_eq!(method["step_s"], 1.0 / 512_000.0, "{method}");
    // The other method's flag is an error, not silently dropped.
    let bad = dir.path().join("bad.wav");
    for (extra, flag) in [
        (&["--integrator", "rk4", "--rtol", "1e-5"][..], "--rtol"),
        (&["--integrator", "rk4", "--atol", "1e-9"][..], "--atol"),
        (&["--step-s", "1e-6"][..], "--step-s"),
    ] {
        let assert = axlebox()
            .args(SHORT_SIMULATE)
            .args(extra)
            .arg("--out")
            .arg(&bad)
            .assert()
            .code(2);
        let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(flag) && err.contains("--integrator"), "{err}");
        assert!(!bad.exists());
    }
}

/// Requests the simulator could not finish, or could not record, are
/// refused before the run with one line naming the field: a fault so
/// narrow that Dormand–Prince's steps (kept under the shortest passage)
/// would number millions per second of record (RK4, which does not locate
/// fault edges, runs it), a speed whose fault lines lie beyond the Nyquist
/// frequency, and a record longer than a WAV holds.
#[test]
fn simulate_refuses_runs_it_could_not_finish_or_record() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.wav");
    let refused: [(&[&str], &str); 3] = [
        // 2 µm at 2000 rpm: a 0.19 µs passage, 5.8e6 steps per second.
        (
            &[
                "--speed",
                "const:2000",
                "--fault-size-mm",
                "0.002",
                "--duration-s",
                "0.001",
            ],
            "fault_size_mm",
        ),
        // BPFI 9.92 × 1e7 rpm / 60 = 1.65 MHz against 256 kHz.
        (
            &["--speed", "const:1e7", "--duration-s", "0.001"],
            "Nyquist",
        ),
        // 300 s × 512 kHz = 1.536e8 frames against 1.342e8.
        (&["--speed", "const:1500", "--duration-s", "300"], "4 GiB"),
    ];
    for (args, named) in refused {
        let assert = axlebox()
            .args(["simulate", "--quiet"])
            .args(args)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2);
        let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(named), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}");
    }
    axlebox()
        .args(["simulate", "--quiet", "--duration-s", "0.001"])
        .args(["--speed", "const:2000", "--fault-size-mm", "0.002"])
        .args(["--integrator", "rk4", "--out"])
        .arg(&out)
        .assert()
        .success();
    assert!(out.exists());
}

/// `[analysis] speed` may list several sources: each run is simulated
/// once and analysed under each, a check reads the source it names (the
/// first by default), and its row says which. The estimated speed's
/// accuracy is the tracker's business; only the plumbing is checked here.
#[test]
fn each_run_is_analysed_once_per_speed_source() {
    let cases = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    let both = SHORT_CASE.replace("speed = \"true\"", "speed = [\"true\", \"estimated\"]")
        + r#"
[[checks]]
check = "order"
kind = "gated"
variant = "paper"
family = "outer"
k = 1
bound = 0.005
window = 0.015
speed = "estimated"
"#;
    write_case(cases.path(), "short-outer", &both);
    let run = replicate("short-outer", cases.path(), Some(out.path()));
    let code = run.get_output().status.code();
    assert!(matches!(code, Some(0 | 1)), "{:?}", run.get_output());
    let summary = json(&out.path().join("summary.json"));
    let names: Vec<&str> = summary["cases"][0]["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "outer 1x (paper, true speed)",
            "outer 1x (paper, estimated speed)"
        ]
    );
    let result: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("short-outer/result.json")).unwrap())
            .unwrap();
    let run = &result["runs"][0];
    let sources: Vec<&str> = run["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["speed_source"].as_str().unwrap())
        .collect();
    assert_eq!(sources, ["true", "estimated"]);
    assert!(run["analyses"][0]["speed"].is_null());
    assert!(run["analyses"][1]["speed"]["estimated_rpm"].is_array());
    // Waveform, speed, and one order spectrum per source.
    for i in 0..4 {
        assert!(out
            .path()
            .join(format!("short-outer/run0-{i}.png"))
            .exists());
    }
    // A check may not read a source the case does not analyse.
    let only_true = both.replace("speed = [\"true\", \"estimated\"]", "speed = \"true\"");
    write_case(cases.path(), "short-outer", &only_true);
    let err = one_line_error(&replicate("short-outer", cases.path(), None).code(2));
    assert!(
        err.contains("checks[1].speed") && err.contains("estimated speed"),
        "{err}"
    );
}

/// Every file a report tree holds that users read as text.
fn text_files(dir: &Path, found: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            text_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "json" || e == "html") {
            found.push(path);
        }
    }
}

#[test]
fn replicate_all_labels_are_words_not_rust_names() {
    let cases = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    shortened_shipped_cases(cases.path());
    // The shortened records fail some gated checks (exit 1); a refused
    // run (exit 2) would write no report to read.
    replicate("all", cases.path(), Some(out.path())).code(predicates::ord::lt(2));
    let mut files = Vec::new();
    text_files(out.path(), &mut files);
    assert!(
        files.iter().any(|f| f.ends_with("summary.json"))
            && files.iter().filter(|f| f.ends_with("index.html")).count() >= 9,
        "{files:?}"
    );
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let names = rust_identifiers(&text);
        assert!(names.is_empty(), "{}: {names:?}", file.display());
    }
}

#[test]
fn the_label_scan_finds_rust_names_and_passes_words() {
    // Names as `{:?}` writes them, in a JSON label, a report heading and
    // a caption.
    for planted in [
        r#"{"name": "PeakAccel grows with fault size (paper)"}"#,
        "<h2>Order spectrum (ComputedOrderTracking)</h2>",
        "strongest family RollerSpin",
        "<td>snrDb</td>",
    ] {
        assert_eq!(rust_identifiers(planted).len(), 1, "{planted}");
    }
    // Words, units, a style sheet and an embedded image are not names.
    let page = "<style>body{font-family:'DejaVu Sans'}</style>\
                <p>SNR 12.5 dB in the 2.1 kHz band, ACSF 0.3</p>\
                <img alt=\"order spectrum\" src=\"data:image/png;base64,iVBORw0KGgoAAAANSUhEUg\">";
    assert_eq!(rust_identifiers(page), Vec::<String>::new());
}
