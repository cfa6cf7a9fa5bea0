//! Continuous extensions: the state between the ends of an accepted step.
//!
//! # References
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I: Nonstiff Problems*, 2nd ed., Springer 1993, Sec. II.6
//!   (dense output, Hermite interpolation; Eq. 6.7 ff. for DOPRI5).
//! - L. F. Shampine, "Some practical Runge–Kutta formulas", *Math. Comp.*
//!   46 (1986) 135–150 (the 4th-order continuous extension of DOPRI5).

/// Cubic Hermite interpolation through (y, f) at both ends of a step.
///
/// `theta` = (t − t_a)/h ∈ [0, 1], `h` the step length. Local error
/// O(h⁴) (h⁴/384 · max|y⁗| at the worst point), the same order as RK4's
/// global error, so interpolating RK4 loses no order.
#[inline]
pub fn hermite_cubic<const N: usize>(
    y_a: &[f64; N],
    f_a: &[f64; N],
    y_b: &[f64; N],
    f_b: &[f64; N],
    h: f64,
    theta: f64,
    out: &mut [f64; N],
) {
    let one_minus = 1.0 - theta;
    let h00 = (1.0 + 2.0 * theta) * one_minus * one_minus;
    let h10 = theta * one_minus * one_minus * h;
    let h01 = theta * theta * (3.0 - 2.0 * theta);
    let h11 = -theta * theta * one_minus * h;
    for i in 0..N {
        out[i] = h00 * y_a[i] + h10 * f_a[i] + h01 * y_b[i] + h11 * f_b[i];
    }
}

// Shampine's dense-output weights for DOPRI5 (HNW I, Sec. II.6; the same
// values as Hairer's `dopri5` code). Stage 2 has weight 0.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The 4th-order continuous extension of one DOPRI5 step, in the nested
/// form y(θ) = r₁ + θ(r₂ + (1−θ)(r₃ + θ(r₄ + (1−θ) r₅))).
///
/// Built from the step's seven stages only (FSAL makes k₇ = f(t_b, y_b)),
/// so it costs no extra right-hand-side evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5Dense<const N: usize> {
    r: [[f64; N]; 5],
}

impl<const N: usize> Dopri5Dense<N> {
    /// Coefficients for the step of length `h` from `y_a` to `y_b` with
    /// stages `k` (k[0] = k₁ … k[6] = k₇).
    #[inline(always)]
    pub fn new(y_a: &[f64; N], y_b: &[f64; N], k: &[[f64; N]; 7], h: f64) -> Self {
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let dy = y_b[i] - y_a[i];
            let bspl = h * k[0][i] - dy;
            r[0][i] = y_a[i];
            r[1][i] = dy;
            r[2][i] = bspl;
            r[3][i] = dy - h * k[6][i] - bspl;
            r[4][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        Dopri5Dense { r }
    }

    /// State at fraction `theta` ∈ [0, 1] of the step.
    #[inline(always)]
    pub fn eval(&self, theta: f64, out: &mut [f64; N]) {
        let one_minus = 1.0 - theta;
        let r = &self.r;
        for i in 0..N {
            out[i] = r[0][i]
                + theta
                    * (r[1][i] + one_minus * (r[2][i] + theta * (r[3][i] + one_minus * r[4][i])));
        }
    }
}
