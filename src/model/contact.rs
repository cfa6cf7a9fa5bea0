//! Roller–race contact: the Hertz power law P = K_t·δ^(10/9) (Eq. 7) and the
//! per-bearing force sums (Eqs. 6, 8, 16).

use super::roller_loop::{RaceFault, RollerLoad, RollerSet, SideLoad, NO_RACE};
use super::FaultGeometry;
use crate::solver::CodePath;

/// The contact exponent n of Eq. 7 (line contact of a roller).
pub const HERTZ_EXPONENT: f64 = 10.0 / 9.0;

/// δ^(10/9) for δ > 0, accurate to a few ulp, without `powf`.
///
/// δ^(10/9) = δ·(δ·z⁸) with z = δ^(−1/9). z starts from the exponent-bit
/// estimate bits(z) ≈ bits(1) − (bits(δ) − bits(1))/9 − bias (a log-linear
/// approximation; the bias centres its error, |ε| ≤ 0.27 instead of 0.81),
/// then two steps of the fifth-order series z ← z·S(ε), ε = 1 − δ·z⁹,
/// S(ε) = 1 + ε/9 + 5ε²/81 + 95ε³/2187 + 665ε⁴/19683 + 4921ε⁵/177147, the
/// binomial series of (1 − ε)^(−1/9): its remainder (~0.024·ε⁶) takes |ε|
/// from 0.27 to ~1e-4 and then to round-off. S is evaluated by Estrin's
/// scheme and δ·z⁹ as (δ·z)·z⁸, which keeps the chain of dependent
/// operations short: the roller loop is bound by that latency, not by the
/// count of operations. No division, no libm call; `benches/model.rs`
/// measures it against `powf` and δ·cbrt(cbrt δ). Subnormal, infinite and
/// NaN inputs fall back to `powf`.
///
/// # References
/// - J. F. Blinn, "Floating-point tricks", IEEE Computer Graphics and
///   Applications 17(4), 1997 (the exponent-bit estimate of a power).
/// - G. Estrin, "Organization of computer systems: the fixed plus variable
///   structure computer", Proc. Western Joint Computer Conference, 1960.
#[inline(always)]
pub fn pow_10_9(delta: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&delta) {
        return delta.powf(HERTZ_EXPONENT);
    }
    pow_10_9_normal(delta)
}

/// Binomial coefficients of (1 − ε)^(−1/9), ε¹ to ε⁵ (see [`pow_10_9`]).
pub(crate) const SERIES: [f64; 5] = [
    1.0 / 9.0,
    5.0 / 81.0,
    95.0 / 2187.0,
    665.0 / 19683.0,
    4921.0 / 177147.0,
];
/// Series steps after the exponent-bit estimate (see [`pow_10_9`]).
pub(crate) const SERIES_STEPS: usize = 2;
/// bits(1.0) >> [`ESTIMATE_LOW_BITS`], as f64.
pub(crate) const ESTIMATE_ONE_HI: f64 = (0x3FF0_0000_0000_0000_u64 >> ESTIMATE_LOW_BITS) as f64;
/// 0.06 of one binade (2^52 mantissa units) >> [`ESTIMATE_LOW_BITS`]: the
/// bias that minimised the largest |ε| of the estimate in a scan of δ over
/// 1e-300…1e300.
pub(crate) const ESTIMATE_BIAS_HI: f64 = (270_215_977_642_230_u64 >> ESTIMATE_LOW_BITS) as f64;
/// Mantissa bits the estimate ignores.
pub(crate) const ESTIMATE_LOW_BITS: u32 = 20;
/// 2⁵², and its bit pattern: the "magic number" of exact small-integer
/// conversions.
pub(crate) const TWO_52: f64 = 4_503_599_627_370_496.0;
pub(crate) const TWO_52_BITS: u64 = 0x4330_0000_0000_0000;

