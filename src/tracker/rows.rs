//! From frames to rows: each frame's verdict, then the output rows, with
//! the jumps as steps and no number where the record has none.
//!
//! A frame has *evidence* when the comb at its ridge stands where noise
//! rarely reaches ([`Z_EVIDENT`], the confident frames). Before the record's first frame with
//! evidence and after its last, and through any stretch without evidence
//! longer than [`MAX_GAP_S`], the ridge follows noise: the shaft stands
//! still, turns too slowly for the record to hold the revolutions a window
//! needs, or shows no line. Those frames say so ([`RowFlag::NoEstimate`],
//! NaN speed, confidence 0) instead of carrying a number. Shorter weak
//! stretches between frames with evidence keep the ridge's value, flagged:
//! its continuity carries it there.

use super::confidence::{confidence_of, RangeCheck, Z_EVIDENT};
use super::iterate::FrameJump;
use super::{RowFlag, CONFIDENT};

/// Longest stretch without evidence, s, that the ridge's value bridges:
/// a sine crest of Eq. 25 under 0 dB noise leaves 0.7 s of frames below
/// the noise level that the ridge follows within 0.5 % (measured on the
/// paper variant's inner-race record at 51.2 kHz); a stop of the shaft
/// between two runs lasts longer.
pub(crate) const MAX_GAP_S: f64 = 1.0;

/// Each frame's speed (NaN without an estimate), confidence and flag.
pub(crate) struct FrameVerdicts {
    pub rpm: Vec<f64>,
    pub conf: Vec<f64>,
    pub flag: Vec<RowFlag>,
}

/// What the frame verdicts are made of.
pub(crate) struct VerdictInput<'a> {
    /// Final ridge speed and its z-score, per frame.
    pub rpm: &'a [f64],
    pub z: &'a [f64],
    /// Final ridge as grid indices, per frame.
    pub ridge: &'a [usize],
    /// The time-domain likelihood (frames × grid) and its ridges inside
    /// the range and over the whole guarded grid, for the range verdict.
    pub range_lik: &'a [f32],
    pub range_ridge: &'a [usize],
    pub free_ridge: &'a [usize],
    pub range: RangeCheck,
    pub hop_s: f64,
}

/// The verdict of every frame.
pub(crate) fn frame_verdicts(v: &VerdictInput) -> FrameVerdicts {
    let n = v.rpm.len();
    let n_grid = v.range_lik.len() / n.max(1);
    let evidence: Vec<bool> = v.z.iter().map(|&z| z >= Z_EVIDENT).collect();
    let none = no_estimate(&evidence, v.hop_s);
    let mut out = FrameVerdicts {
        rpm: Vec::with_capacity(n),
        conf: Vec::with_capacity(n),
        flag: Vec::with_capacity(n),
    };
    for (f, &no_estimate) in none.iter().enumerate() {
        let row = &v.range_lik[f * n_grid..(f + 1) * n_grid];
        let conf = confidence_of(v.z[f]);
        let flag = if let Some(outside) = v.range.outside(row, v.range_ridge[f], v.free_ridge[f]) {
            outside
        } else if no_estimate {
            RowFlag::NoEstimate
        } else if conf < CONFIDENT {
            v.range.at_end(v.ridge[f]).unwrap_or(RowFlag::LowConfidence)
        } else {
            RowFlag::Confident
        };
        out.conf.push(match flag {
            RowFlag::Confident => conf,
            RowFlag::NoEstimate => 0.0,
            _ => conf.min(0.5 * CONFIDENT),
        });
        out.rpm.push(if flag == RowFlag::NoEstimate {
            f64::NAN
        } else {
            v.rpm[f]
        });
        out.flag.push(flag);
    }
    out
}

/// Frames with no estimate: before the first and after the last frame
/// with evidence, and inside stretches without it longer than
/// [`MAX_GAP_S`].
fn no_estimate(evidence: &[bool], hop_s: f64) -> Vec<bool> {
    let n = evidence.len();
    let mut out = vec![true; n];
    let Some(first) = evidence.iter().position(|&e| e) else {
        return out;
    };
    let last = evidence.iter().rposition(|&e| e).expect("one exists");
    let max_gap = (MAX_GAP_S / hop_s).floor() as usize;
    let mut f = first;
    while f <= last {
        if evidence[f] {
            out[f] = false;
            f += 1;
            continue;
        }
        let end = (f..=last)
            .find(|&g| evidence[g])
            .expect("last has evidence");
        if end - f <= max_gap {
            out[f..end].iter_mut().for_each(|o| *o = false);
        }
        f = end;
    }
    out
}

/// The output rows.
pub(crate) struct Rows {
    pub time_s: Vec<f64>,
    /// The frames' speeds carried to the rows (NaN without an estimate).
    pub rpm: Vec<f64>,
    pub confidence: Vec<f64>,
    pub flags: Vec<RowFlag>,
    /// Row indices at which a new stretch starts (the first row after
    /// each jump).
    pub breaks: Vec<usize>,
}

