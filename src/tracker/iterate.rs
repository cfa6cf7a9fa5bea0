//! The order-domain passes, repeated until the ridge stops changing, with
//! the jumps the ridge takes located and built into the next estimate.
//!
//! Each pass resamples the signals by the current estimate, in which
//! frames without evidence are bridged from their neighbours (and the
//! record's ends extrapolated from the nearest evidence, never below
//! standstill), and every located jump is a step of the estimate at its
//! own time: a window across a jump then sees each side at its own speed.

use crate::speed::Tabulated;

use super::comb::SpeedGrid;
use super::confidence::Z_EVIDENT;
use super::jump::{locate, JumpSignal};
use super::order_domain::{evidence_z, order_likelihood, OrderInput, OUT_OF_BAND_Z};
use super::ridge::{viterbi, Transition};

/// Most order-domain passes: measured, the ridge settles (frame speeds
/// within [`CONVERGED`] of the previous pass) after two or three.
const MAX_PASSES: usize = 4;
/// The ridge has stopped changing when no frame with evidence moves by
/// more than this fraction: a quarter of the 0.4 % grid step.
const CONVERGED: f64 = 1e-3;
/// Half-width of the profile's step at a located jump, s: far below the
/// envelope's sample spacing, so the step is a step to the resampler.
const STEP_HALF_WIDTH_S: f64 = 1e-5;
/// Revolutions either side of the jump search interval over which each
/// side's law is trusted by the phase statistic: as many as a window
/// spans on one side.
const JUMP_SPAN_REVOLUTIONS: f64 = 3.0;
/// Frames either side of a jump whose speeds define its laws.
const LAW_FRAMES: usize = 3;
/// Frames without evidence either side of a jump that may straddle it.
const STRADDLE_FRAMES: usize = 1;
/// Smallest step, as a fraction of the slower side's speed, that the laws
/// either side must show at the located time for the ridge's change to be a
/// jump: each law, extrapolated from frames a hop or more away, may be off
/// by up to 5 % (the reach of the jump search's law scales), so a smaller
/// step is a steep stretch of a continuous speed (a 1500 rpm/s chirp shows
/// 0.2–2 %), while Eq. 25's step is 20 %.
const MIN_STEP_FRACTION: f64 = 0.05;

/// A jump of the ridge, located.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FrameJump {
    /// Last frame before the jump.
    pub frame: usize,
    pub time_s: f64,
    pub before_rpm: f64,
    pub after_rpm: f64,
}

/// What the passes work on.
pub(crate) struct Passes<'a> {
    pub order: OrderInput<'a>,
    pub grid: &'a SpeedGrid,
    /// In-range grid indices, first and last.
    pub core: (usize, usize),
    pub rule: Transition,
    pub jump_signal: JumpSignal<'a>,
    /// The time-domain ridge's z-score per frame (its speed is the order
    /// input's anchor).
    pub time_z: &'a [f64],
}

/// The order-domain ridge.
pub(crate) struct OrderRidge {
    /// z-scored likelihood of the last pass, frames × grid.
    pub lik: Vec<f32>,
    /// Ridge, as grid indices, per frame.
    pub ridge: Vec<usize>,
    /// Ridge speed (between grid points), rpm, per frame.
    pub frame_rpm: Vec<f64>,
    pub jumps: Vec<FrameJump>,
}

