//! x^y for the step-size controller, in plain f64 arithmetic.
//!
//! Dormand–Prince scales every step by err^α and err^β (and picks its
//! first step by a fifth root). With libm's `powf` those factors, and so
//! every step size and every output bit of an adaptive run, depended on
//! the CPU: glibc picks an FMA or a non-FMA `pow` at run time, and they
//! do not agree to the last bit. This one is the same IEEE operations
//! everywhere, so a case gives the same steps on any machine (the roller
//! loop and `speed::trig` already give the same bits everywhere).
//!
//! Method: x = 2^e·m with m in [√½, √2]; ln m = 2 atanh s with
//! s = (m − 1)/(m + 1), |s| ≤ 0.172, by its series to s²³ (first omitted
//! term < 1e-18 of it); t = y·ln x with ln 2 split in two; then
//! eᵗ = 2ⁿ·eʳ with n = round(t/ln 2), |r| ≤ ln 2 / 2, eʳ by Taylor to r¹⁴
//! (first omitted term < 1e-18). Relative error a few ulp times (1 + |t|):
//! the controller needs none of that precision, only the determinism.
//!
//! # References
//! - W. J. Cody, W. Waite, *Software Manual for the Elementary Functions*,
//!   Prentice-Hall, 1980 (argument reduction with a split constant).

/// ln 2 = LN2_HI + LN2_LO: LN2_HI has 32 significant bits, so its products
/// with any exponent |n| < 2²⁰ are exact (fdlibm's split).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
/// 2⁵⁴: scales a subnormal x into the normal range.
const TWO_54: f64 = 18_014_398_509_481_984.0;
/// 1/(2k + 1), k = 0…11: the atanh series.
const ATANH: [f64; 12] = [
    1.0,
    1.0 / 3.0,
    1.0 / 5.0,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
    1.0 / 17.0,
    1.0 / 19.0,
    1.0 / 21.0,
    1.0 / 23.0,
];
/// Taylor terms of eʳ: 1/k! for k = 0…14.
const EXP: [f64; 15] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
    1.0 / 87_178_291_200.0,
];

/// x^y for x ≥ 0, the same bits on every machine (see the module docs).
/// 0^y is 0 and ∞^y is ∞ for y > 0; negative or NaN x gives NaN.
pub(crate) fn pow(x: f64, y: f64) -> f64 {
    Powers::new(x).pow(y)
}

/// A base x whose logarithm is taken once for several powers x^y: the
/// controller raises each accepted step's error to two exponents, and the
/// logarithm is half of a power's cost. `Powers::new(x).pow(y)` is
/// [`pow`]`(x, y)` bit for bit (it is how `pow` is computed).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Powers {
    /// Negative or NaN x.
    Nan,
    One,
    Zero,
    Infinity,
    /// Positive finite x ≠ 1, with ln x split as [`ln_parts`] gives it.
    Finite {
        ln_hi: f64,
        ln_lo: f64,
    },
}

impl Powers {
    /// Prepares x ≥ 0.
    pub(crate) fn new(x: f64) -> Self {
        if x.is_nan() || x < 0.0 {
            Powers::Nan
        } else if x == 1.0 {
            Powers::One
        } else if x == 0.0 {
            Powers::Zero
        } else if x == f64::INFINITY {
            Powers::Infinity
        } else {
            let (ln_hi, ln_lo) = ln_parts(x);
            Powers::Finite { ln_hi, ln_lo }
        }
    }

    /// x^y.
    pub(crate) fn pow(&self, y: f64) -> f64 {
        match *self {
            Powers::Nan => f64::NAN,
            _ if y.is_nan() => f64::NAN,
            _ if y == 0.0 => 1.0,
            Powers::One => 1.0,
            Powers::Zero => {
                if y > 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                }
            }
            Powers::Infinity => {
                if y > 0.0 {
                    f64::INFINITY
                } else {
                    0.0
                }
            }
            Powers::Finite { ln_hi, ln_lo } => exp(y * ln_hi + y * ln_lo),
        }
    }
}

/// ln x as (e·LN2_HI, ln m + e·LN2_LO) for a positive finite x: the big
/// part exact, so y·ln x loses nothing to the split.
fn ln_parts(x: f64) -> (f64, f64) {
    let (x, scale) = if x < f64::MIN_POSITIVE {
        (x * TWO_54, -54)
    } else {
        (x, 0)
    };
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023 + scale;
    // Mantissa in [1, 2), then halved above √2 into [√½, √2].
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let series = estrin(&ATANH, s * s);
    let e = e as f64;
    (e * LN2_HI, 2.0 * s * series + e * LN2_LO)
}

