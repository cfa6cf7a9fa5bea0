//! Why an analysis could not run.

/// Errors of an analysis ([`super::order_analysis`], and the verdict's
/// options): each names the input and the rule broken.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The samples themselves.
    #[error("signal: {rule}")]
    Signal { rule: String },
    /// The sampling rate.
    #[error("sampling rate {fs_hz} Hz: must be a positive finite number")]
    SampleRate { fs_hz: f64 },
    /// The speed profile over the record.
    #[error("speed: {rule}")]
    Speed { rule: String },
    /// A band given or found.
    #[error("band {lo_hz}..{hi_hz} Hz: {rule}")]
    Band {
        lo_hz: f64,
        hi_hz: f64,
        rule: String,
    },
    /// An analysis option.
    #[error("analysis option `{field}`: {rule}")]
    Option { field: &'static str, rule: String },
}
