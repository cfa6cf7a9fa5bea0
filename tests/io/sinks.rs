//! Writers: atomic replacement, WAV/CSV/JSON round trips, refusal of bad data.

use std::io::{Seek, SeekFrom, Write};
use std::path::Path;

use axlebox::io::{
    write_json, AtomicFile, CsvColumn, CsvSink, WavSink, WriteError, WRITEBACK_CHUNK_BYTES,
};

fn dir_entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn atomic_file_appears_only_on_commit() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.txt");
    let mut f = AtomicFile::create(&target).unwrap();
    f.write_all(b"hello").unwrap();
    // While open, only the temporary file exists, named after the target.
    let names = dir_entries(dir.path());
    assert_eq!(names.len(), 1);
    let prefix = format!(".out.txt.tmp-{}-", std::process::id());
    assert!(names[0].starts_with(&prefix), "temp name {}", names[0]);
    assert!(!target.exists());
    f.commit().unwrap();
    assert_eq!(std::fs::read(&target).unwrap(), b"hello");
    assert_eq!(dir_entries(dir.path()), vec!["out.txt".to_string()]);
}

#[test]
fn atomic_file_dropped_leaves_old_content_and_no_temp() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("keep.txt");
    std::fs::write(&target, b"old").unwrap();
    {
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"new but unfinished").unwrap();
    }
    assert_eq!(std::fs::read(&target).unwrap(), b"old");
    assert_eq!(dir_entries(dir.path()), vec!["keep.txt".to_string()]);
    // A committed write replaces the old content.
    let mut f = AtomicFile::create(&target).unwrap();
    f.write_all(b"new").unwrap();
    f.commit().unwrap();
    assert_eq!(std::fs::read(&target).unwrap(), b"new");
}

#[test]
fn atomic_file_spanning_write_back_chunks_keeps_every_byte_and_a_patched_header() {
    // Two and a half write-back chunks of a known byte pattern, written in
    // uneven pieces so that the hints fall mid-buffer, then the first bytes
    // patched after a seek, as the WAV sink patches its header: the early
    // write-back must not lose or reorder anything.
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("big.bin");
    let len = WRITEBACK_CHUNK_BYTES * 5 / 2;
    let pattern = |i: usize| (i.wrapping_mul(2_654_435_761) >> 13) as u8;
    let expected: Vec<u8> = (0..len).map(pattern).collect();
    let mut f = AtomicFile::create(&target).unwrap();
    let piece = 65_521; // prime, so pieces straddle chunk boundaries
    for chunk in expected.chunks(piece) {
        f.write_all(chunk).unwrap();
    }
    f.seek(SeekFrom::Start(0)).unwrap();
    f.write_all(b"HEAD").unwrap();
    f.commit().unwrap();
    let written = std::fs::read(&target).unwrap();
    assert_eq!(written.len(), len);
    assert_eq!(&written[..4], b"HEAD");
    assert!(
        written[4..] == expected[4..],
        "content differs after the header"
    );
    assert_eq!(dir_entries(dir.path()), vec!["big.bin".to_string()]);
}

#[test]
fn atomic_file_unwritable_path_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("no_such_dir").join("out.wav");
    let err = AtomicFile::create(&target).unwrap_err();
    assert!(matches!(err, WriteError::Create { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains(&target.display().to_string()), "{msg}");
    assert!(!msg.contains('\n'));
    let err = AtomicFile::create(Path::new("/")).unwrap_err();
    assert!(matches!(err, WriteError::InvalidPath { .. }), "{err:?}");
    // A directory as the target is refused at once (the final rename
    // would fail only after the whole output was written), and nothing
    // is left in its parent.
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let err = AtomicFile::create(&sub).unwrap_err();
    assert!(err.to_string().contains("is a directory"), "{err}");
    assert_eq!(dir_entries(dir.path()), vec!["sub".to_string()]);
}

#[test]
fn wav_sink_round_trips_through_hound_bit_exact() {
    // Less than one of the sink's 64 KiB blocks, and (7 channels, 28-byte
    // frames that do not divide a block) eight and a half of them.
    round_trip(3, 1000);
    round_trip(7, 20_000);
}

fn round_trip(channels: usize, frames: usize) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sim.wav");
    // Physical values well outside +-1 must survive unclipped.
    let value = |i: usize, c: usize| ((i as f32) * 0.37 + c as f32).sin() * 25.0 - c as f32;
    let mut sink = WavSink::create(&path, 51_200, channels).unwrap();
    let mut frame = vec![0.0f32; channels];
    for i in 0..frames {
        for (c, s) in frame.iter_mut().enumerate() {
            *s = value(i, c);
        }
        sink.write_frame(&frame).unwrap();
    }
    assert_eq!(sink.frames(), frames as u64);
    assert!(!path.exists(), "file must not appear before finish");
    sink.finish().unwrap();

    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(bytes.len(), 58 + frames * channels * 4);
    assert_eq!(u16::from_le_bytes([bytes[20], bytes[21]]), 3, "format tag");
    let fact_frames = u32::from_le_bytes(bytes[46..50].try_into().unwrap());
    assert_eq!(fact_frames as usize, frames);

    let mut reader = hound::WavReader::open(&path).unwrap();
    let spec = reader.spec();
    assert_eq!(spec.channels as usize, channels);
    assert_eq!(spec.sample_rate, 51_200);
    assert_eq!(spec.sample_format, hound::SampleFormat::Float);
    let samples: Vec<f32> = reader.samples::<f32>().map(|s| s.unwrap()).collect();
    assert_eq!(samples.len(), frames * channels);
    for (k, s) in samples.iter().enumerate() {
        assert_eq!(s.to_bits(), value(k / channels, k % channels).to_bits());
    }
}

