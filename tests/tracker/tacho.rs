//! Tacho edge detection with hysteresis on a noisy synthetic pulse train.

use axlebox::speed::{SpeedProfile, Tabulated};
use axlebox::tracker::tacho_speed;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Edge timing error from 0.05 V noise on a 5 V edge of slope ~0.8 V per
/// sample is σ ≈ 0.06 sample per edge; intervals are ≥ 256 samples (3000
/// rpm, 4 pulses/rev at 51.2 kHz), so an interval's relative error has
/// σ ≈ 3.5e-4 and the worst of ~500 intervals stays below ~4σ.
const REL_TOL: f64 = 2e-3;

#[test]
fn noisy_pulse_train_gives_the_speed() {
    let fs = 51_200.0;
    let duration = 4.0;
    let ppr = 4.0;
    let profile =
        SpeedProfile::Tabulated(Tabulated::new(vec![0.0, duration], vec![600.0, 3000.0]).unwrap());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let n = (duration * fs) as usize;
    // 5 V pulses, 30 % duty, on a 1 V offset, with 0.05 V Gaussian noise.
    // Edges are smooth steps (logistic, ~1.5 samples wide) centred on the
    // exact pulse angle, so the true edge times are not quantised to samples.
    let logistic = |v: f64| 1.0 / (1.0 + (-v).exp());
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let p = profile.revolutions(t) * ppr;
            let u = p.fract();
            let rising = if u < 0.65 { u } else { u - 1.0 };
            let width = 1.5 * profile.speed_rpm(t) / 60.0 * ppr / fs;
            let level = 5.0 * logistic(rising / width) * logistic((0.3 - rising) / width);
            let u1 = (rng.next_u64() as f64 + 1.0) / (u64::MAX as f64 + 2.0);
            let u2 = rng.next_u64() as f64 / u64::MAX as f64;
            1.0 + level + 0.05 * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
        .collect();
    let tacho = tacho_speed(&x, fs, ppr).unwrap();
    let revs = profile.revolutions(duration) * ppr;
    // Every pulse found once (the first starts at t = 0, so it has no rising edge).
    assert!(
        (tacho.edges_s.len() as f64 - revs.floor()).abs() <= 1.0,
        "{} edges for {revs:.1} pulses",
        tacho.edges_s.len()
    );
    for w in tacho.edges_s.windows(2) {
        let pulses = profile.revolutions(w[1]) * ppr - profile.revolutions(w[0]) * ppr;
        let mean_rpm = pulses / ppr / (w[1] - w[0]) * 60.0;
        let got = 60.0 / (ppr * (w[1] - w[0]));
        assert!(
            ((got - mean_rpm) / mean_rpm).abs() < REL_TOL,
            "interval at {:.4} s: {got} vs {mean_rpm}",
            w[0]
        );
    }
    // Midpoint speeds of a linear ramp equal the interval means.
    for (&t, &w) in tacho.time_s.iter().zip(&tacho.speed_rpm) {
        let truth = profile.speed_rpm(t);
        assert!(
            ((w - truth) / truth).abs() < REL_TOL,
            "t {t}: {w} vs {truth}"
        );
    }
}
