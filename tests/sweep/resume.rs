//! A rerun resumes: whole records are kept (verified by SHA-256), anything
//! else (a damaged WAV, a WAV without its JSON, a killed run's scratch
//! files) is cleared and computed again, and no task is ever written twice.

use std::process::Stdio;
use std::time::{Duration, Instant};

use crate::common::*;

/// Longest wait for a killed run to get going, s (its first records take
/// well under a second; the test machine may be loaded).
const START_TIMEOUT_S: f64 = 120.0;

fn json_records(out: &std::path::Path) -> Vec<String> {
    names(&out.join("records"))
        .into_iter()
        .filter(|n| n.ends_with(".json"))
        .collect()
}

#[test]
fn a_rerun_skips_whole_records_and_redoes_damaged_ones() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "small", SMALL);
    let out = dir.path().join("out");
    assert_eq!(run(&file, &out, &["--task", "3"]).0, 0);
    let first = files(&out.join("records"));
    assert_eq!(first.len(), 2);
    let (code, err) = run(&file, &out, &["--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("11 written, 1 verified and skipped"), "{err}");
    let all = files(&out.join("records"));
    for (name, bytes) in &first {
        assert_eq!(&all[name], bytes, "{name} was rewritten");
    }

    // Damage one WAV: the size check passes, the checksum does not.
    let wav = first.keys().find(|n| n.ends_with(".wav")).unwrap();
    let path = out.join("records").join(wav);
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x55;
    std::fs::write(&path, &bytes).unwrap();
    axlebox()
        .args(["sweep", "status"])
        .arg(&out)
        .assert()
        .success();
    let status = axlebox()
        .args(["sweep", "status", "--verify"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(status.status.code(), Some(1));
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(text.contains("11 done, 1 missing, 0 failed"), "{text}");
    assert!(text.contains("SHA-256 differs"), "{text}");
    let (code, err) = run(&file, &out, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("1 written, 11 verified and skipped, 0 failed (1 damaged record redone)"),
        "{err}"
    );
    assert_eq!(files(&out.join("records")), all);
    axlebox()
        .args(["sweep", "status", "--verify"])
        .arg(&out)
        .assert()
        .success();
}

#[test]
fn leftovers_of_an_interrupted_run_are_cleared_and_redone() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "small", SMALL);
    let (clean, out) = (dir.path().join("clean"), dir.path().join("out"));
    assert_eq!(run(&file, &clean, &[]).0, 0);
    assert_eq!(run(&file, &out, &["--task", "0"]).0, 0);
    // What a run killed mid-task leaves: its scratch directory, its lock
    // file (no longer locked: its holder is gone), and a record whose JSON
    // never came.
    let wav = names(&clean.join("records"))
        .into_iter()
        .find(|n| n.ends_with(".wav") && !out.join("records").join(n).exists())
        .unwrap();
    let id = wav.trim_end_matches(".wav");
    std::fs::create_dir_all(out.join("work").join(id)).unwrap();
    std::fs::write(
        out.join("work").join(id).join(format!(".{id}.wav.tmp-1-0")),
        b"half",
    )
    .unwrap();
    std::fs::write(out.join("work").join(format!("{id}.lock")), b"").unwrap();
    std::fs::copy(
        clean.join("records").join(&wav),
        out.join("records").join(&wav),
    )
    .unwrap();
    let status = axlebox()
        .args(["sweep", "status"])
        .arg(&out)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(text.contains("1 done, 11 missing"), "{text}");
    assert!(text.contains("a WAV without its JSON"), "{text}");
    assert!(text.contains("1 running or interrupted"), "{text}");

    let (code, err) = run(&file, &out, &["--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("11 written, 1 verified"), "{err}");
    assert_eq!(files(&out.join("records")), files(&clean.join("records")));
    assert!(names(&out.join("work")).is_empty());
    assert_eq!(merged_manifest(&out), merged_manifest(&clean));
}

#[test]
fn a_killed_run_leaves_only_whole_records_and_its_rerun_completes_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "small", SMALL);
    let (clean, out) = (dir.path().join("clean"), dir.path().join("out"));
    assert_eq!(run(&file, &clean, &[]).0, 0);

    let bin = assert_cmd::cargo::cargo_bin("axlebox");
    let mut child = std::process::Command::new(bin)
        .args(["sweep", "run"])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--jobs", "1", "--quiet"])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while json_records(&out).len() < 3 {
        assert!(
            started.elapsed().as_secs_f64() < START_TIMEOUT_S,
            "no records after {START_TIMEOUT_S} s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL: no destructor, no clean-up runs
    child.wait().unwrap();
    let kept = json_records(&out).len();
    assert!(kept < SMALL_TASKS, "the run finished before it was killed");
    // Whatever the kill interrupted, records/ holds whole records only.
    let status = axlebox()
        .args(["sweep", "status", "--verify"])
        .arg(&out)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(
        text.contains(&format!(
            "{kept} done, {} missing, 0 failed",
            SMALL_TASKS - kept
        )),
        "{text}"
    );
    assert!(
        !text.contains("damaged") && !text.contains("stray"),
        "{text}"
    );
    assert_eq!(names(&out.join("records")).len(), 2 * kept);

    let (code, err) = run(&file, &out, &["--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(&format!("{} written, {kept} verified", SMALL_TASKS - kept)),
        "{err}"
    );
    assert_eq!(files(&out.join("records")), files(&clean.join("records")));
    assert!(names(&out.join("work")).is_empty());
    assert_eq!(merged_manifest(&out), merged_manifest(&clean));
}

#[test]
fn two_runs_at_once_share_the_tasks_and_write_each_record_once() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), "small", SMALL);
    let out = dir.path().join("out");
    let bin = assert_cmd::cargo::cargo_bin("axlebox");
    let spawn = || {
        std::process::Command::new(&bin)
            .args(["sweep", "run"])
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .args(["--jobs", "1", "--quiet"])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let written = |child: std::process::Child| {
        let output = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&output.stderr).into_owned();
        let n: usize = err
            .split(" written,")
            .next()
            .and_then(|s| s.rsplit(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("{err}"));
        n
    };
    assert_eq!(written(a) + written(b), SMALL_TASKS);
    axlebox()
        .args(["sweep", "status", "--verify"])
        .arg(&out)
        .assert()
        .success();
}
