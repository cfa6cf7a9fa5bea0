//! Test systems with closed-form solutions, and a naive oracle integrator,
//! shared by the solver tests.

use axlebox::solver::OdeSystem;

/// Damped linear oscillator ẍ + 2ζω ẋ + ω² x = 0, state [x, ẋ].
#[derive(Debug, Clone, Copy)]
pub struct Damped {
    pub omega_rad_s: f64,
    pub zeta: f64,
}

impl OdeSystem<2> for Damped {
    fn rhs(&self, _t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let w = self.omega_rad_s;
        dydt[0] = y[1];
        dydt[1] = -2.0 * self.zeta * w * y[1] - w * w * y[0];
    }
}

impl Damped {
    /// Exact state at `t_s` from `y0` at t = 0 (underdamped, ζ < 1).
    pub fn exact(&self, y0: [f64; 2], t_s: f64) -> [f64; 2] {
        let w = self.omega_rad_s;
        let z = self.zeta;
        let wd = w * (1.0 - z * z).sqrt();
        let decay = (-z * w * t_s).exp();
        let (s, c) = (wd * t_s).sin_cos();
        let [x0, v0] = y0;
        [
            decay * (x0 * c + (v0 + z * w * x0) / wd * s),
            decay * (v0 * c - (w * w * x0 + z * w * v0) / wd * s),
        ]
    }
}

/// Undamped oscillator driven off resonance: ẍ + ω² x = cos(Ω t).
#[derive(Debug, Clone, Copy)]
pub struct Forced {
    pub omega_rad_s: f64,
    pub drive_rad_s: f64,
}

impl OdeSystem<2> for Forced {
    fn rhs(&self, t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = (self.drive_rad_s * t_s).cos() - self.omega_rad_s.powi(2) * y[0];
    }
}

impl Forced {
    /// Exact state at `t_s` from `y0` at t = 0.
    pub fn exact(&self, y0: [f64; 2], t_s: f64) -> [f64; 2] {
        let w = self.omega_rad_s;
        let d = self.drive_rad_s;
        let g = 1.0 / (w * w - d * d);
        let a = y0[0] - g;
        let b = y0[1] / w;
        let (s, c) = (w * t_s).sin_cos();
        [
            a * c + b * s + g * (d * t_s).cos(),
            w * (b * c - a * s) - g * d * (d * t_s).sin(),
        ]
    }

    /// Bound on |x⁗| along the exact solution from `y0`.
    pub fn max_fourth_derivative(&self, y0: [f64; 2]) -> f64 {
        let w = self.omega_rad_s;
        let d = self.drive_rad_s;
        let g = 1.0 / (w * w - d * d);
        let amp = (y0[0] - g).hypot(y0[1] / w);
        amp * w.powi(4) + g.abs() * d.powi(4)
    }
}

/// The naive oracle: textbook RK4 on `Vec`s, one step per call, no reuse.
pub fn naive_rk4<S: OdeSystem<N>, const N: usize>(
    system: &S,
    y0: [f64; N],
    t0_s: f64,
    h_s: f64,
    n_steps: usize,
) -> Vec<Vec<f64>> {
    let f = |t: f64, y: &[f64]| -> Vec<f64> {
        let mut arr = [0.0; N];
        arr.copy_from_slice(y);
        let mut out = [0.0; N];
        system.rhs(t, &arr, &mut out);
        out.to_vec()
    };
    let axpy = |y: &[f64], a: f64, k: &[f64]| -> Vec<f64> {
        y.iter().zip(k).map(|(y, k)| y + a * k).collect()
    };
    let mut out = vec![y0.to_vec()];
    for j in 0..n_steps {
        let t = t0_s + j as f64 * h_s;
        let y = out.last().unwrap().clone();
        let k1 = f(t, &y);
        let k2 = f(t + h_s / 2.0, &axpy(&y, h_s / 2.0, &k1));
        let k3 = f(t + h_s / 2.0, &axpy(&y, h_s / 2.0, &k2));
        let k4 = f(t + h_s, &axpy(&y, h_s, &k3));
        let next = (0..N)
            .map(|i| y[i] + h_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect();
        out.push(next);
    }
    out
}

/// Least-squares slope of ln(err) against ln(h): the observed order.
pub fn fitted_order(h: &[f64], err: &[f64]) -> f64 {
    let n = h.len() as f64;
    let xs: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let ys: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// Largest absolute componentwise difference.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// `[1.234e-5, …]` for test logs.
pub fn sci(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v:.3e}")).collect();
    format!("[{}]", parts.join(", "))
}
