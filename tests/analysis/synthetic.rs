//! Synthetic truth: fault impacts locked to the shaft angle at a known order
//! (1 % random slip), ringing a resonance, amplitude following speed, under
//! a run-up, a run-down and a sinusoidal speed, noise at 0 dB SNR. With the
//! true speed the analysis must find the main line within 0.1 % and name
//! the right family; healthy signals must give `none`.

use axlebox::analysis::{analyze, Analysis, AnalysisOptions};
use axlebox::bearing::Family;
use axlebox::bearing::{CharacteristicOrders, Preset};
use axlebox::signal::OrderMethod;
use axlebox::speed::{Polynomial, Sinusoid, SpeedProfile};
use axlebox::synth::{synthesize, ImpulseTrain, Modulation, NoiseLevel, ShaftHarmonic, SynthSpec};

/// Bound on the main line's order error: 0.1 %, the Eq. 25 cases' bound.
const ORDER_REL_TOL: f64 = 1e-3;

const FS_HZ: f64 = 25_600.0;
const DURATION_S: f64 = 10.0;
/// The paper's axle-box bearing (Table 1): BPFO 7.0803, BPFI 9.9197, BSF 2.8659.
fn orders() -> CharacteristicOrders {
    Preset::CrhAxlebox.geometry().orders()
}

fn run_up() -> SpeedProfile {
    // 600 → 1800 rpm in 10 s.
    SpeedProfile::Polynomial(Polynomial::new(vec![120.0, 600.0], DURATION_S).unwrap())
}

fn run_down() -> SpeedProfile {
    // 1800 → 600 rpm in 10 s.
    SpeedProfile::Polynomial(Polynomial::new(vec![-120.0, 1800.0], DURATION_S).unwrap())
}

fn sinusoidal() -> SpeedProfile {
    // 1200 ± 500 rpm at 0.25 Hz.
    SpeedProfile::Sinusoid(Sinusoid::new(1200.0, 500.0, 0.25, 0.0).unwrap())
}

fn train(order: f64, modulation: Option<Modulation>) -> ImpulseTrain {
    ImpulseTrain {
        order,
        slip_fraction: 0.01,
        resonance_hz: 6_000.0,
        damping_ratio: 0.05,
        amplitude: 1.0,
        speed_exponent: 2.0,
        reference_rpm: 1200.0,
        modulation,
    }
}

fn shaft_harmonics() -> Vec<ShaftHarmonic> {
    [(1.0, 0.6), (2.0, 0.3), (3.0, 0.15)]
        .map(|(order, amplitude)| ShaftHarmonic {
            order,
            amplitude,
            phase_rad: 0.0,
        })
        .to_vec()
}

fn record(impulses: Vec<ImpulseTrain>, speed: &SpeedProfile, seed: u64) -> Vec<f64> {
    let spec = SynthSpec {
        fs_hz: FS_HZ,
        duration_s: DURATION_S,
        impulses,
        shaft_harmonics: shaft_harmonics(),
        noise: NoiseLevel::SnrDb { snr_db: 0.0 },
        seed,
    };
    synthesize(&spec, speed).unwrap().samples
}

fn analysed(samples: &[f64], speed: &SpeedProfile, method: OrderMethod) -> Analysis {
    let mut opts = AnalysisOptions::default();
    opts.signal.method = method;
    analyze(samples, FS_HZ, speed, &orders(), &opts).unwrap()
}

/// Checks verdict and main-line accuracy; returns the relative error.
fn check(a: &Analysis, kind: Family, k: usize, true_order: f64) -> f64 {
    assert_eq!(a.diagnosis.kind, Some(kind), "{}", a.diagnosis.reason);
    let f = a.faults.iter().find(|f| f.kind == kind).unwrap();
    let h = f.harmonics.iter().find(|h| h.k == k).unwrap();
    let err = (h.found_order - true_order) / true_order;
    assert!(
        err.abs() < ORDER_REL_TOL,
        "{kind:?} {k}x at {} vs {true_order}: {:.4} %",
        h.found_order,
        100.0 * err
    );
    assert!(h.significant);
    err
}

