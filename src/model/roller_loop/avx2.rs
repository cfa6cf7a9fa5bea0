//! The roller loop on AVX2: four rollers per 256-bit vector, two vectors
//! per eight-lane chunk.
//!
//! Operation for operation the same as the portable loop in `mod.rs` and
//! [`pow_10_9_normal`](crate::model::contact) (same order, no fused
//! multiply-add), so both give the same bits.

use std::arch::x86_64::*;

use super::{quad_total, RaceFault, RollerLoad, RollerSet, LANES};
use crate::model::contact::{
    ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52, TWO_52_BITS,
};

/// Σ P_i (cos θ_i, sin θ_i) over the padded lanes.
///
/// # Safety
/// The CPU must support AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn sum<const RACE_FAULT: bool>(
    set: &RollerSet,
    load: &RollerLoad,
    race: RaceFault,
) -> (f64, f64) {
    let (cos_set, sin_set) = load.direction;
    let (dx, dy) = load.approach_m;
    let cos_set = _mm256_set1_pd(cos_set);
    let sin_set = _mm256_set1_pd(sin_set);
    let dx = _mm256_set1_pd(dx);
    let dy = _mm256_set1_pd(dy);
    let clearance = _mm256_set1_pd(load.law.clearance_m);
    let stiffness = _mm256_set1_pd(load.law.stiffness_n_per_m_10_9);
    let first_depth = _mm256_set1_pd(load.first_roller_depth_m);
    let fault_c = _mm256_set1_pd(race.cos_centre);
    let fault_s = _mm256_set1_pd(race.sin_centre);
    let threshold = _mm256_set1_pd(race.cos_half_arc);
    let depth = _mm256_set1_pd(race.depth_m);
    let min_normal = _mm256_set1_pd(f64::MIN_POSITIVE);
    let one = _mm256_set1_pd(1.0);
    // Lanes 0–3 and 4–7 of each eight-roller chunk, accumulated apart so
    // that their sums match the eight lanes of the other paths.
    let mut acc = [[_mm256_setzero_pd(); 2]; 2];
    let mut i = 0;
    while i + LANES <= set.padded {
        for (half, acc) in acc.iter_mut().enumerate() {
            let j = i + 4 * half;
            // SAFETY (all four loads): j + 4 ≤ padded ≤ MAX_ROLLERS, the
            // arrays' length.
            let oc = _mm256_loadu_pd(set.offset_cos.as_ptr().add(j));
            let os = _mm256_loadu_pd(set.offset_sin.as_ptr().add(j));
            let gap = _mm256_loadu_pd(set.gap_m.as_ptr().add(j));
            let first = _mm256_loadu_pd(set.first.as_ptr().add(j));
            let c = _mm256_sub_pd(_mm256_mul_pd(cos_set, oc), _mm256_mul_pd(sin_set, os));
            let s = _mm256_add_pd(_mm256_mul_pd(sin_set, oc), _mm256_mul_pd(cos_set, os));
            let mut delta = _mm256_add_pd(_mm256_mul_pd(dx, c), _mm256_mul_pd(dy, s));
            delta = _mm256_sub_pd(_mm256_sub_pd(delta, clearance), gap);
            delta = _mm256_sub_pd(delta, _mm256_mul_pd(first, first_depth));
            if RACE_FAULT {
                let along = _mm256_add_pd(_mm256_mul_pd(c, fault_c), _mm256_mul_pd(s, fault_s));
                let over = _mm256_cmp_pd::<_CMP_GT_OQ>(along, threshold);
                delta = _mm256_sub_pd(delta, _mm256_and_pd(over, depth));
            }
            let touching = _mm256_cmp_pd::<_CMP_GE_OQ>(delta, min_normal);
            if _mm256_movemask_pd(touching) == 0 {
                // No roller of these four touches (half the set lies outside
                // the load zone): their ±0 contributions change no sum.
                continue;
            }
            let safe = _mm256_blendv_pd(one, delta, touching);
            let p = _mm256_and_pd(_mm256_mul_pd(stiffness, pow_10_9(safe)), touching);
            acc[0] = _mm256_add_pd(acc[0], _mm256_mul_pd(p, c));
            acc[1] = _mm256_add_pd(acc[1], _mm256_mul_pd(p, s));
        }
        i += LANES;
    }
    let mut qx = [0.0; 4];
    let mut qy = [0.0; 4];
    // SAFETY: each array holds exactly one vector.
    _mm256_storeu_pd(qx.as_mut_ptr(), _mm256_add_pd(acc[0][0], acc[1][0]));
    _mm256_storeu_pd(qy.as_mut_ptr(), _mm256_add_pd(acc[0][1], acc[1][1]));
    (quad_total(&qx), quad_total(&qy))
}

/// `pow_10_9_normal` on four lanes.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn pow_10_9(delta: __m256d) -> __m256d {
    const LOW_BITS: i32 = ESTIMATE_LOW_BITS as i32;
    let two_52 = _mm256_set1_pd(TWO_52);
    let two_52_bits = _mm256_set1_epi64x(TWO_52_BITS as i64);
    let one_hi = _mm256_set1_pd(ESTIMATE_ONE_HI);
    let bits = _mm256_srli_epi64::<LOW_BITS>(_mm256_castpd_si256(delta));
    let hi = _mm256_sub_pd(
        _mm256_castsi256_pd(_mm256_or_si256(bits, two_52_bits)),
        two_52,
    );
    let scaled = _mm256_mul_pd(_mm256_sub_pd(hi, one_hi), _mm256_set1_pd(1.0 / 9.0));
    let z_hi = _mm256_sub_pd(
        _mm256_sub_pd(one_hi, scaled),
        _mm256_set1_pd(ESTIMATE_BIAS_HI),
    );
    let z_bits = _mm256_sub_epi64(
        _mm256_castpd_si256(_mm256_add_pd(z_hi, two_52)),
        two_52_bits,
    );
    let mut z = _mm256_castsi256_pd(_mm256_slli_epi64::<LOW_BITS>(z_bits));
    let one = _mm256_set1_pd(1.0);
    let [c1, c2, c3, c4, c5] = SERIES.map(|c| _mm256_set1_pd(c));
    for _ in 0..SERIES_STEPS {
        let dz = _mm256_mul_pd(delta, z);
        let z2 = _mm256_mul_pd(z, z);
        let z4 = _mm256_mul_pd(z2, z2);
        let z8 = _mm256_mul_pd(z4, z4);
        let eps = _mm256_sub_pd(one, _mm256_mul_pd(dz, z8));
        let e2 = _mm256_mul_pd(eps, eps);
        let e4 = _mm256_mul_pd(e2, e2);
        let a = _mm256_mul_pd(c1, eps);
        let b = _mm256_add_pd(c2, _mm256_mul_pd(c3, eps));
        let d = _mm256_add_pd(c4, _mm256_mul_pd(c5, eps));
        let s_minus_1 = _mm256_add_pd(_mm256_add_pd(a, _mm256_mul_pd(e2, b)), _mm256_mul_pd(e4, d));
        z = _mm256_add_pd(z, _mm256_mul_pd(z, s_minus_1));
    }
    let z2 = _mm256_mul_pd(z, z);
    let z4 = _mm256_mul_pd(z2, z2);
    _mm256_mul_pd(delta, _mm256_mul_pd(delta, _mm256_mul_pd(z4, z4)))
}
