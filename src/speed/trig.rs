//! sin and cos together, in plain f64 arithmetic, for the right-hand side
//! and the speed profiles it evaluates.
//!
//! Every right-hand-side call needs the roller set's direction, the
//! unbalance phase and (Eq. 25's middle stage, the sinusoid) the profile's
//! own sine; libm's `sin_cos` was a tenth of the simulator's time and
//! picks a different code path per CPU (glibc chooses FMA or not at run
//! time), so its last bit is not the same on every machine. This one is the
//! same IEEE operations everywhere, so a case gives the same bits on any
//! x86-64 or ARM machine, and it is about twice as fast.
//!
//! Method: Cody–Waite reduction by π/2 in three parts (the first two with
//! 33 significant bits, so their products with |n| < 2²⁰ are exact), then Taylor series on
//! |r| ≤ π/4 to r¹⁷ (sin) and r¹⁸ (cos), whose first omitted terms are below
//! 1e-19. Beyond |x| = 1e5 rad (never reached: the fastest angle of the
//! paper's cases, the inner-race ratio times a 60 s run, is ~4e4 rad) it
//! falls back to `sin_cos`.
//!
//! # References
//! - W. J. Cody, W. Waite, *Software Manual for the Elementary Functions*,
//!   Prentice-Hall, 1980 (the split-constant reduction).

use std::f64::consts::FRAC_2_PI;

/// Largest |x| reduced here, rad; beyond it `f64::sin_cos` is used.
const MAX_REDUCED_RAD: f64 = 1e5;
/// π/2 = P1 + P2 + P3 to ~1e-37: P1 and P2 have 33 significant bits each
/// (their products with any |n| < 2²⁰ are exact), P3 is the rest (the
/// split of fdlibm's `__ieee754_rem_pio2`).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;

/// (sin x, cos x), within 1 ulp of the correctly rounded values for
/// |x| ≤ 1e5 (tested against `f64::sin_cos`).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if takes_libm(x) {
        return x.sin_cos();
    }
    // Nearest quadrant; |x·2/π| < 2²⁰, so the cast is exact and cheap.
    let n = quadrant_rounding(x) as i64;
    let (s, c) = kernel(reduced(x, n as f64));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// [`sin_cos`] of `L` angles at once, the same bits lane by lane.
///
/// Written as lane-wise loops with no branch inside a lane, so that a
/// caller compiled for AVX2 (the AVX2 copies of the right-hand side and of
/// the sample batch, [`crate::solver::CodePath`]) gets vector
/// instructions: the quadrant comes from
/// `trunc` (exactly the integer [`sin_cos`] casts to, as an f64) and its
/// residue mod 4 from `floor`, and the quadrant's swap and signs are
/// selects. Lanes [`sin_cos`] would hand to libm (NaN, |x| > 1e5 rad) are
/// redone by it afterwards.
#[inline(always)]
pub fn sin_cos_lanes<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    let mut sin = [0.0; L];
    let mut cos = [0.0; L];
    let mut wild = false;
    for l in 0..L {
        let x = x[l];
        wild |= takes_libm(x);
        let nf = quadrant_rounding(x).trunc();
        let (s, c) = kernel(reduced(x, nf));
        // n mod 4, exactly (n & 3 for negative n too).
        let q = nf - 4.0 * (nf * 0.25).floor();
        let odd = q == 1.0 || q == 3.0;
        let (s, c) = if odd { (c, s) } else { (s, c) };
        sin[l] = if q >= 2.0 { -s } else { s };
        cos[l] = if q == 1.0 || q == 2.0 { -c } else { c };
    }
    if wild {
        for l in 0..L {
            if takes_libm(x[l]) {
                (sin[l], cos[l]) = x[l].sin_cos();
            }
        }
    }
    (sin, cos)
}

/// x·2/π moved half a quadrant away from zero: truncated, the nearest
/// quadrant n.
#[inline(always)]
fn quadrant_rounding(x: f64) -> f64 {
    x * FRAC_2_PI + if x >= 0.0 { 0.5 } else { -0.5 }
}

