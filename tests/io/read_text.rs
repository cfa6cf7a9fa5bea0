//! Delimited-text reading: delimiters, headers, `time_s`, errors, and the
//! CSV sink round trip.

use axlebox::io::{
    list_channels, read_recording, ChannelSelector, CsvColumn, CsvSink, ReadOptions, RecordingError,
};

use crate::common::{check_message, opts, write};

#[test]
fn channel_selector_parses_digits_as_index() {
    assert_eq!(ChannelSelector::parse("0"), ChannelSelector::Index(0));
    assert_eq!(ChannelSelector::parse(" 12 "), ChannelSelector::Index(12));
    assert_eq!(
        ChannelSelector::parse("+1"),
        ChannelSelector::Name("+1".into())
    );
    assert_eq!(
        ChannelSelector::parse("accel_g"),
        ChannelSelector::Name("accel_g".into())
    );
}

#[test]
fn csv_with_time_column_gives_rate_names_and_units() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "run.CSV",
        "\"accel [g]\",time_s,force_n\r\n1.5,0.0,10\r\n-2.5,0.001,20\r\n\r\n3e2,0.002,30\r\n",
    );
    let names = list_channels(&p, &ReadOptions::default()).unwrap();
    assert_eq!(names, ["accel [g]", "force_n"]);
    let r = read_recording(&p, &ReadOptions::default()).unwrap();
    assert_eq!(r.samples, [1.5, -2.5, 300.0]);
    assert_eq!(r.channel, "accel [g]");
    assert_eq!(r.unit.as_deref(), Some("g"));
    assert!((r.fs_hz - 1000.0).abs() < 1e-9, "{}", r.fs_hz);
    // Index 1 counts data columns: time_s is skipped, so it is force_n.
    let r = read_recording(&p, &opts(Some("1"), None, None)).unwrap();
    assert_eq!((r.channel.as_str(), r.unit.clone()), ("force_n", None));
    assert_eq!(r.samples, [10.0, 20.0, 30.0]);
    assert_eq!(
        read_recording(&p, &opts(Some("force_n"), None, None))
            .unwrap()
            .samples,
        r.samples
    );
    // --fs-hz agreeing with time_s is accepted, a contradicting one is not.
    assert!(read_recording(&p, &opts(None, None, Some(1000.5))).is_ok());
    let err = read_recording(&p, &opts(None, None, Some(1100.0))).unwrap_err();
    assert!(
        matches!(err, RecordingError::SampleRateConflict { .. }),
        "{err:?}"
    );
    let err = read_recording(&p, &opts(Some("speed_rpm"), None, None)).unwrap_err();
    let msg = check_message(&err, &p);
    assert!(msg.contains("force_n"), "{msg}");
}

#[test]
fn csv_delimiters_and_headerless_files() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("semi.csv", "a;b\n1;2\n3;4\n"),
        ("tab.tsv", "1\t2\n3\t4\n"),
        ("blank.txt", "  1    2\n3 4  \n"),
        ("comma.txt", "1, 2\n3 ,4\n"),
        ("bom.csv", "\u{feff}a,b\n1,2\n3,4\n"),
    ];
    for (name, text) in cases {
        let p = write(dir.path(), name, text);
        let r = read_recording(&p, &opts(Some("1"), None, Some(50.0))).unwrap();
        assert_eq!(r.samples, [2.0, 4.0], "{name}");
        assert_eq!(r.fs_hz, 50.0);
        let err = read_recording(&p, &opts(Some("1"), None, None)).unwrap_err();
        assert!(
            matches!(err, RecordingError::MissingSampleRate { .. }),
            "{name}: {err:?}"
        );
        assert!(check_message(&err, &p).contains("`fs_hz`"));
    }
    // A byte-order mark must not hide the time_s column.
    let p = write(dir.path(), "bomtime.csv", "\u{feff}time_s,x\n0,1\n0.5,2\n");
    assert_eq!(
        read_recording(&p, &ReadOptions::default()).unwrap().fs_hz,
        2.0
    );
    let p = dir.path().join("tab.tsv");
    assert_eq!(
        list_channels(&p, &ReadOptions::default()).unwrap(),
        ["0", "1"]
    );
    let r = read_recording(&p, &opts(None, None, Some(50.0))).unwrap();
    assert_eq!(
        (r.channel.as_str(), r.samples.as_slice()),
        ("0", [1.0, 3.0].as_slice())
    );
}

