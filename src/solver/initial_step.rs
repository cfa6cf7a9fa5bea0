//! The starting step of the adaptive method.
//!
//! # References
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I*, 2nd ed., Springer 1993, Sec. II.4 ("Starting step size").

use super::method::DopriParams;
use super::power::pow;
use super::stats::Tally;
use super::OdeSystem;

/// HNW's starting step size (Sec. II.4): 1 % of the scaled ratio |y|/|f|,
/// refined by a second-derivative estimate from one Euler step. One extra
/// right-hand-side evaluation. The 1e-6 s fallbacks are HNW's, used only
/// when y or f is (nearly) zero.
pub(crate) fn initial_step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    p: &DopriParams<N>,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    tally: &mut Tally,
) -> f64 {
    let sk = |i: usize| p.atol[i] + p.rtol * y0[i].abs();
    let rms =
        |v: &dyn Fn(usize) -> f64| ((0..N).map(|i| v(i).powi(2)).sum::<f64>() / N as f64).sqrt();
    let d0 = rms(&|i| y0[i] / sk(i));
    let d1 = rms(&|i| f0[i] / sk(i));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(p.max_step_s);
    let mut y1 = [0.0; N];
    for i in 0..N {
        y1[i] = y0[i] + h0 * f0[i];
    }
    let mut f1 = [0.0; N];
    system.rhs(t0 + h0, &y1, &mut f1);
    tally.evals(1);
    let d2 = rms(&|i| (f1[i] - f0[i]) / sk(i)) / h0;
    let d = d1.max(d2);
    let h1 = if d <= 1e-15 || !d.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        pow(0.01 / d, 0.2)
    };
    (100.0 * h0).min(h1).min(p.max_step_s)
}
