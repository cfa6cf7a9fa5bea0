//! What an integration cost: the totals a run reports and their running
//! tally.

/// What an integration cost.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected trial steps (error too large or a non-finite trial state).
    pub rejected: u64,
    /// Right-hand-side evaluations, all included (steps, rejected trials,
    /// the initial-step estimate and per-sample derivatives).
    pub rhs_evals: u64,
    /// Shortest accepted step, s (0 when no step was taken).
    pub min_step_s: f64,
    /// Longest accepted step, s (0 when no step was taken).
    pub max_step_s: f64,
    /// Mean accepted step, s (0 when no step was taken).
    pub mean_step_s: f64,
}

/// Running totals behind [`Stats`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tally {
    steps: u64,
    rejected: u64,
    rhs_evals: u64,
    min_step_s: f64,
    max_step_s: f64,
    span_s: f64,
}

impl Tally {
    pub(crate) fn new() -> Self {
        Tally {
            steps: 0,
            rejected: 0,
            rhs_evals: 0,
            min_step_s: f64::INFINITY,
            max_step_s: 0.0,
            span_s: 0.0,
        }
    }

    /// An accepted step of length `h_s` that cost `evals` evaluations.
    #[inline]
    pub(crate) fn accept(&mut self, h_s: f64, evals: u64) {
        self.steps += 1;
        self.rhs_evals += evals;
        self.min_step_s = self.min_step_s.min(h_s);
        self.max_step_s = self.max_step_s.max(h_s);
        self.span_s += h_s;
    }

    /// A rejected trial that cost `evals` evaluations.
    #[inline]
    pub(crate) fn reject(&mut self, evals: u64) {
        self.rejected += 1;
        self.rhs_evals += evals;
    }

    /// Evaluations outside any step.
    #[inline]
    pub(crate) fn evals(&mut self, evals: u64) {
        self.rhs_evals += evals;
    }

    pub(crate) fn stats(&self) -> Stats {
        let any = self.steps > 0;
        Stats {
            steps: self.steps,
            rejected: self.rejected,
            rhs_evals: self.rhs_evals,
            min_step_s: if any { self.min_step_s } else { 0.0 },
            max_step_s: self.max_step_s,
            mean_step_s: if any {
                self.span_s / self.steps as f64
            } else {
                0.0
            },
        }
    }
}
