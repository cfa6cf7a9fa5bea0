//! Every label a user reads from an enum's naming function is the name
//! serde writes and reads, so that reports, JSON and messages say what a
//! user types in a case file.

use crate::bearing::{Family, FaultLine};
use crate::case::{CaseKind, Metric, SpeedSource};
use crate::diagnosis::Explanation;

/// Asserts that `name()` gives serde's name of every listed variant.
macro_rules! assert_serde_names {
    ($enum:ident: $($variant:ident),+) => {
        for v in [$($enum::$variant),+] {
            assert_eq!(serde_json::to_value(v).unwrap(), v.name(), "{v:?}");
        }
    };
}

#[test]
fn names_are_the_serde_names() {
    assert_serde_names!(Family: Outer, Inner, Roller);
    assert_serde_names!(FaultLine: Outer, Inner, RollerSpin, RollerBothRaces);
    assert_serde_names!(Metric: Acsf, SnrDb, PeakAccel, RmsAccel);
    assert_serde_names!(Explanation: Shaft, Outer, Inner, Roller);
    assert_serde_names!(SpeedSource: True, Estimated);
    assert_serde_names!(CaseKind: Simulation, Experiment, Other);
}
