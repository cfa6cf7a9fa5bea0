//! Real constant-speed recordings (CWRU, MFPT, IMS in `../shared/realdata`):
//! the estimate must be within 1 % of each file's rpm where the fault line
//! is clearly visible (README "env" ≥ 20). Skipped when the data is absent.
//!
//! Speed range: 60–3000 rpm, i.e. up to about twice these rigs' motor speeds
//! (a user knows that much). With the default 6000 rpm ceiling two MFPT
//! inner-race records come out with no confident row (flagged, not wrong)
//! and CWRU OR007@3 with 49 % (docs/validation_speed.md).
//!
//! MFPT's 1500 rpm is nominal ("25 Hz input shaft"); the records' own shaft
//! line sits at 24.7–24.9 Hz. MFPT files are therefore checked against that
//! line, measured here independently (peak of the raw spectrum within ±3 %
//! of 25 Hz), and their error against the nominal value is reported too.

#[path = "../../examples/validate_realdata/realdata.rs"]
mod realdata;

use std::path::Path;

use axlebox::bearing::Preset;
use axlebox::io::{read_recording, ReadOptions};
use axlebox::tracker::{track, RowFlag, TrackerOptions};
use realfft::RealFftPlanner;

/// The contract: within 1 % of the reference rpm.
const MAX_REL_ERROR: f64 = 0.01;
/// The estimate must rest on confident rows over at least half the record
/// (the 3 s MFPT records at 200 lb reach 63–64 %).
const MIN_CONFIDENT: f64 = 0.5;
/// Ceiling of the speed search, rpm (see the module docs).
const MAX_RPM: f64 = 3000.0;

/// Which reference a file is checked against.
#[derive(Clone, Copy, PartialEq)]
enum Reference {
    /// The rpm stored in the file (CWRU: recorded with the data).
    Stated,
    /// The raw spectrum's shaft line near the nominal rpm (MFPT).
    ShaftLine,
}

/// (file under converted/, bearing, stated rpm, reference): README env ≥ 20.
const GATED: &[(&str, Preset, f64, Reference)] = &[
    (
        "cwru/12k_Drive_End_IR007_0_105_DE.wav",
        Preset::Skf6205,
        1797.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_IR014_0_169_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_IR021_0_209_DE.wav",
        Preset::Skf6205,
        1797.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_IR021_1_210_DE.wav",
        Preset::Skf6205,
        1774.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_OR007@12_0_156_DE.wav",
        Preset::Skf6205,
        1797.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_OR007@3_0_144_DE.wav",
        Preset::Skf6205,
        1797.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_OR007@6_0_130_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_OR021@6_0_234_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_OR021@6_1_235_DE.wav",
        Preset::Skf6205,
        1771.0,
        Reference::Stated,
    ),
    (
        "mfpt/InnerRaceFault_vload_1.wav",
        Preset::NiceMfpt,
        1500.0,
        Reference::ShaftLine,
    ),
    (
        "mfpt/InnerRaceFault_vload_5.wav",
        Preset::NiceMfpt,
        1500.0,
        Reference::ShaftLine,
    ),
    (
        "mfpt/InnerRaceFault_vload_7.wav",
        Preset::NiceMfpt,
        1500.0,
        Reference::ShaftLine,
    ),
    (
        "mfpt/OuterRaceFault_vload_1.wav",
        Preset::NiceMfpt,
        1500.0,
        Reference::ShaftLine,
    ),
    (
        "mfpt/OuterRaceFault_vload_5.wav",
        Preset::NiceMfpt,
        1500.0,
        Reference::ShaftLine,
    ),
    (
        "mfpt/OuterRaceFault_vload_7.wav",
        Preset::NiceMfpt,
        1500.0,
        Reference::ShaftLine,
    ),
];