/// Rows at `rate_hz` over `duration_s` from the frame verdicts (frame f
/// at f · `hop_s`) and the jumps: between jumps, linear interpolation of
/// the frames with an estimate, out to each jump's own speeds at its time;
/// each row's flag and confidence are its nearest frame's on its side of
/// any jump.
pub(crate) fn rows(
    v: &FrameVerdicts,
    jumps: &[FrameJump],
    hop_s: f64,
    rate_hz: f64,
    duration_s: f64,
) -> Rows {
    let n_rows = (duration_s * rate_hz).floor() as usize + 1;
    let time_s: Vec<f64> = (0..n_rows).map(|k| k as f64 / rate_hz).collect();
    let n_frames = v.rpm.len();
    let mut out = Rows {
        rpm: Vec::with_capacity(n_rows),
        confidence: Vec::with_capacity(n_rows),
        flags: Vec::with_capacity(n_rows),
        breaks: Vec::new(),
        time_s: Vec::new(),
    };
    // Stretch k spans (jump k−1, jump k) in time.
    let edges: Vec<f64> = std::iter::once(f64::NEG_INFINITY)
        .chain(jumps.iter().map(|j| j.time_s))
        .chain(std::iter::once(f64::INFINITY))
        .collect();
    for k in 0..edges.len() - 1 {
        let (lo, hi) = (edges[k], edges[k + 1]);
        let inside: Vec<usize> = (0..n_frames)
            .filter(|&f| {
                let t = f as f64 * hop_s;
                t > lo && t < hi
            })
            .collect();
        let mut knots: Vec<(f64, f64)> = Vec::new();
        if k > 0 {
            knots.push((lo, jumps[k - 1].after_rpm));
        }
        knots.extend(
            inside
                .iter()
                .filter(|&&f| v.rpm[f].is_finite())
                .map(|&f| (f as f64 * hop_s, v.rpm[f])),
        );
        if k + 1 < edges.len() - 1 {
            knots.push((hi, jumps[k].before_rpm));
        }
        let first_row = time_s.partition_point(|&t| t < lo);
        if k > 0 {
            out.breaks.push(first_row);
        }
        for &t in time_s.iter().filter(|&&t| t >= lo && t < hi) {
            let nearest = inside
                .iter()
                .copied()
                .min_by(|&a, &b| {
                    ((a as f64 * hop_s) - t)
                        .abs()
                        .total_cmp(&((b as f64 * hop_s) - t).abs())
                })
                .unwrap_or_else(|| ((t / hop_s).round() as usize).min(n_frames - 1));
            let flag = v.flag[nearest];
            out.flags.push(flag);
            out.confidence.push(v.conf[nearest]);
            out.rpm
                .push(if flag == RowFlag::NoEstimate || knots.is_empty() {
                    f64::NAN
                } else {
                    interpolate(&knots, t)
                });
        }
    }
    out.time_s = time_s;
    out
}

/// Piecewise-linear interpolation through `knots` (increasing times),
/// held beyond the ends.
fn interpolate(knots: &[(f64, f64)], t: f64) -> f64 {
    let i = knots.partition_point(|k| k.0 <= t);
    match i {
        0 => knots[0].1,
        i if i == knots.len() => knots[i - 1].1,
        i => {
            let (a, b) = (knots[i - 1], knots[i]);
            a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_short_gaps_between_evidence_are_bridged() {
        // 0.1 s frames: a 0.5 s gap is bridged, a 1.5 s one is not, and
        // nothing before the first or after the last frame with evidence.
        let e: Vec<bool> = "..xxx.....xx...............xx..."
            .chars()
            .map(|c| c == 'x')
            .collect();
        let none = no_estimate(&e, 0.1);
        let got: String = none.iter().map(|&n| if n { 'n' } else { '-' }).collect();
        assert_eq!(got, "nn----------nnnnnnnnnnnnnnn--nnn");
    }

    #[test]
    fn rows_step_at_a_jump_and_are_nan_without_an_estimate() {
        let v = FrameVerdicts {
            rpm: vec![f64::NAN, 1000.0, 1100.0, 1200.0, 800.0, 850.0],
            conf: vec![0.0, 1.0, 1.0, 1.0, 1.0, 1.0],
            flag: vec![
                RowFlag::NoEstimate,
                RowFlag::Confident,
                RowFlag::Confident,
                RowFlag::Confident,
                RowFlag::Confident,
                RowFlag::Confident,
            ],
        };
        let jumps = [FrameJump {
            frame: 3,
            time_s: 0.33,
            before_rpm: 1230.0,
            after_rpm: 760.0,
        }];
        let r = rows(&v, &jumps, 0.1, 100.0, 0.5);
        assert!(r.rpm[0].is_nan() && r.flags[0] == RowFlag::NoEstimate);
        assert_eq!(r.breaks, vec![33]);
        // Just before the jump: on the line from 1200 at 0.3 s to 1230 at
        // 0.33 s; just after: from 760 at 0.33 s to 800 at 0.4 s.
        assert!((r.rpm[32] - 1220.0).abs() < 1e-9, "{}", r.rpm[32]);
        assert!((r.rpm[33] - 760.0).abs() < 1e-9, "{}", r.rpm[33]);
        assert!((r.rpm[36] - (760.0 + 40.0 * 3.0 / 7.0)).abs() < 1e-9);
    }
}
