//! Per-step overhead of the integrators on a cheap 24-dimensional linear
//! system (12 uncoupled damped oscillators, the bearing model's shape
//! without its ~100 ns right-hand side). Throughput is reported per step.

use std::hint::black_box;

use axlebox::solver::{integrate_sampled, Method, OdeSystem, DEFAULT_RK4_STEP_S};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

/// Twelve damped oscillators, 1–12 kHz, ζ = 0.02: state [x₀…x₁₁, v₀…v₁₁].
struct Linear24 {
    omega2: [f64; 12],
    damping: [f64; 12],
}

impl Linear24 {
    fn new() -> Self {
        let mut omega2 = [0.0; 12];
        let mut damping = [0.0; 12];
        for i in 0..12 {
            let w = std::f64::consts::TAU * 1000.0 * (i + 1) as f64;
            omega2[i] = w * w;
            damping[i] = 2.0 * 0.02 * w;
        }
        Linear24 { omega2, damping }
    }
}

impl OdeSystem<24> for Linear24 {
    // Kept out of line like the real model's large right-hand side, so the
    // integrator is measured around a call, not fused into it.
    #[inline(never)]
    fn rhs(&self, _t_s: f64, y: &[f64; 24], dydt: &mut [f64; 24]) {
        for i in 0..12 {
            dydt[i] = y[12 + i];
            dydt[12 + i] = -self.omega2[i] * y[i] - self.damping[i] * y[12 + i];
        }
    }
}

fn y0() -> [f64; 24] {
    let mut y = [0.0; 24];
    for (i, v) in y.iter_mut().take(12).enumerate() {
        *v = 1e-6 * (i + 1) as f64;
    }
    y
}

/// Steps per RK4 iteration: 10 ms at 512 kHz.
const RK4_STEPS: u64 = 5120;

fn rk4(c: &mut Criterion) {
    let sys = Linear24::new();
    let mut g = c.benchmark_group("rk4_24dim");
    g.throughput(Throughput::Elements(RK4_STEPS));
    for (name, fs_hz) in [("every_step_512k", 512_000.0), ("hermite_51k2", 51_200.0)] {
        let n = (RK4_STEPS as f64 * fs_hz / 512_000.0) as usize + 1;
        g.bench_function(name, |b| {
            b.iter(|| {
                integrate_sampled(&sys, &Method::default(), y0(), 0.0, fs_hz, n, |s| {
                    black_box(s.y[0]);
                    Ok::<(), ()>(())
                })
                .unwrap()
            })
        });
    }
    // The right-hand side alone, as often as RK4 calls it: the difference to
    // the above is the integrator's own per-step cost.
    g.bench_function("rhs_only_4_per_step", |b| {
        let y = y0();
        let mut f = [0.0; 24];
        b.iter(|| {
            for j in 0..4 * RK4_STEPS {
                sys.rhs(j as f64 * DEFAULT_RK4_STEP_S, black_box(&y), &mut f);
                black_box(&f);
            }
        })
    });
    g.finish();
}

fn dopri5(c: &mut Criterion) {
    let sys = Linear24::new();
    let method = Method::dormand_prince(1e-8, 1e-14);
    let fs_hz = 51_200.0;
    let n = 513; // 10 ms
    let run = || {
        integrate_sampled(&sys, &method, y0(), 0.0, fs_hz, n, |s| {
            black_box(s.y[0]);
            Ok::<(), ()>(())
        })
        .unwrap()
    };
    let stats = run();
    eprintln!("dopri5 bench run: {stats:?}");
    let mut g = c.benchmark_group("dopri5_24dim");
    g.throughput(Throughput::Elements(stats.steps + stats.rejected));
    g.bench_function("dense_51k2", |b| b.iter(run));
    g.bench_function("rhs_only_evals", |b| {
        let y = y0();
        let mut f = [0.0; 24];
        b.iter(|| {
            for j in 0..stats.rhs_evals {
                sys.rhs(j as f64 * 1e-9, black_box(&y), &mut f);
                black_box(&f);
            }
        })
    });
    g.finish();
}

criterion_group!(benches, rk4, dopri5);
criterion_main!(benches);
