//! Tacho edge detection with hysteresis on a noisy synthetic pulse train.

use axlebox::speed::{SpeedProfile, Tabulated};
use axlebox::tracker::tacho_speed;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Edge timing error from noise σ = 0.05 on edges a few samples long is
/// ~0.2 sample (4 µs at 51.2 kHz) against intervals ≥ 2.5 ms: well under
/// this relative bound on each interval's mean speed.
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
    // 5 V pulses, 30 % duty, first-order edges (time constant 2 samples),
    // 0.25 V Gaussian noise and a 1 V offset.
    let mut y = 0.0;
    let alpha = 1.0 - (-0.5f64).exp();
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let rev = profile.revolutions(i as f64 / fs) * ppr;
            let target = if rev.fract() < 0.3 { 5.0 } else { 0.0 };
            y += alpha * (target - y);
            let u1 = (rng.next_u64() as f64 + 1.0) / (u64::MAX as f64 + 2.0);
            let u2 = rng.next_u64() as f64 / u64::MAX as f64;
            1.0 + y + 0.25 * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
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