#[test]
fn csv_errors_name_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let fs = Some(100.0);
    let cases: [(&str, &str, &str); 7] = [
        ("nonnum.csv", "x,y\n1,2\n3,abc\n", "line 3, column 2"),
        ("ragged.csv", "x,y\n1,2\n\n3\n", "line 4"),
        ("nan.csv", "x,y\n1,2\n3,4\nNaN,5\n", "line 4, column 1"),
        ("inf.csv", "1 2\n-inf 4\n", "line 2, column 1"),
        ("empty.csv", "", "no non-blank line"),
        ("blankonly.csv", "\n \n", "no non-blank line"),
        ("headeronly.csv", "x,y\n", "no data row"),
    ];
    for (name, text, needle) in cases {
        let p = write(dir.path(), name, text);
        let err = read_recording(&p, &opts(None, None, fs)).unwrap_err();
        let msg = check_message(&err, &p);
        assert!(msg.contains(needle), "{name}: `{needle}` not in {msg}");
    }
    let p = write(dir.path(), "dup.csv", "x,x\n1,2\n");
    assert!(matches!(
        read_recording(&p, &opts(None, None, fs)),
        Err(RecordingError::Text {
            line: 1,
            column: Some(2),
            ..
        })
    ));
    let p = write(dir.path(), "onlytime.csv", "time_s\n0\n1\n");
    assert!(matches!(
        read_recording(&p, &ReadOptions::default()),
        Err(RecordingError::Text { line: 1, .. })
    ));
    let p = write(dir.path(), "var.csv", "1\n2\n");
    assert!(matches!(
        read_recording(&p, &opts(None, Some("x"), fs)),
        Err(RecordingError::OptionNotApplicable { .. })
    ));
}

#[test]
fn csv_time_column_must_be_uniform() {
    let dir = tempfile::tempdir().unwrap();
    // Sample at 0.3 s is missing: the step at line 4 is twice the others.
    let p = write(
        dir.path(),
        "gap.csv",
        "time_s,x\n0,1\n0.1,1\n0.2,1\n0.4,1\n0.5,1\n",
    );
    let err = read_recording(&p, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(err, RecordingError::NonUniformTime { line: 5, .. }),
        "{err:?}"
    );
    check_message(&err, &p);
    // 12 kHz timestamps printed to 1 us jitter by ~1.2 % of a step: accepted.
    let mut text = String::from("time_s,x\n");
    for k in 0..120 {
        text.push_str(&format!("{:.6},{k}\n", k as f64 / 12_000.0));
    }
    let p = write(dir.path(), "rounded.csv", &text);
    let r = read_recording(&p, &ReadOptions::default()).unwrap();
    assert!((r.fs_hz - 12_000.0).abs() / 12_000.0 < 1e-3, "{}", r.fs_hz);
    // Decreasing time is refused.
    let p = write(dir.path(), "back.csv", "time_s,x\n1,1\n0.5,1\n0,1\n");
    assert!(read_recording(&p, &ReadOptions::default()).is_err());
    // One row gives no step.
    let p = write(dir.path(), "one.csv", "time_s,x\n0,1\n");
    assert!(matches!(
        read_recording(&p, &ReadOptions::default()),
        Err(RecordingError::MissingSampleRate { .. })
    ));
}

#[test]
fn csv_sink_round_trips_through_the_reader() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("sim.csv");
    let fs_hz = 25_600.0;
    let cols = [CsvColumn::new("time", "s"), CsvColumn::new("accel", "m_s2")];
    let mut sink = CsvSink::create(&p, &cols).unwrap();
    let value = |k: usize| (k as f64 * 0.01).sin() * 981.0 + 1.0 / 3.0;
    for k in 0..2000 {
        sink.write_row(&[k as f64 / fs_hz, value(k)]).unwrap();
    }
    sink.finish().unwrap();
    let r = read_recording(&p, &ReadOptions::default()).unwrap();
    assert_eq!(r.channel, "accel_m_s2");
    let expected: Vec<f64> = (0..2000).map(value).collect();
    assert_eq!(r.samples, expected);
    assert!((r.fs_hz - fs_hz).abs() / fs_hz < 1e-12, "{}", r.fs_hz);
}

/// IMS snapshots are tab-separated text named by a time stamp
/// (`2003.10.22.12.06.24`): an unknown extension falls back to the content.
#[test]
fn unknown_extension_is_recognised_by_content() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "2003.10.22.12.06.24",
        "0.1\t-0.2\n0.3\t0.4\n-0.5\t0.6\n",
    );
    let r = read_recording(&p, &opts(Some("1"), None, Some(20_000.0))).unwrap();
    assert_eq!(r.samples, [-0.2, 0.4, 0.6]);
    assert_eq!(r.fs_hz, 20_000.0);

    // Bytes that are neither WAV, MAT nor text stay an unknown format.
    let bin = dir.path().join("blob.bin");
    std::fs::write(&bin, [0u8, 159, 146, 150, 1, 2, 3]).unwrap();
    let err = read_recording(&bin, &ReadOptions::default()).unwrap_err();
    assert!(matches!(err, RecordingError::UnknownFormat { .. }), "{err}");
    let msg = check_message(&err, &bin);
    assert!(msg.contains(".bin"), "{msg}");
}
