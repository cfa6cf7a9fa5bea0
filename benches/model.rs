//! Cost of the model's right-hand side: one evaluation, one right-bearing
//! sample derivative and a batch of eight sample derivatives, full and
//! right-bearing (paper and consistent variants, outer fault, mid-profile
//! state), the contact power law against its alternatives, and
//! 0.1 s of the Eq. 25 outer-fault case with a plain RK4 at 1/512000 s
//! (51 200 steps, 204 800 evaluations), and the same 0.1 s through the
//! crate's sampled integration at 512 kHz output, with the cases'
//! Dormand–Prince and with RK4 (what `simulate` does, less the file).

use std::hint::black_box;
use std::path::Path;

use axlebox::bearing::Family;
use axlebox::case::load_case;

use axlebox::model::{
    pow_10_9, pow_10_9_cbrt, pow_10_9_powf, BearingModel, Fault, ModelParams, SampledBearings,
    Variant,
};
use axlebox::solver::{integrate_sampled, Method, OdeSystem, SampleBatch, SAMPLE_BATCH};
use axlebox::speed::{Eq25, Eq25Variant, SpeedProfile};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

/// The paper's sampling rate, Hz (Sec. 3.3): also the RK4 step.
const FS_HZ: f64 = 512_000.0;
/// A time in Eq. 25's oscillating stage, s.
const MID_PROFILE_S: f64 = 3.3;
/// Fault size L0 of Sec. 3.3, m.
const SIZE_M: f64 = 1e-3;

fn model(variant: Variant) -> BearingModel {
    BearingModel::new(
        ModelParams::crh_axlebox(),
        Fault::new(Some(Family::Outer), SIZE_M),
        variant,
        SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal)),
    )
    .expect("preset model")
}

/// Plain classical RK4 (bench-local; the crate's integrators live in `solver`).
fn rk4<S: OdeSystem<24>>(sys: &S, t0: f64, y: &mut [f64; 24], h: f64, steps: usize) {
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; 24], [0.0; 24], [0.0; 24], [0.0; 24]);
    let mut tmp = [0.0; 24];
    for n in 0..steps {
        let t = t0 + n as f64 * h;
        sys.rhs(t, y, &mut k1);
        for i in 0..24 {
            tmp[i] = y[i] + 0.5 * h * k1[i];
        }
        sys.rhs(t + 0.5 * h, &tmp, &mut k2);
        for i in 0..24 {
            tmp[i] = y[i] + 0.5 * h * k2[i];
        }
        sys.rhs(t + 0.5 * h, &tmp, &mut k3);
        for i in 0..24 {
            tmp[i] = y[i] + h * k3[i];
        }
        sys.rhs(t + h, &tmp, &mut k4);
        for i in 0..24 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

fn bench_rhs(c: &mut Criterion) {
    let mut group = c.benchmark_group("rhs");
    group.throughput(Throughput::Elements(1));
    for variant in Variant::BOTH {
        let m = model(variant);
        let mut y = m.equilibrium(MID_PROFILE_S).expect("equilibrium");
        // Move off equilibrium a little so the state is not special.
        rk4(&m, MID_PROFILE_S, &mut y, 1.0 / FS_HZ, 2000);
        let t = MID_PROFILE_S + 2000.0 / FS_HZ;
        let mut dydt = [0.0; 24];
        group.bench_function(format!("{}_outer", variant.name()), |b| {
            b.iter(|| {
                m.rhs(black_box(t), black_box(&y), &mut dydt);
                black_box(&dydt);
            })
        });
        // The per-sample derivative a replication run takes at every output
        // time: the right bearing's accelerations only.
        let right = m.clone().with_sampled_bearings(SampledBearings::RightOnly);
        group.bench_function(format!("{}_outer_sample_right", variant.name()), |b| {
            b.iter(|| {
                right.sample_rhs(black_box(t), black_box(&y), &mut dydt);
                black_box(&dydt);
            })
        });
        // Eight output samples 1/512000 s apart, as the sample loop hands
        // them over between step ends: per batch, so divide by eight.
        let mut batch = SampleBatch::new();
        let mut y_i = y;
        for i in 0..SAMPLE_BATCH {
            batch.t_s[i] = t + i as f64 / FS_HZ;
            batch.y[i] = y_i;
            rk4(&m, batch.t_s[i], &mut y_i, 1.0 / FS_HZ, 1);
        }
        batch.len = SAMPLE_BATCH;
        // `full`: every component; `both`: the sensor channels (the
        // default, what `simulate` takes); `right`: a replication run's.
        let full = m.clone().with_sampled_bearings(SampledBearings::Full);
        for (name, sys) in [("full", &full), ("both", &m), ("right", &right)] {
            group.bench_function(format!("{}_outer_batch8_{name}", variant.name()), |b| {
                b.iter(|| {
                    sys.sample_rhs_batch(black_box(&mut batch));
                    black_box(&batch.dydt);
                })
            });
        }
    }
    group.finish();
}

fn bench_power(c: &mut Criterion) {
    // Deflections spanning the paper variant's (~4e-8 m) and the consistent
    // variant's (~1.4e-6 m) load zones.
    let deltas: Vec<f64> = (0..64).map(|i| 1e-9 * 1.1f64.powi(i)).collect();
    let mut group = c.benchmark_group("pow_10_9");
    group.throughput(Throughput::Elements(deltas.len() as u64));
    type Power = fn(f64) -> f64;
    let cases: [(&str, Power); 3] = [
        ("powf", pow_10_9_powf),
        ("cbrt_cbrt", pow_10_9_cbrt),
        ("bits_series", pow_10_9),
    ];
    for (name, f) in cases {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut s = 0.0;
                for &d in black_box(&deltas) {
                    s += f(d);
                }
                black_box(s)
            })
        });
    }
    group.finish();
}

