//! How an estimated speed curve is scored against the truth.
//!
//! The rule (`docs/validation_speed/rota_speed.py` implements the same one,
//! line for line, for the comparison tracker):
//!
//! - the truth at a row's time `t` is the truth sample nearest to it,
//!   index ⌊t·fs + ½⌋ clamped to the record (a constant for real records);
//! - the *top speed* is the largest truth sample;
//! - a *jump* is a step between two consecutive truth samples larger than
//!   [`JUMP_MIN_STEP_FRACTION`] of the top speed, placed half-way between
//!   them (Eq. 25's 2000 → 1600 rpm at 5 s; no acceleration a shaft can
//!   have moves it that far within one sample);
//! - a row is *scored* when its time lies in the record's middle
//!   (a [`SCORED_EDGE_FRACTION`] cut at each end, where any tracker's
//!   windows are partial), its true speed exceeds
//!   [`SCORED_MIN_SPEED_FRACTION`] of the top speed, and it is farther than
//!   [`JUMP_EXCLUSION_S`] from every jump;
//! - the *speed RMS error* is √(Σ(estimate − truth)² / Σ truth²) over the
//!   scored rows that carry an estimate (a row without one, NaN, counts
//!   against the confident share only): the relative RMS the 60 s cases
//!   gate (`axlebox::replication::scored_rel_rms`), with the jump rule;
//! - *confident* is the share of scored rows the tracker marks confident;
//!   the same RMS over those rows alone is reported beside it.

/// Rows whose true speed is at or below this fraction of the top speed are
/// not scored: near standstill a relative error says nothing.
pub const SCORED_MIN_SPEED_FRACTION: f64 = 0.2;
/// Fraction of the record cut at each end (as the 60 s cases' metric).
pub const SCORED_EDGE_FRACTION: f64 = 0.05;
/// Rows within this time of a jump are not scored: ±25 ms, a step is a
/// change point that any windowed estimate straddles.
pub const JUMP_EXCLUSION_S: f64 = 0.025;
/// A step between consecutive truth samples above this fraction of the top
/// speed is a jump (1 % of 2000 rpm within 2 µs at 512 kHz is 10⁷ rpm/s;
/// Eq. 25's fastest acceleration is 1257 rpm/s).
pub const JUMP_MIN_STEP_FRACTION: f64 = 0.01;

/// The true speed of a record.
pub enum TruthCurve {
    /// One sample per record sample (the simulator's `shaft_speed_rpm`),
    /// stored as float32 exactly as written to the record's WAV.
    Sampled { speed_rpm: Vec<f32>, fs_hz: f64 },
    /// A constant speed (a real recording's stated or measured rpm).
    Constant { speed_rpm: f64 },
}

impl TruthCurve {
    /// True speed at `t_s`: the nearest sample.
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            TruthCurve::Sampled { speed_rpm, fs_hz } => {
                let i = (t_s * fs_hz + 0.5).floor().max(0.0) as usize;
                f64::from(speed_rpm[i.min(speed_rpm.len() - 1)])
            }
            TruthCurve::Constant { speed_rpm } => *speed_rpm,
        }
    }

    /// Largest true speed, rpm.
    pub fn top_rpm(&self) -> f64 {
        match self {
            TruthCurve::Sampled { speed_rpm, .. } => {
                speed_rpm.iter().map(|&v| f64::from(v)).fold(0.0, f64::max)
            }
            TruthCurve::Constant { speed_rpm } => *speed_rpm,
        }
    }

    /// Times of the jumps, s.
    pub fn jumps_s(&self) -> Vec<f64> {
        let TruthCurve::Sampled { speed_rpm, fs_hz } = self else {
            return Vec::new();
        };
        let step = JUMP_MIN_STEP_FRACTION * self.top_rpm();
        speed_rpm
            .windows(2)
            .enumerate()
            .filter(|(_, w)| (f64::from(w[1]) - f64::from(w[0])).abs() > step)
            .map(|(i, _)| (i as f64 + 0.5) / fs_hz)
            .collect()
    }
}

/// The score of one track.
pub struct SpeedScore {
    /// Rows scored.
    pub rows: usize,
    /// Relative RMS error over the scored rows with an estimate (NaN when
    /// none has one).
    pub rel_rms: f64,
    /// Share of scored rows marked confident.
    pub confident_share: f64,
    /// Relative RMS error over the confident scored rows (NaN when none).
    pub rel_rms_confident: f64,
}

/// Scores a track (`time_s`, `speed_rpm`, `confident` per row) of a record
/// lasting `duration_s` against `truth` by the rule of the module docs.
pub fn score_speed_track(
    time_s: &[f64],
    speed_rpm: &[f64],
    confident: &[bool],
    truth: &TruthCurve,
    duration_s: f64,
) -> SpeedScore {
    let top = truth.top_rpm();
    let jumps = truth.jumps_s();
    let (lo, hi) = (
        SCORED_EDGE_FRACTION * duration_s,
        (1.0 - SCORED_EDGE_FRACTION) * duration_s,
    );
    let (mut rows, mut n_conf) = (0usize, 0usize);
    let (mut num, mut den, mut num_c, mut den_c) = (0.0, 0.0, 0.0, 0.0);
    for ((&t, &x), &c) in time_s.iter().zip(speed_rpm).zip(confident) {
        let y = truth.at(t);
        if t < lo
            || t > hi
            || y <= SCORED_MIN_SPEED_FRACTION * top
            || jumps.iter().any(|&j| (t - j).abs() <= JUMP_EXCLUSION_S)
        {
            continue;
        }
        rows += 1;
        if !x.is_finite() {
            continue;
        }
        num += (x - y).powi(2);
        den += y * y;
        if c {
            n_conf += 1;
            num_c += (x - y).powi(2);
            den_c += y * y;
        }
    }
    let ratio = |n: f64, d: f64| if d > 0.0 { (n / d).sqrt() } else { f64::NAN };
    SpeedScore {
        rows,
        rel_rms: ratio(num, den),
        confident_share: if rows > 0 {
            n_conf as f64 / rows as f64
        } else {
            f64::NAN
        },
        rel_rms_confident: ratio(num_c, den_c),
    }
}
