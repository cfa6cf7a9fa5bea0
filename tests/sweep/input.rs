//! Bad input to `sweep` is one line on stderr, exit 2, and nothing
//! written; the shipped example plans; sweep files are not cases.

use std::path::Path;

use crate::common::*;

fn refused(args: &[&std::ffi::OsStr]) -> String {
    let output = axlebox().args(args).output().unwrap();
    assert_eq!(output.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.starts_with("axlebox: "), "{err}");
    err
}

fn os(s: &str) -> &std::ffi::OsStr {
    s.as_ref()
}

#[test]
fn bad_sweep_files_and_choices_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (name, text, says) in [
        (
            "empty-axis",
            SMALL.replace("snr_db = [10.0, 0.0]", "snr_db = []"),
            "`axes.snr_db` is empty",
        ),
        (
            "unknown-key",
            SMALL.replace("replicates = 2", "replicates = 2\nnoise_db = [3.0]"),
            "unknown field `noise_db`",
        ),
        (
            "not-finite",
            SMALL.replace("snr_db = [10.0, 0.0]", "snr_db = [10.0, nan]"),
            "`axes.snr_db[1]` is NaN; every number of a sweep file must be finite",
        ),
        (
            "unknown-sim-key",
            SMALL.replace("seed = 5", "seed = 5\nsead = 6"),
            "unknown field `sead`",
        ),
        (
            "small",
            SMALL.replace("id = \"small\"", "id = \"other\""),
            "`id` is `other`",
        ),
    ] {
        let text = text.replace("id = \"small\"", &format!("id = \"{name}\""));
        let file = write_sweep(dir.path(), name, &text);
        let err = refused(&[
            os("sweep"),
            os("run"),
            file.as_os_str(),
            os("--out"),
            out.as_os_str(),
        ]);
        assert!(err.contains(&file.display().to_string()), "{err}");
        assert!(err.contains(says), "{name}: {err}");
        let err = refused(&[os("sweep"), os("plan"), file.as_os_str()]);
        assert!(err.contains(says), "{name}: {err}");
    }
    // The unknown key is placed by line.
    let file = dir.path().join("unknown-key.toml");
    let err = refused(&[os("sweep"), os("plan"), file.as_os_str()]);
    assert!(err.contains("line 19, column 1"), "{err}");

    let file = write_sweep(dir.path(), "small", SMALL);
    for (flag, value, says) in [
        ("--shard", "3/2", "--shard 3/2: K = 3 exceeds N = 2"),
        ("--shard", "0/8", "numbered 1..=8"),
        (
            "--task",
            "12",
            "--task 12: no such task: give an index 0..=11",
        ),
        ("--task", "0123456789abcdef", "no such task"),
    ] {
        let err = refused(&[
            os("sweep"),
            os("run"),
            file.as_os_str(),
            os("--out"),
            out.as_os_str(),
            os(flag),
            os(value),
        ]);
        assert!(err.contains(says), "{err}");
    }
    assert!(!out.exists(), "a refused run wrote {}", out.display());
}

#[test]
fn a_directory_holding_another_sweep_is_refused_and_left_as_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let one = write_sweep(
        dir.path(),
        "one",
        &SMALL
            .replace("id = \"small\"", "id = \"one\"")
            .replace("replicates = 2", "replicates = 1")
            .replace("fault_size_mm = [0.5, 1.0]", "fault_size_mm = [1.0]")
            .replace("snr_db = [10.0, 0.0]", "snr_db = [10.0]"),
    );
    assert_eq!(run(&one, &out, &[]).0, 0);
    let before = files(&out);
    // The same sweep with one more replicate is another sweep.
    let other = write_sweep(
        dir.path(),
        "one-more",
        &std::fs::read_to_string(&one)
            .unwrap()
            .replace("id = \"one\"", "id = \"one-more\"")
            .replace("replicates = 1", "replicates = 2"),
    );
    let err = refused(&[
        os("sweep"),
        os("run"),
        other.as_os_str(),
        os("--out"),
        out.as_os_str(),
    ]);
    assert!(err.contains("holds the records of sweep `one`"), "{err}");
    assert!(err.contains("choose another --out"), "{err}");
    assert_eq!(files(&out), before);

    // A directory with records but no sweep marker is not taken either.
    let stranger = dir.path().join("stranger");
    std::fs::create_dir_all(stranger.join("records")).unwrap();
    std::fs::write(stranger.join("records").join("x.wav"), b"not ours").unwrap();
    let err = refused(&[
        os("sweep"),
        os("run"),
        one.as_os_str(),
        os("--out"),
        stranger.as_os_str(),
    ]);
    assert!(err.contains("no sweep.json"), "{err}");
    assert_eq!(names(&stranger), ["records"]);

    // status, merge and report need a sweep directory.
    for sub in ["status", "merge", "report"] {
        let err = refused(&[os("sweep"), os(sub), dir.path().as_os_str()]);
        assert!(err.contains("has no sweep.json"), "{err}");
    }
    let err = refused(&[
        os("sweep"),
        os("report"),
        out.as_os_str(),
        os("--x"),
        os("speed_rpm"),
    ]);
    assert!(err.contains("--x speed_rpm: not an axis"), "{err}");
    let err = refused(&[
        os("sweep"),
        os("report"),
        out.as_os_str(),
        os("--x"),
        os("fault"),
        os("--y"),
        os("fault"),
    ]);
    assert!(err.contains("two different axes"), "{err}");
}

#[test]
fn the_shipped_example_plans_48_tasks_and_is_not_a_replication_case() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let example = root.join("cases/sweeps/fault-snr.toml");
    let plan = axlebox()
        .args(["sweep", "plan"])
        .arg(&example)
        .args(["--json", "--shards", "8"])
        .output()
        .unwrap();
    assert!(plan.status.success());
    let plan: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert_eq!(plan["tasks"], 48);
    assert_eq!(plan["refused"], 0);
    assert_eq!(plan["shards"]["count"], 8);
    let cases = axlebox::case::list_cases(&root.join("cases")).unwrap();
    assert!(!cases.is_empty());
    assert!(
        cases
            .iter()
            .all(|p| p.parent() == Some(&*root.join("cases"))),
        "{cases:?}"
    );
}