/// The others (README env < 20 for every fault order, or healthy): tracked
/// and reported, not gated.
const UNGATED: &[(&str, Preset, f64, Reference)] = &[
    (
        "cwru/12k_Drive_End_B007_0_118_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_B014_0_185_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_B021_0_222_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_B021_1_223_DE.wav",
        Preset::Skf6205,
        1774.0,
        Reference::Stated,
    ),
    (
        "cwru/12k_Drive_End_OR014@6_0_197_DE.wav",
        Preset::Skf6205,
        1796.0,
        Reference::Stated,
    ),
    (
        "ims/2003.10.22.12.06.24_ch1.wav",
        Preset::RexnordZa2115,
        2000.0,
        Reference::Stated,
    ),
    (
        "ims/2003.10.22.12.06.24_ch3.wav",
        Preset::RexnordZa2115,
        2000.0,
        Reference::Stated,
    ),
    (
        "ims/2003.10.22.12.06.24_ch5.wav",
        Preset::RexnordZa2115,
        2000.0,
        Reference::Stated,
    ),
    (
        "ims/2003.10.22.12.06.24_ch7.wav",
        Preset::RexnordZa2115,
        2000.0,
        Reference::Stated,
    ),
];

/// Shaft line of the raw spectrum (Hann, 8× zero padding) within ±3 % of
/// `nominal_rpm`, rpm.
fn shaft_line_rpm(x: &[f64], fs_hz: f64, nominal_rpm: f64) -> f64 {
    let n = x.len();
    let pad = 8 * n;
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            (v - mean) * (0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos())
        })
        .collect();
    buf.resize(pad, 0.0);
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(pad);
    let mut spec = fft.make_output_vec();
    fft.process(&mut buf, &mut spec).unwrap();
    let df = fs_hz / pad as f64;
    let f0 = nominal_rpm / 60.0;
    let (lo, hi) = ((0.97 * f0 / df) as usize, (1.03 * f0 / df) as usize);
    let k = (lo..=hi)
        .max_by(|&a, &b| spec[a].norm().total_cmp(&spec[b].norm()))
        .unwrap();
    k as f64 * df * 60.0
}

#[test]
fn constant_speed_recordings_within_one_percent() {
    let root = realdata::realdata_dir();
    let dir: &Path = &root.join("converted");
    if !dir.exists() {
        println!("skipped: {} is absent", dir.display());
        return;
    }
    let opts = TrackerOptions {
        max_rpm: MAX_RPM,
        ..TrackerOptions::default()
    };
    let mut failures = Vec::new();
    println!("| file | stated rpm | reference rpm | estimated rpm | error vs reference % | error vs stated % | confident % | family | scale margin z (rival) | shaft evidence | gated |");
    for (list, gated) in [(GATED, true), (UNGATED, false)] {
        for &(file, preset, stated, reference) in list {
            let rec = read_recording(&dir.join(file), &ReadOptions::default()).expect("readable");
            let t =
                track(&rec.samples, rec.fs_hz, &preset.geometry().orders(), &opts).expect("track");
            let mut conf: Vec<f64> = t
                .speed_rpm
                .iter()
                .zip(&t.flags)
                .filter(|(_, f)| **f == RowFlag::Confident)
                .map(|(w, _)| *w)
                .collect();
            conf.sort_by(f64::total_cmp);
            let est = conf.get(conf.len() / 2).copied().unwrap_or(f64::NAN);
            let reference_rpm = match reference {
                Reference::Stated => stated,
                Reference::ShaftLine => shaft_line_rpm(&rec.samples, rec.fs_hz, stated),
            };
            let err = (est - reference_rpm) / reference_rpm;
            let confident = t.confident_fraction();
            println!(
                "| {file} | {stated} | {reference_rpm:.1} | {est:.1} | {:+.3} | {:+.3} | {:.0} | {:?} | {} | {:.2} | {} |",
                100.0 * err,
                100.0 * (est - stated) / stated,
                100.0 * confident,
                t.diagnostics.dominant_family,
                t.diagnostics
                    .scale_rival
                    .map_or("—".to_string(), |r| format!("{:.2} ({:?})", r.margin_z, r.family)),
                t.diagnostics.shaft_evidence,
                if gated { "yes" } else { "no" }
            );
            if !gated {
                continue;
            }
            if !(err.abs() <= MAX_REL_ERROR && confident >= MIN_CONFIDENT) {
                failures.push(file);
            }
        }
    }
    assert!(
        failures.is_empty(),
        "outside 1 % or not confident: {failures:?}"
    );
}
