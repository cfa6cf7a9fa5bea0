//! Speed discontinuities: where the ridge jumps, and exactly when.
//!
//! The ridge places a jump between two frames, a hop apart (0.1 s). The
//! shaft angle is continuous through a jump, and so is the phase of every
//! line locked to it; only its rate changes. Given the speed law before
//! the jump, L(t), and after it, R(t), a jump at time τ predicts the angle
//! φ_τ(t) = ∫ L up to τ, then ∫ R; the envelope's order lines are coherent
//! with φ_τ over the whole span only when τ is the true jump time. The
//! statistic
//!
//! J(τ) = Σ_h |Σ_n e_n exp(−2πi o_h φ_τ(t_n))|²
//!
//! over the fault harmonics o_h is therefore largest at the jump. Split at
//! τ, the inner sum is a prefix sum under L plus a suffix sum under R turned
//! by the phase both laws have accumulated at τ, so J is evaluated at every
//! envelope sample of the search interval in one pass, and the maximum is
//! refined between samples by a parabola.

use std::f64::consts::TAU;

use realfft::num_complex::Complex;

/// Where the phase statistic is read.
pub(crate) struct JumpSignal<'a> {
    /// Squared envelope, and its rate.
    pub envelope: &'a [f64],
    pub rate_hz: f64,
    /// Orders whose phase is followed (the fault family's harmonics).
    pub orders: &'a [f64],
}

/// A speed law on one side of a jump, rpm at a time.
pub(crate) type Law<'a> = &'a dyn Fn(f64) -> f64;

/// Each law is also tried scaled by up to this fraction either way: laws
/// extrapolated from frames a hop or more from the jump are off by a few
/// per cent (2.7–4.8 % measured on Eq. 25's crest and ramp at 512 kHz),
/// which over the span turns the lines' phase by a cycle or more.
const LAW_SCALE_REACH: f64 = 0.05;
/// Step of the law scales: an eighth of a cycle of phase for the third
/// harmonic of BPFO over three revolutions.
const LAW_SCALE_STEP: f64 = 0.002;

/// A located jump: when, and the scales of the two laws that fit it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Located {
    pub time_s: f64,
    pub before_scale: f64,
    pub after_scale: f64,
}

