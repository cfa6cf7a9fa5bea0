/// Why an integration stopped.
///
/// `E` is the error type of the caller's sample sink, carried through
/// unchanged as [`SolverError::Sink`].
#[derive(Debug, thiserror::Error)]
pub enum SolverError<E> {
    /// A solver or sampling parameter breaks a rule.
    #[error("solver: `{field}` {rule}")]
    Invalid { field: &'static str, rule: String },
    /// The state went non-finite or beyond the runaway bound.
    #[error(
        "solver: integration diverged at t = {time_s:.9} s: state component {component} = {value:.6e}"
    )]
    Diverged {
        /// End of the first step whose state is non-finite or out of bounds, s.
        time_s: f64,
        /// Index of the first offending state component.
        component: usize,
        /// Its value (NaN, ±inf or beyond the bound).
        value: f64,
    },
    /// The adaptive controller asked for a step below the smallest usable one.
    #[error(
        "solver: step size underflow at t = {time_s:.9} s: step {step_s:.3e} s would be below the \
         smallest usable step {min_step_s:.3e} s (the error estimate stays above tolerance; \
         a discontinuity the integrator cannot step across?)"
    )]
    StepUnderflow {
        /// Time at the start of the failing step, s.
        time_s: f64,
        /// Step the controller asked for, s.
        step_s: f64,
        /// Smallest usable step at this time, s.
        min_step_s: f64,
    },
    /// The sample sink returned an error; integration stopped there.
    #[error("sample sink: {0}")]
    Sink(#[source] E),
}

impl<E> SolverError<E> {
    pub(crate) fn invalid(field: &'static str, rule: impl Into<String>) -> Self {
        SolverError::Invalid {
            field,
            rule: rule.into(),
        }
    }
}
