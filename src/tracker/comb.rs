//! The multi-order likelihood: for every frame and candidate speed, the sum
//! of the evidence at every order this bearing can show.
//!
//! A tracker that follows one spectral line locks onto the wrong harmonic as
//! soon as another line is locally stronger; summing a comb of orders makes
//! the true speed the only candidate at which *all* of them line up. The
//! fault families are scale copies of each other (BPFO harmonics at speed s
//! coincide with BPFI harmonics at s·BPFO/BPFI), and the shaft harmonics that
//! the envelope of real records carries (load-zone and unbalance modulation)
//! are one more such series: at s/BPFI a "BPFI family" fits the envelope's
//! shaft lines exactly. Only the shaft lines tell the scale copies apart.
//! The likelihood of a candidate is therefore
//!
//! raw shaft score + max over fault families f of
//! [ score(f) + min(envelope shaft evidence, max(raw shaft score, pairs(f))⁺) ],
//!
//! where a family's score is its harmonics' evidence minus half its half
//! orders' (against the sub-harmonic lock at twice the speed) plus half its
//! sideband pairs', and pairs(f) is the evidence of the ±1× sidebands
//! around its harmonics, each pair counted as far as both lines show. The
//! envelope's shaft lines only corroborate: at BPFO × the true speed they
//! coincide with the BPFO harmonics, and scored on their own they made that
//! super-harmonic win on synthetic records; without them CWRU records locked
//! on fault families fitted to the envelope's shaft lines. What may vouch
//! for them is the raw shaft lines or, for an inner-race fault, which turns
//! with the shaft through the load zone, its own sidebands: the same
//! once-per-revolution modulation that puts those envelope lines at 1×, 2×,
//! 3×. Without that, a strongly modulated inner fault (the consistent model)
//! reads as an inner comb at speed/BPFI, whose harmonics *are* the envelope's
//! shaft lines and whose long windows make stationary lines look stronger
//! than the true, smeared BPFI comb (90 % error). Taking only the best fault
//! family avoids adding the noise of the absent ones.
//!
//! # References
//! - Q. Leclère, H. André, J. Antoni, *A multi-order probabilistic approach
//!   for instantaneous angular speed tracking*, MSSP 81 (2016) 375–386.

use crate::bearing::CharacteristicOrders;

pub use super::family::Family;
pub(crate) use super::family::{max_order, Sidebands, Source};
use super::tfr::Tfr;

/// Harmonics of each fault order in the comb: three cover most of the
/// energy of a squared-envelope impulse train while staying below the
/// envelope band edge at the top of the speed range.
pub(crate) const FAULT_HARMONICS: usize = 3;
/// Harmonics of the shaft order in the raw low band and in the envelope
/// (1×, 2×, 3×): unbalance, misalignment, looseness, load-zone modulation.
pub(crate) const SHAFT_HARMONICS: usize = 3;
/// Weight of a harmonic's sideband pair in its family's score: half, as for
/// the half orders, since a pair is two more noisy reads; the pairs count in
/// full where they vouch for the envelope's shaft lines.
const SIDEBAND_WEIGHT: f32 = 0.5;
/// Weight of the half-order evidence subtracted from a family's score. A
/// candidate at twice the true speed sees the true odd harmonics at its
/// half orders; subtracting them keeps it from winning on the even ones
/// (the harmonic lock Leclère et al. name as trackers' main failure). Half
/// weight, because the half orders of the true speed hold noise, which adds
/// variance to every score.
const HALF_ORDER_WEIGHT: f32 = 0.5;
/// Lowest usable bin of a line: 8 bins of the 2× zero-padded spectrum are
/// 4 cycles per window, clear of the Hann window's DC lobe and of the
/// envelope's slow amplitude trend (with 4 bins, a speed oscillating at
/// 0.25 Hz leaked enough to bury a roller comb: ridge z 2.9 instead of 7).
const MIN_LINE_BIN: f64 = 8.0;
// `family_evidence` reads every family in chunks of one size.
const _: () = assert!(SHAFT_HARMONICS == FAULT_HARMONICS);

/// Log-spaced candidate speeds, rpm.
#[derive(Debug, Clone)]
pub(crate) struct SpeedGrid {
    pub speed_rpm: Vec<f64>,
    /// ln of the ratio between neighbours.
    pub log_step: f64,
}

impl SpeedGrid {
    pub(crate) fn new(lo_rpm: f64, hi_rpm: f64, rel_step: f64) -> Self {
        let log_step = rel_step.ln_1p();
        let n = ((hi_rpm / lo_rpm).ln() / log_step).ceil() as usize + 1;
        let speed_rpm = (0..n)
            .map(|j| lo_rpm * (log_step * j as f64).exp())
            .collect();
        Self {
            speed_rpm,
            log_step,
        }
    }

