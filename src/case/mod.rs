//! Case files: one paper experiment each (`cases/*.toml`).
//!
//! A case says which paper section and figure it replicates, what to simulate
//! (one run per model variant and fault size), how to analyse it, and what to
//! check. Checks are of two kinds: **gated** (a bound that must hold; a failure
//! fails `replicate`) and **claim** (a statement of the paper, reported as
//! reproduced or not with the evidence, never gating). What each check kind
//! proves, and what it cannot, is in `docs/gate.md`.

mod check;
mod error;
mod file;
mod rules;
mod speed_source;

pub use check::{Check, CheckKind, LineCheck, Metric};
pub use error::CaseError;
pub use file::{
    list_cases, load_case, AnalysedChannel, AnalysisSpec, Case, CaseKind, HealthyControl, Refit,
    SweepSpec,
};
pub use rules::{MAX_WINDOW, MIN_WINDOW_OVER_BOUND};
pub use speed_source::{SpeedSource, SpeedSources};