/// Order-domain passes from the estimate `start_rpm` (one speed per
/// frame; `evidence` marks the frames it can vouch for).
pub(crate) fn iterate(p: &Passes, start_rpm: &[f64], evidence: &[bool]) -> OrderRidge {
    let n_frames = start_rpm.len();
    let n_grid = p.grid.speed_rpm.len();
    let hop = p.order.hop_s;
    let (j0, j1) = p.core;
    let core = &p.grid.speed_rpm[j0..=j1];
    let mut est = start_rpm.to_vec();
    let mut trusted = evidence.to_vec();
    let mut jumps: Vec<FrameJump> = Vec::new();
    let mut out = None;
    let mut lik = vec![OUT_OF_BAND_Z; n_frames * n_grid];
    let mut active = vec![true; n_frames];
    for pass in 0..MAX_PASSES {
        let profile = reference_profile(hop, &est, &trusted, &jumps);
        order_likelihood(&p.order, &profile, &active, &mut lik);
        let path = viterbi(&lik, n_grid, j0, core, p.rule);
        let ridge: Vec<usize> = path.iter().map(|&q| j0 + q).collect();
        let rpm: Vec<f64> = ridge
            .iter()
            .enumerate()
            .map(|(f, &j)| {
                p.grid
                    .sub_bin(&lik[f * n_grid..(f + 1) * n_grid], j, p.core)
            })
            .collect();
        let seen: Vec<bool> = ridge
            .iter()
            .enumerate()
            .map(|(f, &j)| {
                let z = lik[f * n_grid + j] as f64;
                evidence_z(z, rpm[f], p.order.anchor_rpm[f], p.time_z[f]) >= Z_EVIDENT
            })
            .collect();
        let new_jumps = locate_jumps(p, &rpm, &seen);
        // Settled when no frame with evidence moves any more; the next
        // pass reads again only the frames whose windows reach a frame
        // that moved.
        let moved: Vec<bool> = rpm
            .iter()
            .zip(&est)
            .map(|(a, b)| (a / b - 1.0).abs() >= CONVERGED)
            .collect();
        let settled = pass > 0
            && !moved.iter().zip(&seen).any(|(&m, &s)| m && s)
            && new_jumps.len() == jumps.len();
        active.fill(false);
        // Frames without evidence are bridged or extrapolated in the next
        // profile, whatever their ridge does.
        for (g, _) in moved
            .iter()
            .zip(&seen)
            .enumerate()
            .filter(|(_, (&m, &s))| m && s)
        {
            let half_s = 0.5 * p.order.window_revolutions * 60.0 / rpm[g].max(1.0);
            let reach = (half_s / hop).ceil() as usize + 1;
            let lo = g.saturating_sub(reach);
            let hi = (g + reach + 1).min(n_frames);
            active[lo..hi].fill(true);
        }
        if !jumps.is_empty() || !new_jumps.is_empty() {
            // A jump moved or appeared: every window near it changes.
            for j in jumps.iter().chain(&new_jumps) {
                let lo = j.frame.saturating_sub(3);
                active[lo..(j.frame + 4).min(n_frames)].fill(true);
            }
        }
        est = rpm.clone();
        trusted = seen;
        jumps = new_jumps;
        out = Some(OrderRidge {
            lik: lik.clone(),
            ridge,
            frame_rpm: rpm,
            jumps: jumps.clone(),
        });
        if settled {
            break;
        }
    }
    out.expect("at least one pass")
}

/// Jumps of the ridge `rpm` between frames that both have evidence, each
/// located by the phase of the lines.
fn locate_jumps(p: &Passes, rpm: &[f64], seen: &[bool]) -> Vec<FrameJump> {
    let hop = p.order.hop_s;
    let n = rpm.len();
    let mut out = Vec::new();
    for f in 0..n.saturating_sub(1) {
        if !p.rule.is_jump(rpm[f], rpm[f + 1]) {
            continue;
        }
        // The frames either side of a jump straddle it and may show
        // little: the nearest frames with evidence within
        // [`STRADDLE_FRAMES`] define it.
        let g = (f.saturating_sub(STRADDLE_FRAMES)..=f)
            .rev()
            .find(|&g| seen[g]);
        let h = (f + 1..(f + 2 + STRADDLE_FRAMES).min(n)).find(|&h| seen[h]);
        let (Some(g), Some(h)) = (g, h) else {
            continue;
        };
        if !p.rule.is_jump(rpm[g], rpm[h]) {
            continue;
        }
        let f = g.max(f.min(h - 1));
        let left: Vec<usize> = (0..=g)
            .rev()
            .filter(|&k| seen[k])
            .take(LAW_FRAMES)
            .collect();
        let right: Vec<usize> = (h..n).filter(|&k| seen[k]).take(LAW_FRAMES).collect();
        let before = |t: f64| law(&left, rpm, hop, t);
        let after = |t: f64| law(&right, rpm, hop, t);
        let slow = rpm[g].min(rpm[h]).max(1.0);
        let span_s = JUMP_SPAN_REVOLUTIONS * 60.0 / slow;
        let interval = ((g as f64 - 0.5) * hop, (h as f64 + 0.5) * hop);
        if let Some(l) = locate(&p.jump_signal, &before, &after, interval, span_s) {
            let t = l.time_s;
            let (b, a) = (
                (l.before_scale * before(t)).max(0.0),
                (l.after_scale * after(t)).max(0.0),
            );
            if (a - b).abs() < MIN_STEP_FRACTION * a.min(b) {
                continue;
            }
            out.push(FrameJump {
                frame: f,
                time_s: t,
                before_rpm: b,
                after_rpm: a,
            });
        }
    }
    in_time_order(out, hop)
}

