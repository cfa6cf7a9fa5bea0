//! The roller loop on AVX2: four rollers per 256-bit vector, two vectors
//! per eight-lane group.
//!
//! Operation for operation the same as [`RollerSet::forces_portable`] and
//! [`pow_10_9_normal`](crate::model::contact) (same order, no fused
//! multiply-add), so both give the same bits.

use std::arch::x86_64::*;

use super::{quad_total, Pack, RollerLoad, RollerSet, LANES};
use crate::model::contact::{
    ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52, TWO_52_BITS,
};

/// Σ P_i (cos θ_i, sin θ_i) of each bearing.
///
/// AVX2 has no compress instruction, so the touching rollers of each
/// four-lane vector are moved to its front by a lane permutation looked up
/// from the touch mask ([`COMPRESS`]), the whole vector is stored at the
/// end of the list, and the length moves on by the count that touch. The
/// deflections before and the power after are four-lane vectors.
///
/// # Safety
/// The CPU must support AVX2.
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
    let min_normal = _mm256_set1_pd(f64::MIN_POSITIVE);
    for (b, side) in load.sides.iter().enumerate() {
        let dx = _mm256_set1_pd(side.approach_m.0);
        let dy = _mm256_set1_pd(side.approach_m.1);
        let first_depth = _mm256_set1_pd(side.first_roller_depth_m);
        let fault_c = _mm256_set1_pd(side.race.cos_centre);
        let fault_s = _mm256_set1_pd(side.race.sin_centre);
        let threshold = _mm256_set1_pd(side.race.cos_half_arc);
        let depth = _mm256_set1_pd(side.race.depth_m);
        let mut j = 0;
        while j < set.count {
            // SAFETY (all four loads): j < count, so j + 4 ≤ padded (a
            // multiple of 8, hence of 4) ≤ MAX_ROLLERS, the arrays' length.
            // The padding lanes past the last whole vector of four are
            // skipped: they never touch.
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
            let touches = _mm256_cmp_pd::<_CMP_GE_OQ>(delta, min_normal);
            let bits = _mm256_movemask_pd(touches) as usize;
            let at = pack.len;
            // Outside the load zone (about half the vectors) nothing is
            // stored; inside it all four touch, and the lanes are already in
            // order. Only the vectors at the zone's edges are permuted.
            // SAFETY (all stores): at + 4 ≤ S·padded < PACK_LEN.
            match bits {
                0 => {}
                ALL_TOUCH => {
                    _mm256_storeu_pd(pack.ptr(0, at), delta);
                    _mm256_storeu_pd(pack.ptr(1, at), c);
                    _mm256_storeu_pd(pack.ptr(2, at), s);
                    pack.len += 4;
                }
                _ => {
                    // SAFETY: `bits` < 16, the table's length.
                    let order = _mm256_loadu_si256(COMPRESS.get_unchecked(bits).as_ptr().cast());
                    _mm256_storeu_pd(pack.ptr(0, at), compress(delta, order));
                    _mm256_storeu_pd(pack.ptr(1, at), compress(c, order));
                    _mm256_storeu_pd(pack.ptr(2, at), compress(s, order));
                    pack.len += usize::from(TOUCHING[bits]);
                }
            }
        }
        pack.ends[b] = pack.len;
    }
    pack.zero_tail();

    // Lanes 0–3 and 4–7 of each eight-entry group, accumulated apart so
    // that their sums match the eight lanes of the other paths.
    let mut acc = [[[_mm256_setzero_pd(); 2]; 2]; S];
    let mut j = 0;
    // Two groups at a time while there are two: the power is one long chain
    // of dependent multiplies, and four independent chains side by side
    // keep the multipliers busy where two leave them waiting on latency.
    while j + LANES < pack.len {
        accumulate::<4, S>(&mut pack, load, j, &mut acc);
        j += 2 * LANES;
    }
    if j < pack.len {
        accumulate::<2, S>(&mut pack, load, j, &mut acc);
    }
    // A loop, not `map`: a closure is compiled without the caller's target
    // features, and its intrinsics would not inline.
    let mut out = [(0.0, 0.0); S];
    for (o, [lo, hi]) in out.iter_mut().zip(acc) {
        *o = (total(lo[0], hi[0]), total(lo[1], hi[1]));
    }
    out
}

