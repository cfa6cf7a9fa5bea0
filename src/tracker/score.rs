//! A track scored against a known speed: the figures the replication and
//! the validation tables report.
//!
//! The scored rows are those whose true speed exceeds
//! [`SCORED_MIN_SPEED_FRACTION`] of the record's top speed, with the first
//! and last [`SCORED_EDGE_FRACTION`] of the record cut (where any tracker's
//! windows are partial) and [`JUMP_GUARD_S`] either side of every true
//! jump (where no speed is defined). Over those rows:
//!
//! - the norm-relative RMS error √(Σ (ŝ − s)² / Σ s²) over the rows with an
//!   estimate (a no-estimate row has no value to compare, and counts
//!   against the next figure);
//! - the share of the scored rows that are confident;
//! - for every true jump, the distance to the nearest reported one.

use crate::speed::SpeedProfile;

use super::{RowFlag, SpeedTrack};

/// Rows whose true speed is above this fraction of the record's top speed
/// are scored: below it a few revolutions span the whole record and no
/// tracker's resolution is meaningful.
pub const SCORED_MIN_SPEED_FRACTION: f64 = 0.2;
/// Fraction of the record cut at each end, where windows are partial.
pub const SCORED_EDGE_FRACTION: f64 = 0.05;
/// Rows within this time of a true jump are not scored: a 5 ms row grid
/// puts up to one row on the wrong side of a jump located within 10 ms,
/// and the speed at the jump itself is undefined.
pub const JUMP_GUARD_S: f64 = 0.025;
/// A reported jump farther than this from a true one does not locate it:
/// the frame hop (0.1 s) and more, so a jump found in the right frame pair
/// is matched and its error stated.
pub const JUMP_MATCH_S: f64 = 0.25;
/// Sampling step of [`truth_jumps`], s.
const JUMP_SCAN_STEP_S: f64 = 1e-3;
/// A change of the true speed by more than this within one
/// [`JUMP_SCAN_STEP_S`] is a jump: 100 rpm per ms is 10⁵ rpm/s, two decades
/// above any shaft's acceleration.
const JUMP_MIN_STEP_RPM: f64 = 100.0;
/// Bisection halvings locating a true jump: 1 ms down to 1 ns.
const JUMP_HALVINGS: usize = 20;

/// How a track compares with the truth.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackScore {
    /// Norm-relative RMS error over the scored rows with an estimate; NaN
    /// (JSON null) when none has one.
    pub rel_rms: f64,
    /// Rows scored.
    pub scored_rows: usize,
    /// Share of the scored rows that are confident.
    pub confident_share: f64,
    /// Share of the scored rows with no estimate (NaN speed).
    pub no_estimate_share: f64,
    /// Per true jump: its time, s, and the signed error of the nearest
    /// reported jump, s (`None` when none lies within [`JUMP_MATCH_S`]).
    pub jumps: Vec<JumpScore>,
    /// Reported jumps that match no true jump.
    pub spurious_jumps: usize,
}

/// One true jump and how well it was located.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JumpScore {
    /// When the true speed jumps, s.
    pub true_time_s: f64,
    /// Reported minus true time, s; `None` when the jump was missed.
    pub error_s: Option<f64>,
}

impl TrackScore {
    /// The largest jump-location error, s: infinite when a jump was
    /// missed, zero without true jumps.
    pub fn worst_jump_error_s(&self) -> f64 {
        self.jumps
            .iter()
            .map(|j| j.error_s.map_or(f64::INFINITY, f64::abs))
            .fold(0.0, f64::max)
    }
}