/// [`pow_10_9`] for a positive normal finite δ, with no branch, so that the
/// roller loop can evaluate it for several rollers at once in SIMD lanes.
///
/// The exponent-bit estimate needs bits(δ)/9. An integer division of 64-bit
/// lanes has no SIMD instruction, so it is done in f64 on the top 44 bits:
/// they convert exactly through the 2⁵² "magic number" (OR into the mantissa
/// of 2⁵², subtract 2⁵²), and adding 2⁵² back rounds the quotient to an
/// integer in the same way. Dropping the low 20 of 52 mantissa bits moves the
/// starting guess by < 2⁻³² relative, nothing next to its ±0.27.
#[inline(always)]
pub(crate) fn pow_10_9_normal(delta: f64) -> f64 {
    let hi = f64::from_bits((delta.to_bits() >> ESTIMATE_LOW_BITS) | TWO_52_BITS) - TWO_52;
    let z_hi = ESTIMATE_ONE_HI - (hi - ESTIMATE_ONE_HI) * (1.0 / 9.0) - ESTIMATE_BIAS_HI;
    let z_bits = ((z_hi + TWO_52).to_bits() - TWO_52_BITS) << ESTIMATE_LOW_BITS;
    let mut z = f64::from_bits(z_bits);
    let [c1, c2, c3, c4, c5] = SERIES;
    for _ in 0..SERIES_STEPS {
        let dz = delta * z;
        let z2 = z * z;
        let z4 = z2 * z2;
        let z8 = z4 * z4;
        let eps = 1.0 - dz * z8;
        let e2 = eps * eps;
        let e4 = e2 * e2;
        // z + z·(S − 1) rather than z·S: the correction is small, so the
        // last rounding is that of z itself (δ = 1 gives exactly 1).
        let s_minus_1 = (c1 * eps + e2 * (c2 + c3 * eps)) + e4 * (c4 + c5 * eps);
        z += z * s_minus_1;
    }
    let z2 = z * z;
    let z4 = z2 * z2;
    // Not (δ·δ)·z⁸: δ² overflows for δ > 1e154.
    delta * (delta * (z4 * z4))
}

/// δ^(10/9) by `powf`: the reference the fast version is checked against.
#[inline]
pub fn pow_10_9_powf(delta: f64) -> f64 {
    delta.powf(HERTZ_EXPONENT)
}

/// δ^(10/9) as δ·cbrt(cbrt δ): an alternative measured in the bench.
#[inline]
pub fn pow_10_9_cbrt(delta: f64) -> f64 {
    delta * delta.cbrt().cbrt()
}

/// What reduces the approach of one bearing's rollers besides the clearance
/// (c_change of Eq. 16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum DepthRule {
    /// No fault in this bearing.
    Healthy,
    /// A race fault centred at the direction (cos θ_c, sin θ_c): rollers with
    /// cos(θ_i − θ_c) > cos(θ_ca/2) drop by the depth (Eqs. 10, 12).
    Race {
        cos_centre: f64,
        sin_centre: f64,
        geometry: FaultGeometry,
    },
    /// A defect on roller 1 that currently drops it by this much (Eq. 14).
    FirstRoller { depth_m: f64 },
}

impl DepthRule {
    /// The race fault the rollers are tested against ([`NO_RACE`] if none)
    /// and roller 1's own drop, m.
    #[inline(always)]
    pub(crate) fn drops(&self) -> (RaceFault, f64) {
        match *self {
            DepthRule::Healthy => (NO_RACE, 0.0),
            DepthRule::Race {
                cos_centre,
                sin_centre,
                geometry,
            } => (
                RaceFault {
                    cos_centre,
                    sin_centre,
                    cos_half_arc: geometry.cos_half_arc,
                    depth_m: geometry.depth_m,
                },
                0.0,
            ),
            DepthRule::FirstRoller { depth_m } => (NO_RACE, depth_m),
        }
    }

    /// The roller loop's input for a bearing under this rule whose inner
    /// ring is displaced by `approach_m` (dx, dy) from its outer ring, m.
    #[inline(always)]
    pub(crate) fn side_load(&self, approach_m: (f64, f64)) -> SideLoad {
        let (race, first_roller_depth_m) = self.drops();
        SideLoad {
            approach_m,
            race,
            first_roller_depth_m,
        }
    }
}

/// Contact law constants of a bearing, and the law itself (Eq. 7): the
/// one copy every roller loop, the per-roller diagnostics and so the
/// static equilibrium use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactLaw {
    pub stiffness_n_per_m_10_9: f64,
    pub clearance_m: f64,
}