/// Adds the loads of the `V` four-lane vectors of packed entries from `j`
/// (a whole number of eight-entry groups) into each bearing's
/// accumulators: vector v goes into half v mod 2, in order, so every lane
/// sums its entries in the same order as the one-group-at-a-time paths.
#[inline(always)]
unsafe fn accumulate<const V: usize, const S: usize>(
    pack: &mut Pack,
    load: &RollerLoad<S>,
    j: usize,
    acc: &mut [[[__m256d; 2]; 2]; S],
) {
    let stiffness = _mm256_set1_pd(load.law.stiffness_n_per_m_10_9);
    let one = _mm256_set1_pd(1.0);
    let (mut delta, mut c, mut s, mut valid) = ([one; V], [one; V], [one; V], [one; V]);
    for v in 0..V {
        let at = j + 4 * v;
        // SAFETY: at < len + LANES, all written (zero_tail).
        delta[v] = _mm256_loadu_pd(pack.ptr(0, at));
        c[v] = _mm256_loadu_pd(pack.ptr(1, at));
        s[v] = _mm256_loadu_pd(pack.ptr(2, at));
        valid[v] = lanes_within(0, pack.len, at);
        delta[v] = _mm256_blendv_pd(one, delta[v], valid[v]);
    }
    let power = pow_10_9(delta);
    for v in 0..V {
        let at = j + 4 * v;
        let p = _mm256_and_pd(_mm256_mul_pd(stiffness, power[v]), valid[v]);
        let (px, py) = (_mm256_mul_pd(p, c[v]), _mm256_mul_pd(p, s[v]));
        let mut lo = 0;
        for (b, acc) in acc.iter_mut().enumerate() {
            let mine = lanes_within(lo, pack.ends[b], at);
            let half = &mut acc[v % 2];
            half[0] = _mm256_add_pd(half[0], _mm256_and_pd(mine, px));
            half[1] = _mm256_add_pd(half[1], _mm256_and_pd(mine, py));
            lo = pack.ends[b];
        }
    }
}

/// All-ones in the lanes l (0–3) with `lo` ≤ `at` + l < `hi`, compared in
/// vector lanes (building the mask from its bits one lane at a time cost
/// 5 % of a replication).
#[inline(always)]
unsafe fn lanes_within(lo: usize, hi: usize, at: usize) -> __m256d {
    // Indices are below PACK_LEN, far inside i64.
    let index = _mm256_add_epi64(_mm256_set1_epi64x(at as i64), _mm256_set_epi64x(3, 2, 1, 0));
    let below_hi = _mm256_cmpgt_epi64(_mm256_set1_epi64x(hi as i64), index);
    let below_lo = _mm256_cmpgt_epi64(_mm256_set1_epi64x(lo as i64), index);
    _mm256_castsi256_pd(_mm256_andnot_si256(below_lo, below_hi))
}

/// The touch mask of a vector whose four lanes all touch.
const ALL_TOUCH: usize = 0b1111;

/// For each 4-bit mask of touching lanes, the 32-bit lane order that moves
/// those f64 lanes, in order, to the front (the rest is don't-care): AVX2
/// has no compress instruction.
const COMPRESS: [[i32; 8]; 16] = compress_table();

/// The number of set bits of each 4-bit touch mask (a table, not
/// `count_ones` at run time: POPCNT is not among AVX2's features).
const TOUCHING: [u8; 16] = {
    let mut table = [0; 16];
    let mut bits = 0;
    while bits < 16 {
        table[bits] = (bits as u32).count_ones() as u8;
        bits += 1;
    }
    table
};

const fn compress_table() -> [[i32; 8]; 16] {
    let mut table = [[0; 8]; 16];
    let mut bits = 0;
    while bits < 16 {
        let (mut lane, mut to): (i32, usize) = (0, 0);
        while lane < 4 {
            if bits & (1 << lane) != 0 {
                // f64 lane `lane` is 32-bit lanes 2·lane and 2·lane + 1.
                table[bits][2 * to] = 2 * lane;
                table[bits][2 * to + 1] = 2 * lane + 1;
                to += 1;
            }
            lane += 1;
        }
        bits += 1;
    }
    table
}

/// The lanes of `v` in the order `order` (from [`COMPRESS`]).
#[inline(always)]
unsafe fn compress(v: __m256d, order: __m256i) -> __m256d {
    _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), order))
}

/// `lane_total` of lanes 0–3 (`lo`) and 4–7 (`hi`).
#[inline(always)]
unsafe fn total(lo: __m256d, hi: __m256d) -> f64 {
    let mut q = [0.0; 4];
    // SAFETY: `q` holds exactly one vector.
    _mm256_storeu_pd(q.as_mut_ptr(), _mm256_add_pd(lo, hi));
    quad_total(&q)
}

