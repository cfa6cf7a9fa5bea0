//! Polynomial speed in t: f(t) = c_n tⁿ + … + c_1 t + c_0 (rpm, t in s), as the
//! paper prints its fitted speed curves (Sec. 4.2).

use super::SpeedError;
use crate::rule::{ensure, positive};

/// How far below zero a polynomial may dip before it is an error, rpm.
///
/// The Sec. 4.2 quartics print constant terms of −2.06e−4 and −6.02e−4 rpm:
/// a fit's rounding, not a shaft turning backwards. Dips smaller than this are
/// taken as standstill (speed 0); anything deeper is refused.
pub const NEGATIVE_DIP_TOLERANCE_RPM: f64 = 0.01;

/// Grid on which sign changes are searched, points per second of span.
/// A quartic has at most four roots; at 1 kHz none closer than 1 ms can hide.
const ROOT_SCAN_POINTS_PER_S: f64 = 1000.0;

/// A polynomial speed profile, clamped at zero where it dips (within
/// [`NEGATIVE_DIP_TOLERANCE_RPM`]) below it; the angle integrates the clamped
/// speed exactly.
/// What a polynomial speed below zero means.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BelowZero {
    /// An error, unless the dip is within [`NEGATIVE_DIP_TOLERANCE_RPM`]
    /// (the printed quartics' round-off): a user's curve that reverses the
    /// shaft is a mistake.
    #[default]
    Reject,
    /// The shaft is at rest there (zero speed, the angle held): a curve
    /// fitted to a run's slow ends may dip below zero, and the paper's
    /// loop re-simulates with such a fit.
    HoldAtRest,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    /// Coefficients, highest power first (the paper's order), rpm/sᵏ.
    coefficients_rpm: Vec<f64>,
    /// Row k: the coefficients of f, f′ and F = ∫f at the same power,
    /// highest first, f and f′ padded with leading zeros to F's length
    /// (which leave Horner's sums exactly as they are). The right-hand side
    /// evaluates the profile at every stage, and one loop over three
    /// independent sums overlaps their multiply-add chains (the profile's
    /// share of a 51.2 kHz quartic run: 5.6 % with three loops, 4.6 % fused).
    fused: Vec<[f64; 3]>,
    /// The intervals where f ≥ 0.
    positive: Vec<Interval>,
    span_s: f64,
}

/// An interval where the speed is not below zero, and the areas that give
/// ∫₀ᵗ f⁺ inside it and after it, rpm·s.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    start_s: f64,
    end_s: f64,
    /// The area before the start minus F at the start: inside, the area to
    /// t is this plus F(t).
    offset: f64,
    /// The area to the end, `offset` + F(end): the area at every later t
    /// until the next interval.
    area_at_end: f64,
}

fn horner(c: &[f64], t: f64) -> f64 {
    c.iter().fold(0.0, |acc, &ck| acc * t + ck)
}

impl Polynomial {
    /// Builds the profile for use on `0 ≤ t ≤ span_s`.
    ///
    /// Errors if a coefficient is not finite, or if the speed goes below
    /// −[`NEGATIVE_DIP_TOLERANCE_RPM`] anywhere in the span.
    pub fn new(coefficients_rpm: Vec<f64>, span_s: f64) -> Result<Self, SpeedError> {
        Self::with_policy(coefficients_rpm, span_s, BelowZero::Reject)
    }

