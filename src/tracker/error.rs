/// Why a speed could not be tracked or fitted.
#[derive(Debug, thiserror::Error)]
pub enum TrackerError {
    /// An option breaks a rule.
    #[error("speed tracker: {0}")]
    InvalidOption(#[from] crate::rule::Broken),
    /// The signal holds a NaN or infinity.
    #[error("speed tracker: sample {index} is not a finite number")]
    NonFinite { index: usize },
    /// The record is too short to hold one analysis window.
    #[error(
        "speed tracker: the record lasts {duration_s:.3} s; at least {needed_s:.3} s are needed"
    )]
    TooShort { duration_s: f64, needed_s: f64 },
    /// Every sample has the same value (a disconnected or saturated
    /// channel): there is no vibration to track.
    #[error("speed tracker: every sample is {value}; a constant record holds no vibration to track (is the channel connected?)")]
    Constant { value: f64 },
    /// No row of an estimate is confident, so the curve is not a speed.
    #[error("speed tracker: none of the estimate's {rows} rows is confident: no speed ridge stands above the noise (pure noise, no rotating machine, or a speed outside `min_rpm`..`max_rpm`)")]
    NotConfident { rows: usize },
    /// Too few confident points for the requested polynomial fit.
    #[error(
        "speed fit: degree {degree} needs more than {degree} confident points, found {points}"
    )]
    FitUnderdetermined { degree: usize, points: usize },
    /// The tacho channel shows fewer than two pulses.
    #[error("tacho channel: found {edges} pulse edge(s); at least 2 are needed (is this the tacho channel, and does the shaft turn?)")]
    NoTachoPulses { edges: usize },
}
