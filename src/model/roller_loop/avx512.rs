//! The roller loop on AVX-512F: eight rollers per 512-bit vector, the
//! touching ones packed with `vcompresspd`.
//!
//! Operation for operation the same as [`RollerSet::forces_portable`] and
//! `pow_10_9_normal` in `contact.rs` (same order, no fused multiply-add),
//! so all paths give the same bits.

use std::arch::x86_64::*;

use super::{quad_total, range_mask, Pack, RollerLoad, RollerSet, LANES};
use crate::model::contact::{
    ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52, TWO_52_BITS,
};

/// Σ P_i (cos θ_i, sin θ_i) of each bearing.
///
/// # Safety
/// The CPU must support AVX-512F.
#[cfg(test)]
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn forces<const S: usize>(
    set: &RollerSet,
    load: &RollerLoad<S>,
) -> [(f64, f64); S] {
    forces_inline(set, load)
}

/// The kernel itself, for inlining into a caller compiled for AVX-512F (the
/// right-hand side's own AVX-512F version), where its intrinsics inline too.
///
/// # Safety
/// The CPU must support AVX-512F.
#[inline(always)]
pub(crate) unsafe fn forces_inline<const S: usize>(
    set: &RollerSet,
    load: &RollerLoad<S>,
) -> [(f64, f64); S] {
    let mut pack = Pack::new();
    let cos_set = _mm512_set1_pd(load.direction.0);
    let sin_set = _mm512_set1_pd(load.direction.1);
    let clearance = _mm512_set1_pd(load.law.clearance_m);
    let min_normal = _mm512_set1_pd(f64::MIN_POSITIVE);
    for (b, side) in load.sides.iter().enumerate() {
        let dx = _mm512_set1_pd(side.approach_m.0);
        let dy = _mm512_set1_pd(side.approach_m.1);
        let first_depth = _mm512_set1_pd(side.first_roller_depth_m);
        let fault_c = _mm512_set1_pd(side.race.cos_centre);
        let fault_s = _mm512_set1_pd(side.race.sin_centre);
        let threshold = _mm512_set1_pd(side.race.cos_half_arc);
        let depth = _mm512_set1_pd(side.race.depth_m);
        let race_fault = side.race.depth_m != 0.0;
        let roller_defect = side.first_roller_depth_m != 0.0;
        let mut i = 0;
        while i + LANES <= set.padded {
            // SAFETY (all four loads): i + LANES ≤ padded ≤ MAX_ROLLERS, the
            // arrays' length.
            let oc = _mm512_loadu_pd(set.offset_cos.as_ptr().add(i));
            let os = _mm512_loadu_pd(set.offset_sin.as_ptr().add(i));
            let gap = _mm512_loadu_pd(set.gap_m.as_ptr().add(i));
            let first = _mm512_loadu_pd(set.first.as_ptr().add(i));
            // Roller 1, the only one a roller defect drops, is in chunk 0.
            let holds_roller_one = i == 0;
            i += LANES;
            let c = _mm512_sub_pd(_mm512_mul_pd(cos_set, oc), _mm512_mul_pd(sin_set, os));
            let s = _mm512_add_pd(_mm512_mul_pd(sin_set, oc), _mm512_mul_pd(cos_set, os));
            let mut delta = _mm512_add_pd(_mm512_mul_pd(dx, c), _mm512_mul_pd(dy, s));
            delta = _mm512_sub_pd(_mm512_sub_pd(delta, clearance), gap);
            // The roller-1 and race terms subtract an exact zero where they
            // do not apply (other chunks, no such fault), so skipping them
            // there leaves the bits of the portable path.
            if holds_roller_one && roller_defect {
                delta = _mm512_sub_pd(delta, _mm512_mul_pd(first, first_depth));
            }
            if race_fault {
                let along = _mm512_add_pd(_mm512_mul_pd(c, fault_c), _mm512_mul_pd(s, fault_s));
                let over = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(along, threshold);
                delta = _mm512_sub_pd(delta, _mm512_maskz_mov_pd(over, depth));
            }
            let touching = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(delta, min_normal);
            // Whole-vector stores of the compressed lanes: the next group
            // overwrites the slack. SAFETY: len + LANES ≤ PACK_LEN, since
            // len counts at most the S·padded − LANES rollers before these.
            let at = pack.len;
            _mm512_storeu_pd(pack.ptr(0, at), _mm512_maskz_compress_pd(touching, delta));
            _mm512_storeu_pd(pack.ptr(1, at), _mm512_maskz_compress_pd(touching, c));
            _mm512_storeu_pd(pack.ptr(2, at), _mm512_maskz_compress_pd(touching, s));
            pack.len += touching.count_ones() as usize;
        }
        pack.ends[b] = pack.len;
    }
    pack.zero_tail();

    let stiffness = _mm512_set1_pd(load.law.stiffness_n_per_m_10_9);
    let one = _mm512_set1_pd(1.0);
    let mut acc = [[_mm512_setzero_pd(); 2]; S];
    let mut j = 0;
    while j < pack.len {
        // SAFETY: j < len and len + LANES entries are written.
        let delta = _mm512_loadu_pd(pack.ptr(0, j));
        let c = _mm512_loadu_pd(pack.ptr(1, j));
        let s = _mm512_loadu_pd(pack.ptr(2, j));
        let valid = range_mask(0, pack.len, j);
        let safe = _mm512_mask_blend_pd(valid, one, delta);
        let p = _mm512_maskz_mov_pd(valid, _mm512_mul_pd(stiffness, pow_10_9(safe)));
        let (px, py) = (_mm512_mul_pd(p, c), _mm512_mul_pd(p, s));
        let mut lo = 0;
        for (b, acc) in acc.iter_mut().enumerate() {
            let mine = range_mask(lo, pack.ends[b], j);
            acc[0] = _mm512_add_pd(acc[0], _mm512_maskz_mov_pd(mine, px));
            acc[1] = _mm512_add_pd(acc[1], _mm512_maskz_mov_pd(mine, py));
            lo = pack.ends[b];
        }
        j += LANES;
    }
    // A loop, not `map`: a closure is compiled without the caller's target
    // features, and its intrinsics would not inline.
    let mut out = [(0.0, 0.0); S];
    for (o, [x, y]) in out.iter_mut().zip(acc) {
        *o = (total(x), total(y));
    }
    out
}

/// `lane_total` of one vector.
#[inline(always)]
unsafe fn total(acc: __m512d) -> f64 {
    let half = _mm256_add_pd(
        _mm512_castpd512_pd256(acc),
        _mm512_extractf64x4_pd::<1>(acc),
    );
    let mut q = [0.0; 4];
    // SAFETY: `q` holds exactly one 256-bit vector.
    _mm256_storeu_pd(q.as_mut_ptr(), half);
    quad_total(&q)
}

/// `pow_10_9_normal` on eight lanes.
#[inline(always)]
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
    let [c1, c2, c3, c4, c5] = [
        _mm512_set1_pd(SERIES[0]),
        _mm512_set1_pd(SERIES[1]),
        _mm512_set1_pd(SERIES[2]),
        _mm512_set1_pd(SERIES[3]),
        _mm512_set1_pd(SERIES[4]),
    ];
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
