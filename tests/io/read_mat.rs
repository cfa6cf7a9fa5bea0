//! MAT-file reading against SciPy-written fixtures (plain and compressed)
//! and a matrw-written file.

use axlebox::io::{list_channels, read_recording, ReadOptions, RecordingError};

use crate::common::{check_message, fixture, opts};

#[test]
fn mat_variables_structs_and_rates() {
    for file in ["level5.mat", "level5_compressed.mat"] {
        let p = fixture(file);
        let names = list_channels(&p, &ReadOptions::default()).unwrap();
        for v in ["X001_DE_time", "X001_FE_time", "rig.gs", "counts", "bad"] {
            assert!(names.iter().any(|n| n == v), "{file}: {v} not in {names:?}");
        }
        assert!(!names
            .iter()
            .any(|n| n == "M" || n == "label" || n == "rig.sr"));

        // Default: the single *_DE_time vector; no rate stored → required.
        let err = read_recording(&p, &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(err, RecordingError::MissingSampleRate { .. }),
            "{err:?}"
        );
        assert!(check_message(&err, &p).contains("`fs_hz`"));
        let r = read_recording(&p, &opts(None, None, Some(12_000.0))).unwrap();
        assert_eq!(r.channel, "X001_DE_time");
        assert_eq!(r.samples, [0.5, -1.25, 2.0, 30.0]);
        assert_eq!(r.fs_hz, 12_000.0);

        // Struct field with its own sample rate.
        let r = read_recording(&p, &opts(None, Some("rig.gs"), None)).unwrap();
        assert_eq!(r.samples, [1.5, -2.25, 3.0, 40.0]);
        assert_eq!(r.fs_hz, 1000.0);
        assert!(read_recording(&p, &opts(None, Some("rig.gs"), Some(1000.0))).is_ok());
        let err = read_recording(&p, &opts(None, Some("rig.gs"), Some(2000.0))).unwrap_err();
        assert!(
            matches!(err, RecordingError::SampleRateConflict { .. }),
            "{err:?}"
        );

        // Integer vectors are taken as stored (no scaling).
        let r = read_recording(&p, &opts(None, Some("counts"), Some(1.0))).unwrap();
        assert_eq!(r.samples, [-32768.0, 0.0, 32767.0]);

        let fs = Some(1.0);
        let err = read_recording(&p, &opts(None, Some("M"), fs)).unwrap_err();
        assert!(
            check_message(&err, &p).contains("3x2, not a vector"),
            "{err}"
        );
        let err = read_recording(&p, &opts(None, Some("label"), fs)).unwrap_err();
        assert!(matches!(err, RecordingError::BadVariable { .. }), "{err:?}");
        let err = read_recording(&p, &opts(None, Some("rig"), fs)).unwrap_err();
        assert!(matches!(err, RecordingError::BadVariable { .. }), "{err:?}");
        let err = read_recording(&p, &opts(None, Some("bad"), fs)).unwrap_err();
        assert!(check_message(&err, &p).contains("sample 2"), "{err}");
        let err = read_recording(&p, &opts(None, Some("X999_DE_time"), fs)).unwrap_err();
        let msg = check_message(&err, &p);
        assert!(
            msg.contains("rig.gs") && msg.contains("X001_DE_time"),
            "{msg}"
        );
        let err = read_recording(&p, &opts(Some("0"), None, fs)).unwrap_err();
        assert!(
            matches!(err, RecordingError::OptionNotApplicable { .. }),
            "{err:?}"
        );
    }
}

#[test]
fn mat_without_a_default_lists_candidates() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("two.mat");
    let mat = matrw::matfile!(
        a_time: matrw::matvar!([1.0, 2.0, 3.0]),
        b_time: matrw::matvar!([4.0, 5.0, 6.0]),
    );
    matrw::save_matfile_v7(p.to_str().unwrap(), mat, false).unwrap();
    let err = read_recording(&p, &opts(None, None, Some(1.0))).unwrap_err();
    assert!(
        matches!(err, RecordingError::VariableNotChosen { .. }),
        "{err:?}"
    );
    let msg = check_message(&err, &p);
    assert!(msg.contains("a_time, b_time"), "{msg}");
    let r = read_recording(&p, &opts(None, Some("b_time"), Some(1.0))).unwrap();
    assert_eq!(r.samples, [4.0, 5.0, 6.0]);

    let p = dir.path().join("notmat.mat");
    std::fs::write(&p, b"hello").unwrap();
    let err = read_recording(&p, &ReadOptions::default()).unwrap_err();
    assert!(matches!(err, RecordingError::Mat { .. }), "{err:?}");
    check_message(&err, &p);
    let missing = dir.path().join("missing.mat");
    let err = read_recording(&missing, &ReadOptions::default()).unwrap_err();
    assert!(matches!(err, RecordingError::Open { .. }), "{err:?}");
    check_message(&err, &missing);
}
