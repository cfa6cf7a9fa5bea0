//! Polynomial speed in t: f(t) = c_n tⁿ + … + c_1 t + c_0 (rpm, t in s), as the
//! paper prints its fitted speed curves (Sec. 4.2).

use super::SpeedError;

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
    /// Derivative coefficients, highest power first, rpm/sᵏ⁺¹ (precomputed:
    /// the right-hand side evaluates the profile at every stage).
    derivative_rpm_per_s: Vec<f64>,
    /// Antiderivative coefficients, highest power first, rpm·s/sᵏ.
    antiderivative: Vec<f64>,
    /// Start and end of each interval where f ≥ 0, and the area before its
    /// start minus the antiderivative at its start, rpm·s, so that the area
    /// to t inside it is that offset plus the antiderivative at t.
    positive: Vec<(f64, f64, f64)>,
    span_s: f64,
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
        if coefficients_rpm.is_empty() {
            return Err(SpeedError::Invalid {
                field: "coefficients_rpm",
                rule: "needs at least one coefficient".into(),
            });
        }
        if coefficients_rpm.iter().any(|c| !c.is_finite()) {
            return Err(SpeedError::Invalid {
                field: "coefficients_rpm",
                rule: "must all be finite numbers".into(),
            });
        }
        if !(span_s.is_finite() && span_s > 0.0) {
            return Err(SpeedError::Invalid {
                field: "duration_s",
                rule: "must be positive".into(),
            });
        }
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
                positive.push((a, b, area - big_f(a)));
                area += big_f(b) - big_f(a);
            }
        }
        let derivative_rpm_per_s = coefficients_rpm[..n - 1]
            .iter()
            .enumerate()
            .map(|(i, c)| c * (n - 1 - i) as f64)
            .collect();
        Ok(Self {
            coefficients_rpm,
            derivative_rpm_per_s,
            antiderivative,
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
        let rpm = horner(&self.coefficients_rpm, t);
        let slope = horner(&self.derivative_rpm_per_s, t);
        let mut area = 0.0;
        for &(a, b, offset) in &self.positive {
            if t < a {
                break;
            }
            area = offset + horner(&self.antiderivative, t.min(b));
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
