//! Linear convolution by overlap-save in FFT blocks, from a borrowed input
//! or over the input itself.
//!
//! Each block's frame is the previous frame's last L − 1 samples (kept
//! aside before the FFT overwrites the frame) followed by `hop` new input
//! samples. A block therefore reads each input sample once, before any
//! output at or after it is written: outputs of a block end `delay` samples
//! before its last new input, so they can be written over the input
//! ([`overlap_save_in_place`]) with exactly the values a separate output
//! buffer would receive.

use std::cell::Cell;

use super::fft::{smooth_len, Planner};

/// Overlap-save block length in taps: each block keeps (factor − 1)/factor
/// of its outputs, so 8 wastes 1/8 of the work on overlap.
const BLOCK_TAPS_FACTOR: usize = 8;

/// Shortest overlap-save block, points: below this FFT overhead dominates.
const MIN_BLOCK: usize = 4096;

/// Applies `K` odd-length filters of one length to `x` without delay and
/// hands `sink(n, [y_0[n], …, y_{K−1}[n]])` every output sample in order:
/// linear convolution by overlap-save in FFT blocks of
/// [`BLOCK_TAPS_FACTOR`]·taps (≥ [`MIN_BLOCK`]) points, one forward FFT per
/// block shared by all filters, so work and memory are block-sized whatever
/// the record length.
pub(crate) fn overlap_save<const K: usize>(
    filters: [&[f64]; K],
    x: &[f64],
    planner: &mut Planner,
    sink: impl FnMut(usize, [f64; K]),
) {
    overlap_save_with(
        filters,
        x.len(),
        planner,
        |start, dst| dst.copy_from_slice(&x[start..start + dst.len()]),
        sink,
    );
}

/// One odd-length filter applied to `x` without delay, the result written
/// over `x`: [`overlap_save`]'s values with no second buffer.
pub(crate) fn overlap_save_in_place(taps: &[f64], x: &mut [f64], planner: &mut Planner) {
    // Reads and writes interleave block by block; shared cells let the
    // reader and the sink both reach the record (a block's writes never
    // reach samples a later block still has to read, see the module docs).
    let cells = Cell::from_mut(x).as_slice_of_cells();
    overlap_save_with(
        [taps],
        cells.len(),
        planner,
        |start, dst| {
            for (d, c) in dst.iter_mut().zip(&cells[start..]) {
                *d = c.get();
            }
        },
        |n, [v]| cells[n].set(v),
    );
}

/// The block loop: `read(start, dst)` fills `dst` with input samples
/// `start..start + dst.len()` (always inside `0..len`), `sink` receives the
/// outputs in order.
fn overlap_save_with<const K: usize>(
    filters: [&[f64]; K],
    len: usize,
    planner: &mut Planner,
    mut read: impl FnMut(usize, &mut [f64]),
    mut sink: impl FnMut(usize, [f64; K]),
) {
    let l = filters[0].len();
    debug_assert!(filters.iter().all(|f| f.len() == l));
    let n_fft = smooth_len((BLOCK_TAPS_FACTOR * l).max(MIN_BLOCK));
    let hop = n_fft - (l - 1);
    let spectra = filters.map(|f| planner.real_spectrum(f, n_fft));
    let fwd = planner.forward_real(n_fft);
    let inv = planner.inverse_real(n_fft);
    let mut frame = fwd.make_input_vec();
    // The L − 1 samples before the block: zeros before the record starts.
    let mut history = vec![0.0; l - 1];
    let mut spec = fwd.make_output_vec();
    let mut product = fwd.make_output_vec();
    let mut outs: [Vec<f64>; K] = std::array::from_fn(|_| inv.make_output_vec());
    let delay = (l - 1) / 2;
    let scale = 1.0 / n_fft as f64;
    // Full convolution output index m = n + delay; block b yields
    // m ∈ [b·hop, b·hop + hop), from inputs [b·hop − (l − 1), b·hop + hop).
    let total = len + delay;
    let mut m0 = 0usize;
    while m0 < total {
        frame[..l - 1].copy_from_slice(&history);
        let fresh = &mut frame[l - 1..];
        let available = len.saturating_sub(m0).min(hop);
        // The last blocks may start past the input (they only flush the
        // filter's delay).
        if available > 0 {
            read(m0, &mut fresh[..available]);
        }
        fresh[available..].iter_mut().for_each(|v| *v = 0.0);
        history.copy_from_slice(&frame[hop..]);
        fwd.process(&mut frame, &mut spec)
            .expect("buffer lengths come from the plan");
        for (h, out) in spectra.iter().zip(outs.iter_mut()) {
            for ((p, s), hk) in product.iter_mut().zip(&spec).zip(h) {
                *p = s * hk;
            }
            product[0].im = 0.0;
            if n_fft.is_multiple_of(2) {
                product[n_fft / 2].im = 0.0;
            }
            inv.process(&mut product, out)
                .expect("buffer lengths come from the plan");
        }
        for j in 0..hop {
            let m = m0 + j;
            if m >= delay && m - delay < len {
                sink(
                    m - delay,
                    std::array::from_fn(|k| outs[k][l - 1 + j] * scale),
                );
            }
        }
        m0 += hop;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_place_gives_the_borrowed_values_exactly() {
        // Several blocks (MIN_BLOCK points each) and ragged ends, one of
        // them leaving a last block that starts past the input (only the
        // delay left to flush).
        let taps: Vec<f64> = (0..1201).map(|k| 1.0 / (1.0 + k as f64)).collect();
        let mut planner = Planner::new();
        let hop = smooth_len(BLOCK_TAPS_FACTOR * taps.len()) - (taps.len() - 1);
        for len in [3 * MIN_BLOCK + 517, 2 * hop - 5, 700] {
            let x: Vec<f64> = (0..len)
                .map(|i| ((i * 7919) % 101) as f64 - 50.0 + (i as f64 * 0.37).sin())
                .collect();
            let mut y = vec![0.0; x.len()];
            overlap_save([&taps], &x, &mut planner, |n, [v]| y[n] = v);
            let mut z = x.clone();
            overlap_save_in_place(&taps, &mut z, &mut planner);
            assert!(
                y.iter().zip(&z).all(|(a, b)| a.to_bits() == b.to_bits()),
                "{len}"
            );
        }
    }
}