/// eᵗ for any t (0 below the subnormals, ∞ beyond f64::MAX).
fn exp(t: f64) -> f64 {
    // e^-746 underflows to 0, e^710 overflows.
    if t < -746.0 {
        return 0.0;
    }
    if t > 710.0 {
        return f64::INFINITY;
    }
    let n = (t * std::f64::consts::LOG2_E).round();
    let r = (t - n * LN2_HI) - n * LN2_LO;
    let series = estrin(&EXP, r);
    // 2ⁿ in two factors, each a normal power of two, so that results in
    // the subnormal range or near f64::MAX are reached without an
    // intermediate over- or underflow.
    let n = n as i64;
    let half = n / 2;
    series * two_to(half) * two_to(n - half)
}

/// Σ c_k x^k by Estrin's scheme: pairs c_2j + c_2j+1·x, then pairs of
/// those in x², and so on. Its dependency chain is log₂ of Horner's (each
/// step's two sums is a pair of independent chains), and the controller
/// waits on these two polynomials every step.
fn estrin<const K: usize>(coeffs: &[f64; K], x: f64) -> f64 {
    let mut terms = *coeffs;
    let mut len = K;
    let mut power = x;
    while len > 1 {
        for j in 0..len / 2 {
            terms[j] = terms[2 * j] + terms[2 * j + 1] * power;
        }
        if len % 2 == 1 {
            terms[len / 2] = terms[len - 1];
        }
        len = len.div_ceil(2);
        power *= power;
    }
    terms[0]
}

/// 2^k for |k| ≤ 1022, exactly.
fn two_to(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative tolerance per unit of (1 + |y ln x|): the logarithm's few
    /// ulp (series, division, split) become an absolute error of t, hence
    /// a relative one of eᵗ growing with |t| (the module docs). The worst
    /// measured here is 1.9 ε per unit; 4 ε leaves room for other CPUs'
    /// libm, the reference.
    const REL_TOL_PER_T: f64 = 4.0 * f64::EPSILON;

    #[test]
    fn matches_libm_over_the_controllers_range_and_beyond() {
        let mut worst = 0.0f64;
        for y in [0.17, 0.04, 0.2, -0.2, 0.5, 1.0 / 3.0, 1.0, 2.5] {
            // x log-uniform over 1e-300…1e300, irregular steps.
            let mut log10_x = -300.0;
            while log10_x <= 300.0 {
                let x = 10f64.powf(log10_x);
                let want = x.powf(y);
                if want.is_normal() {
                    let t = (y * x.ln()).abs();
                    let rel = (pow(x, y) - want).abs() / want;
                    worst = worst.max(rel / (1.0 + t));
                    assert!(
                        rel <= REL_TOL_PER_T * (1.0 + t),
                        "{x:e}^{y}: {} vs libm {want}",
                        pow(x, y)
                    );
                }
                log10_x += 0.000_937_1;
            }
        }
        eprintln!("worst relative error / (1 + |t|): {worst:e}");
    }

    #[test]
    fn one_logarithm_gives_each_powers_bits() {
        // pow as it was, with the logarithm taken inside: the oracle.
        let direct = |x: f64, y: f64| {
            let (hi, lo) = ln_parts(x);
            exp(y * hi + y * lo)
        };
        let mut x = 1e-12;
        while x < 1e3 {
            let base = Powers::new(x);
            for y in [0.17, 0.04, 0.2, -0.75] {
                if x != 1.0 {
                    assert_eq!(base.pow(y).to_bits(), direct(x, y).to_bits(), "{x:e}^{y}");
                }
                assert_eq!(base.pow(y).to_bits(), pow(x, y).to_bits());
            }
            x *= 1.013_7;
        }
        for x in [0.0, 1.0, f64::INFINITY, -2.0, f64::NAN, 5e-324] {
            for y in [0.2, -0.2, 0.0, f64::NAN] {
                let (a, b) = (Powers::new(x).pow(y), pow(x, y));
                assert!(a.to_bits() == b.to_bits(), "{x}^{y}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn exact_and_special_values() {
        assert_eq!(pow(1.0, 0.17), 1.0);
        assert_eq!(pow(3.7, 0.0), 1.0);
        assert_eq!(pow(0.0, 0.2), 0.0);
        assert_eq!(pow(0.0, -0.2), f64::INFINITY);
        assert_eq!(pow(f64::INFINITY, 0.2), f64::INFINITY);
        assert_eq!(pow(f64::INFINITY, -0.2), 0.0);
        assert!(pow(-1.0, 0.2).is_nan());
        assert!(pow(f64::NAN, 0.2).is_nan());
        assert!(pow(2.0, f64::NAN).is_nan());
        // These two powers of two come out exact (not a general claim).
        assert_eq!(pow(4.0, 0.5), 2.0);
        assert_eq!(pow(2.0, 10.0), 1024.0);
        // Subnormal x, and results at the ends of the range.
        let tiny = 5e-324;
        assert!((pow(tiny, 0.5) / tiny.powf(0.5) - 1.0).abs() < 1e-12);
        assert_eq!(pow(1e300, 10.0), f64::INFINITY);
        assert_eq!(pow(1e-300, 10.0), 0.0);
    }
}
