//! The roller loop as lane-wise operations on arrays of four f64, which
//! the compiler turns into the vectors of the code path the caller is
//! compiled for (two-lane SSE2 on the baseline, four-lane AVX2 in the
//! right-hand side's AVX2 copy): no intrinsic.
//!
//! Step for step the algorithm of [`RollerSet::forces_portable`] laid out
//! as vectors of four: the deflections of four rollers at a time, the
//! touching ones packed to the front of each vector (a lane's place is the
//! count of touching lanes before it), the power over the packed list two
//! eight-entry groups at a time (four independent chains of dependent
//! multiplies), each four-lane vector into its half of the eight-lane
//! accumulator. Element-wise IEEE operations in the reference's order, so
//! the same bits (tested).

use super::{quad_total, Pack, RollerLoad, RollerSet, LANES};
use crate::model::contact::ContactLaw;

/// Lanes of one vector.
const W: usize = 4;

/// Σ P_i (cos θ_i, sin θ_i) of each bearing.
#[inline(always)]
pub(super) fn forces<const S: usize>(set: &RollerSet, load: &RollerLoad<S>) -> [(f64, f64); S] {
    let mut pack = Pack::new();
    let (cos_set, sin_set) = load.direction;
    // Whole vectors of four up to the last roller: the padding lanes past
    // them never touch.
    let vectors = set.count.div_ceil(W);
    for (b, side) in load.sides.iter().enumerate() {
        let rollers = set
            .offset_cos
            .chunks_exact(W)
            .zip(set.offset_sin.chunks_exact(W));
        let extra = set.gap_m.chunks_exact(W).zip(set.first.chunks_exact(W));
        for ((oc, os), (gap, first)) in rollers.zip(extra).take(vectors) {
            let (mut delta, mut c, mut s) = ([0.0; W], [0.0; W], [0.0; W]);
            let mut touches = [false; W];
            for l in 0..W {
                c[l] = cos_set * oc[l] - sin_set * os[l];
            }
            for l in 0..W {
                s[l] = sin_set * oc[l] + cos_set * os[l];
            }
            for l in 0..W {
                delta[l] = side.deflection_m(&load.law, c[l], s[l], gap[l], first[l]);
            }
            for l in 0..W {
                touches[l] = ContactLaw::touches(delta[l]);
            }
            // Each touching lane to the count of touching lanes before it;
            // a lane that does not touch is written where the next one
            // goes, and overwritten (or left as slack past the end).
            let mut at = pack.len;
            for l in 0..W {
                // SAFETY: at < len + W ≤ S·padded < PACK_LEN.
                unsafe { pack.put(at, [delta[l], c[l], s[l]]) };
                at += usize::from(touches[l]);
            }
            pack.len = at;
        }
        pack.ends[b] = pack.len;
    }
    pack.zero_tail();

    // Lanes 0–3 and 4–7 of each eight-entry group, accumulated apart so
    // that their sums match the eight lanes of the reference.
    let mut acc = [[[[0.0; W]; 2]; 2]; S];
    let mut j = 0;
    while j + LANES < pack.len {
        accumulate::<4, 16, S>(&pack, load, j, &mut acc);
        j += 2 * LANES;
    }
    if j < pack.len {
        accumulate::<2, 8, S>(&pack, load, j, &mut acc);
    }
    let mut out = [(0.0, 0.0); S];
    for (o, [lo, hi]) in out.iter_mut().zip(acc) {
        *o = (total(&lo[0], &hi[0]), total(&lo[1], &hi[1]));
    }
    out
}

/// Adds the loads of the `V` four-lane vectors (`E` = 4·`V` entries) of
/// packed entries from `j` into each bearing's accumulators: vector v into
/// half v mod 2, in order, as the reference sums entry k into lane k mod 8.
#[inline(always)]
fn accumulate<const V: usize, const E: usize, const S: usize>(
    pack: &Pack,
    load: &RollerLoad<S>,
    j: usize,
    acc: &mut [[[[f64; W]; 2]; 2]; S],
) {
    let stiffness = load.law.stiffness_n_per_m_10_9;
    // SAFETY: j < len, and E ≤ 2·LANES entries from j are written: those
    // before len by the packing, len..len + LANES by `zero_tail` (two
    // groups are taken only while j + LANES < len).
    let [delta, c, s] = [0, 1, 2].map(|q| unsafe { pack.group::<E>(q, j) });
    // Past the last entry (the zeroed slack) the power runs on 1.0 and its
    // load is dropped.
    let mut safe = [0.0; E];
    for e in 0..E {
        safe[e] = if j + e < pack.len { delta[e] } else { 1.0 };
    }
    let power = pow_lanes(&safe);
    for v in 0..V {
        let mut lo = 0;
        for (b, acc) in acc.iter_mut().enumerate() {
            let half = &mut acc[v % 2];
            for l in 0..W {
                let e = W * v + l;
                let at = j + e;
                let p = if at < pack.len {
                    stiffness * power[e]
                } else {
                    0.0
                };
                let mine = lo <= at && at < pack.ends[b];
                half[0][l] += if mine { p * c[e] } else { 0.0 };
                half[1][l] += if mine { p * s[e] } else { 0.0 };
            }
            lo = pack.ends[b];
        }
    }
}

/// `lane_total` of lanes 0–3 (`lo`) and 4–7 (`hi`).
#[inline(always)]
fn total(lo: &[f64; W], hi: &[f64; W]) -> f64 {
    let mut q = [0.0; W];
    for l in 0..W {
        q[l] = lo[l] + hi[l];
    }
    quad_total(&q)
}

/// `pow_10_9_normal` on `E` lanes, operation by operation across the
/// lanes so that each is one loop the compiler vectorises.
#[inline(always)]
fn pow_lanes<const E: usize>(delta: &[f64; E]) -> [f64; E] {
    use crate::model::contact::{
        ESTIMATE_BIAS_HI, ESTIMATE_LOW_BITS, ESTIMATE_ONE_HI, SERIES, SERIES_STEPS, TWO_52,
        TWO_52_BITS,
    };
    let mut z = [0.0; E];
    for e in 0..E {
        let hi = f64::from_bits((delta[e].to_bits() >> ESTIMATE_LOW_BITS) | TWO_52_BITS) - TWO_52;
        let z_hi = ESTIMATE_ONE_HI - (hi - ESTIMATE_ONE_HI) * (1.0 / 9.0) - ESTIMATE_BIAS_HI;
        z[e] = f64::from_bits(((z_hi + TWO_52).to_bits() - TWO_52_BITS) << ESTIMATE_LOW_BITS);
    }
    let [c1, c2, c3, c4, c5] = SERIES;
    for _ in 0..SERIES_STEPS {
        for e in 0..E {
            let dz = delta[e] * z[e];
            let z2 = z[e] * z[e];
            let z4 = z2 * z2;
            let z8 = z4 * z4;
            let eps = 1.0 - dz * z8;
            let e2 = eps * eps;
            let e4 = e2 * e2;
            let s_minus_1 = (c1 * eps + e2 * (c2 + c3 * eps)) + e4 * (c4 + c5 * eps);
            z[e] += z[e] * s_minus_1;
        }
    }
    let mut out = [0.0; E];
    for e in 0..E {
        let z2 = z[e] * z[e];
        let z4 = z2 * z2;
        out[e] = delta[e] * (delta[e] * (z4 * z4));
    }
    out
}