/// The time in `[lo_s, hi_s]` at which the speed most likely jumps from
/// `before` to `after` (each within [`LAW_SCALE_REACH`]), each law trusted
/// over `span_s` beyond the interval on its own side. `None` when the
/// interval holds no envelope sample.
pub(crate) fn locate(
    signal: &JumpSignal,
    before: Law,
    after: Law,
    (lo_s, hi_s): (f64, f64),
    span_s: f64,
) -> Option<Located> {
    let rate = signal.rate_hz;
    let n_env = signal.envelope.len();
    let first = ((lo_s - span_s) * rate).floor().max(0.0) as usize;
    let last = (((hi_s + span_s) * rate).ceil() as usize).min(n_env);
    let n_lo = ((lo_s * rate).ceil().max(0.0) as usize).max(first);
    let n_hi = ((hi_s * rate).floor().max(0.0) as usize).min(last.saturating_sub(1));
    if last <= first + 2 || n_hi <= n_lo {
        return None;
    }
    let e = &signal.envelope[first..last];
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    let dt = 1.0 / rate;
    // Revolutions under each law from the span's first sample.
    let angle = |law: Law| -> Vec<f64> {
        let mut rev = Vec::with_capacity(e.len());
        let mut acc = 0.0;
        let mut prev = law(first as f64 * dt);
        rev.push(0.0);
        for k in 1..e.len() {
            let s = law((first + k) as f64 * dt);
            acc += 0.5 * (prev + s) * dt / 60.0;
            prev = s;
            rev.push(acc);
        }
        rev
    };
    let rev_l = angle(before);
    let rev_r = angle(after);
    let len = e.len();
    let steps = (LAW_SCALE_REACH / LAW_SCALE_STEP).round() as i32;
    let scales: Vec<f64> = (-steps..=steps)
        .map(|i| 1.0 + i as f64 * LAW_SCALE_STEP)
        .collect();
    let n_tau = n_hi - n_lo + 1;
    let n_s = scales.len();
    // score[tau][a][b], summed over the orders.
    let mut score = vec![0.0f64; n_tau * n_s * n_s];
    let mut prefix = vec![Complex::new(0.0, 0.0); n_s * n_tau];
    let mut suffix = vec![Complex::new(0.0, 0.0); n_s * n_tau];
    for &o in signal.orders {
        // prefix: Σ_{m<k} e_m exp(−2πi o c φ_L(m)); suffix likewise from
        // k on, under R; kept only at the candidate split points.
        for (a, &c) in scales.iter().enumerate() {
            let mut acc = Complex::new(0.0, 0.0);
            for k in 0..=(n_hi - first) {
                if k >= n_lo - first {
                    prefix[a * n_tau + k - (n_lo - first)] = acc;
                }
                acc += Complex::from_polar(e[k] - mean, -TAU * o * c * rev_l[k]);
            }
            let mut acc = Complex::new(0.0, 0.0);
            for k in (n_lo - first..len).rev() {
                acc += Complex::from_polar(e[k] - mean, -TAU * o * c * rev_r[k]);
                if k <= n_hi - first {
                    suffix[a * n_tau + k - (n_lo - first)] = acc;
                }
            }
        }
        // |p_a + e^{−iθ_a} e^{iθ_b} s_b| = |p_a e^{iθ_a} + s_b e^{iθ_b}|,
        // θ = 2π o c φ at the split point: each side turned once.
        for t in 0..n_tau {
            let k = n_lo - first + t;
            for (a, &ca) in scales.iter().enumerate() {
                let i = a * n_tau + t;
                prefix[i] *= Complex::from_polar(1.0, TAU * o * ca * rev_l[k]);
                suffix[i] *= Complex::from_polar(1.0, TAU * o * ca * rev_r[k]);
            }
            for a in 0..n_s {
                let x = prefix[a * n_tau + t];
                let row = &mut score[(t * n_s + a) * n_s..(t * n_s + a + 1) * n_s];
                for (sc, b) in row.iter_mut().zip(0..n_s) {
                    *sc += (x + suffix[b * n_tau + t]).norm_sqr();
                }
            }
        }
    }
    let best = (0..score.len()).max_by(|&x, &y| score[x].total_cmp(&score[y]))?;
    let (t, a, b) = (best / (n_s * n_s), (best / n_s) % n_s, best % n_s);
    // The statistic along τ at the best scales, refined by a parabola.
    let at = |t: usize| score[(t * n_s + a) * n_s + b];
    let shift = if t > 0 && t + 1 < n_tau {
        let (l, m, r) = (at(t - 1), at(t), at(t + 1));
        let denom = l - 2.0 * m + r;
        if denom < 0.0 {
            (0.5 * (l - r) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    } else {
        0.0
    };
    Some(Located {
        time_s: ((n_lo + t) as f64 + shift) * dt,
        before_scale: scales[a],
        after_scale: scales[b],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Location error allowed on a clean impulse train, s: a fifth of the
    /// 5 ms impact spacing.
    const CLEAN_TOL_S: f64 = 1e-3;
    /// Location error allowed when the laws must first be rescaled, s: the
    /// 0.2 % scale grid leaves up to 0.1 % of speed, a fifth of the 10 ms
    /// the tracker must meet.
    const SCALED_TOL_S: f64 = 2e-3;

    /// Envelope of an impact train at `order` per revolution, 2000 rpm
    /// until `jump_s`, 1600 rpm after, at 8 kHz.
    fn stepped_train(order: f64, jump_s: f64) -> Vec<f64> {
        let rate = 8000.0;
        let mut out = Vec::new();
        let mut rev = 0.0;
        let mut last_impact = 0.0;
        for n in 0..(2.0 * rate) as usize {
            let t = n as f64 / rate;
            let rpm = if t < jump_s { 2000.0 } else { 1600.0 };
            rev += rpm / 60.0 / rate;
            let phase = rev * order;
            let v = if phase.floor() > last_impact {
                last_impact = phase.floor();
                1.0
            } else {
                0.0
            };
            out.push(v);
        }
        out
    }

    /// Order and time of the step in the tests' impact train.
    const ORDER: f64 = 7.08;
    const JUMP_S: f64 = 1.0137;

    /// Locates the step of the [`stepped_train`] at [`ORDER`], with the
    /// laws either side (2000 and 1600 rpm) scaled by `before_factor` and
    /// `after_factor`.
    fn locate_step(before_factor: f64, after_factor: f64) -> Located {
        let env = stepped_train(ORDER, JUMP_S);
        let signal = JumpSignal {
            envelope: &env,
            rate_hz: 8000.0,
            orders: &[ORDER, 2.0 * ORDER],
        };
        let before = |_: f64| 2000.0 * before_factor;
        let after = |_: f64| 1600.0 * after_factor;
        locate(&signal, &before, &after, (0.9, 1.1), 0.15).unwrap()
    }

    #[test]
    fn the_phase_of_the_lines_locates_a_step_between_frames() {
        let t = locate_step(1.0, 1.0).time_s;
        assert!((t - JUMP_S).abs() < CLEAN_TOL_S, "located at {t}");
    }

    #[test]
    fn laws_a_few_per_cent_off_still_locate_the_step() {
        let got = locate_step(1.03, 0.97);
        assert!(
            (got.time_s - JUMP_S).abs() < SCALED_TOL_S,
            "located at {}",
            got.time_s
        );
        // The scales found undo the laws' errors.
        assert!((got.before_scale * 1.03 - 1.0).abs() < 0.004, "{got:?}");
        assert!((got.after_scale * 0.97 - 1.0).abs() < 0.004, "{got:?}");
    }
}
