//! The most likely speed path through the frames (Viterbi).
//!
//! Score of a path = Σ frame likelihoods − λ Σ |Δ speed|, with speed
//! changes between consecutive frames bounded by the physical acceleration
//! limit `|s_i − s_{i−1}| ≤ a_max · hop`, except for rare discontinuities (a
//! speed step, a wheel slip): a transition from any speed to any other at a
//! fixed cost. The linear (Laplacian) penalty lets the best bounded
//! predecessor of every candidate be found in O(1) amortised with two
//! monotone queues (one per side), and the best unbounded one is the best
//! of the previous frame, so one frame costs O(grid), not O(grid × window):
//! that is what keeps a 60 s record under a second.
//!
//! # References
//! - A. J. Viterbi, *Error bounds for convolutional codes and an
//!   asymptotically optimum decoding algorithm*, IEEE Trans. Inf. Theory 13
//!   (1967) 260–269.
//! - P. F. Felzenszwalb, D. P. Huttenlocher, *Distance transforms of sampled
//!   functions*, Theory of Computing 8 (2012) 415–428 (lower envelopes for
//!   penalised max-convolution; here the L1 case with a window bound).

/// Transition rules of the ridge.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Transition {
    /// Largest speed change between frames, rpm.
    pub max_step_rpm: f64,
    /// Penalty per rpm of change, likelihood units.
    pub penalty_per_rpm: f64,
    /// Cost of a discontinuity (a change beyond `max_step_rpm`, to any
    /// speed), likelihood units; `None` forbids them.
    pub jump_cost: Option<f64>,
}

impl Transition {
    /// Whether the step between two consecutive path speeds is a
    /// discontinuity rather than a bounded change.
    pub(crate) fn is_jump(&self, from_rpm: f64, to_rpm: f64) -> bool {
        (to_rpm - from_rpm).abs() > self.max_step_rpm
    }
}

