//! Whitened short-time spectra on a common frame clock.
//!
//! A speed tracker must tell apart orders that lie a fraction of an order
//! apart (a fault line and its cage or shaft sidebands), so its windows must
//! span a fixed number of *revolutions*, not seconds: a few revolutions are
//! 0.2 s at 1800 rpm but 2 s at 180 rpm. [`Tfr`] is one such STFT, with one
//! window length, serving one octave of candidate speeds; the tracker builds
//! one per octave and per signal (squared envelope, raw low band). All share
//! the frame times `i · hop`, so the likelihood of frame `i` can draw on each.
//!
//! Each frame's power spectrum is divided by its local noise floor (a moving
//! mean over ±[`FLOOR_HALF_WIDTH`] bins, recomputed after clipping peaks at
//! [`FLOOR_CLIP`] times the first estimate, so that lines do not raise their
//! own floor), then compressed as ln(1 + q) − E[ln(1 + q)]: zero-mean under
//! Gaussian noise, and a single huge line cannot outvote several moderate
//! ones that agree.

use realfft::RealFftPlanner;

/// Half-width of the moving-mean noise floor, bins (of the 2× zero-padded
/// spectrum, so ±24 bins ≈ ±12 resolution cells ≈ ±2 orders at 6 revolutions
/// per window).
const FLOOR_HALF_WIDTH: usize = 24;
/// Peaks above this multiple of the first floor estimate are clipped before
/// the second: keeps a strong line from whitening itself away.
const FLOOR_CLIP: f64 = 3.0;
/// E[ln(1 + q)] for q ~ Exp(1), the whitened power of Gaussian noise in one
/// bin: e·E₁(1) = 0.596347… (E₁ the exponential integral).
const NOISE_MEAN_LOG: f64 = 0.596_347_362_323_194;
/// Zero padding of each frame: 2× halves the scalloping loss of off-bin
/// lines, so linear interpolation between bins reads a line's level well.
const ZERO_PAD: usize = 2;

/// One STFT: frames × bins of whitened, compressed power.
pub(crate) struct Tfr {
    /// Bin spacing, Hz.
    pub df_hz: f64,
    /// Bins per frame (DC to the last usable one).
    pub n_bins: usize,
    /// Frames × bins, row-major.
    g: Vec<f32>,
}

/// Frame clock and window of one STFT.
pub(crate) struct FrameSpec {
    /// Number of frames; frame i is centred at `i · hop_s`.
    pub n_frames: usize,
    /// Frame hop, s.
    pub hop_s: f64,
    /// Window length, samples.
    pub n_win: usize,
    /// Highest frequency worth keeping, Hz (the signal's low-pass edge).
    pub max_hz: f64,
}

/// One window's whitened spectrum, with its buffers (reused frame to frame).
pub(crate) struct FrameAnalyser {
    n_win: usize,
    /// Bin spacing, Hz.
    pub df_hz: f64,
    /// Bins kept.
    pub n_bins: usize,
    window: Vec<f64>,
    fft: std::sync::Arc<dyn realfft::RealToComplex<f64>>,
    buf: Vec<f64>,
    out: Vec<realfft::num_complex::Complex<f64>>,
    scratch: Vec<realfft::num_complex::Complex<f64>>,
    power: Vec<f64>,
    floor: Vec<f64>,
    clipped: Vec<f64>,
    cumsum: Vec<f64>,
    /// Whether the floor is the moving median rather than the clipped
    /// moving mean.
    median_floor: bool,
}

