//! Shared by the model tests.

use axlebox::bearing::Family;
use axlebox::model::{BearingModel, Fault, ModelParams, Side, Variant};
use axlebox::solver::OdeSystem;
use axlebox::speed::{Eq25, Eq25Variant, SpeedProfile};

/// TEST ORACLE: classical fourth-order Runge–Kutta with a fixed step, written
/// out plainly here so the model's tests do not depend on `solver`.
/// Calls `observe(t, y, dydt)` at the start of every step.
pub fn rk4<S: OdeSystem<24>>(
    sys: &S,
    t0: f64,
    y: &mut [f64; 24],
    h: f64,
    steps: usize,
    mut observe: impl FnMut(f64, &[f64; 24], &[f64; 24]),
) {
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; 24], [0.0; 24], [0.0; 24], [0.0; 24]);
    let mut tmp = [0.0; 24];
    for n in 0..steps {
        let t = t0 + n as f64 * h;
        sys.rhs(t, y, &mut k1);
        observe(t, y, &k1);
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

/// A deterministic, non-special perturbation: position i moved by
/// `dx_m`·sin(i + 1), velocity by `dv_m_per_s`·cos(i + 1).
pub fn perturbed(y: &[f64; 24], dx_m: f64, dv_m_per_s: f64) -> [f64; 24] {
    let mut out = *y;
    for i in 0..12 {
        out[i] += dx_m * ((i + 1) as f64).sin();
        out[12 + i] += dv_m_per_s * ((i + 1) as f64).cos();
    }
    out
}

/// Fault size of Sec. 3.3's cases, L0 = 1 mm, m.
pub const FAULT_SIZE_M: f64 = 1e-3;

/// The fault set-ups the per-sample tests cover: each kind on the right
/// bearing (the one the cases analyse), an outer fault on the left, and a
/// healthy pair.
pub const FAULT_SETUPS: [(Option<Family>, Side); 5] = [
    (Some(Family::Outer), Side::Right),
    (Some(Family::Inner), Side::Right),
    (Some(Family::Roller), Side::Right),
    (Some(Family::Outer), Side::Left),
    (None, Side::Right),
];

/// The paper's bearing under Eq. 25 as printed, with a [`FAULT_SIZE_M`]
/// fault of `kind` on `bearing` (none for [`None`]).
pub fn eq25_model(variant: Variant, kind: Option<Family>, bearing: Side) -> BearingModel {
    let mut fault = match kind {
        None => Fault::healthy(),
        _ => Fault::new(kind, FAULT_SIZE_M),
    };
    fault.bearing = bearing;
    BearingModel::new(
        ModelParams::crh_axlebox(),
        fault,
        variant,
        SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal)),
    )
    .expect("preset model")
}
