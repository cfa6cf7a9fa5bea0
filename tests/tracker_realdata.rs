//! Real constant-speed recordings (CWRU, MFPT in `../shared/realdata`): the
//! estimate must be within 1 % of each file's stated rpm where the fault
//! line is clearly visible (README "env" ≥ 20). Skipped when absent.

use std::path::Path;

use axlebox::bearing::Preset;
use axlebox::io::{read_recording, ReadOptions};
use axlebox::tracker::{track, RowFlag, TrackerOptions};

/// The contract: within 1 % of the stated rpm.
const MAX_REL_ERROR: f64 = 0.01;
/// A constant-speed record with a clear fault line must be tracked
/// confidently over most of its length.
const MIN_CONFIDENT: f64 = 0.8;

/// (file under converted/, bearing, stated rpm): README env ≥ 20.
const FILES: &[(&str, Preset, f64)] = &[
    (
        "cwru/12k_Drive_End_IR007_0_105_DE.wav",
        Preset::Skf6205,
        1797.0,
    ),
    (
        "cwru/12k_Drive_End_IR014_0_169_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "cwru/12k_Drive_End_IR021_0_209_DE.wav",
        Preset::Skf6205,
        1797.0,
    ),
    (
        "cwru/12k_Drive_End_IR021_1_210_DE.wav",
        Preset::Skf6205,
        1774.0,
    ),
    (
        "cwru/12k_Drive_End_OR007@12_0_156_DE.wav",
        Preset::Skf6205,
        1797.0,
    ),
    (
        "cwru/12k_Drive_End_OR007@3_0_144_DE.wav",
        Preset::Skf6205,
        1797.0,
    ),
    (
        "cwru/12k_Drive_End_OR007@6_0_130_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "cwru/12k_Drive_End_OR021@6_0_234_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "cwru/12k_Drive_End_OR021@6_1_235_DE.wav",
        Preset::Skf6205,
        1771.0,
    ),
    ("mfpt/InnerRaceFault_vload_1.wav", Preset::NiceMfpt, 1500.0),
    ("mfpt/InnerRaceFault_vload_5.wav", Preset::NiceMfpt, 1500.0),
    ("mfpt/InnerRaceFault_vload_7.wav", Preset::NiceMfpt, 1500.0),
    ("mfpt/OuterRaceFault_vload_1.wav", Preset::NiceMfpt, 1500.0),
    ("mfpt/OuterRaceFault_vload_5.wav", Preset::NiceMfpt, 1500.0),
    ("mfpt/OuterRaceFault_vload_7.wav", Preset::NiceMfpt, 1500.0),
];

/// The others (README env < 20 for every fault order, or healthy): tracked
/// and reported, not gated.
const UNGATED: &[(&str, Preset, f64)] = &[
    (
        "cwru/12k_Drive_End_B007_0_118_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "cwru/12k_Drive_End_B014_0_185_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "cwru/12k_Drive_End_B021_0_222_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "cwru/12k_Drive_End_B021_1_223_DE.wav",
        Preset::Skf6205,
        1774.0,
    ),
    (
        "cwru/12k_Drive_End_OR014@6_0_197_DE.wav",
        Preset::Skf6205,
        1796.0,
    ),
    (
        "ims/2003.10.22.12.06.24_ch1.wav",
        Preset::RexnordZa2115,
        2000.0,
    ),
    (
        "ims/2003.10.22.12.06.24_ch3.wav",
        Preset::RexnordZa2115,
        2000.0,
    ),
    (
        "ims/2003.10.22.12.06.24_ch5.wav",
        Preset::RexnordZa2115,
        2000.0,
    ),
    (
        "ims/2003.10.22.12.06.24_ch7.wav",
        Preset::RexnordZa2115,
        2000.0,
    ),
];

/// (median of confident rows, confident fraction, family).
fn estimate(dir: &Path, file: &str, preset: Preset) -> (f64, f64, String) {
    let rec = read_recording(&dir.join(file), &ReadOptions::default()).expect("readable");
    let orders = preset.geometry().orders();
    let t = track(&rec.samples, rec.fs_hz, &orders, &TrackerOptions::default()).expect("track");
    let mut conf: Vec<f64> = t
        .speed_rpm
        .iter()
        .zip(&t.flags)
        .filter(|(_, f)| **f == RowFlag::Confident)
        .map(|(w, _)| *w)
        .collect();
    conf.sort_by(f64::total_cmp);
    let median = conf.get(conf.len() / 2).copied().unwrap_or(f64::NAN);
    (
        median,
        t.confident_fraction(),
        format!("{:?}", t.diagnostics.dominant_family),
    )
}

#[test]
fn constant_speed_recordings_within_one_percent() {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/realdata/converted"
    ));
    if !dir.exists() {
        println!("skipped: {} is absent", dir.display());
        return;
    }
    let mut failures = Vec::new();
    println!("| file | stated rpm | estimated rpm | error % | confident % | family | gated |");
    for (list, gated) in [(FILES, true), (UNGATED, false)] {
        for &(file, preset, rpm) in list {
            let (est, confident, family) = estimate(dir, file, preset);
            let err = (est - rpm) / rpm;
            println!(
                "| {file} | {rpm} | {est:.1} | {:+.3} | {:.0} | {family} | {} |",
                100.0 * err,
                100.0 * confident,
                if gated { "yes" } else { "no" }
            );
            if gated && !(err.abs() <= MAX_REL_ERROR && confident >= MIN_CONFIDENT) {
                failures.push(file);
            }
        }
    }
    assert!(
        failures.is_empty(),
        "outside 1 % or not confident: {failures:?}"
    );
}
