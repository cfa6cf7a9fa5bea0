//! Roller–race contact: the Hertz power law P = K_t·δ^(10/9) (Eq. 7) and the
//! per-bearing force sums (Eqs. 6, 8, 16).

use super::{FaultGeometry, MAX_ROLLERS};

/// The contact exponent n of Eq. 7 (line contact of a roller).
pub const HERTZ_EXPONENT: f64 = 10.0 / 9.0;

/// δ^(10/9) for δ > 0, accurate to a few ulp, without `powf`.
///
/// δ^(10/9) = δ·(δ·z⁸) with z = δ^(−1/9). z starts from the exponent-bit
/// estimate bits(z) ≈ bits(1) − (bits(δ) − bits(1))/9 − bias (a log-linear
/// approximation; the bias centres its error, |ε| ≤ 0.27 instead of 0.81),
/// then three steps of the third-order series
/// z ← z·(1 + ε/9 + 5ε²/81 + 95ε³/2187), ε = 1 − δ·z⁹, which is the binomial
/// series of (1 − ε)^(−1/9): |ε| goes 0.27 → ~2e-3 → ~1e-10 → round-off.
/// No division, no libm call; `benches/model.rs` measures it against `powf`
/// and δ·cbrt(cbrt δ). Subnormal, infinite and NaN inputs fall back to `powf`.
///
/// # References
/// - J. F. Blinn, "Floating-point tricks", IEEE Computer Graphics and
///   Applications 17(4), 1997 (the exponent-bit estimate of a power).
#[inline(always)]
pub fn pow_10_9(delta: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&delta) {
        return delta.powf(HERTZ_EXPONENT);
    }
    const ONE_BITS: i64 = 0x3FF0_0000_0000_0000;
    // 0.06 of one binade (2^52 mantissa units): the bias that minimised the
    // largest |ε| of the estimate in a scan of δ over 1e-300…1e300.
    const BIAS_BITS: i64 = 270_215_977_642_230;
    let bits = delta.to_bits() as i64;
    let mut z = f64::from_bits((ONE_BITS - (bits - ONE_BITS) / 9 - BIAS_BITS) as u64);
    // Binomial coefficients of (1 − ε)^(−1/9) up to ε³.
    const C1: f64 = 1.0 / 9.0;
    const C2: f64 = 5.0 / 81.0;
    const C3: f64 = 95.0 / 2187.0;
    for _ in 0..3 {
        let z2 = z * z;
        let z4 = z2 * z2;
        let z8 = z4 * z4;
        let eps = 1.0 - delta * (z8 * z);
        z *= 1.0 + eps * (C1 + eps * (C2 + eps * C3));
    }
    let z2 = z * z;
    let z4 = z2 * z2;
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

/// Per-roller constants of a roller set: cos and sin of the pitch offsets
/// 2π(i − 1)/N0 (Eq. 5), in fixed-size arrays so the sum allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RollerSet {
    pub count: usize,
    pub offset_cos: [f64; MAX_ROLLERS],
    pub offset_sin: [f64; MAX_ROLLERS],
}

impl RollerSet {
    /// `count` ≤ [`MAX_ROLLERS`] (checked by parameter validation).
    pub fn new(count: usize) -> Self {
        let mut offset_cos = [0.0; MAX_ROLLERS];
        let mut offset_sin = [0.0; MAX_ROLLERS];
        for i in 0..count {
            let (s, c) = (std::f64::consts::TAU * i as f64 / count as f64).sin_cos();
            offset_cos[i] = c;
            offset_sin[i] = s;
        }
        Self {
            count,
            offset_cos,
            offset_sin,
        }
    }

    /// cos θ_i, sin θ_i of roller `i` (0-based) when roller 1 is at the angle
    /// whose cosine and sine are `cos_set`, `sin_set`.
    #[inline(always)]
    pub fn direction(&self, i: usize, cos_set: f64, sin_set: f64) -> (f64, f64) {
        let (oc, os) = (self.offset_cos[i], self.offset_sin[i]);
        (cos_set * oc - sin_set * os, sin_set * oc + cos_set * os)
    }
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

/// Contact law constants of a bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactLaw {
    pub stiffness_n_per_m_10_9: f64,
    pub clearance_m: f64,
}

/// Contact force (F_x, F_y) of one bearing on its outer ring, N (Eq. 8):
/// Σ P_i (cos θ_i, sin θ_i) with δ_i = dx cos θ_i + dy sin θ_i − c0 − c_i
/// (Eq. 16), dx = x1 − x2, dy = y1 − y2, and P_i only where δ_i > 0.
#[inline(always)]
pub(crate) fn bearing_force(
    set: &RollerSet,
    law: &ContactLaw,
    rule: &DepthRule,
    (cos_set, sin_set): (f64, f64),
    (dx, dy): (f64, f64),
) -> (f64, f64) {
    match *rule {
        DepthRule::Healthy => sum::<false>(
            set,
            law,
            (cos_set, sin_set),
            (dx, dy),
            (0.0, 0.0, 2.0, 0.0),
            0.0,
        ),
        DepthRule::Race {
            cos_centre,
            sin_centre,
            geometry,
        } => sum::<true>(
            set,
            law,
            (cos_set, sin_set),
            (dx, dy),
            (
                cos_centre,
                sin_centre,
                geometry.cos_half_arc,
                geometry.depth_m,
            ),
            0.0,
        ),
        DepthRule::FirstRoller { depth_m } => sum::<false>(
            set,
            law,
            (cos_set, sin_set),
            (dx, dy),
            (0.0, 0.0, 2.0, 0.0),
            depth_m,
        ),
    }
}

/// The roller loop, specialised on whether a race fault is tested.
#[inline(always)]
fn sum<const RACE_FAULT: bool>(
    set: &RollerSet,
    law: &ContactLaw,
    (cos_set, sin_set): (f64, f64),
    (dx, dy): (f64, f64),
    (fc, fs, threshold, depth): (f64, f64, f64, f64),
    first_roller_depth_m: f64,
) -> (f64, f64) {
    let n = set.count.min(MAX_ROLLERS);
    let oc = &set.offset_cos[..n];
    let os = &set.offset_sin[..n];
    let mut fx = 0.0;
    let mut fy = 0.0;
    for i in 0..n {
        let c = cos_set * oc[i] - sin_set * os[i];
        let s = sin_set * oc[i] + cos_set * os[i];
        let mut delta = dx * c + dy * s - law.clearance_m;
        if RACE_FAULT && c * fc + s * fs > threshold {
            delta -= depth;
        }
        if i == 0 {
            delta -= first_roller_depth_m;
        }
        if delta > 0.0 {
            let p = law.stiffness_n_per_m_10_9 * pow_10_9(delta);
            fx += p * c;
            fy += p * s;
        }
    }
    (fx, fy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative accuracy required of the fast power: the brief asks ~1e-12;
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

    #[test]
    fn roller_directions_are_unit_and_evenly_spaced() {
        let set = RollerSet::new(17);
        let (s, c) = 0.3f64.sin_cos();
        for i in 0..17 {
            let (ci, si) = set.direction(i, c, s);
            let theta = 0.3 + std::f64::consts::TAU * i as f64 / 17.0;
            assert!((ci - theta.cos()).abs() < 1e-15 && (si - theta.sin()).abs() < 1e-15);
        }
    }
}
