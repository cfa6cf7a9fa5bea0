//! The roller loop on AVX2: four rollers per 256-bit vector, two vectors
//! per eight-lane group.
//!
//! Operation for operation the same as [`RollerSet::forces_portable`] and
//! [`pow_10_9_normal`](crate::model::contact) (same order, no fused
//! multiply-add), so both give the same bits.

use std::arch::x86_64::*;

use super::{quad_total, range_mask, Pack, RollerLoad, RollerSet, LANES};
use crate::model::contact::{
    ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52, TWO_52_BITS,
};

/// Σ P_i (cos θ_i, sin θ_i) of each bearing.
///
/// AVX2 has no compress instruction, so the touching rollers are packed
/// lane by lane (without a branch: each entry is written, and the length
/// moves on only if it touches); the deflections before and the power
/// after are four-lane vectors.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(test)]
#[target_feature(enable = "avx2")]
pub(super) unsafe fn forces<const S: usize>(
    set: &RollerSet,
    load: &RollerLoad<S>,
) -> [(f64, f64); S] {
    forces_inline(set, load)
}

/// The kernel itself, for inlining into a caller compiled for AVX2 (the
/// right-hand side's own AVX2 version), where its intrinsics inline too.
///
/// # Safety
/// The CPU must support AVX2.
#[inline(always)]
pub(crate) unsafe fn forces_inline<const S: usize>(
    set: &RollerSet,
    load: &RollerLoad<S>,
) -> [(f64, f64); S] {
    let mut pack = Pack::new();
    let cos_set = _mm256_set1_pd(load.direction.0);
    let sin_set = _mm256_set1_pd(load.direction.1);
    let clearance = _mm256_set1_pd(load.law.clearance_m);
    for (b, side) in load.sides.iter().enumerate() {
        let dx = _mm256_set1_pd(side.approach_m.0);
        let dy = _mm256_set1_pd(side.approach_m.1);
        let first_depth = _mm256_set1_pd(side.first_roller_depth_m);
        let fault_c = _mm256_set1_pd(side.race.cos_centre);
        let fault_s = _mm256_set1_pd(side.race.sin_centre);
        let threshold = _mm256_set1_pd(side.race.cos_half_arc);
        let depth = _mm256_set1_pd(side.race.depth_m);
        let mut j = 0;
        while j + 4 <= set.padded {
            // SAFETY (all four loads): j + 4 ≤ padded ≤ MAX_ROLLERS, the
            // arrays' length.
            let oc = _mm256_loadu_pd(set.offset_cos.as_ptr().add(j));
            let os = _mm256_loadu_pd(set.offset_sin.as_ptr().add(j));
            let gap = _mm256_loadu_pd(set.gap_m.as_ptr().add(j));
            let first = _mm256_loadu_pd(set.first.as_ptr().add(j));
            j += 4;
            let c = _mm256_sub_pd(_mm256_mul_pd(cos_set, oc), _mm256_mul_pd(sin_set, os));
            let s = _mm256_add_pd(_mm256_mul_pd(sin_set, oc), _mm256_mul_pd(cos_set, os));
            let mut delta = _mm256_add_pd(_mm256_mul_pd(dx, c), _mm256_mul_pd(dy, s));
            delta = _mm256_sub_pd(_mm256_sub_pd(delta, clearance), gap);
            delta = _mm256_sub_pd(delta, _mm256_mul_pd(first, first_depth));
            let along = _mm256_add_pd(_mm256_mul_pd(c, fault_c), _mm256_mul_pd(s, fault_s));
            let over = _mm256_cmp_pd::<_CMP_GT_OQ>(along, threshold);
            delta = _mm256_sub_pd(delta, _mm256_and_pd(over, depth));
            let (mut d, mut cs, mut ss) = ([0.0; 4], [0.0; 4], [0.0; 4]);
            // SAFETY: each array holds exactly one vector.
            _mm256_storeu_pd(d.as_mut_ptr(), delta);
            _mm256_storeu_pd(cs.as_mut_ptr(), c);
            _mm256_storeu_pd(ss.as_mut_ptr(), s);
            for ((d, c), s) in d.into_iter().zip(cs).zip(ss) {
                let at = pack.len;
                // SAFETY: at < S·padded ≤ PACK_LEN.
                pack.ptr(0, at).write(d);
                pack.ptr(1, at).write(c);
                pack.ptr(2, at).write(s);
                pack.len += usize::from(d >= f64::MIN_POSITIVE);
            }
        }
        pack.ends[b] = pack.len;
    }
    pack.zero_tail();

    let stiffness = _mm256_set1_pd(load.law.stiffness_n_per_m_10_9);
    let one = _mm256_set1_pd(1.0);
    // Lanes 0–3 and 4–7 of each eight-entry group, accumulated apart so
    // that their sums match the eight lanes of the other paths.
    let mut acc = [[[_mm256_setzero_pd(); 2]; 2]; S];
    let mut j = 0;
    while j < pack.len {
        for half in 0..2 {
            let at = j + 4 * half;
            // SAFETY: at < len + LANES, all written.
            let delta = _mm256_loadu_pd(pack.ptr(0, at));
            let c = _mm256_loadu_pd(pack.ptr(1, at));
            let s = _mm256_loadu_pd(pack.ptr(2, at));
            let valid = lane_mask(range_mask(0, pack.len, j) >> (4 * half));
            let safe = _mm256_blendv_pd(one, delta, valid);
            let p = _mm256_and_pd(_mm256_mul_pd(stiffness, pow_10_9(safe)), valid);
            let (px, py) = (_mm256_mul_pd(p, c), _mm256_mul_pd(p, s));
            let mut lo = 0;
            for (b, acc) in acc.iter_mut().enumerate() {
                let mine = lane_mask(range_mask(lo, pack.ends[b], j) >> (4 * half));
                acc[half][0] = _mm256_add_pd(acc[half][0], _mm256_and_pd(mine, px));
                acc[half][1] = _mm256_add_pd(acc[half][1], _mm256_and_pd(mine, py));
                lo = pack.ends[b];
            }
        }
        j += LANES;
    }
    // A loop, not `map`: a closure is compiled without the caller's target
    // features, and its intrinsics would not inline.
    let mut out = [(0.0, 0.0); S];
    for (o, [lo, hi]) in out.iter_mut().zip(acc) {
        *o = (total(lo[0], hi[0]), total(lo[1], hi[1]));
    }
    out
}

/// All-ones in the lanes of the low four bits of `bits`.
#[inline(always)]
unsafe fn lane_mask(bits: u8) -> __m256d {
    let bit = |l: u8| if bits & (1 << l) != 0 { -1i64 } else { 0 };
    _mm256_castsi256_pd(_mm256_set_epi64x(bit(3), bit(2), bit(1), bit(0)))
}

/// `lane_total` of lanes 0–3 (`lo`) and 4–7 (`hi`).
#[inline(always)]
unsafe fn total(lo: __m256d, hi: __m256d) -> f64 {
    let mut q = [0.0; 4];
    // SAFETY: `q` holds exactly one vector.
    _mm256_storeu_pd(q.as_mut_ptr(), _mm256_add_pd(lo, hi));
    quad_total(&q)
}

/// `pow_10_9_normal` on four lanes.
#[inline(always)]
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
    let [c1, c2, c3, c4, c5] = [
        _mm256_set1_pd(SERIES[0]),
        _mm256_set1_pd(SERIES[1]),
        _mm256_set1_pd(SERIES[2]),
        _mm256_set1_pd(SERIES[3]),
        _mm256_set1_pd(SERIES[4]),
    ];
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
