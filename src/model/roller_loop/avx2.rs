//! The roller loop on AVX2, in `pulp`'s 256-bit vectors: four rollers per
//! vector, two vectors per eight-lane group.
//!
//! Operation for operation the same as [`RollerSet::forces_portable`] and
//! [`pow_10_9_normal`](crate::model::contact) (same order, no fused
//! multiply-add), so both give the same bits. Each `pulp` operation used
//! here is one AVX or AVX2 instruction (`mul_f64x4` is `vmulpd`,
//! `add_f64x4` is `vaddpd`); only its `mul_add_*` would fuse, and none is
//! used. The touch mask and the lane permutation have no typed `pulp`
//! form, so they are its safe wrappers of `_mm256_movemask_pd` and
//! `_mm256_permutevar8x32_ps`.

use pulp::x86::V3;
use pulp::{cast, f64x4, i64x4, m64x4, u64x4};

use super::{quad_total, Pack, RollerLoad, RollerSet, LANES};
use crate::model::contact::{
    ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52, TWO_52_BITS,
};

/// Σ P_i (cos θ_i, sin θ_i) of each bearing, out of line, compiled for
/// the instructions `simd` stands for.
pub(super) fn forces<const S: usize>(
    simd: V3,
    set: &RollerSet,
    load: &RollerLoad<S>,
) -> [(f64, f64); S] {
    simd.vectorize(Forces { simd, set, load })
}

/// [`forces_inline`]'s arguments, as the operation [`V3::vectorize`]
/// compiles for its instructions (a closure would not inline into it, and
/// every vector operation would become a call).
struct Forces<'a, const S: usize> {
    simd: V3,
    set: &'a RollerSet,
    load: &'a RollerLoad<S>,
}

impl<const S: usize> pulp::NullaryFnOnce for Forces<'_, S> {
    type Output = [(f64, f64); S];

    #[inline(always)]
    fn call(self) -> Self::Output {
        forces_inline(self.simd, self.set, self.load)
    }
}

/// The kernel itself, for inlining into a caller compiled for AVX2 (the
/// right-hand side's own AVX2 version).
///
/// AVX2 has no compress instruction, so the touching rollers of each
/// four-lane vector are moved to its front by a lane permutation looked up
/// from the touch mask ([`COMPRESS`]), the whole vector is stored at the
/// end of the list, and the length moves on by the count that touch.
#[inline(always)]
pub(crate) fn forces_inline<const S: usize>(
    simd: V3,
    set: &RollerSet,
    load: &RollerLoad<S>,
) -> [(f64, f64); S] {
    let mut pack = Pack::new();
    let cos_set = simd.splat_f64x4(load.direction.0);
    let sin_set = simd.splat_f64x4(load.direction.1);
    let clearance = simd.splat_f64x4(load.law.clearance_m);
    let min_normal = simd.splat_f64x4(f64::MIN_POSITIVE);
    let quads = |a| {
        pulp::as_arrays::<4, f64>(a)
            .0
            .iter()
            .copied()
            .map(cast::<_, f64x4>)
    };
    // The padding lanes past the last whole vector of four are skipped:
    // they never touch.
    let vectors = set.count.div_ceil(4);
    for (b, side) in load.sides.iter().enumerate() {
        let dx = simd.splat_f64x4(side.approach_m.0);
        let dy = simd.splat_f64x4(side.approach_m.1);
        let first_depth = simd.splat_f64x4(side.first_roller_depth_m);
        let fault_c = simd.splat_f64x4(side.race.cos_centre);
        let fault_s = simd.splat_f64x4(side.race.sin_centre);
        let threshold = simd.splat_f64x4(side.race.cos_half_arc);
        let depth = simd.splat_f64x4(side.race.depth_m);
        let rollers = quads(&set.offset_cos)
            .zip(quads(&set.offset_sin))
            .zip(quads(&set.gap_m))
            .zip(quads(&set.first))
            .take(vectors);
        for (((oc, os), gap), first) in rollers {
            let c = simd.sub_f64x4(simd.mul_f64x4(cos_set, oc), simd.mul_f64x4(sin_set, os));
            let s = simd.add_f64x4(simd.mul_f64x4(sin_set, oc), simd.mul_f64x4(cos_set, os));
            let mut delta = simd.add_f64x4(simd.mul_f64x4(dx, c), simd.mul_f64x4(dy, s));
            delta = simd.sub_f64x4(simd.sub_f64x4(delta, clearance), gap);
            delta = simd.sub_f64x4(delta, simd.mul_f64x4(first, first_depth));
            let along = simd.add_f64x4(simd.mul_f64x4(c, fault_c), simd.mul_f64x4(s, fault_s));
            let over = simd.cmp_gt_f64x4(along, threshold);
            delta = simd.sub_f64x4(delta, simd.and_f64x4(cast(over), depth));
            let touches = simd.cmp_ge_f64x4(delta, min_normal);
            let bits = simd.avx._mm256_movemask_pd(cast(touches)) as usize & ALL_TOUCH;
            let at = pack.len;
            // Outside the load zone (about half the vectors) nothing is
            // stored; inside it all four touch, and the lanes are already in
            // order. Only the vectors at the zone's edges are permuted.
            // SAFETY (all stores): at + 4 ≤ S·padded < PACK_LEN.
            match bits {
                0 => {}
                ALL_TOUCH => unsafe {
                    pack.store4(0, at, cast(delta));
                    pack.store4(1, at, cast(c));
                    pack.store4(2, at, cast(s));
                    pack.len += 4;
                },
                _ => unsafe {
                    let order = cast(COMPRESS[bits]);
                    pack.store4(0, at, compress(simd, delta, order));
                    pack.store4(1, at, compress(simd, c, order));
                    pack.store4(2, at, compress(simd, s, order));
                    pack.len += usize::from(TOUCHING[bits]);
                },
            }
        }
        pack.ends[b] = pack.len;
    }
    pack.zero_tail();

    // Lanes 0–3 and 4–7 of each eight-entry group, accumulated apart so
    // that their sums match the eight lanes of the other paths.
    let zero = simd.splat_f64x4(0.0);
    let mut acc = [[[zero; 2]; 2]; S];
    let mut j = 0;
    // Two groups at a time while there are two: the power is one long chain
    // of dependent multiplies, and four independent chains side by side
    // keep the multipliers busy where two leave them waiting on latency.
    while j + LANES < pack.len {
        accumulate::<4, S>(simd, &mut pack, load, j, &mut acc);
        j += 2 * LANES;
    }
    if j < pack.len {
        accumulate::<2, S>(simd, &mut pack, load, j, &mut acc);
    }
    let mut out = [(0.0, 0.0); S];
    for (o, [lo, hi]) in out.iter_mut().zip(acc) {
        *o = (total(simd, lo[0], hi[0]), total(simd, lo[1], hi[1]));
    }
    out
}

