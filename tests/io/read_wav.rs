//! WAV reading against files from independent writers (Python `wave`,
//! hound) and our own sink; extension dispatch.

use std::path::Path;

use axlebox::io::{list_channels, read_recording, ReadOptions, RecordingError, WavSink};

use crate::common::{check_message, fixture, opts};

#[test]
fn pcm_wavs_scale_by_two_to_bits_minus_one() {
    let p = fixture("pcm16_stereo_8000hz.wav");
    assert_eq!(
        list_channels(&p, &ReadOptions::default()).unwrap(),
        ["0", "1"]
    );
    let r = read_recording(&p, &ReadOptions::default()).unwrap();
    assert_eq!(r.fs_hz, 8000.0);
    assert_eq!(r.channel, "0");
    let codes = [0, 1, -1, 32767, -32768, 16384, -16384, 100];
    let expected: Vec<f64> = codes.iter().map(|&c| f64::from(c) / 32768.0).collect();
    assert_eq!(r.samples, expected);
    let r1 = read_recording(&p, &opts(Some("1"), None, None)).unwrap();
    let expected: Vec<f64> = (0..8).map(|k| f64::from(k * 1000) / 32768.0).collect();
    assert_eq!(r1.samples, expected);

    let r = read_recording(&fixture("pcm24_mono_44100hz.wav"), &ReadOptions::default()).unwrap();
    assert_eq!(r.fs_hz, 44100.0);
    let codes = [8388607, -8388608, 1, 0, -4194304];
    let expected: Vec<f64> = codes.iter().map(|&c| f64::from(c) / 8388608.0).collect();
    assert_eq!(r.samples, expected);

    let r = read_recording(&fixture("pcm8_mono_11025hz.wav"), &ReadOptions::default()).unwrap();
    assert_eq!(r.samples, [-1.0, 0.0, 127.0 / 128.0, -0.5]);
}

#[test]
fn wav_channel_rate_and_option_errors() {
    let p = fixture("pcm16_stereo_8000hz.wav");
    let err = read_recording(&p, &opts(Some("2"), None, None)).unwrap_err();
    assert!(
        matches!(err, RecordingError::UnknownChannel { .. }),
        "{err:?}"
    );
    check_message(&err, &p);
    let err = read_recording(&p, &opts(Some("left"), None, None)).unwrap_err();
    assert!(
        matches!(err, RecordingError::UnknownChannel { .. }),
        "{err:?}"
    );
    let err = read_recording(&p, &opts(None, Some("x"), None)).unwrap_err();
    assert!(
        matches!(err, RecordingError::OptionNotApplicable { .. }),
        "{err:?}"
    );
    // --fs-hz must agree with the header.
    assert_eq!(
        read_recording(&p, &opts(None, None, Some(8000.0)))
            .unwrap()
            .fs_hz,
        8000.0
    );
    let err = read_recording(&p, &opts(None, None, Some(8001.0))).unwrap_err();
    assert!(
        matches!(err, RecordingError::SampleRateConflict { .. }),
        "{err:?}"
    );
    for bad in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        let err = read_recording(&p, &opts(None, None, Some(bad))).unwrap_err();
        assert!(
            matches!(err, RecordingError::InvalidSampleRate { .. }),
            "{err:?}"
        );
    }
}

