//! Tests of the fast kurtogram: the blocked split against the obvious
//! loop on every code path, the same kurtogram on every code path, the
//! band of ringing impacts found anywhere in the spectrum, the streamed
//! first level against whole nodes, and white noise's near-zero kurtosis.

use super::*;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// One output at a time, the obvious loop: the oracle of the blocked
/// split.
fn split_one_at_a_time(
    input: &[Complex<f64>],
    h_rev: &[Complex<f64>],
    shift: bool,
) -> Vec<Complex<f64>> {
    let l = h_rev.len();
    if input.len() < l {
        return Vec::new();
    }
    (0..(input.len() - l) / 2 + 1)
        .map(|m| {
            let (mut re, mut im) = (0.0, 0.0);
            for (hk, xk) in h_rev.iter().zip(&input[2 * m..2 * m + l]) {
                re += hk.re * xk.re - hk.im * xk.im;
                im += hk.re * xk.im + hk.im * xk.re;
            }
            let s = if shift && m % 2 == 1 { -1.0 } else { 1.0 };
            Complex::new(s * re, s * im)
        })
        .collect()
}

#[test]
fn blocked_split_has_the_bits_of_one_output_at_a_time() {
    for path in CodePath::available() {
        blocked_split_matches_on(path);
    }
}

fn blocked_split_matches_on(path: CodePath) {
    let name = path.name();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let bank = Bank::new(path, 1); // only its filters are used here
                                   // Lengths around whole blocks and below one filter.
    for n in [0, 5, 16, 17, 18, 23, 24, 25, 31, 1000, 1001, 1003] {
        let x: Vec<Complex<f64>> = (0..n)
            .map(|_| Complex::new(gaussian(&mut rng), gaussian(&mut rng)))
            .collect();
        let real: Vec<f64> = x.iter().map(|c| c.re).collect();
        for (h, shift) in [(&bank.lo, false), (&bank.hi, true)] {
            let mut out = Vec::new();
            split(path, &x, h, shift, &mut out);
            assert_eq!(out, split_one_at_a_time(&x, h, shift), "{name}, n = {n}");
            split(path, &real, h, shift, &mut out);
            let as_complex: Vec<Complex<f64>> =
                real.iter().map(|&v| Complex::new(v, 0.0)).collect();
            let expected: Vec<Complex<f64>> = split_one_at_a_time(&as_complex, h, shift);
            for (a, b) in out.iter().zip(&expected) {
                // x·im = 0 adds exact zeros in the complex form, except
                // that −0 + 0 is +0: compare values, not bits, here.
                assert!(a.re == b.re && a.im == b.im, "{name}, n = {n}: {a} vs {b}");
            }
            assert_eq!(out.len(), expected.len());
        }
    }
}