/// Adds the loads of the `V` four-lane vectors of packed entries from `j`
/// (a whole number of eight-entry groups) into each bearing's
/// accumulators: vector v goes into half v mod 2, in order, so every lane
/// sums its entries in the same order as the one-group-at-a-time paths.
#[inline(always)]
fn accumulate<const V: usize, const S: usize>(
    simd: V3,
    pack: &mut Pack,
    load: &RollerLoad<S>,
    j: usize,
    acc: &mut [[[f64x4; 2]; 2]; S],
) {
    let stiffness = simd.splat_f64x4(load.law.stiffness_n_per_m_10_9);
    let one = simd.splat_f64x4(1.0);
    let mut valid = [cast::<_, m64x4>(one); V];
    let (mut delta, mut c, mut s) = ([one; V], [one; V], [one; V]);
    for v in 0..V {
        let at = j + 4 * v;
        // SAFETY: at + 4 ≤ len + LANES, all written (zero_tail).
        unsafe {
            delta[v] = cast(pack.load4(0, at));
            c[v] = cast(pack.load4(1, at));
            s[v] = cast(pack.load4(2, at));
        }
        valid[v] = lanes_within(simd, 0, pack.len, at);
        delta[v] = simd.select_f64x4(valid[v], delta[v], one);
    }
    let power = pow_10_9(simd, delta);
    for v in 0..V {
        let at = j + 4 * v;
        let p = simd.and_f64x4(simd.mul_f64x4(stiffness, power[v]), cast(valid[v]));
        let (px, py) = (simd.mul_f64x4(p, c[v]), simd.mul_f64x4(p, s[v]));
        let mut lo = 0;
        for (b, acc) in acc.iter_mut().enumerate() {
            let mine: f64x4 = cast(lanes_within(simd, lo, pack.ends[b], at));
            let half = &mut acc[v % 2];
            half[0] = simd.add_f64x4(half[0], simd.and_f64x4(mine, px));
            half[1] = simd.add_f64x4(half[1], simd.and_f64x4(mine, py));
            lo = pack.ends[b];
        }
    }
}

/// All-ones in the lanes l (0–3) with `lo` ≤ `at` + l < `hi`.
#[inline(always)]
fn lanes_within(simd: V3, lo: usize, hi: usize, at: usize) -> m64x4 {
    // Indices are below PACK_LEN, far inside i64.
    let index = simd.wrapping_add_i64x4(simd.splat_i64x4(at as i64), i64x4(0, 1, 2, 3));
    let below_hi = simd.cmp_gt_i64x4(simd.splat_i64x4(hi as i64), index);
    let below_lo = simd.cmp_gt_i64x4(simd.splat_i64x4(lo as i64), index);
    simd.andnot_m64x4(below_lo, below_hi)
}

