//! Least-squares polynomial fit of a speed curve, printed in the paper's
//! form `f(t) = a4 t^4 + … + a0` (Sec. 4.2: rpm, t in s).
//!
//! Powers of t up to t⁴ over 60 s span eight decades, so the normal
//! equations of the raw Vandermonde matrix are hopeless; the fit is solved
//! by SVD in the scaled variable u = (t − c)/h ∈ [−1, 1] and only then
//! expanded into powers of t.

use crate::rule::ensure;
use nalgebra::{DMatrix, DVector};

use super::{RowFlag, SpeedTrack, TrackerError};

/// Highest degree accepted: beyond 8 the expansion into powers of t loses
/// more digits than a speed curve has.
pub const MAX_DEGREE: usize = 8;

/// The rule on a fit's degree: at most [`MAX_DEGREE`]. Checked by the
/// fit, and by the tracker before it starts when a fit is asked for.
pub(crate) fn check_degree(degree: usize) -> Result<(), TrackerError> {
    Ok(ensure(
        degree <= MAX_DEGREE,
        "fit_degree",
        format_args!("must be at most {MAX_DEGREE}"),
    )?)
}

/// A fitted polynomial speed curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PolyFit {
    /// Coefficients a_n … a_0, highest power first, rpm/sᵏ.
    pub coefficients_rpm: Vec<f64>,
    /// RMS of the fit residual over the fitted rows, rpm.
    pub rms_residual_rpm: f64,
    /// Rows used.
    pub points: usize,
}

impl PolyFit {
    /// Fits `speed_rpm(time_s)` by least squares.
    pub fn fit(time_s: &[f64], speed_rpm: &[f64], degree: usize) -> Result<Self, TrackerError> {
        check_degree(degree)?;
        let n = time_s.len().min(speed_rpm.len());
        if n <= degree {
            return Err(TrackerError::FitUnderdetermined { degree, points: n });
        }
        let (t_min, t_max) = time_s[..n]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
                (a.min(t), b.max(t))
            });
        let c = 0.5 * (t_min + t_max);
        let h = (0.5 * (t_max - t_min)).max(f64::MIN_POSITIVE);
        let a = DMatrix::from_fn(n, degree + 1, |i, k| ((time_s[i] - c) / h).powi(k as i32));
        let b = DVector::from_column_slice(&speed_rpm[..n]);
        let svd = a.clone().svd(true, true);
        let scaled = svd
            .solve(&b, 1e-12)
            .map_err(|_| TrackerError::FitUnderdetermined { degree, points: n })?;
        let residual = &a * &scaled - &b;
        let rms_residual_rpm = (residual.norm_squared() / n as f64).sqrt();
        // p(t) = Σ_k s_k ((t − c)/h)^k, expanded by the binomial theorem.
        let mut ascending = vec![0.0; degree + 1];
        for k in 0..=degree {
            let sk = scaled[k] / h.powi(k as i32);
            let mut binom = 1.0;
            for (i, a) in ascending.iter_mut().enumerate().take(k + 1) {
                *a += sk * binom * (-c).powi((k - i) as i32);
                binom = binom * (k - i) as f64 / (i + 1) as f64;
            }
        }
        ascending.reverse();
        Ok(Self {
            coefficients_rpm: ascending,
            rms_residual_rpm,
            points: n,
        })
    }

    /// Value at `t_s`, rpm.
    pub fn eval(&self, t_s: f64) -> f64 {
        self.coefficients_rpm
            .iter()
            .fold(0.0, |acc, &a| acc * t_s + a)
    }

    /// Degree of the polynomial.
    pub fn degree(&self) -> usize {
        self.coefficients_rpm.len() - 1
    }

    /// The paper's form: `f(t) = -0.002 t^4 + 0.2535 t^3 - … - 2.0618e-4`.
    pub fn formula(&self) -> String {
        let n = self.degree();
        let mut s = String::from("f(t) =");
        for (i, &a) in self.coefficients_rpm.iter().enumerate() {
            let power = n - i;
            let sign = if a < 0.0 { '-' } else { '+' };
            let mag = format_coefficient(a.abs());
            let term = match power {
                0 => mag,
                1 => format!("{mag} t"),
                p => format!("{mag} t^{p}"),
            };
            if i == 0 {
                let lead = if a < 0.0 { "-" } else { "" };
                s.push_str(&format!(" {lead}{term}"));
            } else {
                s.push_str(&format!(" {sign} {term}"));
            }
        }
        s
    }
}

/// Seven significant digits (the paper prints up to seven), scientific notation outside [1e-3, 1e6).
fn format_coefficient(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else if (1e-3..1e6).contains(&v) {
        let digits = (6 - v.log10().floor() as i32).max(0) as usize;
        let text = format!("{v:.digits$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        format!("{v:.5e}")
    }
}

/// Fit to the confident rows of a track.
pub(crate) fn fit_track(track: &SpeedTrack, degree: usize) -> Result<PolyFit, TrackerError> {
    let (t, w): (Vec<f64>, Vec<f64>) = track
        .time_s
        .iter()
        .zip(&track.speed_rpm)
        .zip(&track.flags)
        .filter(|(_, f)| **f == RowFlag::Confident)
        .map(|((t, w), _)| (*t, *w))
        .unzip();
    PolyFit::fit(&t, &w, degree)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off of an SVD fit of exact polynomial data, relative to the
    /// largest term (~1650 rpm).
    const EXACT_FIT_TOL: f64 = 1e-9;

    #[test]
    fn recovers_the_papers_quartic_exactly_on_noiseless_data() {
        // Sec. 4.2.1, outer-ring fault.
        let want = [-0.002, 0.2535, -11.7572, 232.4658, -2.0618e-4];
        let t: Vec<f64> = (0..6001).map(|i| i as f64 * 0.01).collect();
        let w: Vec<f64> = t
            .iter()
            .map(|&t| want.iter().fold(0.0, |acc, &a| acc * t + a))
            .collect();
        let fit = PolyFit::fit(&t, &w, 4).unwrap();
        for (k, (&got, &exp)) in fit.coefficients_rpm.iter().zip(&want).enumerate() {
            // Coefficient k multiplies t^(4−k) ≤ 60^(4−k): compare the term.
            let scale = 60f64.powi(4 - k as i32);
            assert!(
                ((got - exp) * scale).abs() < EXACT_FIT_TOL * 1650.0,
                "a{}: {got} vs {exp}",
                4 - k
            );
        }
        assert!(fit.rms_residual_rpm < 1e-8);
    }

    #[test]
    fn prints_in_the_papers_form() {
        let fit = PolyFit {
            coefficients_rpm: vec![-0.002, 0.2535, -11.7572, 232.4658, -2.0618e-4],
            rms_residual_rpm: 0.0,
            points: 5,
        };
        assert_eq!(
            fit.formula(),
            "f(t) = -0.002 t^4 + 0.2535 t^3 - 11.7572 t^2 + 232.4658 t - 2.06180e-4"
        );
    }

    #[test]
    fn too_few_points_is_an_error() {
        assert!(matches!(
            PolyFit::fit(&[0.0, 1.0], &[1.0, 2.0], 4),
            Err(TrackerError::FitUnderdetermined { .. })
        ));
    }
}
