//! Every file in the shared real-data set (`../shared/realdata`, see its
//! README and manifest.csv): converted WAVs match the manifest, raw MAT and
//! ASCII files equal the converted WAVs after f32 rounding. Skipped, with a
//! message, when the data is absent.

#[path = "../../examples/validate_realdata/realdata.rs"]
mod realdata;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use axlebox::io::{list_channels, read_recording, ChannelSelector, ReadOptions, RecordingError};

/// CWRU's 12k drive-end sets are sampled at 12 kHz (CWRU Bearing Data
/// Center); the .mat files do not store it.
const CWRU_12K_FS_HZ: f64 = 12_000.0;
/// IMS snapshots: 20 kHz (NASA IMS bearing data readme); not stored.
const IMS_FS_HZ: f64 = 20_000.0;
/// MFPT files store `bearing.sr` = 48828 Hz.
const MFPT_FS_HZ: f64 = 48_828.0;

fn realdata() -> Option<PathBuf> {
    let root = realdata::realdata_dir();
    if root.join("manifest.csv").is_file() {
        Some(root)
    } else {
        println!("skipped: real data not found at {}", root.display());
        None
    }
}

struct Row {
    converted: PathBuf,
    raw: PathBuf,
    variable: String,
    fs_hz: f64,
    n_samples: usize,
}