/// Best path through the columns `first..first + speeds.len()` of
/// `likelihood` (frames × `row_len`, row-major): the speed index (into
/// `speeds`) per frame.
pub(crate) fn viterbi(
    likelihood: &[f32],
    row_len: usize,
    first: usize,
    speeds: &[f64],
    rule: Transition,
) -> Vec<usize> {
    let n = speeds.len();
    let frames = likelihood.len() / row_len;
    if frames == 0 || n == 0 {
        return Vec::new();
    }
    let row_of = |f: usize| &likelihood[f * row_len + first..f * row_len + first + n];
    // Window [lo[p], hi[p]] of predecessors allowed for p; both ends are
    // non-decreasing in p because the grid is sorted.
    let mut lo = vec![0usize; n];
    let mut hi = vec![0usize; n];
    let (mut a, mut b) = (0usize, 0usize);
    for p in 0..n {
        while speeds[p] - speeds[a] > rule.max_step_rpm {
            a += 1;
        }
        while b + 1 < n && speeds[b + 1] - speeds[p] <= rule.max_step_rpm {
            b += 1;
        }
        lo[p] = a;
        hi[p] = b.max(p);
    }
    let lam = rule.penalty_per_rpm;
    let mut score: Vec<f64> = row_of(0).iter().map(|&v| v as f64).collect();
    let mut next = vec![0.0; n];
    let mut back = vec![0u32; frames * n];
    let mut queue = vec![0usize; n];
    for f in 1..frames {
        let row = row_of(f);
        let bp = &mut back[f * n..(f + 1) * n];
        // Left side: max over q in [lo[p], p] of score[q] + λ s_q, minus λ s_p.
        let (mut head, mut tail) = (0usize, 0usize);
        for p in 0..n {
            let v = score[p] + lam * speeds[p];
            while tail > head && score[queue[tail - 1]] + lam * speeds[queue[tail - 1]] <= v {
                tail -= 1;
            }
            queue[tail] = p;
            tail += 1;
            while queue[head] < lo[p] {
                head += 1;
            }
            let q = queue[head];
            next[p] = score[q] + lam * (speeds[q] - speeds[p]);
            bp[p] = q as u32;
        }
        // Right side: max over q in [p, hi[p]] of score[q] − λ s_q, plus λ s_p.
        let (mut head, mut tail) = (0usize, 0usize);
        let mut pushed = n; // next index to enter the queue, descending
        for p in (0..n).rev() {
            while pushed > p {
                pushed -= 1;
                let q = pushed;
                let v = score[q] - lam * speeds[q];
                while tail > head && score[queue[tail - 1]] - lam * speeds[queue[tail - 1]] <= v {
                    tail -= 1;
                }
                queue[tail] = q;
                tail += 1;
            }
            // Entries pushed earlier have larger indices; drop those past hi.
            while queue[head] > hi[p] {
                head += 1;
            }
            let q = queue[head];
            let v = score[q] - lam * (speeds[q] - speeds[p]);
            if v > next[p] {
                next[p] = v;
                bp[p] = q as u32;
            }
        }
        if let Some(cost) = rule.jump_cost {
            let best = (0..n)
                .max_by(|&x, &y| score[x].total_cmp(&score[y]))
                .expect("grid is not empty");
            let v = score[best] - cost;
            for (nx, b) in next.iter_mut().zip(bp.iter_mut()) {
                if v > *nx {
                    *nx = v;
                    *b = best as u32;
                }
            }
        }
        for ((s, &nx), &r) in score.iter_mut().zip(&next).zip(row) {
            *s = nx + r as f64;
        }
    }
    let mut j = (0..n)
        .max_by(|&x, &y| score[x].total_cmp(&score[y]))
        .expect("grid is not empty");
    let mut path = vec![0usize; frames];
    for f in (0..frames).rev() {
        path[f] = j;
        if f > 0 {
            j = back[f * n + j] as usize;
        }
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force reference: every predecessor tried.
    fn brute(likelihood: &[f32], speeds: &[f64], rule: Transition) -> Vec<usize> {
        let n = speeds.len();
        let frames = likelihood.len() / n;
        let mut score: Vec<f64> = likelihood[..n].iter().map(|&v| v as f64).collect();
        let mut back = vec![0usize; frames * n];
        for f in 1..frames {
            let mut next = vec![f64::NEG_INFINITY; n];
            for p in 0..n {
                for q in 0..n {
                    let d = (speeds[p] - speeds[q]).abs();
                    let v = if d <= rule.max_step_rpm {
                        score[q] - rule.penalty_per_rpm * d
                    } else {
                        rule.jump_cost.map_or(f64::NEG_INFINITY, |c| score[q] - c)
                    };
                    if v > next[p] {
                        next[p] = v;
                        back[f * n + p] = q;
                    }
                }
                next[p] += likelihood[f * n + p] as f64;
            }
            score = next;
        }
        let mut j = (0..n)
            .max_by(|&x, &y| score[x].total_cmp(&score[y]))
            .unwrap();
        let mut path = vec![0; frames];
        for f in (0..frames).rev() {
            path[f] = j;
            if f > 0 {
                j = back[f * n + j];
            }
        }
        path
    }

    #[test]
    fn matches_brute_force_on_random_scores() {
        use rand_chacha::rand_core::{RngCore, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let speeds: Vec<f64> = (0..60).map(|j| 100.0 * 1.03f64.powi(j)).collect();
        let frames = 40;
        let lik: Vec<f32> = (0..frames * speeds.len())
            .map(|_| (rng.next_u32() % 1000) as f32 / 100.0)
            .collect();
        for jump_cost in [None, Some(4.0), Some(12.0)] {
            let rule = Transition {
                max_step_rpm: 40.0,
                penalty_per_rpm: 0.05,
                jump_cost,
            };
            assert_eq!(
                viterbi(&lik, speeds.len(), 0, &speeds, rule),
                brute(&lik, &speeds, rule)
            );
        }
    }

    /// The ramp and step tests' speed grid, 0–1990 rpm by 10 rpm, and
    /// their rule: ≤ 30 rpm per frame at 0.01 per rpm, a discontinuity at
    /// `jump_cost` (or none).
    fn ten_rpm_grid(jump_cost: Option<f64>) -> (Vec<f64>, Transition) {
        let speeds = (0..200).map(|j| 10.0 * j as f64).collect();
        let rule = Transition {
            max_step_rpm: 30.0,
            penalty_per_rpm: 0.01,
            jump_cost,
        };
        (speeds, rule)
    }

    #[test]
    fn follows_a_ramp_and_respects_the_step_bound() {
        // Out to the outlier and back costs 60, more than its 50.
        let (speeds, rule) = ten_rpm_grid(Some(30.0));
        let frames = 50;
        let mut lik = vec![0.0f32; frames * 200];
        for f in 0..frames {
            lik[f * 200 + 20 + 2 * f] = 5.0; // ramp, 20 rpm per frame
            lik[f * 200 + 190] = if f == 25 { 50.0 } else { 0.0 }; // far outlier
        }
        let path = viterbi(&lik, 200, 0, &speeds, rule);
        for (f, &j) in path.iter().enumerate() {
            assert_eq!(j, 20 + 2 * f, "frame {f}");
        }
    }

    /// A step of 400 rpm between frames 19 and 20, beyond the 30 rpm bound:
    /// followed with a discontinuity allowed, lost without.
    fn stepped() -> Vec<f32> {
        let frames = 40;
        let mut lik = vec![0.0f32; frames * 200];
        for f in 0..frames {
            let j = if f < 20 { 150 } else { 110 };
            lik[f * 200 + j] = 5.0;
        }
        lik
    }

    #[test]
    fn a_discontinuity_is_followed_at_its_cost() {
        let (speeds, rule) = ten_rpm_grid(Some(10.0));
        let lik = stepped();
        let path = viterbi(&lik, 200, 0, &speeds, rule);
        for (f, &j) in path.iter().enumerate() {
            assert_eq!(j, if f < 20 { 150 } else { 110 }, "frame {f}");
        }
        let jumps = path
            .windows(2)
            .filter(|w| rule.is_jump(speeds[w[0]], speeds[w[1]]))
            .count();
        assert_eq!(jumps, 1);
    }

    #[test]
    fn without_a_discontinuity_the_step_is_smeared() {
        let (speeds, rule) = ten_rpm_grid(None);
        let lik = stepped();
        let path = viterbi(&lik, 200, 0, &speeds, rule);
        let wrong = path
            .iter()
            .enumerate()
            .filter(|&(f, &j)| j != if f < 20 { 150 } else { 110 })
            .count();
        // 400 rpm at ≤ 30 rpm per frame takes at least 13 frames.
        assert!(wrong >= 6, "{wrong} frames off the step");
    }
}
