//! The sampled driver: integrate and hand the state to a sink at a uniform
//! output rate, independent of the internal step.

use super::batch::PendingSamples;
use super::code_path::CodePath;
use super::dopri5::Dopri5Stepper;
use super::grid::Grid;
use super::method::{check_dopri, check_rk4_step, check_runaway, Method};
use super::rk4::Rk4Stepper;
use super::stats::{Stats, Tally};
use super::switch::piece_step_cap;
use super::{OdeSystem, SolverError};

/// One output sample.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a, const N: usize> {
    /// Sample index k (0-based).
    pub index: usize,
    /// Sample time t₀ + k/fs, s.
    pub t_s: f64,
    /// State at `t_s`.
    pub y: &'a [f64; N],
    /// Right-hand side f(`t_s`, `y`), evaluated at this very state: the
    /// step's own derivative where a step ends on the sample, else
    /// [`OdeSystem::sample_rhs`] (which a system may restrict to the
    /// components its sink reads), possibly through
    /// [`OdeSystem::sample_rhs_batch`].
    pub dydt: &'a [f64; N],
}

/// An integrator seen step by step: the current accepted step [t_a, t_b],
/// its end values and an interpolant inside it.
pub(crate) trait Stepper<const N: usize> {
    /// Takes one accepted step from the current end, its end placed by `grid`.
    fn advance<S: OdeSystem<N>, E>(
        &mut self,
        system: &S,
        grid: &Grid,
        tally: &mut Tally,
    ) -> Result<(), SolverError<E>>;
    /// End time of the current step, s.
    fn t_b(&self) -> f64;
    /// State and derivative at the end of the current step.
    fn end(&self) -> (&[f64; N], &[f64; N]);
    /// State at `t_s` inside the current step.
    fn interpolate(&mut self, t_s: f64, out: &mut [f64; N]);
}

/// Fails with [`SolverError::Diverged`] if a component of `y` is non-finite
/// or beyond ±`bound`.
#[inline]
pub(crate) fn check_state<const N: usize, E>(
    t_s: f64,
    y: &[f64; N],
    bound: f64,
) -> Result<(), SolverError<E>> {
    // Fast path, run every step: Σ|yᵢ| ≤ bound implies every |yᵢ| ≤ bound,
    // and NaN or ±inf anywhere makes the sum fail `<=`. Four partial sums
    // keep the adds independent so they vectorise. Only when the sum is over
    // (divergence, or a state whose components are merely large together)
    // does the exact per-component scan run.
    let mut partial = [0.0f64; 4];
    for (i, v) in y.iter().enumerate() {
        partial[i % 4] += v.abs();
    }
    if (partial[0] + partial[1]) + (partial[2] + partial[3]) <= bound {
        return Ok(());
    }
    if y.iter().all(|v| v.abs() <= bound) {
        return Ok(());
    }
    let (component, value) = y
        .iter()
        .copied()
        .enumerate()
        .find(|(_, v)| v.is_nan() || v.abs() > bound)
        .unwrap_or((0, f64::NAN));
    Err(SolverError::Diverged {
        time_s: t_s,
        component,
        value,
    })
}