/// `jumps` sorted by time, of any two within a hop of each other only the
/// larger step kept: the row stretches between jumps must not overlap.
fn in_time_order(mut jumps: Vec<FrameJump>, hop_s: f64) -> Vec<FrameJump> {
    jumps.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let size = |j: &FrameJump| (j.after_rpm - j.before_rpm).abs();
    let mut out: Vec<FrameJump> = Vec::with_capacity(jumps.len());
    for j in jumps {
        match out.last_mut() {
            Some(last) if j.time_s - last.time_s < hop_s => {
                if size(&j) > size(last) {
                    *last = j;
                }
            }
            _ => out.push(j),
        }
    }
    out
}

/// The speed through `frames` (indices, nearest the jump first), as a
/// line through the nearest two (held with one), at `t`.
fn law(frames: &[usize], rpm: &[f64], hop: f64, t: f64) -> f64 {
    match frames {
        [] => f64::NAN,
        [a] => rpm[*a],
        [a, b, ..] => {
            let (ta, tb) = (*a as f64 * hop, *b as f64 * hop);
            rpm[*a] + (rpm[*a] - rpm[*b]) / (ta - tb) * (t - ta)
        }
    }
}

/// The estimate as a profile for resampling: the ridge's values between
/// the first and last frame with evidence of each stretch between jumps,
/// the trend of the nearest two extended beyond them and floored at
/// standstill; a step at each jump.
pub(crate) fn reference_profile(
    hop: f64,
    rpm: &[f64],
    trusted: &[bool],
    jumps: &[FrameJump],
) -> Tabulated {
    let n = rpm.len();
    // Stretches between jumps: [start, end) frame ranges.
    let mut bounds = vec![0usize];
    bounds.extend(jumps.iter().map(|j| j.frame + 1));
    bounds.push(n);
    let mut filled = rpm.to_vec();
    for w in bounds.windows(2) {
        let (a, b) = (w[0], w[1]);
        let known: Vec<usize> = (a..b).filter(|&f| trusted[f]).collect();
        if known.is_empty() {
            continue;
        }
        let (first, last) = (known[0], known[known.len() - 1]);
        // Inside the stretch the ridge's own values stand: its continuity
        // carries it through weak frames better than a straight line
        // through a sine's crest would. Before the first and after the
        // last frame with evidence the ridge follows noise, and the trend
        // of the evidence is extended instead.
        for (f, v) in filled.iter_mut().enumerate().take(b).skip(a) {
            if f >= first && f <= last {
                continue;
            }
            let pair = if f < first {
                [first, known.get(1).copied().unwrap_or(first)]
            } else {
                [
                    known
                        .get(known.len().wrapping_sub(2))
                        .copied()
                        .unwrap_or(last),
                    last,
                ]
            };
            *v = if pair[0] == pair[1] {
                rpm[pair[0]]
            } else {
                let (t0, t1) = (pair[0] as f64 * hop, pair[1] as f64 * hop);
                rpm[pair[0]] + (rpm[pair[1]] - rpm[pair[0]]) * (f as f64 * hop - t0) / (t1 - t0)
            }
            .max(0.0);
        }
    }
    // Frame knots, but none on the far side of a jump from its stretch
    // (a frame whose window straddled the jump took the other side's
    // speed), then each jump's step.
    let mut knots: Vec<(f64, f64)> = Vec::with_capacity(n + 2 * jumps.len());
    for (f, &v) in filled.iter().enumerate() {
        let t = f as f64 * hop;
        let wrong_side = jumps.iter().any(|j| {
            (f <= j.frame && t >= j.time_s - STEP_HALF_WIDTH_S)
                || (f > j.frame && t <= j.time_s + STEP_HALF_WIDTH_S)
        });
        if !wrong_side {
            knots.push((t, v.max(0.0)));
        }
    }
    for j in jumps {
        knots.push((j.time_s - STEP_HALF_WIDTH_S, j.before_rpm));
        knots.push((j.time_s + STEP_HALF_WIDTH_S, j.after_rpm));
    }
    knots.sort_by(|a, b| a.0.total_cmp(&b.0));
    knots.dedup_by(|b, a| b.0 <= a.0);
    let (times, speeds): (Vec<f64>, Vec<f64>) = knots.into_iter().unzip();
    Tabulated::new(times, speeds).expect("knot times increase and speeds are finite and ≥ 0")
}
