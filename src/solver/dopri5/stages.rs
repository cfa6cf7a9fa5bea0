//! The Dormand–Prince 5(4) tableau and one trial step's stages: the
//! formulas, apart from the step-size control that uses them
//! (the stepper in `dopri5.rs`).
//!
//! # References
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta
//!   formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26 (the tableau).
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I*, 2nd ed., Springer 1993, Sec. II.5 Table 5.2.

use super::super::dense::Dopri5Dense;
use super::super::OdeSystem;

// Dormand & Prince (1980), Table 2 "RK5(4)7M"; HNW I, Table 5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights = row 7 (FSAL): b = a7·.
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b − b̂ (5th minus embedded 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// The stages of one DOPRI5 trial step from `t_a` to `t_b`.
///
/// `k[0]` must hold f(t_a, y_a) on entry; on return `k[1..7]` hold the other
/// stages (`k[6]` = f(t_b, y_new), the next step's k₁), `y_new` the 5th-order
/// solution and `y_err` the difference to the embedded 4th-order one.
/// Six right-hand-side evaluations.
#[inline(always)]
pub(super) fn stages<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_a: f64,
    t_b: f64,
    y_a: &[f64; N],
    k: &mut [[f64; N]; 7],
    y_new: &mut [f64; N],
    y_err: &mut [f64; N],
) {
    let h = t_b - t_a;
    let mut s = [0.0; N];
    for i in 0..N {
        s[i] = y_a[i] + h * A21 * k[0][i];
    }
    system.rhs(t_a + C2 * h, &s, &mut k[1]);
    for i in 0..N {
        s[i] = y_a[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
    }
    system.rhs(t_a + C3 * h, &s, &mut k[2]);
    for i in 0..N {
        s[i] = y_a[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
    }
    system.rhs(t_a + C4 * h, &s, &mut k[3]);
    for i in 0..N {
        s[i] = y_a[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
    }
    system.rhs(t_a + C5 * h, &s, &mut k[4]);
    for i in 0..N {
        s[i] = y_a[i]
            + h * (A61 * k[0][i] + A62 * k[1][i] + A63 * k[2][i] + A64 * k[3][i] + A65 * k[4][i]);
    }
    system.rhs(t_b, &s, &mut k[5]);
    for i in 0..N {
        y_new[i] =
            y_a[i] + h * (B1 * k[0][i] + B3 * k[2][i] + B4 * k[3][i] + B5 * k[4][i] + B6 * k[5][i]);
    }
    let (head, tail) = k.split_at_mut(6);
    system.rhs(t_b, y_new, &mut tail[0]);
    let k7 = &tail[0];
    for i in 0..N {
        y_err[i] = h
            * (E1 * head[0][i]
                + E3 * head[2][i]
                + E4 * head[3][i]
                + E5 * head[4][i]
                + E6 * head[5][i]
                + E7 * k7[i]);
    }
}

/// One fixed DOPRI5 step, for fixed-step use and for testing the formulas.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5Step<const N: usize> {
    /// 5th-order solution at t + h.
    pub y: [f64; N],
    /// 5th-order minus embedded 4th-order solution (the local error estimate).
    pub y_err: [f64; N],
    /// Stages k₁ … k₇ (k₇ = f(t + h, y)).
    pub k: [[f64; N]; 7],
    /// The step's dense output.
    pub dense: Dopri5Dense<N>,
}

/// One DOPRI5 step of length `h_s` from (`t_s`, `y`), given `k1` = f(t_s, y).
pub fn dopri5_step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_s: f64,
    h_s: f64,
    y: &[f64; N],
    k1: &[f64; N],
) -> Dopri5Step<N> {
    let mut k = [[0.0; N]; 7];
    k[0] = *k1;
    let mut y_new = [0.0; N];
    let mut y_err = [0.0; N];
    stages(system, t_s, t_s + h_s, y, &mut k, &mut y_new, &mut y_err);
    Dopri5Step {
        y: y_new,
        y_err,
        dense: Dopri5Dense::new(y, &y_new, &k, h_s),
        k,
    }
}
