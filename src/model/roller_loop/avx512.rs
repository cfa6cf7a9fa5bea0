//! The roller loop on AVX-512F: eight rollers per 512-bit vector.
//!
//! Operation for operation the same as the portable loop in `mod.rs` and
//! `pow_10_9_normal` in `contact.rs` (same order, no fused multiply-add), so
//! all paths give the same bits.

use std::arch::x86_64::*;

use super::{quad_total, RaceFault, RollerLoad, RollerSet, LANES};
use crate::model::contact::{
    ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52, TWO_52_BITS,
};

/// Σ P_i (cos θ_i, sin θ_i) over the padded lanes.
///
/// # Safety
/// The CPU must support AVX-512F.
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn sum<const RACE_FAULT: bool>(
    set: &RollerSet,
    load: &RollerLoad,
    race: RaceFault,
) -> (f64, f64) {
    let (cos_set, sin_set) = load.direction;
    let (dx, dy) = load.approach_m;
    let cos_set = _mm512_set1_pd(cos_set);
    let sin_set = _mm512_set1_pd(sin_set);
    let dx = _mm512_set1_pd(dx);
    let dy = _mm512_set1_pd(dy);
    let clearance = _mm512_set1_pd(load.law.clearance_m);
    let stiffness = _mm512_set1_pd(load.law.stiffness_n_per_m_10_9);
    let first_depth = _mm512_set1_pd(load.first_roller_depth_m);
    let fault_c = _mm512_set1_pd(race.cos_centre);
    let fault_s = _mm512_set1_pd(race.sin_centre);
    let threshold = _mm512_set1_pd(race.cos_half_arc);
    let depth = _mm512_set1_pd(race.depth_m);
    let min_normal = _mm512_set1_pd(f64::MIN_POSITIVE);
    let one = _mm512_set1_pd(1.0);
    let mut acc_x = _mm512_setzero_pd();
    let mut acc_y = _mm512_setzero_pd();
    let mut i = 0;
    while i + LANES <= set.padded {
        // SAFETY (all four loads): i + LANES ≤ padded ≤ MAX_ROLLERS, the
        // arrays' length.
        let oc = _mm512_loadu_pd(set.offset_cos.as_ptr().add(i));
        let os = _mm512_loadu_pd(set.offset_sin.as_ptr().add(i));
        let gap = _mm512_loadu_pd(set.gap_m.as_ptr().add(i));
        let first = _mm512_loadu_pd(set.first.as_ptr().add(i));
        i += LANES;
        let c = _mm512_sub_pd(_mm512_mul_pd(cos_set, oc), _mm512_mul_pd(sin_set, os));
        let s = _mm512_add_pd(_mm512_mul_pd(sin_set, oc), _mm512_mul_pd(cos_set, os));
        let mut delta = _mm512_add_pd(_mm512_mul_pd(dx, c), _mm512_mul_pd(dy, s));
        delta = _mm512_sub_pd(_mm512_sub_pd(delta, clearance), gap);
        delta = _mm512_sub_pd(delta, _mm512_mul_pd(first, first_depth));
        if RACE_FAULT {
            let along = _mm512_add_pd(_mm512_mul_pd(c, fault_c), _mm512_mul_pd(s, fault_s));
            let over = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(along, threshold);
            delta = _mm512_sub_pd(delta, _mm512_maskz_mov_pd(over, depth));
        }
        let touching = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(delta, min_normal);
        if touching == 0 {
            // No roller of these eight touches: their ±0 contributions
            // change no sum.
            continue;
        }
        let safe = _mm512_mask_blend_pd(touching, one, delta);
        let p = _mm512_maskz_mov_pd(touching, _mm512_mul_pd(stiffness, pow_10_9(safe)));
        acc_x = _mm512_add_pd(acc_x, _mm512_mul_pd(p, c));
        acc_y = _mm512_add_pd(acc_y, _mm512_mul_pd(p, s));
    }
    let half_x = _mm256_add_pd(
        _mm512_castpd512_pd256(acc_x),
        _mm512_extractf64x4_pd::<1>(acc_x),
    );
    let half_y = _mm256_add_pd(
        _mm512_castpd512_pd256(acc_y),
        _mm512_extractf64x4_pd::<1>(acc_y),
    );
    let mut qx = [0.0; 4];
    let mut qy = [0.0; 4];
    // SAFETY: each array holds exactly one 256-bit vector.
    _mm256_storeu_pd(qx.as_mut_ptr(), half_x);
    _mm256_storeu_pd(qy.as_mut_ptr(), half_y);
    (quad_total(&qx), quad_total(&qy))
}

/// `pow_10_9_normal` on eight lanes.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn pow_10_9(delta: __m512d) -> __m512d {
    const LOW_BITS: u32 = ESTIMATE_LOW_BITS;
    let two_52 = _mm512_set1_pd(TWO_52);
    let two_52_bits = _mm512_set1_epi64(TWO_52_BITS as i64);
    let one_hi = _mm512_set1_pd(ESTIMATE_ONE_HI);
    let bits = _mm512_srli_epi64::<LOW_BITS>(_mm512_castpd_si512(delta));
    let hi = _mm512_sub_pd(
        _mm512_castsi512_pd(_mm512_or_si512(bits, two_52_bits)),
        two_52,
    );
    let scaled = _mm512_mul_pd(_mm512_sub_pd(hi, one_hi), _mm512_set1_pd(1.0 / 9.0));
    let z_hi = _mm512_sub_pd(
        _mm512_sub_pd(one_hi, scaled),
        _mm512_set1_pd(ESTIMATE_BIAS_HI),
    );
    let z_bits = _mm512_sub_epi64(
        _mm512_castpd_si512(_mm512_add_pd(z_hi, two_52)),
        two_52_bits,
    );
    let mut z = _mm512_castsi512_pd(_mm512_slli_epi64::<LOW_BITS>(z_bits));
    let one = _mm512_set1_pd(1.0);
    let [c1, c2, c3, c4, c5] = SERIES.map(|c| _mm512_set1_pd(c));
    for _ in 0..SERIES_STEPS {
        let dz = _mm512_mul_pd(delta, z);
        let z2 = _mm512_mul_pd(z, z);
        let z4 = _mm512_mul_pd(z2, z2);
        let z8 = _mm512_mul_pd(z4, z4);
        let eps = _mm512_sub_pd(one, _mm512_mul_pd(dz, z8));
        let e2 = _mm512_mul_pd(eps, eps);
        let e4 = _mm512_mul_pd(e2, e2);
        let a = _mm512_mul_pd(c1, eps);
        let b = _mm512_add_pd(c2, _mm512_mul_pd(c3, eps));
        let d = _mm512_add_pd(c4, _mm512_mul_pd(c5, eps));
        let s_minus_1 = _mm512_add_pd(_mm512_add_pd(a, _mm512_mul_pd(e2, b)), _mm512_mul_pd(e4, d));
        z = _mm512_add_pd(z, _mm512_mul_pd(z, s_minus_1));
    }
    let z2 = _mm512_mul_pd(z, z);
    let z4 = _mm512_mul_pd(z2, z2);
    _mm512_mul_pd(delta, _mm512_mul_pd(delta, _mm512_mul_pd(z4, z4)))
}
