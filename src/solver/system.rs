use super::batch::SampleBatch;

/// A first-order ODE system dy/dt = f(t, y) of fixed dimension `N`.
///
/// The dimension is a const generic so states live on the stack and the
/// integrators' stage arithmetic unrolls; the 12-DOF bearing model is
/// `OdeSystem<24>`.
pub trait OdeSystem<const N: usize> {
    /// Writes dy/dt at (`t_s`, `y`) into `dydt`.
    ///
    /// This is the integrators' inner loop: implementations must not allocate
    /// and should do no per-call setup.
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]);

    /// Writes dy/dt at an output sample, where the sink reads only some
    /// components (a system may leave the others unwritten or NaN; see its
    /// documentation). The integrators step with [`Self::rhs`] and call this
    /// only for the derivative they hand to the sample sink. Defaults to the
    /// full right-hand side.
    #[inline]
    fn sample_rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.rhs(t_s, y, dydt)
    }

    /// Writes the derivatives of a batch of output samples: entry i of
    /// `batch.dydt` as [`Self::sample_rhs`] would write it at (`batch.t_s[i]`,
    /// `batch.y[i]`), for i < `batch.len`. A system that can evaluate several
    /// instants faster together overrides it; it must give the same bits
    /// as [`Self::sample_rhs`] one sample at a time, so that batching never
    /// changes a record. Defaults to that loop.
    #[inline]
    fn sample_rhs_batch(&self, batch: &mut SampleBatch<N>) {
        for i in 0..batch.len {
            self.sample_rhs(batch.t_s[i], &batch.y[i], &mut batch.dydt[i]);
        }
    }

    /// Whether f jumps in t at instants [`Self::piece`] can tell apart
    /// (a roller meeting a fault edge). Asked once per integration; when
    /// false, [`Self::piece`] is never called. Defaults to false: f is
    /// taken as smooth in t, and the adaptive method's error control alone
    /// deals with any jump.
    fn has_switches(&self) -> bool {
        false
    }

    /// A label of the smooth piece of f(·, y) that holds at `t_s`: constant
    /// between two switches, different on the two sides of each. It must be
    /// computed with the very arithmetic of [`Self::rhs`], so that at every
    /// double t the label and f agree on which side of a switch t lies.
    /// The adaptive stepper ends its steps on switches
    /// (see [`super::integrate_sampled`]).
    fn piece(&self, _t_s: f64) -> u64 {
        0
    }

    /// A lower bound on how long f stays on one piece, or off it, anywhere
    /// in [`t0_s`, `t1_s`], s: the shortest time between two switches that
    /// a label bit can show. The stepper compares the labels of a step's
    /// two ends only, so a step longer than a whole piece could hold two
    /// switches that cancel; it therefore caps its step below this
    /// (`switch.rs`). Read once per integration, only when
    /// [`Self::has_switches`]. Defaults to no bound.
    fn shortest_piece_s(&self, _t0_s: f64, _t1_s: f64) -> f64 {
        f64::INFINITY
    }
}
