//! Errors of the report layer.

/// Anything that can go wrong while drawing a chart, building a page or
/// writing either to disk.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The embedded DejaVu Sans could not be registered with plotters.
    #[error("font: the embedded DejaVu Sans was rejected by the font parser")]
    Font,
    /// A chart or page was given data it cannot draw.
    #[error("{chart}: {field}: {rule}")]
    InvalidInput {
        /// Which chart or page (`"waveform"`, `"html index"`, ...).
        chart: &'static str,
        /// Which parameter or data slice, with an index where it helps.
        field: String,
        /// The rule that was broken.
        rule: String,
    },
    /// plotters failed while drawing (should not happen on valid input).
    #[error("{chart}: drawing failed: {message}")]
    Draw {
        /// Which chart.
        chart: &'static str,
        /// plotters' description of the failure.
        message: String,
    },
    /// The PNG encoder failed.
    #[error("{chart}: PNG encoding failed: {source}")]
    Encode {
        /// Which chart.
        chart: &'static str,
        /// The encoder's error.
        #[source]
        source: image::ImageError,
    },
    /// Writing an output file failed (the error names the file).
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
}

impl ReportError {
    /// Shorthand for [`ReportError::InvalidInput`].
    pub(crate) fn invalid(
        chart: &'static str,
        field: impl Into<String>,
        rule: impl Into<String>,
    ) -> Self {
        Self::InvalidInput {
            chart,
            field: field.into(),
            rule: rule.into(),
        }
    }

    /// A closure turning any plotters error into [`ReportError::Draw`].
    pub(crate) fn draw<E: std::fmt::Display>(chart: &'static str) -> impl Fn(E) -> Self {
        move |e| Self::Draw {
            chart,
            message: e.to_string(),
        }
    }
}