    /// As [`Self::new`], with a chosen meaning for stretches below zero.
    pub fn with_policy(
        coefficients_rpm: Vec<f64>,
        span_s: f64,
        below_zero: BelowZero,
    ) -> Result<Self, SpeedError> {
        ensure(
            !coefficients_rpm.is_empty(),
            "coefficients_rpm",
            "needs at least one coefficient",
        )?;
        ensure(
            coefficients_rpm.iter().all(|c| c.is_finite()),
            "coefficients_rpm",
            "must all be finite numbers",
        )?;
        ensure(positive(span_s), "duration_s", "must be positive")?;
        let n = coefficients_rpm.len();
        let mut antiderivative: Vec<f64> = coefficients_rpm
            .iter()
            .enumerate()
            .map(|(i, c)| c / (n - i) as f64)
            .collect();
        antiderivative.push(0.0);

        let f = |t: f64| horner(&coefficients_rpm, t);
        let steps = (span_s * ROOT_SCAN_POINTS_PER_S).ceil().max(16.0) as usize;
        let mut boundaries = vec![0.0];
        let mut prev_t = 0.0;
        let mut prev_f = f(0.0);
        let mut lowest = (prev_f, 0.0);
        for i in 1..=steps {
            let t = span_s * i as f64 / steps as f64;
            let ft = f(t);
            if ft < lowest.0 {
                lowest = (ft, t);
            }
            if (prev_f < 0.0) != (ft < 0.0) {
                boundaries.push(bisect_root(&f, prev_t, t));
            }
            prev_t = t;
            prev_f = ft;
        }
        boundaries.push(span_s);
        if below_zero == BelowZero::Reject && lowest.0 < -NEGATIVE_DIP_TOLERANCE_RPM {
            return Err(SpeedError::Negative {
                time_s: lowest.1,
                speed_rpm: lowest.0,
            });
        }
        let big_f = |t: f64| horner(&antiderivative, t);
        let mut positive = Vec::new();
        let mut area = 0.0;
        for w in boundaries.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b > a && f(0.5 * (a + b)) >= 0.0 {
                let offset = area - big_f(a);
                positive.push(Interval {
                    start_s: a,
                    end_s: b,
                    offset,
                    area_at_end: offset + big_f(b),
                });
                area += big_f(b) - big_f(a);
            }
        }
        let derivative: Vec<f64> = coefficients_rpm[..n - 1]
            .iter()
            .enumerate()
            .map(|(i, c)| c * (n - 1 - i) as f64)
            .collect();
        // F has n + 1 coefficients, f n and f′ n − 1.
        let fused = (0..=n)
            .map(|k| {
                let padded = |c: &[f64], zeros: usize| if k < zeros { 0.0 } else { c[k - zeros] };
                [
                    padded(&coefficients_rpm, 1),
                    padded(&derivative, 2),
                    antiderivative[k],
                ]
            })
            .collect();
        Ok(Self {
            coefficients_rpm,
            fused,
            positive,
            span_s,
        })
    }

    /// Coefficients, highest power first, rpm.
    pub fn coefficients_rpm(&self) -> &[f64] {
        &self.coefficients_rpm
    }

    /// The span the profile was validated on, s.
    pub fn span_s(&self) -> f64 {
        self.span_s
    }

    /// (rpm, rpm/s, ∫ rpm dt in rpm·s) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let [rpm, slope, big_f] = self
            .fused
            .iter()
            .fold([0.0; 3], |acc, c| [0, 1, 2].map(|j| acc[j] * t + c[j]));
        let mut area = 0.0;
        for i in &self.positive {
            if t < i.start_s {
                break;
            }
            area = if t <= i.end_s {
                i.offset + big_f
            } else {
                i.area_at_end
            };
        }
        if rpm < 0.0 {
            (0.0, 0.0, area)
        } else {
            (rpm, slope, area)
        }
    }
}

fn bisect_root(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let lo_negative = f(lo) < 0.0;
    // 60 halvings take any span below f64 resolution.
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == lo_negative {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The evaluation as first written, three separate Horner sums and the
    /// area recomputed at min(t, end): the oracle of the fused loop.
    fn eval_separately(p: &Polynomial, t: f64) -> (f64, f64, f64) {
        let c = &p.coefficients_rpm;
        let n = c.len();
        let derivative: Vec<f64> = (0..n - 1).map(|i| c[i] * (n - 1 - i) as f64).collect();
        let mut antiderivative: Vec<f64> = (0..n).map(|i| c[i] / (n - i) as f64).collect();
        antiderivative.push(0.0);
        let rpm = horner(c, t);
        let slope = horner(&derivative, t);
        let mut area = 0.0;
        for i in &p.positive {
            if t < i.start_s {
                break;
            }
            area = i.offset + horner(&antiderivative, t.min(i.end_s));
        }
        if rpm < 0.0 {
            (0.0, 0.0, area)
        } else {
            (rpm, slope, area)
        }
    }

    #[test]
    fn the_fused_loop_gives_the_bits_of_three_separate_sums() {
        let cases: [(Vec<f64>, BelowZero); 4] = [
            // Sec. 4.2.1's quartic as printed.
            (
                vec![-0.002, 0.2535, -11.7572, 232.4658, -2.0618e-4],
                BelowZero::Reject,
            ),
            (vec![1500.0], BelowZero::Reject),
            (vec![40.0, 300.0], BelowZero::Reject),
            // Dips below zero twice: three positive intervals.
            (vec![1.0, -15.0, 66.0, -80.0, 10.0], BelowZero::HoldAtRest),
        ];
        for (coefficients, policy) in cases {
            let p = Polynomial::with_policy(coefficients.clone(), 60.0, policy).expect("valid");
            for k in 0..=6000 {
                let t = 0.01 * k as f64 + 1e-3 * (k as f64).sin();
                let (a, b) = (p.eval(t), eval_separately(&p, t));
                assert_eq!(
                    [a.0, a.1, a.2].map(f64::to_bits),
                    [b.0, b.1, b.2].map(f64::to_bits),
                    "{coefficients:?} at t = {t}"
                );
            }
        }
    }
}