impl ContactLaw {
    /// Whether a roller of approach `delta_m` carries a load: δ at least
    /// the smallest normal f64, the domain of [`pow_10_9_normal`] (a
    /// subnormal approach, under 1e-307 m, carries none).
    #[inline(always)]
    pub fn touches(delta_m: f64) -> bool {
        delta_m >= f64::MIN_POSITIVE
    }

    /// P = K_t·δ^(10/9), N, of a roller for which [`Self::touches`] holds.
    #[inline(always)]
    pub fn touching_load_n(&self, delta_m: f64) -> f64 {
        self.stiffness_n_per_m_10_9 * pow_10_9_normal(delta_m)
    }
}

/// The roller loop's input for `S` bearings (two, or one alone) at one
/// instant: entry b of `rules` and `approaches_m` (dx = x1 − x2,
/// dy = y1 − y2, m) is bearing b; the bearings' rollers share the cage
/// direction.
#[inline(always)]
pub(crate) fn roller_load<const S: usize>(
    law: &ContactLaw,
    rules: [&DepthRule; S],
    direction: (f64, f64),
    approaches_m: [(f64, f64); S],
) -> RollerLoad<S> {
    RollerLoad {
        law: *law,
        direction,
        sides: std::array::from_fn(|b| rules[b].side_load(approaches_m[b])),
    }
}

/// Contact forces (F_x, F_y) of `S` bearings on their outer rings, N
/// (Eq. 8): Σ P_i (cos θ_i, sin θ_i) with δ_i = dx cos θ_i + dy sin θ_i −
/// c0 − c_i (Eq. 16), and P_i only where δ_i > 0 (see [`roller_load`]), on
/// the code path `path`.
#[inline(always)]
pub(crate) fn bearing_forces<const S: usize>(
    path: CodePath,
    set: &RollerSet,
    law: &ContactLaw,
    rules: [&DepthRule; S],
    direction: (f64, f64),
    approaches_m: [(f64, f64); S],
) -> [(f64, f64); S] {
    set.forces_on(path, &roller_load(law, rules, direction, approaches_m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative accuracy required of the fast power: the model needs ~1e-12;
    /// it and both references are a few ulp (≤ ~1e-15) from exact.
    const POW_REL_TOL: f64 = 1e-14;

    #[test]
    fn fast_power_matches_exact_references() {
        // Reference over 1e-250…1e250 (beyond ~1e±277 the result leaves the
        // normal range): δ·cbrt(cbrt δ), a few ulp from exact. `powf` is not
        // a good reference far from 1: its exponent fl(10/9) is off by
        // ~6e-17, which costs 6e-17·|ln δ| (3e-14 at 1e-250; found against
        // 40-digit mpmath, where the fast version stays within 2.1e-15).
        let mut worst_cbrt = 0.0f64;
        let mut worst_powf = 0.0f64;
        let mut x = 1e-250;
        while x < 1e250 {
            for m in [1.0, 1.1, 1.37, 1.999, 2.5, 3.7, 5.1, 7.77, 9.99] {
                let d = x * m;
                let reference = pow_10_9_cbrt(d);
                worst_cbrt = worst_cbrt.max(((pow_10_9(d) - reference) / reference).abs());
                // Contact deflections (1e-15…1e-3 m): powf's exponent error is
                // < 6e-17·35 = 2e-15 there.
                if (1e-15..1e-3).contains(&d) {
                    let p = pow_10_9_powf(d);
                    worst_powf = worst_powf.max(((pow_10_9(d) - p) / p).abs());
                }
            }
            x *= 10.0;
        }
        assert!(
            worst_cbrt < POW_REL_TOL,
            "worst relative error vs cbrt {worst_cbrt:e}"
        );
        assert!(
            worst_powf < POW_REL_TOL,
            "worst relative error vs powf {worst_powf:e}"
        );
    }

    #[test]
    fn fast_power_edge_inputs() {
        assert_eq!(pow_10_9(1.0), 1.0);
        let sub = f64::MIN_POSITIVE / 4.0;
        assert_eq!(pow_10_9(sub), sub.powf(HERTZ_EXPONENT));
        assert!(pow_10_9(f64::NAN).is_nan());
        assert_eq!(pow_10_9(f64::INFINITY), f64::INFINITY);
    }
}
