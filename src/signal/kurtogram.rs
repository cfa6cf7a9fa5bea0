//! Fast kurtogram: spectral kurtosis on a dyadic tree of decimated
//! quasi-analytic filters, to find the resonance band fault impacts excite.
//!
//! Each node holds a complex band signal at a decimated rate r covering a
//! band of width r/2. Two complex filters (a real low-pass prototype
//! modulated to r/8 and 3r/8) split it into its lower and upper halves,
//! each decimated by 2; the upper half is shifted by r/4 (a (−1)ⁿ
//! modulation after decimation) so every child again covers [0, r'/2] of
//! its own rate in increasing frequency order. Level k thus holds 2ᵏ bands
//! of width fs/2^(k+1) at a total cost of O(N·taps) per level, not per band.
//! The kurtosis of a complex band signal c is E|c|⁴/(E|c|²)² − 2, zero for
//! circular Gaussian noise. Only the dyadic levels are computed (Antoni's
//! 1/3-levels are not).
//!
//! # References
//! - J. Antoni, *Fast computation of the kurtogram for the detection of
//!   transient faults*, MSSP 21 (2007) 108–124, Sec. 3 (tree of
//!   quasi-analytic filters h0, h1 with decimation by 2).
//! - J. Antoni, R. B. Randall, *The spectral kurtosis: application to the
//!   vibratory surveillance and diagnostics of rotating machines*, MSSP 20
//!   (2006) 308–331 (complex kurtosis, its value for noise).

use rustfft::num_complex::Complex;

use crate::solver::CodePath;

mod level_one;
use level_one::level_one;

/// Taps of the prototype low-pass: Antoni's (2007) 16. The tree's cost is
/// proportional to it (it dominates the analysis time of long records);
/// longer filters would separate neighbouring bands a little better.
const PROTOTYPE_TAPS: usize = 16;

/// Fewest samples a node may hold for its kurtosis to be estimated: the
/// estimator's standard deviation for Gaussian noise is ≈ 2/√n, so 2048
/// samples keep it near 0.04, well below the values impacts produce (≥ 1).
const MIN_NODE_SAMPLES: usize = 2048;

/// Limits of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KurtogramLimits {
    /// Narrowest band allowed, Hz: the squared envelope of a band of width B
    /// only carries modulation frequencies below B.
    pub min_bandwidth_hz: f64,
    /// Deepest level computed.
    pub max_level: usize,
}

/// Spectral kurtosis of every band of every level.
#[derive(Debug, Clone, PartialEq)]
pub struct Kurtogram {
    /// Sampling rate of the analysed signal, Hz.
    pub fs_hz: f64,
    /// `kurtosis[k - 1][i]`: level k (2ᵏ bands), band i from low to high.
    pub kurtosis: Vec<Vec<f64>>,
    /// Best (level, band index).
    pub best: (usize, usize),
}

impl Kurtogram {
    /// Band `i` of level `k`, Hz.
    pub fn band_hz(&self, level: usize, index: usize) -> (f64, f64) {
        let width = 0.5 * self.fs_hz / (1usize << level) as f64;
        (index as f64 * width, (index + 1) as f64 * width)
    }

    /// The band with the highest kurtosis, Hz.
    pub fn best_band_hz(&self) -> (f64, f64) {
        self.band_hz(self.best.0, self.best.1)
    }

    /// Kurtosis of the best band.
    pub fn best_kurtosis(&self) -> f64 {
        self.kurtosis[self.best.0 - 1][self.best.1]
    }
}

/// The two half-band filters, the code path their splits run on, and the
/// deepest level the tree of splits goes to.
struct Bank {
    lo: Vec<Complex<f64>>,
    hi: Vec<Complex<f64>>,
    path: CodePath,
    last: usize,
}

