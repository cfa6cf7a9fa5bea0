//! Spearman's rank correlation, as claim checks use it ("grows with fault
//! size").
//!
//! Pearson's correlation of the ranks, with tied values given the average
//! of the ranks they span (the textbook 1 − 6Σd²/(n(n² − 1)) holds only
//! without ties). Undefined, and so NaN, for fewer than two pairs, a NaN
//! value or a constant series (zero rank variance).
//!
//! # References
//! - C. Spearman, *The proof and measurement of association between two
//!   things*, Am. J. Psychol. 15 (1904) 72–101; ties by mid-ranks as in
//!   M. G. Kendall, *Rank Correlation Methods* (1948), Ch. 3.

/// Ranks 1..=n of `v`, ties sharing the mean of their ranks.
fn mid_ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut ranks = vec![0.0; v.len()];
    let mut start = 0;
    while start < idx.len() {
        let mut end = start + 1;
        while end < idx.len() && v[idx[end]] == v[idx[start]] {
            end += 1;
        }
        // Positions start..end (0-based) hold ranks start+1..=end.
        let mean = 0.5 * (start + 1 + end) as f64;
        for &i in &idx[start..end] {
            ranks[i] = mean;
        }
        start = end;
    }
    ranks
}

/// Spearman's ρ of `y` against `x` (pairs up to the shorter length).
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    if n < 2 || x[..n].iter().chain(&y[..n]).any(|v| v.is_nan()) {
        return f64::NAN;
    }
    let (rx, ry) = (mid_ranks(&x[..n]), mid_ranks(&y[..n]));
    let mean = 0.5 * (n + 1) as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        let (dx, dy) = (a - mean, b - mean);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if sxx == 0.0 || syy == 0.0 {
        return f64::NAN;
    }
    sxy / (sxx * syy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZES: [f64; 6] = [0.2, 0.5, 0.8, 1.0, 1.5, 2.0];

    #[test]
    fn monotone_series_give_plus_and_minus_one() {
        let up = [1.0, 2.0, 5.0, 9.0, 9.5, 30.0];
        assert_eq!(spearman(&SIZES, &up), 1.0);
        let down: Vec<f64> = up.iter().map(|v| -v).collect();
        assert_eq!(spearman(&SIZES, &down), -1.0);
    }

    #[test]
    fn without_ties_it_is_the_textbook_formula() {
        // The fault-size-outer peak levels (paper variant): ranks 1 3 4 2 5 6.
        let y = [8.7337, 9.0903, 9.1452, 8.9100, 9.1645, 9.3703];
        let d2: f64 = [0.0f64, 1.0, 1.0, -2.0, 0.0, 0.0]
            .iter()
            .map(|d| d * d)
            .sum();
        let textbook = 1.0 - 6.0 * d2 / (6.0 * 35.0);
        assert!((spearman(&SIZES, &y) - textbook).abs() < 1e-12);
        assert!((textbook - 0.828_571_428_571_428_6).abs() < 1e-12);
    }

    #[test]
    fn ties_take_average_ranks() {
        assert_eq!(mid_ranks(&[3.0, 1.0, 3.0, 2.0]), [3.5, 1.0, 3.5, 2.0]);
        // x = 1..4, y = 1, 2, 2, 3: ranks 1, 2.5, 2.5, 4; Pearson of the
        // ranks = 4.5 / √(5 · 4.5) = 0.9487 (SciPy's spearmanr agrees),
        // where the no-ties formula would give 1.0.
        let rho = spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0, 2.0, 3.0]);
        assert!((rho - 4.5 / (5.0f64 * 4.5).sqrt()).abs() < 1e-12, "{rho}");
        assert!(rho < 1.0);
    }

    #[test]
    fn undefined_cases_are_nan_never_a_pass() {
        // Constant series: no rank variance.
        assert!(spearman(&SIZES, &[2.5; 6]).is_nan());
        assert!(spearman(&[1.0; 3], &[1.0, 2.0, 3.0]).is_nan());
        // A missing value.
        let mut y = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        y[2] = f64::NAN;
        assert!(spearman(&SIZES, &y).is_nan());
        // Too few pairs.
        assert!(spearman(&[1.0], &[1.0]).is_nan());
        assert!(spearman(&[], &[]).is_nan());
        // NaN compares false, so a claim "ρ ≥ 0.8" cannot pass on it.
        let reproduced = |rho: f64| rho >= 0.8;
        assert!(!reproduced(spearman(&SIZES, &[2.5; 6])));
    }
}