impl FrameAnalyser {
    /// Windows of `n_win` samples at `rate_hz`, bins up to `max_hz`.
    pub(crate) fn new(
        rate_hz: f64,
        n_win: usize,
        max_hz: f64,
        planner: &mut RealFftPlanner<f64>,
    ) -> Self {
        let n_win = n_win.max(8);
        let n_fft = super::spectrum::fast_len(ZERO_PAD * n_win);
        let df_hz = rate_hz / n_fft as f64;
        let n_bins = ((max_hz / df_hz).floor() as usize).clamp(2, n_fft / 2 + 1);
        let window = (0..n_win)
            .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * (i as f64 + 0.5) / n_win as f64).cos())
            .collect();
        let fft = planner.plan_fft_forward(n_fft);
        Self {
            n_win,
            df_hz,
            n_bins,
            window,
            buf: fft.make_input_vec(),
            out: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            power: vec![0.0; n_bins],
            floor: vec![0.0; n_bins],
            clipped: vec![0.0; n_bins],
            cumsum: vec![0.0; n_bins + 1],
            median_floor: false,
        }
    }

    /// The same analyser with the moving median as its noise floor: for
    /// spectra dense with lines (a roller defect's cage sidebands every
    /// 0.42 order), where the clipped mean counts the lines as floor.
    pub(crate) fn with_median_floor(mut self) -> Self {
        self.median_floor = true;
        self
    }

    /// Whitened, compressed spectrum of the window of `x` (at `rate_hz`)
    /// centred at `centre_s`, into `row` (`n_bins` long). A window entirely
    /// outside the record gives zeros (no evidence).
    pub(crate) fn analyse(&mut self, x: &[f64], rate_hz: f64, centre_s: f64, row: &mut [f32]) {
        let n_win = self.n_win;
        let centre = (centre_s * rate_hz).round() as i64;
        let start = centre - (n_win / 2) as i64;
        self.buf.iter_mut().for_each(|b| *b = 0.0);
        let lo = start.max(0) as usize;
        let hi = ((start + n_win as i64).max(0) as usize).min(x.len());
        if lo >= hi {
            row.iter_mut().for_each(|v| *v = 0.0);
            return;
        }
        // The local mean (the envelope's DC) would leak into low bins.
        let mean = x[lo..hi].iter().sum::<f64>() / (hi - lo) as f64;
        let offset = (lo as i64 - start) as usize;
        let dst = self.buf[offset..].iter_mut().zip(&self.window[offset..]);
        for ((b, w), &v) in dst.zip(&x[lo..hi]) {
            *b = (v - mean) * w;
        }
        self.fft
            .process_with_scratch(&mut self.buf, &mut self.out, &mut self.scratch)
            .expect("buffer lengths come from the plan");
        for (p, c) in self.power.iter_mut().zip(&self.out) {
            *p = c.norm_sqr();
        }
        if self.median_floor {
            local_median(&self.power, &mut self.clipped, &mut self.floor);
        } else {
            local_mean(&self.power, &mut self.cumsum, &mut self.floor);
            for ((c, &f), &p) in self.clipped.iter_mut().zip(&self.floor).zip(&self.power) {
                *c = p.min(FLOOR_CLIP * f);
            }
            local_mean(&self.clipped, &mut self.cumsum, &mut self.floor);
        }
        for ((v, &p), &f) in row.iter_mut().zip(&self.power).zip(&self.floor) {
            *v = if f > 0.0 {
                ((p / f).ln_1p() - NOISE_MEAN_LOG) as f32
            } else {
                0.0
            };
        }
    }
}

impl Tfr {
    /// STFT of `x` (sampled at `rate_hz`) on the frame clock of `spec`.
    pub(crate) fn compute(
        x: &[f64],
        rate_hz: f64,
        spec: &FrameSpec,
        planner: &mut RealFftPlanner<f64>,
    ) -> Self {
        let mut fa = FrameAnalyser::new(rate_hz, spec.n_win, spec.max_hz, planner);
        let n_bins = fa.n_bins;
        let mut g = vec![0.0f32; spec.n_frames * n_bins];
        for (frame, row) in g.chunks_exact_mut(n_bins).enumerate() {
            fa.analyse(x, rate_hz, frame as f64 * spec.hop_s, row);
        }
        Self {
            df_hz: fa.df_hz,
            n_bins,
            g,
        }
    }

    /// A one-frame TFR with the analyser's bins, to be filled by
    /// [`FrameAnalyser::analyse`] through [`Tfr::row_mut`].
    pub(crate) fn single_frame(fa: &FrameAnalyser) -> Self {
        Self {
            df_hz: fa.df_hz,
            n_bins: fa.n_bins,
            g: vec![0.0; fa.n_bins],
        }
    }