/// Integrates `system` from (`t0_s`, `y0`) and calls `on_sample` at the
/// `n_samples` times t₀ + k/`fs_hz`, k = 0, 1, …, n − 1.
///
/// The internal step is independent of the output rate. Between step ends
/// the state comes from the method's interpolant (cubic Hermite for RK4,
/// the 4th-order continuous extension for Dormand–Prince) and `dydt` is the
/// right-hand side evaluated at that interpolated state, eight samples at a
/// time ([`OdeSystem::sample_rhs_batch`], `batch.rs`); at a step end the
/// step's own state and end derivative (the next step's k₁) are reused. No
/// step ends after the last sample time, so `rhs` is never called beyond it.
/// When the system labels the pieces of f ([`OdeSystem::has_switches`]),
/// Dormand–Prince ends each step on the switch it would cross and starts the
/// next just past it, and keeps its steps shorter than the system's
/// shortest piece ([`OdeSystem::shortest_piece_s`], `switch.rs`); RK4 keeps
/// its fixed grid.
/// The hot loop is allocation-free and statically dispatched.
///
/// # Errors
/// [`SolverError::Invalid`] for bad parameters, [`SolverError::Diverged`]
/// when a state goes non-finite or beyond the runaway bound,
/// [`SolverError::StepUnderflow`] when Dormand–Prince cannot meet its
/// tolerance, and [`SolverError::Sink`] with the sink's own error.
///
/// # References
/// - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
///   Equations I*, 2nd ed., Springer 1993, Sec. II.6 (dense output).
pub fn integrate_sampled<S, const N: usize, F, E>(
    system: &S,
    method: &Method,
    y0: [f64; N],
    t0_s: f64,
    fs_hz: f64,
    n_samples: usize,
    on_sample: F,
) -> Result<Stats, SolverError<E>>
where
    S: OdeSystem<N>,
    F: FnMut(Sample<'_, N>) -> Result<(), E>,
{
    let run = Run {
        method,
        y0,
        t0_s,
        fs_hz,
        n_samples,
    };
    match CodePath::fastest() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: a `CodePath::Avx2` exists only on a CPU that reports AVX2.
        CodePath::Avx2(_) => unsafe { integrate_avx2(system, run, on_sample) },
        CodePath::Portable => integrate(system, run, on_sample),
    }
}

/// Where the driver's samples go: [`integrate_sampled`]'s `on_sample`.
trait SampleSink<const N: usize, E>: FnMut(Sample<'_, N>) -> Result<(), E> {}

impl<const N: usize, E, F: FnMut(Sample<'_, N>) -> Result<(), E>> SampleSink<N, E> for F {}

/// One run's settings, as [`integrate_sampled`] takes them, handed on to
/// whichever compiled copy of its body runs.
#[derive(Clone, Copy)]
struct Run<'m, const N: usize> {
    method: &'m Method,
    y0: [f64; N],
    t0_s: f64,
    fs_hz: f64,
    n_samples: usize,
}

/// [`integrate_sampled`]'s body compiled for AVX2, so that the stage
/// sums, error norm and interpolant over the states run in four-lane
/// vectors (the baseline gives two-lane SSE2). Element-wise operations, no
/// fused multiply-add, the same in-order sums: the baseline's bits.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn integrate_avx2<S: OdeSystem<N>, const N: usize, E>(
    system: &S,
    run: Run<'_, N>,
    on_sample: impl SampleSink<N, E>,
) -> Result<Stats, SolverError<E>> {
    integrate(system, run, on_sample)
}

/// The body of [`integrate_sampled`], inlined (with the steppers and the
/// sample loop) into each compiled copy.
#[inline(always)]
fn integrate<S: OdeSystem<N>, const N: usize, E>(
    system: &S,
    run: Run<'_, N>,
    on_sample: impl SampleSink<N, E>,
) -> Result<Stats, SolverError<E>> {
    let Run {
        method,
        y0,
        t0_s,
        fs_hz,
        n_samples,
    } = run;
    let grid = Grid::new(t0_s, fs_hz, n_samples)?;
    let bound = check_runaway(method.runaway_bound())?;
    let mut tally = Tally::new();
    if n_samples == 0 {
        return Ok(tally.stats());
    }
    check_state(t0_s, &y0, bound)?;
    let mut f0 = [0.0; N];
    system.rhs(t0_s, &y0, &mut f0);
    tally.evals(1);
    match method {
        Method::Rk4 { step_s, .. } => {
            let step_s = check_rk4_step(*step_s)?;
            let stepper = Rk4Stepper::new(step_s, bound, t0_s, &y0, &f0);
            drive(system, stepper, &grid, &mut tally, on_sample)?;
        }
        Method::DormandPrince {
            rtol,
            atol,
            max_step_s,
            initial_step_s,
            min_step_s,
            ..
        } => {
            let max_step_s = piece_step_cap(system, *max_step_s, t0_s, grid.time(n_samples - 1));
            let params = check_dopri(*rtol, atol, max_step_s, *initial_step_s, *min_step_s)?;
            let stepper = Dopri5Stepper::new(system, params, bound, t0_s, &y0, &f0, &mut tally);
            drive(system, stepper, &grid, &mut tally, on_sample)?;
        }
    }
    Ok(tally.stats())
}