/// Times at which `truth` jumps within `[0, duration_s]`, s (to 1 ns).
pub fn truth_jumps(truth: &SpeedProfile, duration_s: f64) -> Vec<f64> {
    let steps = (duration_s / JUMP_SCAN_STEP_S).floor() as usize;
    let mut out = Vec::new();
    for k in 0..steps {
        let (mut a, mut b) = (
            k as f64 * JUMP_SCAN_STEP_S,
            (k + 1) as f64 * JUMP_SCAN_STEP_S,
        );
        let step = |a: f64, b: f64| (truth.speed_rpm(b) - truth.speed_rpm(a)).abs();
        if step(a, b) <= JUMP_MIN_STEP_RPM {
            continue;
        }
        for _ in 0..JUMP_HALVINGS {
            let m = 0.5 * (a + b);
            if step(a, m) >= step(m, b) {
                b = m;
            } else {
                a = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

/// Which rows are scored: the rule of the module's header, once.
struct ScoredRows {
    top_rpm: f64,
    lo_s: f64,
    hi_s: f64,
    jumps_s: Vec<f64>,
}

impl ScoredRows {
    fn new(true_rpm: &[f64], truth: &SpeedProfile, duration_s: f64) -> Self {
        ScoredRows {
            top_rpm: true_rpm.iter().copied().fold(0.0f64, f64::max),
            lo_s: SCORED_EDGE_FRACTION * duration_s,
            hi_s: (1.0 - SCORED_EDGE_FRACTION) * duration_s,
            jumps_s: truth_jumps(truth, duration_s),
        }
    }

    fn contains(&self, t: f64, true_rpm: f64) -> bool {
        let near_jump = self.jumps_s.iter().any(|&j| (t - j).abs() <= JUMP_GUARD_S);
        t >= self.lo_s
            && t <= self.hi_s
            && true_rpm > SCORED_MIN_SPEED_FRACTION * self.top_rpm
            && !near_jump
    }
}

/// Norm-relative RMS error of any speed series (`rpm` at `time_s`, e.g. a
/// polynomial fitted to a track) against `truth`, over the scored rows
/// with a finite value; NaN when there is none.
pub fn series_rel_rms(time_s: &[f64], rpm: &[f64], truth: &SpeedProfile, duration_s: f64) -> f64 {
    let true_rpm: Vec<f64> = time_s.iter().map(|&t| truth.speed_rpm(t)).collect();
    let rows = ScoredRows::new(&true_rpm, truth, duration_s);
    rel_rms_over(&rows, time_s, rpm, &true_rpm)
}

/// √(Σ (x − y)² / Σ y²) over the rows `rows` scores where `x` is finite.
fn rel_rms_over(rows: &ScoredRows, time_s: &[f64], rpm: &[f64], true_rpm: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for ((&t, &x), &y) in time_s.iter().zip(rpm).zip(true_rpm) {
        if rows.contains(t, y) && x.is_finite() {
            num += (x - y).powi(2);
            den += y * y;
        }
    }
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        f64::NAN
    }
}

/// Scores `track` against `truth` over a record of `duration_s`, the true
/// jumps being found in `truth` itself ([`truth_jumps`]).
pub fn score_track(track: &SpeedTrack, truth: &SpeedProfile, duration_s: f64) -> TrackScore {
    let true_rpm: Vec<f64> = track.time_s.iter().map(|&t| truth.speed_rpm(t)).collect();
    let rows = ScoredRows::new(&true_rpm, truth, duration_s);
    let (mut scored, mut confident, mut missing) = (0usize, 0usize, 0usize);
    for (i, (&t, &y)) in track.time_s.iter().zip(&true_rpm).enumerate() {
        if !rows.contains(t, y) {
            continue;
        }
        scored += 1;
        confident += usize::from(track.flags[i] == RowFlag::Confident);
        missing += usize::from(!track.speed_rpm[i].is_finite());
    }
    let rel_rms = rel_rms_over(&rows, &track.time_s, &track.speed_rpm, &true_rpm);
    let jumps_s = rows.jumps_s;
    let share = |n: usize| {
        if scored > 0 {
            n as f64 / scored as f64
        } else {
            0.0
        }
    };
    let mut matched = vec![false; track.jumps.len()];
    let jumps = jumps_s
        .iter()
        .map(|&tj| {
            let nearest = track
                .jumps
                .iter()
                .enumerate()
                .map(|(k, j)| (k, j.time_s - tj))
                .filter(|(_, e)| e.abs() <= JUMP_MATCH_S)
                .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            if let Some((k, _)) = nearest {
                matched[k] = true;
            }
            JumpScore {
                true_time_s: tj,
                error_s: nearest.map(|(_, e)| e),
            }
        })
        .collect();
    TrackScore {
        rel_rms,
        scored_rows: scored,
        confident_share: share(confident),
        no_estimate_share: share(missing),
        jumps,
        spurious_jumps: matched.iter().filter(|m| !**m).count(),
    }
}
