//! The kurtogram's first level, streamed from the real record.
//!
//! A level-1 node is half the record in complex samples (31 MB for 7.5 s
//! at 512 kHz), the largest buffer of the tree, and all it is needed for
//! is its kurtosis and its two children. So it is never held whole: it is
//! computed chunk by chunk, twice: the first pass sums it (for its mean)
//! and builds its lower child, the second sums its central moments and
//! builds its upper child, each child descended before the next is built.
//! Every node sample is the same dot product as in the whole-node
//! computation, and every sum runs over the samples in the same order, so
//! the kurtogram is bit-for-bit the one computed from whole nodes; the
//! price is computing level 1 twice, half a complex level's work.

use rustfft::num_complex::Complex;

use super::{descend, kurtosis_of_sums, split, Bank};
use crate::solver::CodePath;

/// Node samples per chunk: a multiple of 4, so every chunk starts on an
/// even sample of the node and of its children (the upper filters' (−1)ⁿ
/// shift counts from the chunk start).
const CHUNK: usize = 1 << 15;

/// Computes `kurtosis[0][child]` (the node `split(x, h, shift)`) and
/// every level below it.
pub(super) fn level_one(
    x: &[f64],
    h: &[Complex<f64>],
    shift: bool,
    child: usize,
    bank: &Bank,
    kurtosis: &mut [Vec<f64>],
) {
    let l = h.len();
    let n_node = if x.len() < l {
        0
    } else {
        (x.len() - l) / 2 + 1
    };
    if n_node == 0 {
        kurtosis[0][child] = 0.0;
        descend(&[], 2, child, bank, kurtosis);
        return;
    }
    let n = n_node as f64;
    let mut chunks = Chunks::new(bank.path, x, h, shift, n_node);
    let mut part = Vec::new();
    let descending = bank.last >= 2;
    // The children's length when split from the whole node.
    let n_child = if n_node < l { 0 } else { (n_node - l) / 2 + 1 };

    // Pass 1: the mean, and the lower child.
    let mut sum = Complex::new(0.0, 0.0);
    let mut lower = Vec::with_capacity(if descending { n_child } else { 0 });
    chunks.for_each(|core, node| {
        sum = core.iter().fold(sum, |acc, v| acc + v);
        if descending {
            chunks_child(bank, node, &bank.lo, false, &mut part, &mut lower);
        }
    });
    let mean = sum / n;
    if descending {
        finish_child(lower, 2 * child, bank, kurtosis);
    }

    // Pass 2: the central moments, and the upper child.
    let (mut m2, mut m4) = (0.0, 0.0);
    let mut upper = Vec::with_capacity(if descending { n_child } else { 0 });
    chunks.for_each(|core, node| {
        for v in core {
            let p = (v - mean).norm_sqr();
            m2 += p;
            m4 += p * p;
        }
        if descending {
            chunks_child(bank, node, &bank.hi, true, &mut part, &mut upper);
        }
    });
    kurtosis[0][child] = kurtosis_of_sums(m2, m4, n);
    if descending {
        finish_child(upper, 2 * child + 1, bank, kurtosis);
    }
}

/// The level-2 node at `index`: its kurtosis, then its subtree.
fn finish_child(node: Vec<Complex<f64>>, index: usize, bank: &Bank, kurtosis: &mut [Vec<f64>]) {
    kurtosis[1][index] = super::complex_kurtosis(&node);
    descend(&node, 3, index, bank, kurtosis);
}

/// Appends the child outputs a chunk (with its tail) determines, by way of
/// the scratch `part`.
fn chunks_child(
    bank: &Bank,
    node: &[Complex<f64>],
    h: &[Complex<f64>],
    shift: bool,
    part: &mut Vec<Complex<f64>>,
    child: &mut Vec<Complex<f64>>,
) {
    split(bank.path, node, h, shift, part);
    child.extend_from_slice(part);
}

/// The level-1 node in chunks: chunk `[a, b)` is handed over with the
/// L − 2 samples after it (while the node lasts), which the children's
/// outputs `[a/2, b/2)` also read.
struct Chunks<'a> {
    path: CodePath,
    x: &'a [f64],
    h: &'a [Complex<f64>],
    shift: bool,
    n_node: usize,
    buf: Vec<Complex<f64>>,
}

impl<'a> Chunks<'a> {
    fn new(
        path: CodePath,
        x: &'a [f64],
        h: &'a [Complex<f64>],
        shift: bool,
        n_node: usize,
    ) -> Self {
        Self {
            path,
            x,
            h,
            shift,
            n_node,
            buf: Vec::with_capacity(CHUNK + h.len()),
        }
    }

    /// Calls `f(core, with_tail)` for every chunk in order.
    fn for_each(&mut self, mut f: impl FnMut(&[Complex<f64>], &[Complex<f64>])) {
        let l = self.h.len();
        let mut a = 0;
        while a < self.n_node {
            let b = (a + CHUNK).min(self.n_node);
            let end = (b + l - 2).min(self.n_node);
            // Node samples [a, end) from inputs [2a, 2(end − 1) + l).
            split(
                self.path,
                &self.x[2 * a..2 * (end - 1) + l],
                self.h,
                self.shift,
                &mut self.buf,
            );
            f(&self.buf[..b - a], &self.buf);
            a = b;
        }
    }
}
