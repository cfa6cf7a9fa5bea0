//! Tracking time of a 60 s record at 51.2 kHz (the paper's Sec. 4.2 record
//! length and rig rate) on one core: the contract is under 1 s.

use axlebox::bearing::Preset;
use axlebox::speed::{Polynomial, SpeedProfile};
use axlebox::synth::{synthesize, ImpulseTrain, NoiseLevel, ShaftHarmonic, SynthSpec};
use axlebox::tracker::{track, TrackerOptions};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let orders = Preset::CrhAxlebox.geometry().orders();
    let profile = SpeedProfile::Polynomial(
        Polynomial::new(vec![-0.002, 0.2535, -11.7572, 232.4658, -2.0618e-4], 60.0).unwrap(),
    );
    let spec = SynthSpec {
        fs_hz: 51_200.0,
        duration_s: 60.0,
        impulses: vec![ImpulseTrain {
            order: orders.bpfo,
            slip_fraction: 0.01,
            resonance_hz: 15_000.0,
            damping_ratio: 0.05,
            amplitude: 1.0,
            speed_exponent: 1.0,
            reference_rpm: 1650.0,
            modulation: None,
        }],
        shaft_harmonics: vec![ShaftHarmonic {
            order: 1.0,
            amplitude: 0.05,
            phase_rad: 0.0,
        }],
        noise: NoiseLevel::SnrDb { snr_db: 0.0 },
        seed: 9,
    };
    let x = synthesize(&spec, &profile).unwrap().samples;
    let opts = TrackerOptions {
        fit_degree: Some(4),
        ..TrackerOptions::default()
    };
    let mut group = c.benchmark_group("tracker");
    group.sample_size(10);
    group.bench_function("track 60 s at 51.2 kHz", |b| {
        b.iter(|| track(&x, 51_200.0, &orders, &opts).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
