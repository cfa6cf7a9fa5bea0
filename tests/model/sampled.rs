//! The per-sample derivative restricted to the sensor channels of both
//! bearings ([`SampledBearings::Both`], the default) or of the right one
//! ([`SampledBearings::RightOnly`]) gives the same bits as the full
//! right-hand side for the components it keeps, and NaN for the rest, and a
//! whole simulation's kept channels do not change with it.

use crate::common::{eq25_model, FAULT_SETUPS};
use axlebox::bearing::Family;
use axlebox::model::{
    BearingModel, Dof, SampledBearings, Side, Variant, STATE_LEN, VELOCITY_OFFSET,
};
use axlebox::simulation::{channel_index, Simulation, SimulationSpec, CHANNEL_COUNT};
use axlebox::solver::{Method, OdeSystem, Stats};
use axlebox::speed::SpeedSpec;
use indicatif::ProgressBar;

/// The acceleration components a restricted sample keeps: each kept
/// bearing's outer ring x and y and resonator y.
fn kept(sampled: SampledBearings) -> Vec<usize> {
    let sides: &[Side] = match sampled {
        SampledBearings::Full => unreachable!("the full derivative keeps everything"),
        SampledBearings::Both => &[Side::Right, Side::Left],
        SampledBearings::RightOnly => &[Side::Right],
    };
    sides
        .iter()
        .flat_map(|side| {
            let d = side.dofs();
            [d.outer_x, d.outer_y, d.resonator_y].map(|dof: Dof| dof.velocity())
        })
        .collect()
}

/// Perturbation of the displacements, m: five times the paper variant's
/// ~4e-8 m contact deflection, so which rollers touch changes.
const DISPLACEMENT_STEP_M: f64 = 2e-7;
/// Perturbation of the velocities, m/s: that displacement at ~1 kHz.
const VELOCITY_STEP_M_PER_S: f64 = 1e-3;

/// A state near the equilibrium, moved by a deterministic pattern large
/// enough to change which rollers touch.
fn perturbed(m: &BearingModel, t_s: f64, k: usize) -> [f64; STATE_LEN] {
    let mut y = m.equilibrium(t_s).expect("equilibrium");
    for (i, v) in y.iter_mut().enumerate() {
        let scale = if i < VELOCITY_OFFSET {
            DISPLACEMENT_STEP_M
        } else {
            VELOCITY_STEP_M_PER_S
        };
        *v += scale * ((k * 31 + i * 7) as f64).sin();
    }
    y
}

#[test]
fn restricted_samples_keep_the_full_bits() {
    for sampled in [SampledBearings::Both, SampledBearings::RightOnly] {
        let kept = kept(sampled);
        for variant in Variant::BOTH {
            for (kind, bearing) in FAULT_SETUPS {
                let full =
                    eq25_model(variant, kind, bearing).with_sampled_bearings(SampledBearings::Full);
                let restricted = full.clone().with_sampled_bearings(sampled);
                for k in 0..200 {
                    let t_s = 0.3 + 0.0357 * k as f64;
                    let y = perturbed(&full, t_s, k);
                    let (mut a, mut b, mut c) =
                        ([0.0; STATE_LEN], [0.0; STATE_LEN], [0.0; STATE_LEN]);
                    full.rhs(t_s, &y, &mut a);
                    restricted.sample_rhs(t_s, &y, &mut b);
                    full.sample_rhs(t_s, &y, &mut c);
                    let what = format!("{sampled:?} {variant:?} {kind:?} t {t_s}");
                    assert_eq!(a, c, "{what}: the full sample is the full derivative");
                    for i in 0..STATE_LEN {
                        if kept.contains(&i) {
                            assert_eq!(a[i].to_bits(), b[i].to_bits(), "{what} i {i}");
                        } else {
                            assert!(b[i].is_nan(), "{what}: component {i} should be NaN");
                        }
                    }
                    // The stepping derivative is the full one either way.
                    restricted.rhs(t_s, &y, &mut b);
                    assert_eq!(a, b, "{what}");
                }
            }
        }
    }
}

/// A short Eq. 25 run of `fault` on the right bearing at 51.2 kHz, from
/// rest at equilibrium.
fn short_run(variant: Variant, fault: Option<Family>, duration_s: f64) -> SimulationSpec {
    SimulationSpec {
        bearing: "crh-axlebox".into(),
        variant,
        fault,
        fault_size_mm: 1.0,
        fault_bearing: Side::Right,
        fault_angle_deg: None,
        speed: SpeedSpec::Eq25,
        duration_s,
        fs_hz: 51_200.0,
        integrator: Method::dormand_prince(1e-4, 1e-12),
        noise: None,
        seed: 0,
    }
}

/// Every frame of `spec`'s record, as bits, with samples restricted to
/// `sampled`, and the integrator's figures.
fn record(spec: &SimulationSpec, sampled: SampledBearings) -> (Vec<[u64; CHANNEL_COUNT]>, Stats) {
    let sim = Simulation::new(spec)
        .expect("spec")
        .with_sampled_bearings(sampled);
    let mut frames = Vec::new();
    let stats = sim
        .run(&ProgressBar::hidden(), |_, f| {
            frames.push(f.map(f64::to_bits));
            Ok(())
        })
        .expect("runs");
    (frames, stats)
}

#[test]
fn the_default_sample_keeps_every_sensor_channel_of_the_full_one() {
    let spec = short_run(Variant::Consistent, Some(Family::Inner), 0.4);
    let record = |sampled| record(&spec, sampled);
    let (default, stats_default) = record(SampledBearings::default());
    let (full, stats_full) = record(SampledBearings::Full);
    assert_eq!(SampledBearings::default(), SampledBearings::Both);
    assert_eq!(stats_default, stats_full);
    assert_eq!(default.len(), full.len());
    if let Some(k) = (0..full.len()).find(|&k| default[k] != full[k]) {
        panic!("frame {k} differs: {:?} vs {:?}", default[k], full[k]);
    }
}

#[test]
fn a_simulation_restricted_to_the_right_bearing_keeps_its_channels() {
    let spec = short_run(Variant::Paper, Some(Family::Outer), 0.6);
    let record = |sampled| record(&spec, sampled);
    let (all, stats_all) = record(SampledBearings::Both);
    let (right, stats_right) = record(SampledBearings::RightOnly);
    assert_eq!(
        stats_all, stats_right,
        "the integration itself is unchanged"
    );
    for name in [
        "right_outer_x_m_s2",
        "right_outer_y_m_s2",
        "right_resonator_y_m_s2",
        "shaft_speed_rpm",
    ] {
        let c = channel_index(name).expect("channel");
        assert!(all.iter().zip(&right).all(|(a, b)| a[c] == b[c]), "{name}");
    }
    let left = channel_index("left_outer_y_m_s2").expect("channel");
    // Sample 0 and samples on step ends carry the step's full derivative;
    // the others, most of them, are NaN.
    let nan = right
        .iter()
        .filter(|f| f64::from_bits(f[left]).is_nan())
        .count();
    assert!(
        nan > right.len() / 2,
        "{nan} of {} left samples NaN",
        right.len()
    );
}