    /// Speed at grid index `j` refined by a parabola through the z-scores
    /// `row` of its neighbours (in log speed), kept inside `core` (first
    /// and last index).
    pub(crate) fn sub_bin(&self, row: &[f32], j: usize, core: (usize, usize)) -> f64 {
        let s = self.speed_rpm[j];
        if j <= core.0 || j >= core.1 {
            return s;
        }
        let (a, b, c) = (row[j - 1] as f64, row[j] as f64, row[j + 1] as f64);
        let denom = a - 2.0 * b + c;
        if denom >= 0.0 {
            return s; // not a local maximum
        }
        let delta = (0.5 * (a - c) / denom).clamp(-0.5, 0.5);
        s * (delta * self.log_step).exp()
    }

    /// Index of the grid point nearest `rpm` (clamped).
    pub(crate) fn index_of(&self, rpm: f64) -> usize {
        let j = ((rpm / self.speed_rpm[0]).ln() / self.log_step).round();
        (j.max(0.0) as usize).min(self.speed_rpm.len() - 1)
    }
}

/// Where one line of one candidate speed is read: TFR, bin, fraction.
#[derive(Debug, Clone, Copy)]
struct Lookup {
    tfr: u16,
    bin: u32,
    frac: f32,
}

/// Lines and precomputed lookups for every candidate speed.
pub(crate) struct Comb {
    /// Per speed: `[shaft lines…, family 0 lines…, family 1 …]`, or `None`
    /// where the line lies outside its TFR (treated as noise: zero evidence).
    lookups: Vec<Option<Lookup>>,
    per_speed: usize,
    /// The families in each speed's lookups: both shaft families, then the
    /// fault families the comb may choose from.
    families: Vec<Family>,
    /// Lookups of each family, in `families` order.
    spans_len: Vec<usize>,
    /// Whether the one fault family is known.
    known: bool,
}

/// For each candidate speed, which TFR (by index into the caller's list) of
/// each source serves it.
pub(crate) struct TfrChoice<'a> {
    /// TFR of the raw low band, per speed index.
    pub raw: &'a [usize],
    /// TFR of the squared envelope for the fault lines, per speed index.
    pub envelope: &'a [usize],
    /// TFR of the squared envelope for its shaft lines, per speed index:
    /// a longer window than the fault lines', as a line of low order
    /// smears little in it (see `first_pass`) and needs more revolutions
    /// to clear the window's DC lobe.
    pub envelope_shaft: &'a [usize],
}

impl Comb {
    /// `known_fault`: the one fault family the record is known to carry, or
    /// `None` to let every frame and candidate take the best of all four;
    /// `sidebands`: which sidebands the fault families read.
    pub(crate) fn new(
        orders: &CharacteristicOrders,
        grid: &SpeedGrid,
        tfrs: &[Tfr],
        choice: &TfrChoice,
        known_fault: Option<Family>,
        sidebands: Sidebands,
    ) -> Self {
        let families: Vec<Family> = match known_fault {
            Some(f) => vec![Family::Shaft, Family::ShaftEnvelope, f],
            None => Family::ALL.to_vec(),
        };
        let spans_len: Vec<usize> = families
            .iter()
            .map(|f| f.lookups(orders, sidebands))
            .collect();
        let per_speed = spans_len.iter().sum();
        let mut lookups = Vec::with_capacity(grid.speed_rpm.len() * per_speed);
        for (j, &rpm) in grid.speed_rpm.iter().enumerate() {
            let shaft_hz = rpm / 60.0;
            for fam in &families {
                let t = match (fam, fam.source()) {
                    (_, Source::Raw) => choice.raw[j],
                    (Family::ShaftEnvelope, _) => choice.envelope_shaft[j],
                    _ => choice.envelope[j],
                };
                let tfr = &tfrs[t];
                // Harmonics h = 1, 2, 3, then the half orders h − ½ between
                // them.
                let multiples = (1..=FAULT_HARMONICS)
                    .map(|h| h as f64)
                    .chain((1..=FAULT_HARMONICS).map(|h| h as f64 - 0.5));
                let base = fam.order(orders);
                let sidebands = fam
                    .sideband_order(orders, sidebands)
                    .into_iter()
                    .flat_map(|d| {
                        (1..=FAULT_HARMONICS).flat_map(move |h| {
                            let h = h as f64 * base;
                            [h - d, h + d]
                        })
                    });
                for order in multiples.map(|m| base * m).chain(sidebands) {
                    let pos = order * shaft_hz / tfr.df_hz;
                    // A line must complete a few cycles in the window to be
                    // told from the DC lobe and the envelope's slow
                    // amplitude trend; closer to DC there is no evidence.
                    let usable = pos >= MIN_LINE_BIN && pos < (tfr.n_bins - 1) as f64;
                    lookups.push(usable.then(|| Lookup {
                        tfr: t as u16,
                        bin: pos.floor() as u32,
                        frac: pos.fract() as f32,
                    }));
                }
            }
        }
        Self {
            lookups,
            per_speed,
            families,
            spans_len,
            known: known_fault.is_some(),
        }
    }

    /// The fault families this comb chooses from.
    pub(crate) fn fault_families(&self) -> &[Family] {
        &self.families[2..]
    }