impl Bank {
    fn new(path: CodePath, last: usize) -> Self {
        // Cutoff r/8 (0.25 of Nyquist): modulated to r/8 and 3r/8 the two
        // filters meet at −6 dB at r/4 and cover [0, r/2] between them.
        let proto = prototype_lowpass(PROTOTYPE_TAPS, 0.25);
        let centre = 0.5 * (PROTOTYPE_TAPS as f64 - 1.0);
        let modulate = |f: f64| -> Vec<Complex<f64>> {
            proto
                .iter()
                .enumerate()
                .map(|(n, &h)| {
                    Complex::from_polar(h, std::f64::consts::TAU * f * (n as f64 - centre))
                })
                .collect()
        };
        let reversed = |mut v: Vec<Complex<f64>>| {
            v.reverse();
            v
        };
        Self {
            lo: reversed(modulate(0.125)),
            hi: reversed(modulate(0.375)),
            path,
            last,
        }
    }
}

/// Hamming-windowed sinc low-pass, cutoff `cut` in units of Nyquist, unit DC
/// gain (SciPy `firwin(taps, cut)`).
fn prototype_lowpass(taps: usize, cut: f64) -> Vec<f64> {
    let centre = 0.5 * (taps as f64 - 1.0);
    let mut h: Vec<f64> = (0..taps)
        .map(|n| {
            let m = n as f64 - centre;
            let x = std::f64::consts::PI * cut * m;
            let ideal = if m == 0.0 { cut } else { cut * x.sin() / x };
            ideal * (0.54 - 0.46 * (std::f64::consts::TAU * n as f64 / (taps as f64 - 1.0)).cos())
        })
        .collect();
    let dc: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v /= dc);
    h
}

/// Outputs of a split computed side by side. Each keeps its own in-order
/// sum over the taps, so it has the same bits as computed alone; the
/// independent chains hide the latency of the adds, which bound the
/// one-output-at-a-time loop (a fifth of a 512 kHz case's analysis).
const BLOCK: usize = 4;

/// Filters by `h` and keeps every second output (valid part only); the
/// upper child is shifted down by a quarter of the input rate. `h` is
/// stored time-reversed, so each output is a forward dot product. The
/// input is a complex band, or the real record for the first split (real
/// samples times complex taps).
fn split<T: Sample>(
    path: CodePath,
    input: &[T],
    h_rev: &[Complex<f64>],
    shift: bool,
    out: &mut Vec<Complex<f64>>,
) {
    match path {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: a `CodePath::Avx2` exists only on a CPU with AVX2.
        CodePath::Avx2(_) => unsafe { split_avx2(input, h_rev, shift, out) },
        CodePath::Portable => split_with(input, h_rev, shift, out),
    }
}

/// [`split`] compiled for AVX2: the same operations on wider vectors
/// (element-wise, no fused multiply-add), so the same bits.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn split_avx2<T: Sample>(
    input: &[T],
    h_rev: &[Complex<f64>],
    shift: bool,
    out: &mut Vec<Complex<f64>>,
) {
    split_with(input, h_rev, shift, out);
}

/// A sample type a split filters.
trait Sample {
    /// One tap's contribution (re, im) to a split output.
    fn term(hk: &Complex<f64>, xk: &Self) -> (f64, f64);
}

impl Sample for Complex<f64> {
    #[inline(always)]
    fn term(hk: &Complex<f64>, xk: &Self) -> (f64, f64) {
        (hk.re * xk.re - hk.im * xk.im, hk.re * xk.im + hk.im * xk.re)
    }
}

impl Sample for f64 {
    #[inline(always)]
    fn term(hk: &Complex<f64>, &xk: &Self) -> (f64, f64) {
        (hk.re * xk, hk.im * xk)
    }
}