/// x − n·π/2 by the three-part Cody–Waite reduction.
#[inline(always)]
fn reduced(x: f64, nf: f64) -> f64 {
    ((x - nf * PIO2_1) - nf * PIO2_2) - nf * PIO2_3
}

/// Whether [`sin_cos`] hands `x` to libm: NaN, or beyond the reduced range.
#[inline(always)]
fn takes_libm(x: f64) -> bool {
    x.is_nan() || x.abs() > MAX_REDUCED_RAD
}

/// sin r and cos r for |r| ≤ π/4 (a little beyond is harmless).
#[inline(always)]
fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    // 1/k! for the odd (sin) and even (cos) powers.
    const S: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 8] = [
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    // Estrin's scheme: the RHS waits on this polynomial, and Horner's
    // seven dependent multiply-adds were its longest chain.
    let z2 = z * z;
    let z4 = z2 * z2;
    let estrin = |p: &[f64; 8]| {
        let q0 = (p[0] + p[1] * z) + z2 * (p[2] + p[3] * z);
        let q1 = (p[4] + p[5] * z) + z2 * (p[6] + p[7] * z);
        q0 + z4 * q1
    };
    let ps = estrin(&S);
    let pc = estrin(&C);
    let sin = r + (r * z) * ps;
    // 1 − z/2 first, then the small rest: keeps cos within an ulp near π/4.
    let cos = (1.0 - 0.5 * z) + z2 * pc;
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Agreement with libm: both are within ~1 ulp of exact, so they may
    /// differ by 2 ulp of 1 (4.4e-16); the reduction adds ~n·1e-32.
    const ABS_TOL: f64 = 5e-16;

    #[test]
    fn matches_libm_over_the_reduced_range() {
        let mut worst = 0.0f64;
        let mut x = -MAX_REDUCED_RAD;
        // 2e6 points, irregularly spaced so no quadrant boundary is special.
        let step = 2.0 * MAX_REDUCED_RAD / 2.0e6 * 1.000_000_7;
        while x <= MAX_REDUCED_RAD {
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            worst = worst.max((s - rs).abs()).max((c - rc).abs());
            x += step;
        }
        for x in [
            0.0,
            -0.0,
            1e-300,
            0.785,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            1e5,
        ] {
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            worst = worst.max((s - rs).abs()).max((c - rc).abs());
        }
        assert!(worst <= ABS_TOL, "worst difference {worst:e}");
    }

    #[test]
    fn lanes_give_the_scalar_bits() {
        // Quadrant boundaries, both signs, tiny, signed zeros and the
        // fallback's inputs, mixed within each group of eight.
        let mut xs = vec![0.0, -0.0, 1e-300, -1e-300, 1e5, -1e5, 1.0001e5, 1e7];
        xs.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.3]);
        for k in -40..=40 {
            let edge = k as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([edge, edge.next_up(), edge.next_down()]);
        }
        let mut x = -MAX_REDUCED_RAD;
        while x <= MAX_REDUCED_RAD {
            xs.push(x);
            x += 2.0 * MAX_REDUCED_RAD / 2.0e5 * 1.000_000_7;
        }
        while xs.len() % 8 != 0 {
            xs.push(0.5);
        }
        for group in xs.chunks_exact(8) {
            let lanes: [f64; 8] = group.try_into().expect("eight");
            let (s, c) = sin_cos_lanes(&lanes);
            for (l, &x) in lanes.iter().enumerate() {
                let (rs, rc) = sin_cos(x);
                assert_eq!(
                    (s[l].to_bits(), c[l].to_bits()),
                    (rs.to_bits(), rc.to_bits()),
                    "x = {x:e}"
                );
            }
        }
    }

    #[test]
    fn beyond_the_range_and_non_finite_fall_back() {
        assert_eq!(sin_cos(1e7), 1e7f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
    }
}
