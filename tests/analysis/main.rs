//! The order analysis (`axlebox::analysis`, on `axlebox::signal`): the DSP
//! against SciPy, synthetic records with known truth, and real recordings.

mod recordings;
mod signal_golden;
mod synthetic;