    /// The first (for a one-frame TFR, the only) row.
    pub(crate) fn row_mut(&mut self) -> &mut [f32] {
        &mut self.g[..self.n_bins]
    }

    /// Evidence at fractional bin `pos` of `frame`, linearly interpolated.
    #[inline]
    pub(crate) fn at(&self, frame: usize, bin: u32, frac: f32) -> f32 {
        let row = frame * self.n_bins + bin as usize;
        let a = self.g[row];
        let b = self.g[row + 1];
        a + frac * (b - a)
    }
}

/// Moving median of `x` over ±FLOOR_HALF_WIDTH, over ln 2 (the mean of
/// an exponential variable whose median it is), evaluated every
/// MEDIAN_STRIDE bins and interpolated between.
fn local_median(x: &[f64], scratch: &mut [f64], out: &mut [f64]) {
    const MEDIAN_STRIDE: usize = 8;
    let n = x.len();
    let mut prev: Option<(usize, f64)> = None;
    let mut c = 0usize;
    loop {
        let lo = c.saturating_sub(FLOOR_HALF_WIDTH);
        let hi = (c + FLOOR_HALF_WIDTH + 1).min(n);
        let w = &mut scratch[..hi - lo];
        w.copy_from_slice(&x[lo..hi]);
        let mid = w.len() / 2;
        let (_, m, _) = w.select_nth_unstable_by(mid, f64::total_cmp);
        let m = *m / std::f64::consts::LN_2;
        match prev {
            None => out[c] = m,
            Some((pc, pm)) => {
                for (k, o) in out.iter_mut().enumerate().take(c + 1).skip(pc + 1) {
                    let a = (k - pc) as f64 / (c - pc) as f64;
                    *o = pm + a * (m - pm);
                }
            }
        }
        prev = Some((c, m));
        if c + 1 >= n {
            break;
        }
        c = (c + MEDIAN_STRIDE).min(n - 1);
    }
}

/// Moving mean of `x` over ±FLOOR_HALF_WIDTH (truncated at the ends).
fn local_mean(x: &[f64], cumsum: &mut [f64], out: &mut [f64]) {
    cumsum[0] = 0.0;
    for (i, v) in x.iter().enumerate() {
        cumsum[i + 1] = cumsum[i] + v;
    }
    let n = x.len();
    for (i, o) in out.iter_mut().enumerate() {
        let lo = i.saturating_sub(FLOOR_HALF_WIDTH);
        let hi = (i + FLOOR_HALF_WIDTH + 1).min(n);
        *o = (cumsum[hi] - cumsum[lo]) / (hi - lo) as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tone_stands_out_and_follows_its_frequency() {
        // 1 s chirp from 20 to 40 Hz at 400 Hz: frame i (hop 0.1 s) has its
        // peak at the instantaneous frequency 20 + 20 t.
        let rate = 400.0;
        let x: Vec<f64> = (0..400)
            .map(|i| {
                let t = i as f64 / rate;
                (std::f64::consts::TAU * (20.0 * t + 10.0 * t * t)).cos()
            })
            .collect();
        let spec = FrameSpec {
            n_frames: 11,
            hop_s: 0.1,
            n_win: 80,
            max_hz: 180.0,
        };
        let tfr = Tfr::compute(&x, rate, &spec, &mut RealFftPlanner::new());
        for frame in 2..9 {
            let row = &tfr.g[frame * tfr.n_bins..(frame + 1) * tfr.n_bins];
            let peak = (0..tfr.n_bins)
                .max_by(|&a, &b| row[a].total_cmp(&row[b]))
                .unwrap();
            let want = 20.0 + 20.0 * frame as f64 * 0.1;
            // The 0.2 s window resolves 5 Hz; the peak bin lies within one
            // resolution cell of the instantaneous frequency.
            assert!(
                (peak as f64 * tfr.df_hz - want).abs() < 5.0,
                "frame {frame}: peak {} Hz, want {want}",
                peak as f64 * tfr.df_hz
            );
            assert!(row[peak] > 2.0, "whitened peak {} too weak", row[peak]);
        }
    }
}