    /// Each family's lookups in one speed's row, in `families` order.
    fn spans<'a>(
        &'a self,
        row: &'a [Option<Lookup>],
    ) -> impl Iterator<Item = (Family, &'a [Option<Lookup>])> {
        let mut at = 0usize;
        self.families
            .iter()
            .zip(&self.spans_len)
            .map(move |(&f, &len)| {
                let span = &row[at..at + len];
                at += len;
                (f, span)
            })
    }

    /// Likelihood of every candidate speed in `frame`, into `out`.
    pub(crate) fn frame_likelihood(&self, tfrs: &[Tfr], frame: usize, out: &mut [f32]) {
        let read = |l: &Option<Lookup>| match l {
            Some(l) => tfrs[l.tfr as usize].at(frame, l.bin, l.frac),
            None => 0.0,
        };
        // Score of one family: its harmonics, minus a share of its half
        // orders, plus a share of its sideband pairs; and the pairs alone.
        // A pair counts only as far as both of its lines show (floored at
        // zero), so a family whose lines carry no sidebands loses nothing
        // and noise at one side adds nothing.
        let score = |fam: &[Option<Lookup>]| {
            let (lines, rest) = fam.split_at(FAULT_HARMONICS);
            let (halves, sidebands) = rest.split_at(FAULT_HARMONICS);
            let pairs: f32 = sidebands
                .chunks_exact(2)
                .map(|p| read(&p[0]).min(read(&p[1])).max(0.0))
                .sum();
            let own = lines.iter().map(read).sum::<f32>()
                - HALF_ORDER_WEIGHT * halves.iter().map(read).sum::<f32>()
                + SIDEBAND_WEIGHT * pairs;
            (own, pairs)
        };
        for (o, row) in out
            .iter_mut()
            .zip(self.lookups.chunks_exact(self.per_speed))
        {
            let mut fams = self.spans(row).map(|(_, span)| span);
            let (raw, _) = score(fams.next().expect("raw shaft family"));
            let env = fams.next().expect("envelope shaft family")[..FAULT_HARMONICS]
                .iter()
                .map(read)
                .sum::<f32>();
            let best = self
                .families
                .iter()
                .skip(2)
                .zip(fams)
                .map(|(family, f)| {
                    let (own, pairs) = score(f);
                    let vouching = if family.sidebands_are_shaft() {
                        pairs
                    } else {
                        0.0
                    };
                    let shaft = raw + envelope_shaft_credit(env, raw, vouching);
                    // With the family known, the shaft lines corroborate
                    // its comb and never outweigh it: a strong 1×, 2× at a
                    // speed where the fault comb is weak (a sub-multiple of
                    // the true speed) would otherwise outscore the speed
                    // where the fault lines stand.
                    if self.known {
                        own + shaft.min(own.max(0.0))
                    } else {
                        own + shaft
                    }
                })
                .fold(f32::NEG_INFINITY, f32::max);
            *o = best;
        }
    }

    /// Evidence of each family (in [`Family::ALL`] order, zero for a family
    /// left out of the comb) at speed index `j` in `frame`: the sum of its
    /// harmonics.
    pub(crate) fn family_evidence(&self, tfrs: &[Tfr], frame: usize, j: usize) -> [f32; 6] {
        let row = &self.lookups[j * self.per_speed..(j + 1) * self.per_speed];
        let read = |l: &Option<Lookup>| match l {
            Some(l) => tfrs[l.tfr as usize].at(frame, l.bin, l.frac),
            None => 0.0,
        };
        let mut out = [0.0; 6];
        for (family, lines) in self.spans(row) {
            let k = Family::ALL
                .iter()
                .position(|f| *f == family)
                .expect("a comb family is one of ALL");
            out[k] = lines[..FAULT_HARMONICS].iter().map(read).sum();
        }
        out
    }
}

/// How much of the envelope's shaft evidence `env` a candidate may count:
/// as much as something else vouches for its speed, the raw shaft score
/// `raw` or the fault family's sideband pairs `pairs` (the same
/// once-per-revolution modulation seen around each fault line), and never
/// less than nothing.
pub(crate) fn envelope_shaft_credit(env: f32, raw: f32, pairs: f32) -> f32 {
    env.min(raw.max(pairs).max(0.0))
}

/// The fault family with the most evidence along the confident ridge, from
/// each frame's [`Comb::family_evidence`] at the ridge.
pub(crate) fn dominant_family(
    comb: &Comb,
    ridge_evidence: &[[f32; 6]],
    flags: &[super::RowFlag],
) -> Family {
    let mut total = [0.0f64; 6];
    for (ev, flag) in ridge_evidence.iter().zip(flags) {
        if *flag != super::RowFlag::Confident {
            continue;
        }
        for (t, &e) in total.iter_mut().zip(ev) {
            *t += e as f64;
        }
    }
    strongest_fault(comb, &total)
}

/// The comb's fault family with the most `evidence` (in [`Family::ALL`]
/// order).
pub(crate) fn strongest_fault<T: Copy + PartialOrd>(comb: &Comb, evidence: &[T; 6]) -> Family {
    let k = comb
        .fault_families()
        .iter()
        .map(|f| Family::ALL.iter().position(|a| a == f).expect("in ALL"))
        .max_by(|&a, &b| evidence[a].partial_cmp(&evidence[b]).expect("finite"))
        .expect("at least one fault family");
    Family::ALL[k]
}
