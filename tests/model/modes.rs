//! Linear modes at the static equilibrium, from the eigenvalues of the
//! numerically linearised right-hand side: docs/paper-notes.md gives ~3.3 kHz,
//! 8.2–8.4 kHz and 15.3 kHz (resonator) for the paper variant.

use axlebox::model::{BearingModel, Fault, ModelParams, Variant};
use axlebox::speed::SpeedProfile;

fn modes(variant: Variant) -> Vec<axlebox::model::LinearMode> {
    let m = BearingModel::new(
        ModelParams::crh_axlebox(),
        Fault::healthy(),
        variant,
        SpeedProfile::Constant { speed_rpm: 0.0 },
    )
    .unwrap();
    let y = m.equilibrium(0.0).unwrap();
    let modes = m.linear_modes(0.0, &y);
    for md in &modes {
        println!(
            "{variant:?}: {:.1} Hz, zeta {:.4}",
            md.damped_frequency_hz, md.damping_ratio
        );
    }
    modes
}

/// Those bands, widened by their rounding ("~3.3", "8.2–8.4", "15.3").
#[test]
fn paper_modes_are_those_notes_report() {
    let f: Vec<f64> = modes(Variant::Paper)
        .iter()
        .map(|m| m.damped_frequency_hz)
        .collect();
    // Five mode pairs (one of each per bearing); the shaft is overdamped.
    assert_eq!(f.len(), 10, "{f:?}");
    let in_band = |lo: f64, hi: f64| f.iter().filter(|&&x| (lo..=hi).contains(&x)).count();
    assert_eq!(in_band(3_150.0, 3_350.0), 4, "{f:?}");
    assert_eq!(in_band(8_150.0, 8_450.0), 4, "{f:?}");
    assert_eq!(in_band(15_200.0, 15_350.0), 2, "{f:?}");
}

/// The resonator keeps Table 3's damping ratio C_b/(2√(K_b m_b)) = 0.0500
/// to within the coupling to the outer ring (~2 %).
#[test]
fn resonator_mode_keeps_its_damping_ratio() {
    for variant in Variant::BOTH {
        let top = *modes(variant).last().unwrap();
        assert!(
            (top.damping_ratio / 0.05 - 1.0).abs() < 0.03,
            "{variant:?}: {top:?}"
        );
        // √(K_b/m_b)/2π = 15.0 kHz, raised a little by the outer ring.
        assert!((15_000.0..15_500.0).contains(&top.damped_frequency_hz));
    }
}

/// The consistent variant's inner rings sit on a contact ~50× more loaded,
/// hence stiffer: their modes rise above the paper's 8.2–8.4 kHz.
#[test]
fn consistent_inner_ring_modes_are_stiffer() {
    let f: Vec<f64> = modes(Variant::Consistent)
        .iter()
        .map(|m| m.damped_frequency_hz)
        .collect();
    assert_eq!(f.len(), 10, "{f:?}");
    assert_eq!(
        f.iter()
            .filter(|&&x| (9_000.0..11_000.0).contains(&x))
            .count(),
        4,
        "{f:?}"
    );
}