/// The sample loop shared by every method (monomorphised per method).
#[inline(always)]
fn drive<S: OdeSystem<N>, const N: usize, E>(
    system: &S,
    mut stepper: impl Stepper<N>,
    grid: &Grid,
    tally: &mut Tally,
    mut on_sample: impl SampleSink<N, E>,
) -> Result<(), SolverError<E>> {
    let mut pending = PendingSamples::new();
    let mut k = 0;
    // Before the first step the stepper's "current step" is the point t₀,
    // so sample 0 takes the reuse branch.
    // The next sample's time, recomputed from k only when k moves.
    let mut t_s = grid.time(0);
    loop {
        let t_b = stepper.t_b();
        while k < grid.n_samples {
            if t_s > t_b {
                break;
            }
            if t_s == t_b {
                // The samples before it go out first, in order.
                pending.flush(system, &mut on_sample, tally)?;
                let (y_b, f_b) = stepper.end();
                on_sample(Sample {
                    index: k,
                    t_s,
                    y: y_b,
                    dydt: f_b,
                })
                .map_err(SolverError::Sink)?;
            } else {
                stepper.interpolate(t_s, pending.push(k, t_s));
                if pending.is_full() {
                    pending.flush(system, &mut on_sample, tally)?;
                }
            }
            k += 1;
            t_s = grid.time(k);
        }
        if k == grid.n_samples {
            pending.flush(system, &mut on_sample, tally)?;
            return Ok(());
        }
        // Pending samples wait across the step: their states are already
        // interpolated, and a full batch costs less per sample.
        stepper.advance(system, grid, tally)?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator (ω₀ = 100 rad/s, 2ζω₀ = 3 /s) driven by a
    /// half-wave-rectified 40 rad/s sine, whose kinks make the adaptive
    /// solver reject steps: enough of every operation (stages, error norm,
    /// rejections, interpolation) to tell two compiled copies apart if they
    /// rounded differently. Sampled at 3 kHz for 1 s, from 1 mm at rest.
    struct Driven;

    impl OdeSystem<2> for Driven {
        fn rhs(&self, t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
            let force = (40.0 * t_s).sin().max(0.0);
            dydt[0] = y[1];
            dydt[1] = -1e4 * y[0] - 3.0 * y[1] + force;
        }
    }

    #[test]
    fn the_avx2_copy_gives_the_portable_bits() {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::solver::Avx2::detect().is_none() {
                println!("skipped: this CPU has no AVX2");
                return;
            }
            for method in [Method::rk4(1e-3), Method::dormand_prince(1e-6, 1e-12)] {
                let record = |avx2: bool| {
                    let mut out = Vec::new();
                    let sink = |s: Sample<'_, 2>| -> Result<(), ()> {
                        out.push((s.y[0].to_bits(), s.dydt[1].to_bits()));
                        Ok(())
                    };
                    let run = Run {
                        method: &method,
                        y0: [1e-3, 0.0],
                        t0_s: 0.0,
                        fs_hz: 3000.0,
                        n_samples: 3000,
                    };
                    let stats = if avx2 {
                        // SAFETY: checked above.
                        unsafe { integrate_avx2(&Driven, run, sink) }
                    } else {
                        integrate(&Driven, run, sink)
                    }
                    .expect("integrates");
                    (out, stats)
                };
                assert_eq!(record(false), record(true), "{method:?}");
            }
        }
    }
}