fn bench_integration(c: &mut Criterion) {
    let mut group = c.benchmark_group("eq25_outer_0p1s_rk4");
    group.sample_size(10);
    let steps = (0.1 * FS_HZ) as usize;
    group.throughput(Throughput::Elements(4 * steps as u64));
    for variant in Variant::BOTH {
        let m = model(variant);
        let y0 = m.equilibrium(MID_PROFILE_S).expect("equilibrium");
        group.bench_function(variant.name(), |b| {
            b.iter(|| {
                let mut y = y0;
                rk4(&m, MID_PROFILE_S, &mut y, 1.0 / FS_HZ, steps);
                black_box(y)
            })
        });
    }
    group.finish();
}

/// The integrator of `cases/eq25-outer.toml` (Dormand–Prince, rtol 3e-4),
/// read from the case file so the bench follows it.
fn cases_dormand_prince() -> Method {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/eq25-outer.toml");
    load_case(&path)
        .expect("the shipped case loads")
        .simulation
        .integrator
}

fn bench_sampled(c: &mut Criterion) {
    let mut group = c.benchmark_group("eq25_outer_0p1s_sampled");
    group.sample_size(10);
    let samples = (0.1 * FS_HZ) as usize;
    group.throughput(Throughput::Elements(samples as u64));
    let methods = [
        ("dormand_prince", cases_dormand_prince()),
        ("rk4", Method::rk4(1.0 / FS_HZ)),
    ];
    let m = model(Variant::Paper);
    let y0 = m.equilibrium(MID_PROFILE_S).expect("equilibrium");
    for (name, method) in &methods {
        group.bench_function(*name, |b| {
            b.iter(|| {
                let mut sum = 0.0;
                integrate_sampled(&m, method, y0, MID_PROFILE_S, FS_HZ, samples, |s| {
                    sum += s.dydt[17];
                    Ok::<(), ()>(())
                })
                .expect("integrates");
                black_box(sum)
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    bench_rhs,
    bench_power,
    bench_integration,
    bench_sampled
);
criterion_main!(benches);