#[test]
fn wav_sink_dropped_without_finish_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("partial.wav");
    {
        let mut sink = WavSink::create(&path, 12_000, 1).unwrap();
        sink.write_frame(&[0.5]).unwrap();
    }
    assert!(dir_entries(dir.path()).is_empty());
}

#[test]
fn wav_sink_refuses_bad_parameters_and_frames() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.wav");
    assert!(matches!(
        WavSink::create(&path, 0, 1),
        Err(WriteError::Parameter { .. })
    ));
    assert!(matches!(
        WavSink::create(&path, 12_000, 0),
        Err(WriteError::Parameter { .. })
    ));
    assert!(matches!(
        WavSink::create(&path, 12_000, 20_000),
        Err(WriteError::Parameter { .. })
    ));
    let mut sink = WavSink::create(&path, 12_000, 2).unwrap();
    let err = sink.write_frame(&[1.0]).unwrap_err();
    assert!(
        matches!(
            err,
            WriteError::Width {
                got: 1,
                expected: 2,
                ..
            }
        ),
        "{err:?}"
    );
    let err = sink.write_frame(&[1.0, f32::NAN]).unwrap_err();
    assert!(
        matches!(err, WriteError::NonFinite { column: 1, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("bad.wav"));
    drop(sink);
    assert!(dir_entries(dir.path()).is_empty());
}

#[test]
fn csv_sink_round_trips_every_f64_bit_exact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("table.csv");
    let columns = [CsvColumn::new("time", "s"), CsvColumn::new("accel", "m_s2")];
    // Values whose shortest decimal form is long or extreme.
    let tricky = [
        0.1,
        1.0 / 3.0,
        -0.0,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        -123456.789e-12,
        std::f64::consts::PI * 1e200,
    ];
    let mut sink = CsvSink::create(&path, &columns).unwrap();
    for (i, &v) in tricky.iter().enumerate() {
        sink.write_row(&[i as f64 * 1e-4, v]).unwrap();
    }
    assert_eq!(sink.rows(), tricky.len() as u64);
    sink.finish().unwrap();

    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,accel_m_s2"));
    for (i, line) in lines.enumerate() {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells.len(), 2);
        assert_eq!(cells[0].to_bits(), (i as f64 * 1e-4).to_bits());
        assert_eq!(cells[1].to_bits(), tricky[i].to_bits(), "row {i}: {line}");
    }
}

#[test]
fn csv_sink_refuses_bad_columns_and_rows() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    assert!(matches!(
        CsvSink::create(&path, &[]),
        Err(WriteError::Parameter { .. })
    ));
    assert!(matches!(
        CsvSink::create(&path, &[CsvColumn::new("a,b", "s")]),
        Err(WriteError::Parameter { .. })
    ));
    assert!(matches!(
        CsvSink::create(&path, &[CsvColumn::new("a", "")]),
        Err(WriteError::Parameter { .. })
    ));
    let mut sink = CsvSink::create(&path, &[CsvColumn::new("x", "m")]).unwrap();
    let err = sink.write_row(&[1.0, 2.0]).unwrap_err();
    assert!(matches!(err, WriteError::Width { index: 2, .. }), "{err:?}");
    let err = sink.write_row(&[f64::INFINITY]).unwrap_err();
    assert!(
        matches!(
            err,
            WriteError::NonFinite {
                index: 2,
                column: 1,
                ..
            }
        ),
        "{err:?}"
    );
    drop(sink);
    assert!(dir_entries(dir.path()).is_empty());
}

#[test]
fn write_json_is_pretty_atomic_and_round_trips() {
    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct Summary {
        fs_hz: f64,
        orders: Vec<f64>,
        label: String,
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.json");
    let value = Summary {
        fs_hz: 48_828.125,
        orders: vec![3.5848, 5.4152, 0.1 + 0.2],
        label: "outer race".into(),
    };
    write_json(&path, &value).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\n  \"fs_hz\""), "not pretty: {text}");
    assert!(text.ends_with('\n'));
    let back: Summary = serde_json::from_str(&text).unwrap();
    assert_eq!(back, value);
    assert_eq!(dir_entries(dir.path()), vec!["summary.json".to_string()]);
    // A value that cannot be serialised leaves no file.
    let bad_path = dir.path().join("bad.json");
    let mut map = std::collections::BTreeMap::new();
    map.insert(vec![1u8], 1); // non-string keys are not JSON
    assert!(matches!(
        write_json(&bad_path, &map),
        Err(WriteError::Json { .. })
    ));
    assert_eq!(dir_entries(dir.path()), vec!["summary.json".to_string()]);
}
