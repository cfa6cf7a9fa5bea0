//! Wall time and accuracy of the integrators on the paper's Sec. 3.3 case:
//! Eq. 25 speed, outer-ring fault L0 = 1 mm, 7.5 s at 512 kHz output.
//!
//! Accuracy is the relative RMS difference of the right outer ring's vertical
//! acceleration against RK4 at 1/16 of the default step (the reference).
//!
//! ```sh
//! cargo run --release --example integrator_accuracy [-- DURATION_S [VARIANT [RTOLS]]]
//! ```
//!
//! RTOLS is a comma-separated list of Dormand–Prince relative tolerances
//! (default 1e-3,1e-4,1e-5,1e-6,1e-8).

use std::time::Instant;

use axlebox::bearing::Family;
use axlebox::model::{Side, Variant};
use axlebox::simulation::{Simulation, SimulationSpec, PAPER_FS_HZ};
use axlebox::solver::Method;
use axlebox::speed::SpeedSpec;
use indicatif::ProgressBar;

/// Index of `right_outer_y_m_s2` in a frame.
const CHANNEL: usize = 1;

fn run(spec: &SimulationSpec) -> (Vec<f64>, f64, u64) {
    let sim = Simulation::new(spec).expect("valid spec");
    let mut out = Vec::with_capacity(sim.n_samples());
    let started = Instant::now();
    let stats = sim
        .run(&ProgressBar::hidden(), |_, frame| {
            out.push(frame[CHANNEL]);
            Ok(())
        })
        .expect("integration succeeds");
    (out, started.elapsed().as_secs_f64(), stats.rhs_evals)
}

fn rel_rms(a: &[f64], reference: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(reference).map(|(x, y)| (x - y).powi(2)).sum();
    let den: f64 = reference.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let duration_s: f64 = args
        .get(1)
        .map_or(7.5, |s| s.parse().expect("duration in s"));
    let variant = match args.get(2).map(String::as_str) {
        Some("consistent") => Variant::Consistent,
        _ => Variant::Paper,
    };
    let rtols: Vec<f64> = args.get(3).map_or(vec![1e-3, 1e-4, 1e-5, 1e-6, 1e-8], |s| {
        s.split(',')
            .map(|v| v.trim().parse().expect("a relative tolerance"))
            .collect()
    });
    let base = SimulationSpec {
        bearing: "crh-axlebox".into(),
        variant,
        fault: Some(Family::Outer),
        fault_size_mm: 1.0,
        fault_bearing: Side::Right,
        fault_angle_deg: None,
        speed: SpeedSpec::Eq25,
        duration_s,
        fs_hz: PAPER_FS_HZ,
        integrator: Method::default(),
        noise: None,
        seed: 0,
    };
    let h = 1.0 / PAPER_FS_HZ;
    let with = |m: Method| SimulationSpec {
        integrator: m,
        ..base.clone()
    };
    println!("Eq. 25, outer fault 1 mm, {variant:?} variant, {duration_s} s at 512 kHz output");
    let (reference, t_ref, n_ref) = run(&with(Method::rk4(h / 16.0)));
    println!("reference RK4 h/16: {t_ref:.2} s, {n_ref} rhs evaluations");
    let (rk4, t_rk4, n_rk4) = run(&with(Method::rk4(h)));
    println!(
        "RK4 h = 1/512000 s: {t_rk4:.3} s, {n_rk4} rhs evaluations, rel. RMS error {:.3e}",
        rel_rms(&rk4, &reference)
    );
    for rtol in rtols {
        let (dp, t_dp, n_dp) = run(&with(Method::dormand_prince(rtol, 1e-12)));
        println!(
            "Dormand-Prince rtol {rtol:e}: {t_dp:.3} s, {n_dp} rhs evaluations, rel. RMS error {:.3e}",
            rel_rms(&dp, &reference)
        );
    }
}