/// `pow_10_9_normal` on `V` vectors of four lanes, step by step across the
/// vectors so that their chains interleave.
#[inline(always)]
unsafe fn pow_10_9<const V: usize>(delta: [__m256d; V]) -> [__m256d; V] {
    const LOW_BITS: i32 = ESTIMATE_LOW_BITS as i32;
    let two_52 = _mm256_set1_pd(TWO_52);
    let two_52_bits = _mm256_set1_epi64x(TWO_52_BITS as i64);
    let one_hi = _mm256_set1_pd(ESTIMATE_ONE_HI);
    let ninth = _mm256_set1_pd(1.0 / 9.0);
    let bias = _mm256_set1_pd(ESTIMATE_BIAS_HI);
    let mut z = [two_52; V];
    for v in 0..V {
        let bits = _mm256_srli_epi64::<LOW_BITS>(_mm256_castpd_si256(delta[v]));
        let hi = _mm256_sub_pd(
            _mm256_castsi256_pd(_mm256_or_si256(bits, two_52_bits)),
            two_52,
        );
        let scaled = _mm256_mul_pd(_mm256_sub_pd(hi, one_hi), ninth);
        let z_hi = _mm256_sub_pd(_mm256_sub_pd(one_hi, scaled), bias);
        let z_bits = _mm256_sub_epi64(
            _mm256_castpd_si256(_mm256_add_pd(z_hi, two_52)),
            two_52_bits,
        );
        z[v] = _mm256_castsi256_pd(_mm256_slli_epi64::<LOW_BITS>(z_bits));
    }
    let one = _mm256_set1_pd(1.0);
    let [c1, c2, c3, c4, c5] = [
        _mm256_set1_pd(SERIES[0]),
        _mm256_set1_pd(SERIES[1]),
        _mm256_set1_pd(SERIES[2]),
        _mm256_set1_pd(SERIES[3]),
        _mm256_set1_pd(SERIES[4]),
    ];
    for _ in 0..SERIES_STEPS {
        for v in 0..V {
            let z = &mut z[v];
            let dz = _mm256_mul_pd(delta[v], *z);
            let z2 = _mm256_mul_pd(*z, *z);
            let z4 = _mm256_mul_pd(z2, z2);
            let z8 = _mm256_mul_pd(z4, z4);
            let eps = _mm256_sub_pd(one, _mm256_mul_pd(dz, z8));
            let e2 = _mm256_mul_pd(eps, eps);
            let e4 = _mm256_mul_pd(e2, e2);
            let a = _mm256_mul_pd(c1, eps);
            let b = _mm256_add_pd(c2, _mm256_mul_pd(c3, eps));
            let d = _mm256_add_pd(c4, _mm256_mul_pd(c5, eps));
            let s_minus_1 =
                _mm256_add_pd(_mm256_add_pd(a, _mm256_mul_pd(e2, b)), _mm256_mul_pd(e4, d));
            *z = _mm256_add_pd(*z, _mm256_mul_pd(*z, s_minus_1));
        }
    }
    let mut out = z;
    for v in 0..V {
        let z2 = _mm256_mul_pd(z[v], z[v]);
        let z4 = _mm256_mul_pd(z2, z2);
        out[v] = _mm256_mul_pd(delta[v], _mm256_mul_pd(delta[v], _mm256_mul_pd(z4, z4)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compress_table_moves_each_masks_lanes_to_the_front_in_order() {
        if crate::solver::Avx2::detect().is_none() {
            eprintln!("skipped: this CPU has no AVX2");
            return;
        }
        for bits in 0..16usize {
            let kept: Vec<f64> = (0..4)
                .filter(|l| bits & (1 << l) != 0)
                .map(|l| 10.0 + l as f64)
                .collect();
            let mut out = [0.0; 4];
            // SAFETY: the CPU reports AVX2; `out` holds one vector.
            unsafe {
                let v = _mm256_set_pd(13.0, 12.0, 11.0, 10.0);
                let order = _mm256_loadu_si256(COMPRESS[bits].as_ptr().cast());
                _mm256_storeu_pd(out.as_mut_ptr(), compress(v, order));
            }
            assert_eq!(&out[..kept.len()], &kept[..], "mask {bits:04b}");
            assert_eq!(usize::from(TOUCHING[bits]), kept.len(), "mask {bits:04b}");
        }
    }
}