/// The split loop for either input type.
#[inline(always)]
fn split_with<T: Sample>(
    input: &[T],
    h_rev: &[Complex<f64>],
    shift: bool,
    out: &mut Vec<Complex<f64>>,
) {
    out.clear();
    let l = h_rev.len();
    if input.len() < l {
        return;
    }
    let outputs = (input.len() - l) / 2 + 1;
    out.reserve(outputs);
    let sign = |m: usize| if shift && m % 2 == 1 { -1.0 } else { 1.0 };
    let mut m = 0;
    while m + BLOCK <= outputs {
        // The BLOCK windows, overlapping, start 2 samples apart.
        let span = &input[2 * m..2 * m + l + 2 * (BLOCK - 1)];
        let (mut re, mut im) = ([0.0; BLOCK], [0.0; BLOCK]);
        for (k, hk) in h_rev.iter().enumerate() {
            for j in 0..BLOCK {
                let (r, i) = T::term(hk, &span[2 * j + k]);
                re[j] += r;
                im[j] += i;
            }
        }
        for j in 0..BLOCK {
            let s = sign(m + j);
            out.push(Complex::new(s * re[j], s * im[j]));
        }
        m += BLOCK;
    }
    for m in m..outputs {
        let window = &input[2 * m..2 * m + l];
        let (mut re, mut im) = (0.0, 0.0);
        for (hk, xk) in h_rev.iter().zip(window) {
            let (r, i) = T::term(hk, xk);
            re += r;
            im += i;
        }
        let s = sign(m);
        out.push(Complex::new(s * re, s * im));
    }
}

/// Complex kurtosis E|c|⁴/(E|c|²)² − 2 after removing the mean.
pub fn complex_kurtosis(c: &[Complex<f64>]) -> f64 {
    if c.is_empty() {
        return 0.0;
    }
    let n = c.len() as f64;
    let mean: Complex<f64> = c.iter().sum::<Complex<f64>>() / n;
    let (mut m2, mut m4) = (0.0, 0.0);
    for v in c {
        let p = (v - mean).norm_sqr();
        m2 += p;
        m4 += p * p;
    }
    kurtosis_of_sums(m2, m4, n)
}

/// The kurtosis from the sums of |c − mean|² and |c − mean|⁴ over `n`
/// samples.
fn kurtosis_of_sums(mut m2: f64, mut m4: f64, n: f64) -> f64 {
    m2 /= n;
    m4 /= n;
    if m2 <= f64::MIN_POSITIVE {
        return 0.0;
    }
    m4 / (m2 * m2) - 2.0
}

fn descend(node: &[Complex<f64>], level: usize, index: usize, bank: &Bank, out: &mut [Vec<f64>]) {
    if level > bank.last {
        return;
    }
    for (child, h, shift) in [(0usize, &bank.lo, false), (1, &bank.hi, true)] {
        let mut c = Vec::with_capacity(node.len() / 2 + 1);
        split(bank.path, node, h, shift, &mut c);
        let i = 2 * index + child;
        out[level - 1][i] = complex_kurtosis(&c);
        descend(&c, level + 1, i, bank, out);
    }
}

/// Computes the kurtogram of `x` sampled at `fs_hz`.
pub fn fast_kurtogram(x: &[f64], fs_hz: f64, limits: KurtogramLimits) -> Kurtogram {
    kurtogram_on(CodePath::fastest(), x, fs_hz, limits)
}

/// [`fast_kurtogram`] on the code path `path` (every path gives the same
/// bits).
fn kurtogram_on(path: CodePath, x: &[f64], fs_hz: f64, limits: KurtogramLimits) -> Kurtogram {
    // Deepest level: bands no narrower than allowed and nodes long enough.
    let mut last = 1usize;
    while last < limits.max_level {
        let next_width = 0.5 * fs_hz / (1usize << (last + 1)) as f64;
        let next_len = x.len() >> (last + 1);
        if next_width < limits.min_bandwidth_hz || next_len < MIN_NODE_SAMPLES {
            break;
        }
        last += 1;
    }
    let bank = Bank::new(path, last);
    let mut kurtosis: Vec<Vec<f64>> = (1..=last).map(|k| vec![0.0; 1 << k]).collect();
    // Level 1 from the real record directly (half the multiplications);
    // the children's kurtosis removes their own means.
    for (child, h, shift) in [(0usize, &bank.lo, false), (1, &bank.hi, true)] {
        level_one(x, h, shift, child, &bank, &mut kurtosis);
    }
    let mut best = (1usize, 0usize);
    let mut best_k = f64::NEG_INFINITY;
    for (k, row) in kurtosis.iter().enumerate() {
        for (i, &v) in row.iter().enumerate() {
            if v > best_k {
                best_k = v;
                best = (k + 1, i);
            }
        }
    }
    Kurtogram {
        fs_hz,
        kurtosis,
        best,
    }
}

#[cfg(test)]
mod tests;
