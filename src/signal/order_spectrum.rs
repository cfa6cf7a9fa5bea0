//! Amplitude spectrum over shaft orders of a signal on a uniform angle
//! grid, with sub-bin peak location for a Hann window.
//!
//! # References
//! - T. Grandke, *Interpolation algorithms for discrete Fourier transforms
//!   of weighted signals*, IEEE Trans. Instrum. Meas. 32 (1983) 350–355
//!   (the two-bin estimator for the Hann window, exact for one tone).

use rustfft::num_complex::Complex;

use super::fft::Planner;

/// Which order-spectrum method produced a result (computed order tracking
/// where a file does not say).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OrderMethod {
    /// Computed order tracking: the squared envelope resampled on a
    /// uniform angle grid, then an FFT.
    #[default]
    ComputedOrderTracking,
    /// Eqs. 20–21: short-time spectra at uniform angle steps, a Fourier
    /// transform over angle, integrated over the band (Abboud et al. 2016).
    AngleTime,
}

impl OrderMethod {
    /// The name used in files, JSON and reports.
    pub const fn name(self) -> &'static str {
        match self {
            OrderMethod::ComputedOrderTracking => "computed-order-tracking",
            OrderMethod::AngleTime => "angle-time",
        }
    }
}

/// Amplitude spectrum over orders.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderSpectrum {
    /// Order of each bin (multiples of shaft speed).
    pub order: Vec<f64>,
    /// Amplitude of each bin: a component a·cos(2π·Ω·θ) reads a at Ω.
    pub amplitude: Vec<f64>,
    /// Bin spacing, orders (1 / analysed revolutions).
    pub resolution_orders: f64,
    /// Method that produced it.
    pub method: OrderMethod,
}

/// A located spectral peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Bin of the local maximum.
    pub bin: usize,
    /// Interpolated order.
    pub order: f64,
    /// Interpolated amplitude (scalloping corrected).
    pub amplitude: f64,
}

impl OrderSpectrum {
    /// Hann-windowed amplitude spectrum of `u` (mean already removed),
    /// sampled at `samples_per_rev`, up to `max_order`.
    pub fn from_angle_signal(
        u: &[f64],
        samples_per_rev: f64,
        max_order: f64,
        method: OrderMethod,
        planner: &mut Planner,
    ) -> Self {
        let m = u.len();
        let fft = planner.forward_real(m);
        let mut input = fft.make_input_vec();
        let mut window_sum = 0.0;
        for (i, (dst, &v)) in input.iter_mut().zip(u).enumerate() {
            let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / m as f64).cos();
            window_sum += w;
            *dst = v * w;
        }
        let mut output: Vec<Complex<f64>> = fft.make_output_vec();
        fft.process(&mut input, &mut output)
            .expect("buffer lengths come from the plan");
        let resolution_orders = samples_per_rev / m as f64;
        let bins = ((max_order / resolution_orders).ceil() as usize + 2).min(output.len());
        let scale = 2.0 / window_sum.max(f64::MIN_POSITIVE);
        Self {
            order: (0..bins).map(|k| k as f64 * resolution_orders).collect(),
            amplitude: output[..bins].iter().map(|c| c.norm() * scale).collect(),
            resolution_orders,
            method,
        }
    }

    /// Bin nearest to `order` (clamped to the spectrum).
    pub fn bin_of(&self, order: f64) -> usize {
        ((order / self.resolution_orders).round().max(0.0) as usize).min(self.order.len() - 1)
    }

    /// Grandke's Hann-window estimate around local maximum `bin`.
    pub fn refine(&self, bin: usize) -> Peak {
        let a = &self.amplitude;
        let centre = a[bin];
        if bin == 0 || bin + 1 >= a.len() || centre <= 0.0 {
            return Peak {
                bin,
                order: self.order[bin],
                amplitude: centre,
            };
        }
        let (left, right) = (a[bin - 1], a[bin + 1]);
        let (alpha, sign) = if right >= left {
            (right / centre, 1.0)
        } else {
            (left / centre, -1.0)
        };
        // δ = (2α − 1)/(α + 1), clamped to half a bin: a noisy neighbour
        // larger than the centre cannot occur at a local maximum, so the
        // clamp only guards rounding.
        let delta = (sign * (2.0 * alpha - 1.0) / (alpha + 1.0)).clamp(-0.5, 0.5);
        // Hann main lobe: |W(δ)|/|W(0)| = sinc(δ)/(1 − δ²).
        let sinc = if delta == 0.0 {
            1.0
        } else {
            let x = std::f64::consts::PI * delta;
            x.sin() / x
        };
        Peak {
            bin,
            order: (bin as f64 + delta) * self.resolution_orders,
            amplitude: centre * (1.0 - delta * delta) / sinc,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grandke's estimator is exact for one tone without its negative-
    /// frequency image; the image at distance ~2Ω leaks ≲ 1e-4 bins here.
    const LOCATION_TOL_BINS: f64 = 2e-3;
    const AMPLITUDE_TOL: f64 = 2e-3;

    #[test]
    fn method_names_are_the_serde_names() {
        for m in [OrderMethod::ComputedOrderTracking, OrderMethod::AngleTime] {
            assert_eq!(serde_json::to_value(m).unwrap(), m.name());
        }
    }

    #[test]
    fn sub_bin_location_and_amplitude_are_unbiased() {
        let (spr, revs) = (64.0, 135.0);
        let m = (spr * revs) as usize;
        let mut worst = 0.0f64;
        for step in 0..20 {
            let order = 7.0 + step as f64 * 0.0371;
            let u: Vec<f64> = (0..m)
                .map(|i| 0.8 * (std::f64::consts::TAU * order * i as f64 / spr + 0.3).cos())
                .collect();
            let s = OrderSpectrum::from_angle_signal(
                &u,
                spr,
                20.0,
                OrderMethod::ComputedOrderTracking,
                &mut Planner::new(),
            );
            let bin = s.bin_of(order);
            let bin = (bin.saturating_sub(1)..=bin + 1)
                .max_by(|&a, &b| s.amplitude[a].total_cmp(&s.amplitude[b]))
                .unwrap();
            let p = s.refine(bin);
            let err_bins = (p.order - order).abs() / s.resolution_orders;
            worst = worst.max(err_bins);
            assert!(err_bins < LOCATION_TOL_BINS, "{order}: {err_bins} bins");
            assert!((p.amplitude - 0.8).abs() < AMPLITUDE_TOL, "{}", p.amplitude);
        }
        assert!(worst > 0.0);
    }
}