#[test]
fn outer_fault_under_run_up_run_down_and_sinusoidal_speed() {
    let bpfo = orders().bpfo;
    for (seed, speed) in [(11u64, run_up()), (12, run_down()), (13, sinusoidal())] {
        let x = record(vec![train(bpfo, None)], &speed, seed);
        let a = analysed(&x, &speed, OrderMethod::ComputedOrderTracking);
        let err = check(&a, Family::Outer, 1, bpfo);
        println!("outer, seed {seed}: 1x error {:+.4} %", 100.0 * err);
    }
}

#[test]
fn inner_fault_modulated_by_the_shaft() {
    let bpfi = orders().bpfi;
    let speed = run_up();
    let m = Modulation {
        order: 1.0,
        depth: 0.5,
    };
    let x = record(vec![train(bpfi, Some(m))], &speed, 21);
    let a = analysed(&x, &speed, OrderMethod::ComputedOrderTracking);
    let err = check(&a, Family::Inner, 1, bpfi);
    println!("inner: 1x error {:+.4} %", 100.0 * err);
}

#[test]
fn roller_fault_at_twice_the_spin_order() {
    // A roller defect striking both races: impacts at 2×BSF, the roller
    // family's k = 2.
    let bsf2 = 2.0 * orders().bsf;
    let speed = sinusoidal();
    let x = record(vec![train(bsf2, None)], &speed, 31);
    let a = analysed(&x, &speed, OrderMethod::ComputedOrderTracking);
    let err = check(&a, Family::Roller, 2, bsf2);
    println!("roller: 2xBSF error {:+.4} %", 100.0 * err);
}

#[test]
fn angle_time_method_finds_the_same_fault() {
    let bpfo = orders().bpfo;
    let speed = run_up();
    let x = record(vec![train(bpfo, None)], &speed, 41);
    let a = analysed(&x, &speed, OrderMethod::AngleTime);
    assert_eq!(a.signal.method, OrderMethod::AngleTime);
    let err = check(&a, Family::Outer, 1, bpfo);
    println!("outer, angle-time: 1x error {:+.4} %", 100.0 * err);
}

#[test]
fn healthy_signal_gives_none() {
    for (seed, speed) in [(51u64, run_up()), (52, run_down()), (53, sinusoidal())] {
        let x = record(Vec::new(), &speed, seed);
        let a = analysed(&x, &speed, OrderMethod::ComputedOrderTracking);
        assert_eq!(a.diagnosis.kind, None, "{}", a.diagnosis.reason);
    }
}

/// docs/paper-notes.md, "A healthy bearing shows BPFO too": after the local z-score a healthy bearing also
/// shows a BPFO line (rollers passing the load zone modulate the vibration
/// smoothly). Position and significance alone then say "outer"; the level
/// gate, given a healthy limit, says "none", while a real fault far above
/// that limit keeps its verdict.
#[test]
fn load_zone_modulation_is_told_from_a_fault_by_level() {
    let o = orders();
    let speed = run_up();
    let quiet = SynthSpec {
        fs_hz: FS_HZ,
        duration_s: DURATION_S,
        impulses: Vec::new(),
        shaft_harmonics: Vec::new(),
        noise: NoiseLevel::Rms { rms: 1e-3 },
        seed: 61,
    };
    let noise = synthesize(&quiet, &speed).unwrap().samples;
    let healthy: Vec<f64> = noise
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let theta = speed.state(i as f64 / FS_HZ).angle_rad;
            v * (1.0 + 0.8 * (o.bpfo * theta).cos())
        })
        .collect();
    let faulty = record(vec![train(o.bpfo, None)], &speed, 62);

    let plain = analysed(&healthy, &speed, OrderMethod::ComputedOrderTracking);
    assert_eq!(
        plain.diagnosis.kind,
        Some(Family::Outer),
        "the caveat itself"
    );

    // Healthy limit: ten times the healthy band level, far below the fault's.
    let limit = 10.0 * plain.signal.evidence.band_rms;
    let gated = AnalysisOptions {
        diagnosis: axlebox::diagnosis::DiagnosisOptions {
            min_band_rms: Some(limit),
            ..Default::default()
        },
        ..AnalysisOptions::default()
    };
    let h = analyze(&healthy, FS_HZ, &speed, &o, &gated).unwrap();
    assert_eq!(h.diagnosis.kind, None, "{}", h.diagnosis.reason);
    let f = analyze(&faulty, FS_HZ, &speed, &o, &gated).unwrap();
    assert_eq!(
        f.diagnosis.kind,
        Some(Family::Outer),
        "{}",
        f.diagnosis.reason
    );
}
