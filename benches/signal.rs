//! End-to-end order analysis of a 60 s record at 51.2 kHz (the paper's
//! Sec. 4 rig rate and length), under the Sec. 4.2 outer-fault quartic:
//! kurtogram, band-pass, squared envelope, computed order tracking,
//! peaks and verdict. Target: under 2 s on one core.

use axlebox::analysis::{analyze, AnalysisOptions};
use axlebox::bearing::Preset;
use axlebox::signal::OrderMethod;
use axlebox::speed::SpeedSpec;
use axlebox::synth::{synthesize, ImpulseTrain, NoiseLevel, SynthSpec};
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let fs_hz = 51_200.0;
    let duration_s = 60.0;
    let speed = SpeedSpec::paper_outer_quartic().build(duration_s).unwrap();
    let orders = Preset::CrhAxlebox.geometry().orders();
    let spec = SynthSpec {
        fs_hz,
        duration_s,
        impulses: vec![ImpulseTrain {
            order: orders.bpfo,
            slip_fraction: 0.01,
            resonance_hz: 15_000.0,
            damping_ratio: 0.05,
            amplitude: 1.0,
            speed_exponent: 2.0,
            reference_rpm: 1500.0,
            modulation: None,
        }],
        shaft_harmonics: Vec::new(),
        noise: NoiseLevel::SnrDb { snr_db: 0.0 },
        seed: 1,
    };
    let x = synthesize(&spec, &speed).unwrap().samples;
    let mut group = c.benchmark_group("analyze_60s_51k2");
    group.sample_size(10);
    for (name, method) in [
        ("cot", OrderMethod::ComputedOrderTracking),
        ("angle_time", OrderMethod::AngleTime),
    ] {
        let mut opts = AnalysisOptions::default();
        opts.signal.method = method;
        group.bench_function(name, |b| {
            b.iter(|| analyze(&x, fs_hz, &speed, &orders, &opts).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