/// The touch mask of a vector whose four lanes all touch.
const ALL_TOUCH: usize = 0b1111;

/// For each 4-bit mask of touching lanes, the 32-bit lane order that moves
/// those f64 lanes, in order, to the front (the rest is don't-care): AVX2
/// has no compress instruction.
const COMPRESS: [[i32; 8]; 16] = compress_table();

/// The number of set bits of each 4-bit touch mask.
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
fn compress(simd: V3, v: f64x4, order: core::arch::x86_64::__m256i) -> [f64; 4] {
    cast(simd.avx2._mm256_permutevar8x32_ps(cast(v), order))
}

/// `lane_total` of lanes 0–3 (`lo`) and 4–7 (`hi`).
#[inline(always)]
fn total(simd: V3, lo: f64x4, hi: f64x4) -> f64 {
    quad_total(&cast(simd.add_f64x4(lo, hi)))
}

/// `pow_10_9_normal` on `V` vectors of four lanes, step by step across the
/// vectors so that their chains interleave.
#[inline(always)]
fn pow_10_9<const V: usize>(simd: V3, delta: [f64x4; V]) -> [f64x4; V] {
    const LOW_BITS: i32 = ESTIMATE_LOW_BITS as i32;
    let two_52 = simd.splat_f64x4(TWO_52);
    let two_52_bits = simd.splat_u64x4(TWO_52_BITS);
    let one_hi = simd.splat_f64x4(ESTIMATE_ONE_HI);
    let ninth = simd.splat_f64x4(1.0 / 9.0);
    let bias = simd.splat_f64x4(ESTIMATE_BIAS_HI);
    let mut z = [two_52; V];
    for v in 0..V {
        let bits = simd.shr_const_u64x4::<LOW_BITS>(cast(delta[v]));
        let hi = simd.sub_f64x4(cast(simd.or_u64x4(bits, two_52_bits)), two_52);
        let scaled = simd.mul_f64x4(simd.sub_f64x4(hi, one_hi), ninth);
        let z_hi = simd.sub_f64x4(simd.sub_f64x4(one_hi, scaled), bias);
        let z_bits: u64x4 =
            simd.wrapping_sub_u64x4(cast(simd.add_f64x4(z_hi, two_52)), two_52_bits);
        z[v] = cast(simd.shl_const_u64x4::<LOW_BITS>(z_bits));
    }
    let one = simd.splat_f64x4(1.0);
    let [c1, c2, c3, c4, c5] = SERIES.map(|c| simd.splat_f64x4(c));
    for _ in 0..SERIES_STEPS {
        for v in 0..V {
            let z = &mut z[v];
            let dz = simd.mul_f64x4(delta[v], *z);
            let z2 = simd.mul_f64x4(*z, *z);
            let z4 = simd.mul_f64x4(z2, z2);
            let z8 = simd.mul_f64x4(z4, z4);
            let eps = simd.sub_f64x4(one, simd.mul_f64x4(dz, z8));
            let e2 = simd.mul_f64x4(eps, eps);
            let e4 = simd.mul_f64x4(e2, e2);
            let a = simd.mul_f64x4(c1, eps);
            let b = simd.add_f64x4(c2, simd.mul_f64x4(c3, eps));
            let d = simd.add_f64x4(c4, simd.mul_f64x4(c5, eps));
            let s_minus_1 = simd.add_f64x4(
                simd.add_f64x4(a, simd.mul_f64x4(e2, b)),
                simd.mul_f64x4(e4, d),
            );
            *z = simd.add_f64x4(*z, simd.mul_f64x4(*z, s_minus_1));
        }
    }
    let mut out = z;
    for v in 0..V {
        let z2 = simd.mul_f64x4(z[v], z[v]);
        let z4 = simd.mul_f64x4(z2, z2);
        out[v] = simd.mul_f64x4(delta[v], simd.mul_f64x4(delta[v], simd.mul_f64x4(z4, z4)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compress_table_moves_each_masks_lanes_to_the_front_in_order() {
        let Some(simd) = V3::try_new() else {
            eprintln!("skipped: this CPU has no AVX2");
            return;
        };
        for bits in 0..16usize {
            let kept: Vec<f64> = (0..4)
                .filter(|l| bits & (1 << l) != 0)
                .map(|l| 10.0 + l as f64)
                .collect();
            let out = simd
                .vectorize(|| compress(simd, f64x4(10.0, 11.0, 12.0, 13.0), cast(COMPRESS[bits])));
            assert_eq!(&out[..kept.len()], &kept[..], "mask {bits:04b}");
            assert_eq!(usize::from(TOUCHING[bits]), kept.len(), "mask {bits:04b}");
        }
    }
}
