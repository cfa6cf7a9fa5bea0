//! The tracker must not invent a confident curve: pure noise, and a speed
//! outside the given range, produce warnings and low confidence.

use crate::common::{z_quantiles, Recipe, FS_HZ};
use axlebox::bearing::Preset;
use axlebox::speed::SpeedProfile;
use axlebox::tracker::{track, RowFlag, TrackerOptions};
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// At most this fraction of a pure-noise record may come out confident:
/// the confidence threshold sits above the ridge z-scores noise reaches.
const NOISE_MAX_CONFIDENT: f64 = 0.05;
/// At most this fraction of an out-of-range record may be confident.
const OUT_OF_RANGE_MAX_CONFIDENT: f64 = 0.2;

fn gaussian_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u1 = (rng.next_u64() as f64 + 1.0) / (u64::MAX as f64 + 2.0);
            let u2 = rng.next_u64() as f64 / u64::MAX as f64;
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
        .collect()
}

#[test]
fn pure_noise_gives_a_warning_and_low_confidence() {
    let orders = Preset::CrhAxlebox.geometry().orders();
    for seed in [11, 12] {
        let x = gaussian_noise((10.0 * FS_HZ) as usize, seed);
        let t = track(&x, FS_HZ, &orders, &TrackerOptions::default()).unwrap();
        let mean_conf = t.confidence.iter().sum::<f64>() / t.confidence.len() as f64;
        println!(
            "noise seed {seed}: confident {:.1} %, mean confidence {mean_conf:.3}, {}, warnings {:?}",
            100.0 * t.confident_fraction(),
            z_quantiles(&t.diagnostics.ridge_z),
            t.warnings
        );
        assert!(t.confident_fraction() <= NOISE_MAX_CONFIDENT);
        assert!(!t.warnings.is_empty(), "pure noise must warn");
    }
}

#[test]
fn speed_above_the_range_is_flagged() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let r = Recipe::new(SpeedProfile::Constant { speed_rpm: 2500.0 }, 8.0, o.bpfo);
    let opts = TrackerOptions {
        max_rpm: 1500.0,
        ..TrackerOptions::default()
    };
    let t = track(&r.samples(), FS_HZ, &o, &opts).unwrap();
    let above = t
        .flags
        .iter()
        .filter(|f| **f == RowFlag::AboveRange)
        .count();
    println!(
        "above range: confident {:.1} %, above-range rows {above}, {}, warnings {:?}",
        100.0 * t.confident_fraction(),
        z_quantiles(&t.diagnostics.ridge_z),
        t.warnings
    );
    assert!(t.confident_fraction() <= OUT_OF_RANGE_MAX_CONFIDENT);
    assert!(
        t.warnings.iter().any(|w| w.contains("`max_rpm`")),
        "{:?}",
        t.warnings
    );
}

#[test]
fn speed_below_the_range_is_flagged() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let r = Recipe::new(SpeedProfile::Constant { speed_rpm: 700.0 }, 8.0, o.bpfo);
    let opts = TrackerOptions {
        min_rpm: 1000.0,
        ..TrackerOptions::default()
    };
    let t = track(&r.samples(), FS_HZ, &o, &opts).unwrap();
    println!(
        "below range: confident {:.1} %, {}, warnings {:?}",
        100.0 * t.confident_fraction(),
        z_quantiles(&t.diagnostics.ridge_z),
        t.warnings
    );
    assert!(t.confident_fraction() <= OUT_OF_RANGE_MAX_CONFIDENT);
    assert!(
        t.warnings.iter().any(|w| w.contains("`min_rpm`")),
        "{:?}",
        t.warnings
    );
}
