//! Local normalisation of a squared envelope (the paper's Eqs. 17–19).
//!
//! Eq. 17 z-scores the signal by its local mean and standard deviation over
//! a window positioned at uniform angle steps ("τ(φ), the angle-fixed time
//! increment used for positioning the window"); Eqs. 18–19 are plain
//! (rectangular) local averages. For a band-passed signal (local mean ≈ 0)
//! the squared envelope of z = x/σ is |x + jHx|²/σ², and σ² is half the
//! local mean of |x + jHx|²; so the z-scored squared envelope is
//! 2·SE/⟨SE⟩, with ⟨·⟩ a rectangular average over the window. We position
//! the window in angle (a fixed number of revolutions), so it always spans
//! the same number of fault impacts whatever the speed; the paper's
//! "1/T = max(dφ/dt)" would be about one revolution at top speed.
//!
//! # References
//! - Liu et al., Eqs. 17–19 (Sec. 3.2).
//! - R. Urbanek, T. Barszcz, J. Antoni, *Time–frequency approach to
//!   extraction of selected second-order cyclostationary vibration
//!   components for varying operational conditions*, Measurement 46 (2013);
//!   D. Abboud et al., MSSP 70–71 (2016), Sec. 4 (the z-score against
//!   speed-dependent amplitude).

/// Local mean below this fraction of the overall mean counts as "no
/// signal": dividing by it would turn rounding noise into unit-variance
/// noise. 1e-9 is far below any real dynamic range (a 24-bit recorder
/// spans 1.7e7 in amplitude, 3e14 in power, but a whole window that
/// quiet carries no impacts to find).
pub const LOCAL_POWER_GUARD: f64 = 1e-9;

/// Rectangular mean of `values` over `window` points centred on each
/// point, taken over kept points only (0 where none is kept).
pub fn local_mean(values: &[f64], kept: &[bool], window: usize) -> Vec<f64> {
    let n = values.len();
    let mut sum = vec![0.0; n + 1];
    let mut count = vec![0u32; n + 1];
    for i in 0..n {
        let k = kept[i];
        sum[i + 1] = sum[i] + if k { values[i] } else { 0.0 };
        count[i + 1] = count[i] + u32::from(k);
    }
    let half = window.max(1) / 2;
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            let c = count[b] - count[a];
            if c > 0 {
                (sum[b] - sum[a]) / c as f64
            } else {
                0.0
            }
        })
        .collect()
}

/// The factor that turns `v` into the z-scored squared envelope 2·v/⟨v⟩,
/// or 0 where the point is not kept or its local mean is below
/// [`LOCAL_POWER_GUARD`] of the overall mean.
pub fn normalising_gain(mean: &[f64], kept: &[bool]) -> Vec<f64> {
    let (total, count) = mean
        .iter()
        .zip(kept)
        .filter(|(_, &k)| k)
        .fold((0.0, 0usize), |(s, c), (&m, _)| (s + m, c + 1));
    let overall = if count > 0 { total / count as f64 } else { 0.0 };
    mean.iter()
        .zip(kept)
        .map(|(&m, &k)| {
            if k && m > 0.0 && m > LOCAL_POWER_GUARD * overall {
                2.0 / m
            } else {
                0.0
            }
        })
        .collect()
}

/// Replaces `values` by 2·v/⟨v⟩ − 2 (the z-scored squared envelope with
/// its mean removed), ⟨v⟩ from [`local_mean`]. Points not kept, or whose
/// local mean is below [`LOCAL_POWER_GUARD`] of the overall mean, become 0.
pub fn local_normalise(values: &mut [f64], kept: &[bool], window: usize) {
    let mean = local_mean(values, kept, window);
    let gain = normalising_gain(&mean, kept);
    for (v, g) in values.iter_mut().zip(gain) {
        *v = if g > 0.0 { g * *v - 2.0 } else { 0.0 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removes_a_slow_level_change_and_keeps_the_modulation() {
        // v = L(i)·(1 + 0.5 cos(2π i/16)) with L growing 10×: normalised,
        // the modulation depth is 0.5 everywhere. The 257-point window is
        // 16 periods plus one sample, which biases the mean by ≤ 0.5/257.
        let n = 8192;
        let mut v: Vec<f64> = (0..n)
            .map(|i| {
                let level = 1.0 + 9.0 * i as f64 / n as f64;
                level * (1.0 + 0.5 * (std::f64::consts::TAU * i as f64 / 16.0).cos())
            })
            .collect();
        local_normalise(&mut v, &vec![true; n], 256);
        for (i, &z) in v.iter().enumerate().skip(256).take(n - 512) {
            let expected = 2.0 * 0.5 * (std::f64::consts::TAU * i as f64 / 16.0).cos();
            assert!((z - expected).abs() < 0.01, "{i}: {z} vs {expected}");
        }
    }

    #[test]
    fn silent_and_excluded_stretches_become_zero() {
        let mut v = vec![1.0; 100];
        v[40..60].iter_mut().for_each(|x| *x = 0.0);
        let mut kept = vec![true; 100];
        kept[..10].iter_mut().for_each(|k| *k = false);
        local_normalise(&mut v, &kept, 10);
        assert!(v[..10].iter().all(|&z| z == 0.0));
        assert!(v[45..55].iter().all(|&z| z == 0.0));
        assert!(v[20..30].iter().all(|&z| z.abs() < 1e-12));
    }
}
