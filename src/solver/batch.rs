//! Output samples handed to the system a batch at a time.
//!
//! Between two step ends the sink's derivative is f at an interpolated
//! state, one evaluation per sample: at 512 kHz that is most of a run's
//! evaluations. A system can evaluate several such samples faster together
//! than one by one (the bearing model runs its roller loop across eight
//! sample times at once), so the sample loop collects the interpolated
//! samples, in order, and asks for their derivatives a batch at a time
//! ([`super::OdeSystem::sample_rhs_batch`]). The sink still sees every
//! sample once, in index order.

use super::sampled::Sample;
use super::stats::Tally;
use super::{OdeSystem, SolverError};

/// Samples per batch: the roller loop's eight lanes, two AVX2 vectors of
/// four f64.
pub const SAMPLE_BATCH: usize = 8;

/// Up to [`SAMPLE_BATCH`] output samples whose derivatives are wanted.
///
/// Entries `len..` are unused; a system may read them (they hold copies of
/// earlier entries or zeros) but their results are discarded.
#[derive(Debug, Clone)]
pub struct SampleBatch<const N: usize> {
    /// Sample times, s.
    pub t_s: [f64; SAMPLE_BATCH],
    /// States at those times.
    pub y: [[f64; N]; SAMPLE_BATCH],
    /// Where the system writes f(`t_s[i]`, `y[i]`) (as
    /// [`super::OdeSystem::sample_rhs`] would).
    pub dydt: [[f64; N]; SAMPLE_BATCH],
    /// Entries in use.
    pub len: usize,
}

impl<const N: usize> SampleBatch<N> {
    /// An empty batch.
    pub fn new() -> Self {
        Self {
            t_s: [0.0; SAMPLE_BATCH],
            y: [[0.0; N]; SAMPLE_BATCH],
            dydt: [[0.0; N]; SAMPLE_BATCH],
            len: 0,
        }
    }

    /// Fills the unused entries with copies of the last used one, so that a
    /// system evaluating all [`SAMPLE_BATCH`] lanes sees real states there.
    pub fn pad(&mut self) {
        if self.len == 0 {
            return;
        }
        let last = self.len - 1;
        for i in self.len..SAMPLE_BATCH {
            self.t_s[i] = self.t_s[last];
            self.y[i] = self.y[last];
        }
    }
}

impl<const N: usize> Default for SampleBatch<N> {
    fn default() -> Self {
        Self::new()
    }
}

/// The interpolated samples waiting for their derivatives, and the index
/// of the first of them.
pub(crate) struct PendingSamples<const N: usize> {
    batch: SampleBatch<N>,
    first_index: usize,
}

impl<const N: usize> PendingSamples<N> {
    pub(crate) fn new() -> Self {
        Self {
            batch: SampleBatch::new(),
            first_index: 0,
        }
    }

    /// Slot for sample `index` at `t_s`: its state is to be written into the
    /// returned array. Indices must follow each other.
    #[inline(always)]
    pub(crate) fn push(&mut self, index: usize, t_s: f64) -> &mut [f64; N] {
        debug_assert!(self.batch.len < SAMPLE_BATCH);
        if self.batch.len == 0 {
            self.first_index = index;
        }
        debug_assert_eq!(self.first_index + self.batch.len, index);
        let i = self.batch.len;
        self.batch.len += 1;
        self.batch.t_s[i] = t_s;
        &mut self.batch.y[i]
    }

    /// Whether the batch is full.
    #[inline(always)]
    pub(crate) fn is_full(&self) -> bool {
        self.batch.len == SAMPLE_BATCH
    }

    /// Evaluates the pending samples' derivatives (counted in `tally`) and
    /// hands them to the sink, in order.
    #[inline(always)]
    pub(crate) fn flush<S, F, E>(
        &mut self,
        system: &S,
        on_sample: &mut F,
        tally: &mut Tally,
    ) -> Result<(), SolverError<E>>
    where
        S: OdeSystem<N>,
        F: FnMut(Sample<'_, N>) -> Result<(), E>,
    {
        let len = self.batch.len;
        if len == 0 {
            return Ok(());
        }
        self.batch.pad();
        system.sample_rhs_batch(&mut self.batch);
        tally.evals(len as u64);
        self.batch.len = 0;
        for i in 0..len {
            on_sample(Sample {
                index: self.first_index + i,
                t_s: self.batch.t_s[i],
                y: &self.batch.y[i],
                dydt: &self.batch.dydt[i],
            })
            .map_err(SolverError::Sink)?;
        }
        Ok(())
    }
}
