//! The band-pass design, its zero-delay application and the analytic
//! signal against SciPy (`reference_data/golden/signal/make_golden.py`).

use std::path::PathBuf;

use axlebox::signal::analytic::analytic_signal;
use axlebox::signal::fft::Planner;
use axlebox::signal::fir::BandPass;

/// Same formulas in double precision; only summation order differs, so
/// agreement is at rounding level relative to the data's scale.
const TAP_TOL: f64 = 1e-14;
const OUTPUT_TOL: f64 = 1e-12;
const ANALYTIC_TOL: f64 = 1e-12;

fn golden(name: &str) -> Vec<Vec<f64>> {
    let path: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "reference_data/golden/signal",
        name,
    ]
    .iter()
    .collect();
    let mut r = csv::Reader::from_path(&path).unwrap();
    r.records()
        .map(|rec| rec.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn firwin_taps_match_scipy() {
    let expected: Vec<f64> = golden("bandpass_taps.csv")
        .into_iter()
        .map(|r| r[0])
        .collect();
    let bp = BandPass::with_taps(2_500.0, 4_000.0, 12_000.0, 81).unwrap();
    assert_eq!(bp.taps.len(), expected.len());
    for (i, (a, b)) in bp.taps.iter().zip(&expected).enumerate() {
        assert!((a - b).abs() < TAP_TOL, "tap {i}: {a} vs {b}");
    }
}

#[test]
fn zero_delay_filtering_matches_scipy_convolve_same() {
    let rows = golden("bandpass_output.csv");
    let x: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let bp = BandPass::with_taps(2_500.0, 4_000.0, 12_000.0, 81).unwrap();
    let y = bp.apply(&x, &mut Planner::new());
    for (i, (a, r)) in y.iter().zip(&rows).enumerate() {
        assert!((a - r[1]).abs() < OUTPUT_TOL, "sample {i}: {a} vs {}", r[1]);
    }
}

#[test]
fn analytic_signal_matches_scipy_hilbert() {
    let rows = golden("analytic.csv");
    for length in [255usize, 256] {
        let part: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] as usize == length).collect();
        assert_eq!(part.len(), length);
        let x: Vec<f64> = part.iter().map(|r| r[1]).collect();
        let a = analytic_signal(&x, &mut Planner::new());
        for (i, (z, r)) in a.iter().zip(&part).enumerate() {
            assert!((z.re - r[2]).abs() < ANALYTIC_TOL, "{length}/{i} re");
            assert!((z.im - r[3]).abs() < ANALYTIC_TOL, "{length}/{i} im");
            assert!(
                (z.norm_sqr() - r[4]).abs() < ANALYTIC_TOL,
                "{length}/{i} |.|²"
            );
        }
    }
}