fn gaussian(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
    // Box–Muller from two uniforms in (0, 1].
    let u = |r: &mut rand_chacha::ChaCha8Rng| (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let (a, b) = (u(rng).max(1e-300), u(rng));
    (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
}

/// Impacts every `period` s ringing at `f_res` in white noise.
fn ringing_impacts(f_res: f64, fs: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (zeta, period) = (0.03, 0.011);
    let mut x: Vec<f64> = (0..n).map(|_| 0.5 * gaussian(&mut rng)).collect();
    let mut t_imp = 0.002;
    while t_imp < n as f64 / fs {
        let i0 = (t_imp * fs) as usize;
        for (i, v) in x.iter_mut().enumerate().skip(i0).take(400) {
            let t = (i - i0) as f64 / fs;
            let w = std::f64::consts::TAU * f_res;
            *v += 3.0 * (-zeta * w * t).exp() * (w * t).sin();
        }
        t_imp += period;
    }
    x
}

#[test]
fn finds_the_band_of_ringing_impacts_anywhere_in_the_spectrum() {
    // Resonances low, in the middle and high in the spectrum check that
    // the tree keeps its bands in frequency order. (Each ring-down,
    // 1/(ζω) ≤ 2 ms, is short against the 11 ms impact period: a
    // longer one would be a near-continuous tone, not impulsive.) They
    // sit inside dyadic bands: a resonance on a band edge is split
    // between two bands and either neighbour may win.
    let fs = 20_000.0;
    for (seed, f_res) in [(7u64, 3_400.0), (8, 6_300.0), (9, 8_100.0)] {
        let x = ringing_impacts(f_res, fs, 1 << 16, seed);
        let kg = fast_kurtogram(
            &x,
            fs,
            KurtogramLimits {
                min_bandwidth_hz: 300.0,
                max_level: 8,
            },
        );
        let (lo, hi) = kg.best_band_hz();
        assert!(lo <= f_res && f_res <= hi, "{f_res}: band {lo}..{hi}");
        assert!(kg.best_kurtosis() > 1.0);
    }
}

#[test]
fn every_code_path_gives_the_portable_kurtogram_bit_for_bit() {
    let paths = CodePath::available();
    if paths.len() == 1 {
        eprintln!("only the portable path ran: this CPU has no AVX2");
    }
    let limits = KurtogramLimits {
        min_bandwidth_hz: 1.0,
        max_level: 6,
    };
    // A length that leaves ragged ends at every level.
    let x = ringing_impacts(6_300.0, 20_000.0, 150_001, 11);
    let reference = kurtogram_on(CodePath::Portable, &x, 20_000.0, limits);
    for &path in &paths[1..] {
        let found = kurtogram_on(path, &x, 20_000.0, limits);
        assert_eq!(found.best, reference.best, "{}", path.name());
        for (a, b) in found
            .kurtosis
            .iter()
            .flatten()
            .zip(reference.kurtosis.iter().flatten())
        {
            assert_eq!(a.to_bits(), b.to_bits(), "{}", path.name());
        }
    }
}

/// The whole-node computation the streamed first level replaces.
fn whole_node_kurtogram(x: &[f64], last: usize) -> Vec<Vec<f64>> {
    let bank = Bank::new(CodePath::fastest(), last);
    let mut kurtosis: Vec<Vec<f64>> = (1..=last).map(|k| vec![0.0; 1 << k]).collect();
    for (child, h, shift) in [(0usize, &bank.lo, false), (1, &bank.hi, true)] {
        let mut c = Vec::new();
        split(bank.path, x, h, shift, &mut c);
        kurtosis[0][child] = complex_kurtosis(&c);
        descend(&c, 2, child, &bank, &mut kurtosis);
    }
    kurtosis
}

#[test]
fn streamed_first_level_is_bit_identical_to_whole_nodes() {
    // Lengths around the chunk size and ragged ends; levels 1 to 5.
    for (seed, n) in [
        (1u64, 70_001usize),
        (2, 65_552),
        (3, 131_090),
        (4, 5_000),
        (5, 200_003),
    ] {
        let x = ringing_impacts(3_400.0, 20_000.0, n, seed);
        let max_level = 5;
        let kg = fast_kurtogram(
            &x,
            20_000.0,
            KurtogramLimits {
                min_bandwidth_hz: 1.0,
                max_level,
            },
        );
        let whole = whole_node_kurtogram(&x, kg.kurtosis.len());
        for (a, b) in kg.kurtosis.iter().flatten().zip(whole.iter().flatten()) {
            assert_eq!(a.to_bits(), b.to_bits(), "n = {n}");
        }
    }
}

#[test]
fn noise_has_near_zero_kurtosis_everywhere() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let x: Vec<f64> = (0..1 << 16).map(|_| gaussian(&mut rng)).collect();
    let kg = fast_kurtogram(
        &x,
        10_000.0,
        KurtogramLimits {
            min_bandwidth_hz: 100.0,
            max_level: 5,
        },
    );
    // 6 σ of the estimator at the deepest level's 2048 samples.
    for row in &kg.kurtosis {
        for &k in row {
            assert!(k.abs() < 6.0 * 2.0 / (2048f64).sqrt(), "{k}");
        }
    }
}
