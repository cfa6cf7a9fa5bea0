//! A task the simulator refuses lands in `failed/` with its message; the
//! other tasks complete, and every exit code says whether all succeeded.

use crate::common::*;

/// Three tasks, one of which asks for a 10 nm fault: at 1800 rpm the
/// Dormand–Prince steps would have to stay under ~1 ns, which the
/// simulator refuses before running.
const WITH_A_BAD_SIZE: &str = r#"
id = "bad-size"
title = "One refused fault size"

[simulation]
bearing = "crh-axlebox"
fault = "outer"
speed = { profile = "constant", speed_rpm = 1800.0 }
duration_s = 0.4
fs_hz = 51200.0

[axes]
fault_size_mm = [1.0, 0.00001, 0.5]
"#;

#[test]
fn a_refused_task_is_recorded_and_the_others_complete() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "bad-size", WITH_A_BAD_SIZE);
    let out = dir.path().join("out");

    let plan = axlebox()
        .args(["sweep", "plan"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(plan.status.success());
    let text = String::from_utf8_lossy(&plan.stdout);
    assert!(text.contains("1 task the simulator refuses"), "{text}");
    assert!(
        text.contains("refused: simulation: `fault_size_mm` is 0.00001 mm"),
        "{text}"
    );

    let (code, err) = run(&file, &out, &["--jobs", "2"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("3 tasks: 2 written, 0 verified and skipped, 1 failed"),
        "{err}"
    );
    assert!(
        err.contains("task 1 (") && err.contains("failed: simulation: `fault_size_mm`"),
        "{err}"
    );
    assert!(err.contains("1 of 3 tasks failed"), "{err}");
    let failed = names(&out.join("failed"));
    assert_eq!(failed.len(), 1);
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("failed").join(&failed[0])).unwrap())
            .unwrap();
    assert_eq!(doc["stage"], "simulation");
    assert_eq!(doc["task_index"], 1);
    assert_eq!(doc["parameters"]["fault_size_mm"], 0.00001);
    assert!(doc["error"]
        .as_str()
        .unwrap()
        .contains("more than the 5e6 allowed"));
    assert_eq!(names(&out.join("records")).len(), 4);
    assert!(names(&out.join("work")).is_empty());

    let status = axlebox()
        .args(["sweep", "status"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(status.status.code(), Some(1));
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(
        text.contains("3 tasks: 2 done, 0 missing, 1 failed"),
        "{text}"
    );
    assert!(text.contains("failed       1 "), "{text}");

    let merge = axlebox()
        .args(["sweep", "merge"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(merge.status.code(), Some(1), "an incomplete merge says so");
    let manifest = std::fs::read_to_string(out.join("manifest.csv")).unwrap();
    assert_eq!(manifest.lines().count(), 3, "{manifest}");

    // With no [analysis] there is nothing to map.
    let report = axlebox()
        .args(["sweep", "report"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(report.status.code(), Some(2));
    let err = String::from_utf8_lossy(&report.stderr);
    assert!(err.contains("its sweep has no [analysis]"), "{err}");

    // The failure stays a failure on a rerun; the records stay as they are.
    let records = files(&out.join("records"));
    let (code, err) = run(&file, &out, &[]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("0 written, 2 verified and skipped, 1 failed"),
        "{err}"
    );
    assert_eq!(files(&out.join("records")), records);
}