#[test]
fn float_wavs_are_never_clipped_and_round_trip_the_sink() {
    let dir = tempfile::tempdir().unwrap();
    // hound writes float32 as WAVE_FORMAT_EXTENSIBLE; 5 channels.
    let ext = dir.path().join("ext.WAV");
    let spec = hound::WavSpec {
        channels: 5,
        sample_rate: 512_000,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(&ext, spec).unwrap();
    for i in 0..100 {
        for c in 0..5 {
            w.write_sample(i as f32 * 0.75 - c as f32 * 40.0).unwrap();
        }
    }
    w.finalize().unwrap();
    let r = read_recording(&ext, &opts(Some("4"), None, None)).unwrap();
    assert_eq!(r.fs_hz, 512_000.0);
    let expected: Vec<f64> = (0..100)
        .map(|i| f64::from(i as f32 * 0.75 - 160.0))
        .collect();
    assert_eq!(r.samples, expected);

    // Our own sink (format tag 3) back through the reader: identical.
    let ours = dir.path().join("ours.wav");
    let mut sink = WavSink::create(&ours, 20_000, 2).unwrap();
    let value = |i: usize, c: usize| ((i * 7 + c) as f32).sin() * 12.5;
    for i in 0..500 {
        sink.write_frame(&[value(i, 0), value(i, 1)]).unwrap();
    }
    sink.finish().unwrap();
    for c in 0..2 {
        let r = read_recording(&ours, &opts(Some(&c.to_string()), None, None)).unwrap();
        assert_eq!(r.fs_hz, 20_000.0);
        let expected: Vec<f64> = (0..500).map(|i| f64::from(value(i, c))).collect();
        assert_eq!(r.samples, expected);
    }
}

#[test]
fn broken_wavs_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.wav");
    let mut sink = WavSink::create(&good, 1000, 2).unwrap();
    for i in 0..10 {
        sink.write_frame(&[i as f32, -(i as f32)]).unwrap();
    }
    sink.finish().unwrap();
    let bytes = std::fs::read(&good).unwrap();

    // Data cut after 3.5 frames: the header still declares 10.
    let cut = dir.path().join("cut.wav");
    std::fs::write(&cut, &bytes[..58 + 3 * 8 + 4]).unwrap();
    let err = read_recording(&cut, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            RecordingError::Truncated {
                declared_frames: 10,
                complete_frames: 3,
                ..
            }
        ),
        "{err:?}"
    );
    check_message(&err, &cut);

    // Cut inside the header.
    let head = dir.path().join("head.wav");
    std::fs::write(&head, &bytes[..30]).unwrap();
    let err = read_recording(&head, &ReadOptions::default()).unwrap_err();
    assert!(matches!(err, RecordingError::Wav { .. }), "{err:?}");
    check_message(&err, &head);

    // A complete header with no frames.
    let empty = dir.path().join("empty.wav");
    WavSink::create(&empty, 1000, 1).unwrap().finish().unwrap();
    let err = read_recording(&empty, &ReadOptions::default()).unwrap_err();
    assert!(matches!(err, RecordingError::Empty { .. }), "{err:?}");

    // NaN in the chosen channel (hound writes it; our sink refuses to).
    let nan = dir.path().join("nan.wav");
    let spec = hound::WavSpec {
        channels: 2,
        sample_rate: 1000,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(&nan, spec).unwrap();
    for s in [1.0, f32::NAN, 2.0, 3.0, f32::INFINITY, 4.0] {
        w.write_sample(s).unwrap();
    }
    w.finalize().unwrap();
    // Frames (1, NaN), (2, 3), (inf, 4).
    let err = read_recording(&nan, &ReadOptions::default()).unwrap_err();
    let msg = check_message(&err, &nan);
    assert!(msg.contains("frame 2"), "{msg}");
    let err = read_recording(&nan, &opts(Some("1"), None, None)).unwrap_err();
    let msg = check_message(&err, &nan);
    assert!(msg.contains("frame 0") && msg.contains("NaN"), "{msg}");
}

#[test]
fn unknown_extensions_are_refused() {
    for name in ["x.flac", "x", "x.wav.gz"] {
        let p = Path::new(name);
        let err = read_recording(p, &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(err, RecordingError::UnknownFormat { .. }),
            "{err:?}"
        );
        check_message(&err, p);
    }
}

/// A simulated WAV's channels go by the names in its JSON sidecar
/// (`sim.wav` → `sim.json`), with their units; without one, by index only.
#[test]
fn channel_names_come_from_the_sidecar() {
    let dir = tempfile::tempdir().unwrap();
    let wav = dir.path().join("sim.wav");
    let mut sink = WavSink::create(&wav, 1000, 2).unwrap();
    for i in 0..8 {
        sink.write_frame(&[i as f32, -(i as f32)]).unwrap();
    }
    sink.finish().unwrap();
    let no_sidecar = read_recording(&wav, &opts(Some("left"), None, None)).unwrap_err();
    assert!(
        no_sidecar.to_string().contains("no sidecar"),
        "{no_sidecar}"
    );
    std::fs::write(
        dir.path().join("sim.json"),
        r#"{"fs_hz": 1000.0, "channels": [{"name": "right_y_m_s2", "unit": "m/s^2"},
            {"name": "left_y_m_s2", "unit": "m/s^2"}]}"#,
    )
    .unwrap();
    assert_eq!(
        list_channels(&wav, &ReadOptions::default()).unwrap(),
        ["right_y_m_s2", "left_y_m_s2"]
    );
    let r = read_recording(&wav, &opts(Some("left_y_m_s2"), None, None)).unwrap();
    assert_eq!(r.samples[3], -3.0);
    assert_eq!(r.channel, "left_y_m_s2");
    assert_eq!(r.unit.as_deref(), Some("m/s^2"));
    let unknown = read_recording(&wav, &opts(Some("left"), None, None)).unwrap_err();
    assert!(unknown.to_string().contains("left_y_m_s2"), "{unknown}");
}
