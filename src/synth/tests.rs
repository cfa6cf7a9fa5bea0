use super::*;
use crate::speed::SpeedSpec;

fn outer_train(order: f64, slip: f64) -> ImpulseTrain {
    ImpulseTrain {
        order,
        slip_fraction: slip,
        resonance_hz: 3000.0,
        damping_ratio: 0.05,
        amplitude: 1.0,
        speed_exponent: 0.0,
        reference_rpm: 1000.0,
        modulation: None,
    }
}

fn spec(impulses: Vec<ImpulseTrain>, noise: NoiseLevel, seed: u64) -> SynthSpec {
    SynthSpec {
        fs_hz: 20_000.0,
        duration_s: 2.0,
        impulses,
        shaft_harmonics: vec![ShaftHarmonic {
            order: 1.0,
            amplitude: 0.1,
            phase_rad: 0.0,
        }],
        noise,
        seed,
    }
}

#[test]
fn events_are_locked_to_the_angle_at_the_order() {
    let speed = SpeedSpec::parse("poly:300,600")
        .unwrap()
        .build(2.0)
        .unwrap(); // run-up
    let rec = synthesize(
        &spec(vec![outer_train(3.5848, 0.0)], NoiseLevel::None, 1),
        &speed,
    )
    .unwrap();
    let spacing = std::f64::consts::TAU / 3.5848;
    for w in rec.events.windows(2) {
        assert!((w[1].angle_rad - w[0].angle_rad - spacing).abs() < 1e-9);
        // The event time is where the exact shaft angle reaches the event angle.
        assert!((speed.state(w[1].time_s).angle_rad - w[1].angle_rad).abs() < 1e-9);
    }
    // 2 s of 600→1800 rpm is 40 revolutions: ~143 impacts at 3.58 per rev.
    let expected = speed.revolutions(2.0) * 3.5848;
    assert!(
        (rec.events.len() as f64 - expected).abs() <= 1.0,
        "{}",
        rec.events.len()
    );
}

#[test]
fn slip_spreads_the_spacing_by_the_requested_fraction() {
    let speed = SpeedSpec::parse("const:1800").unwrap().build(2.0).unwrap();
    let rec = synthesize(
        &spec(vec![outer_train(5.0, 0.01)], NoiseLevel::None, 7),
        &speed,
    )
    .unwrap();
    let spacing = std::f64::consts::TAU / 5.0;
    let d: Vec<f64> = rec
        .events
        .windows(2)
        .map(|w| (w[1].angle_rad - w[0].angle_rad) / spacing - 1.0)
        .collect();
    let sd = (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt();
    // ~300 draws: the sample s.d. lies within ±25 % of 0.01 with near certainty.
    assert!((0.0075..0.0125).contains(&sd), "slip s.d. {sd}");
}

#[test]
fn response_is_the_damped_sinusoid() {
    // One impact, no noise: samples equal A e^(−ζωτ) sin(ω_d τ) after the event.
    let speed = SpeedSpec::parse("const:60").unwrap().build(2.0).unwrap(); // 1 rev/s
    let mut s = spec(vec![outer_train(0.6, 0.0)], NoiseLevel::None, 3);
    s.shaft_harmonics.clear();
    let rec = synthesize(&s, &speed).unwrap();
    let e = rec.events[0];
    let (omega, zeta) = (std::f64::consts::TAU * 3000.0, 0.05);
    let omega_d = omega * (1.0f64 - zeta * zeta).sqrt();
    let first = (e.time_s * s.fs_hz).ceil() as usize;
    // A sample time is exact to ~1 ulp of t (2e-16 s near 1.5 s); the
    // response's slope A·ω ≈ 2e4 /s turns that into ~1e-11, and the phasor
    // recurrence adds ~n·ε: 1e-10 bounds both with margin.
    const RESPONSE_TOL: f64 = 1e-10;
    for i in first..first + 400 {
        let tau = i as f64 / s.fs_hz - e.time_s;
        let exact = (-zeta * omega * tau).exp() * (omega_d * tau).sin();
        // Past the cut-off the response is dropped: it is then below the
        // cut-off fraction of the peak.
        let envelope = (-zeta * omega * tau).exp();
        let tol = if envelope > super::render::RESPONSE_CUTOFF {
            RESPONSE_TOL
        } else {
            super::render::RESPONSE_CUTOFF
        };
        assert!(
            (rec.samples[i] - exact).abs() < tol,
            "sample {i} (first {first}): {} vs {exact}",
            rec.samples[i]
        );
    }
}

#[test]
fn snr_sets_the_noise_power_and_seed_reproduces_bits() {
    let speed = SpeedSpec::parse("const:1500").unwrap().build(2.0).unwrap();
    let run = |noise: NoiseLevel, seed: u64| {
        synthesize(&spec(vec![outer_train(3.0, 0.01)], noise, seed), &speed).unwrap()
    };
    let zero_db = NoiseLevel::SnrDb { snr_db: 0.0 };
    let a = run(zero_db, 42);
    let b = run(zero_db, 42);
    assert!(a
        .samples
        .iter()
        .zip(&b.samples)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    let c = run(zero_db, 43);
    assert!(a.samples != c.samples);
    // 0 dB: total power is twice the clean power (within the noise's sampling spread).
    let clean = run(NoiseLevel::None, 42);
    let p = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64;
    let ratio = p(&a.samples) / p(&clean.samples);
    assert!((1.9..2.1).contains(&ratio), "power ratio {ratio}");
}

#[test]
fn gaussian_stream_has_unit_moments() {
    let mut g = GaussianNoise::new(5);
    let n = 200_000;
    let v: Vec<f64> = (0..n).map(|_| g.next_normal()).collect();
    let mean = v.iter().sum::<f64>() / n as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
    // Standard errors: mean 0.0022, variance 0.0032; bounds are ~4.5 s.e.
    assert!(
        mean.abs() < 0.01 && (var - 1.0).abs() < 0.015,
        "{mean} {var}"
    );
}

#[test]
fn invalid_parameters_name_the_field() {
    let speed = SpeedSpec::parse("const:1500").unwrap().build(2.0).unwrap();
    let mut t = outer_train(3.0, 0.01);
    t.resonance_hz = 15_000.0; // above fs/2 = 10 kHz
    let err = synthesize(&spec(vec![t], NoiseLevel::None, 1), &speed)
        .unwrap_err()
        .to_string();
    assert!(err.contains("resonance_hz"), "{err}");
}