fn manifest(root: &Path) -> Vec<Row> {
    let mut reader = csv::Reader::from_path(root.join("manifest.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (c, r, v, f, n) = (
        col("converted"),
        col("raw"),
        col("variable"),
        col("fs_hz"),
        col("n_samples"),
    );
    reader
        .records()
        .map(|rec| rec.unwrap())
        .filter(|rec| rec[c].ends_with(".wav"))
        .map(|rec| Row {
            converted: root.join(&rec[c]),
            raw: root.join(&rec[r]),
            variable: rec[v].to_string(),
            fs_hz: rec[f].parse().unwrap(),
            n_samples: rec[n].parse().unwrap(),
        })
        .collect()
}

fn as_f32(samples: &[f64]) -> Vec<f32> {
    samples.iter().map(|&x| x as f32).collect()
}

#[test]
fn converted_wavs_match_the_manifest_and_raw_mats_match_them() {
    let Some(root) = realdata() else { return };
    let rows = manifest(&root);
    assert_eq!(rows.len(), 28, "manifest rows with a WAV");
    let mut mats = 0;
    for row in &rows {
        let wav = read_recording(&row.converted, &ReadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(wav.fs_hz, row.fs_hz, "{}", row.converted.display());
        assert_eq!(
            wav.samples.len(),
            row.n_samples,
            "{}",
            row.converted.display()
        );
        // Physical units (g): several files exceed 1, nothing is clipped.
        if row.raw.extension().is_none_or(|e| e != "mat") {
            continue;
        }
        mats += 1;
        let (var, fs_hz) = if row.variable.ends_with("_DE_time") {
            (row.variable.clone(), Some(CWRU_12K_FS_HZ))
        } else {
            assert_eq!(row.variable, "bearing.gs");
            (row.variable.clone(), None) // the file stores bearing.sr
        };
        let opts = ReadOptions {
            var: Some(var.clone()),
            fs_hz,
            ..ReadOptions::default()
        };
        let mat = read_recording(&row.raw, &opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(mat.channel, var);
        assert_eq!(mat.fs_hz, row.fs_hz, "{}", row.raw.display());
        assert_eq!(
            as_f32(&mat.samples),
            as_f32(&wav.samples),
            "{}",
            row.raw.display()
        );
        if fs_hz.is_none() {
            assert_eq!(mat.fs_hz, MFPT_FS_HZ);
        } else {
            // CWRU: the default variable is the single *_DE_time vector,
            // and without --fs-hz the reader refuses to guess.
            let default = ReadOptions {
                fs_hz,
                ..ReadOptions::default()
            };
            assert_eq!(read_recording(&row.raw, &default).unwrap().channel, var);
            let err = read_recording(&row.raw, &ReadOptions::default()).unwrap_err();
            assert!(
                matches!(err, RecordingError::MissingSampleRate { .. }),
                "{err}"
            );
        }
    }
    assert_eq!(mats, 20, "14 CWRU + 6 MFPT MAT-files");
}

#[test]
fn max_abs_sample_exceeds_one_somewhere() {
    let Some(root) = realdata() else { return };
    let peak = manifest(&root)
        .iter()
        .map(|row| {
            let r = read_recording(&row.converted, &ReadOptions::default()).unwrap();
            r.samples.iter().fold(0.0f64, |m, s| m.max(s.abs()))
        })
        .fold(0.0f64, f64::max);
    assert!(
        peak > 1.0,
        "peak |x| = {peak} g: the set is known to exceed 1 g"
    );
}

#[test]
fn ims_ascii_snapshot_reads_as_eight_channels() {
    let Some(root) = realdata() else { return };
    let rows = manifest(&root);
    let ims: Vec<&Row> = rows
        .iter()
        .filter(|r| r.variable.starts_with("column "))
        .collect();
    assert_eq!(ims.len(), 8);
    let raws: BTreeSet<&PathBuf> = ims.iter().map(|r| &r.raw).collect();
    assert_eq!(raws.len(), 1);
    // The snapshot is named by its timestamp (no extension we know): the
    // reader recognises it as text by its content.
    let link = ims[0].raw.clone();
    let channels = list_channels(&link, &ReadOptions::default()).unwrap();
    assert_eq!(channels, ["0", "1", "2", "3", "4", "5", "6", "7"]);
    for row in ims {
        let column: usize = row.variable["column ".len()..].parse().unwrap();
        let opts = ReadOptions {
            channel: Some(ChannelSelector::Index(column - 1)),
            fs_hz: Some(IMS_FS_HZ),
            ..ReadOptions::default()
        };
        let r = read_recording(&link, &opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.fs_hz, row.fs_hz);
        assert_eq!(r.samples.len(), row.n_samples);
        let wav = read_recording(&row.converted, &ReadOptions::default()).unwrap();
        assert_eq!(as_f32(&r.samples), as_f32(&wav.samples), "column {column}");
    }
    let err = read_recording(&link, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(err, RecordingError::MissingSampleRate { .. }),
        "{err}"
    );
}

#[test]
fn sqv_speed_profile_is_refused_as_non_uniform_but_raw_columns_read() {
    let Some(root) = realdata() else { return };
    // One tacho point per revolution: time_s is not uniformly sampled.
    let converted = root.join("converted/sqv/SQV_REC3642_tacho_speed_profile.csv");
    let opts = ReadOptions {
        channel: Some(ChannelSelector::Name("rpm".into())),
        ..ReadOptions::default()
    };
    let err = read_recording(&converted, &opts).unwrap_err();
    assert!(
        matches!(err, RecordingError::NonUniformTime { .. }),
        "{err}"
    );
    assert_eq!(
        list_channels(&converted, &ReadOptions::default()).unwrap(),
        ["rpm"]
    );
    // The raw single-column files (no header, `%.18e` numbers) read as
    // sequences once a nominal rate is given.
    let per_point = ReadOptions {
        fs_hz: Some(1.0),
        ..ReadOptions::default()
    };
    let time = read_recording(&root.join("raw/sqv_sliu7102/time.csv"), &per_point).unwrap();
    let speed = read_recording(&root.join("raw/sqv_sliu7102/speed.csv"), &per_point).unwrap();
    assert_eq!(time.samples.len(), 489);
    assert_eq!(speed.samples.len(), 489);
    // First lines of the files, exactly as printed there.
    assert_eq!(
        time.samples[0],
        "2.316210937500000178e+00".parse::<f64>().unwrap()
    );
    assert_eq!(
        speed.samples[0],
        "2.075675675675675791e+02".parse::<f64>().unwrap()
    );
    assert!(time.samples.windows(2).all(|w| w[1] > w[0]));
}
