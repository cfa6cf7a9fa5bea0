//! `sweep run` gives the same records and the same manifest, byte for
//! byte, however the tasks are split: all at once on two threads, three
//! shards, or one task at a time; and the ids are those `sweep plan` lists.

use crate::common::*;

/// The cost model's attempt count was fitted within 10 % of every
/// calibration run (docs/sweeps.md); these records are none of them.
const ATTEMPT_MODEL_TOLERANCE: f64 = 0.15;
/// Disk: the WAV's size is exact, the JSON's (~1 % of it here) modelled.
const DISK_MODEL_TOLERANCE: f64 = 0.02;

#[test]
fn records_and_manifest_are_the_same_bytes_whatever_the_shard_layout() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "small", SMALL);
    let (whole, sharded, single) = (
        dir.path().join("whole"),
        dir.path().join("sharded"),
        dir.path().join("single"),
    );

    let (code, err) = run(&file, &whole, &["--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("12 tasks: 12 written"), "{err}");
    assert!(
        err.contains("records per CPU-hour") && err.contains("MB written"),
        "{err}"
    );
    for k in 1..=3 {
        let (code, err) = run(
            &file,
            &sharded,
            &["--shard", &format!("{k}/3"), "--jobs", "1"],
        );
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("4 tasks: 4 written"), "shard {k}: {err}");
    }
    for i in (0..SMALL_TASKS).rev() {
        let (code, err) = run(&file, &single, &["--task", &i.to_string()]);
        assert_eq!(code, 0, "{err}");
    }

    let records = files(&whole.join("records"));
    assert_eq!(records.len(), 2 * SMALL_TASKS);
    assert_eq!(files(&sharded.join("records")), records);
    assert_eq!(files(&single.join("records")), records);
    let manifest = merged_manifest(&whole);
    assert_eq!(merged_manifest(&sharded), manifest);
    assert_eq!(merged_manifest(&single), manifest);
    assert_eq!(
        String::from_utf8(manifest).unwrap().lines().count(),
        1 + SMALL_TASKS
    );
    // The run-dependent part lives apart, one row per task.
    let timings = std::fs::read_to_string(whole.join("timings.csv")).unwrap();
    assert_eq!(timings.lines().count(), 1 + SMALL_TASKS);
    assert!(timings.starts_with("index,id,outcome,host,"), "{timings}");
    for d in [&whole, &sharded, &single] {
        assert!(names(&d.join("work")).is_empty(), "{}", d.display());
        assert!(names(&d.join("failed")).is_empty(), "{}", d.display());
    }
}

#[test]
fn plan_lists_the_ids_run_writes_and_the_manifest_names_their_checksums() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "small", SMALL);
    let out = dir.path().join("out");
    let plan = axlebox()
        .args(["sweep", "plan"])
        .arg(&file)
        .args(["--json", "--shards", "3"])
        .output()
        .unwrap();
    assert!(plan.status.success());
    let plan: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert_eq!(plan["tasks"], SMALL_TASKS);
    assert_eq!(plan["refused"], 0);
    assert!(plan["estimate"]["cpu_s"].as_f64().unwrap() > 0.0);
    let ids: Vec<String> = plan["task_list"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["id"].as_str().unwrap().to_string())
        .collect();
    let (code, err) = run(&file, &out, &["--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    // The cost model's step attempts and bytes against the run's own
    // (deterministic) counts: within the model's measured spread.
    for t in plan["task_list"].as_array().unwrap() {
        let id = t["id"].as_str().unwrap();
        let log: serde_json::Value = serde_json::from_slice(
            &std::fs::read(out.join("logs").join(format!("{id}.json"))).unwrap(),
        )
        .unwrap();
        let attempts =
            log["solver_steps"].as_f64().unwrap() + log["solver_rejected"].as_f64().unwrap();
        let modelled = t["estimate"]["step_attempts"].as_f64().unwrap();
        assert!(
            (modelled / attempts - 1.0).abs() < ATTEMPT_MODEL_TOLERANCE,
            "{id}: {modelled} modelled, {attempts} taken"
        );
        let bytes = log["bytes"].as_f64().unwrap();
        let modelled = t["estimate"]["bytes"].as_f64().unwrap();
        assert!(
            (modelled / bytes - 1.0).abs() < DISK_MODEL_TOLERANCE,
            "{id}: {modelled} B, {bytes} B"
        );
    }
    let manifest = String::from_utf8(merged_manifest(&out)).unwrap();
    let mut lines = manifest.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (row, id) in lines.zip(&ids) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells[col("id")], id);
        let wav = out.join(cells[col("file")]);
        let (digest, bytes) = axlebox::sweep::sha256_file(&wav).unwrap();
        assert_eq!(cells[col("sha256")], digest);
        assert_eq!(cells[col("bytes")], bytes.to_string());
        let verdict = cells[col("verdict")];
        assert!(
            ["none", "outer", "inner", "roller"].contains(&verdict),
            "{row}"
        );
    }
    // The record's JSON names its channels as `simulate`'s sidecar does, so
    // `analyze` finds them by name.
    axlebox()
        .arg("analyze")
        .arg(out.join("records").join(format!("{}.wav", ids[5])))
        .args([
            "--channel",
            "right_outer_y_m_s2",
            "--bearing",
            "crh-axlebox",
        ])
        .args(["--speed-channel", "shaft_speed_rpm"])
        .assert()
        .success();
    // And the report maps them.
    axlebox()
        .args(["sweep", "report"])
        .arg(&out)
        .args(["--x", "snr_db", "--y", "fault_size_mm"])
        .assert()
        .success();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(
        html.matches("data:image/png;base64,").count(),
        3,
        "confusion, accuracy, speed"
    );
    assert!(html.contains("Verdict accuracy over fault_size_mm × snr_db"));
}
