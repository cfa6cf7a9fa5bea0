//! Where a bearing fault is, and the line it shows in an order spectrum.
//!
//! [`Family`] is the one fault-family type of the crate: what a simulation
//! seeds, what a case file checks, what a verdict names and what a sweep
//! labels. Where "no fault" is a value (a healthy simulation, a verdict
//! that names no family) the type is `Option<Family>`, written `"none"` in
//! files, flags and JSON by [`or_none`] and named by [`fault_name`].
//!
//! [`FaultLine`] is the line a fault of a family shows, which for a rolling
//! element depends on how the model moves its defect: the spin order BSF
//! under the paper's literal rule, 2 × BSF when the defect strikes both
//! races (`docs/paper-notes.md`, "Fault kinematics").

use std::fmt;

use super::CharacteristicOrders;

/// A bearing fault family (Eqs. 22–24 give its characteristic order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    /// Outer race: BPFO, Eq. 22 (Sec. 2.3.1).
    Outer,
    /// Inner race: BPFI, Eq. 23 (Sec. 2.3.2).
    Inner,
    /// Rolling element: BSF, Eq. 24 with its sign corrected (Sec. 2.3.3); a
    /// defect striking both races shows at 2 × BSF, harmonic k = 2.
    Roller,
}

/// The name of "no fault" in files, flags and JSON.
pub const NO_FAULT: &str = "none";

impl Family {
    /// The three families, in the order analyses list them.
    pub const ALL: [Family; 3] = [Family::Outer, Family::Inner, Family::Roller];

    /// The name used in files, flags, JSON and reports.
    pub const fn name(self) -> &'static str {
        match self {
            Family::Outer => "outer",
            Family::Inner => "inner",
            Family::Roller => "roller",
        }
    }

    /// The family called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The family's fundamental characteristic order: BPFO, BPFI or BSF.
    pub fn order(self, orders: &CharacteristicOrders) -> f64 {
        match self {
            Family::Outer => orders.bpfo,
            Family::Inner => orders.bpfi,
            Family::Roller => orders.bsf,
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The name of a fault family or of none ([`NO_FAULT`]).
pub const fn fault_name(family: Option<Family>) -> &'static str {
    match family {
        Some(f) => f.name(),
        None => NO_FAULT,
    }
}

/// Every value of `Option<Family>`, none first, as sweeps and confusion
/// matrices list them.
pub const FAULTS_OR_NONE: [Option<Family>; 4] = [
    None,
    Some(Family::Outer),
    Some(Family::Inner),
    Some(Family::Roller),
];

/// The line of one fault family, as a record shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultLine {
    /// BPFO.
    Outer,
    /// BPFI.
    Inner,
    /// A roller defect at its spin order BSF (the paper's literal rule).
    RollerSpin,
    /// A roller defect striking both races once per spin: 2 × BSF.
    RollerBothRaces,
}

impl FaultLine {
    /// The name used in files, flags, JSON and reports.
    pub const fn name(self) -> &'static str {
        match self {
            FaultLine::Outer => "outer",
            FaultLine::Inner => "inner",
            FaultLine::RollerSpin => "roller-spin",
            FaultLine::RollerBothRaces => "roller-both-races",
        }
    }

    /// The family whose line this is.
    pub const fn family(self) -> Family {
        match self {
            FaultLine::Outer => Family::Outer,
            FaultLine::Inner => Family::Inner,
            FaultLine::RollerSpin | FaultLine::RollerBothRaces => Family::Roller,
        }
    }

    /// The line's order: BPFO, BPFI, BSF or 2 × BSF.
    pub fn order(self, orders: &CharacteristicOrders) -> f64 {
        match self {
            FaultLine::RollerBothRaces => 2.0 * orders.bsf,
            _ => self.family().order(orders),
        }
    }
}

/// Serde for an `Option<Family>` field: the family's name, or `"none"`
/// (`#[serde(with = "crate::bearing::or_none")]`). [`list`](or_none::list)
/// and [`or_null`](or_none::or_null) do the same inside a list and inside
/// an `Option` that JSON writes as `null`.
pub mod or_none {
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::{fault_name, Family, NO_FAULT};

    const NAMES: [&str; 4] = [NO_FAULT, "outer", "inner", "roller"];

    /// One `Option<Family>` as its name.
    #[derive(Clone, Copy)]
    struct Named(Option<Family>);

    impl Serialize for Named {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.serialize_str(fault_name(self.0))
        }
    }

    impl<'de> Deserialize<'de> for Named {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let text = String::deserialize(d)?;
            match Family::from_name(&text) {
                Some(f) => Ok(Named(Some(f))),
                None if text == NO_FAULT => Ok(Named(None)),
                None => Err(D::Error::unknown_variant(&text, &NAMES)),
            }
        }
    }

    pub fn serialize<S: Serializer>(value: &Option<Family>, s: S) -> Result<S::Ok, S::Error> {
        Named(*value).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Family>, D::Error> {
        Named::deserialize(d).map(|n| n.0)
    }

    /// An optional list of `Option<Family>` (a sweep's `fault` axis).
    pub mod list {
        use super::*;

        pub fn serialize<S: Serializer>(
            value: &Option<Vec<Option<Family>>>,
            s: S,
        ) -> Result<S::Ok, S::Error> {
            value
                .as_ref()
                .map(|v| v.iter().copied().map(Named).collect::<Vec<_>>())
                .serialize(s)
        }

        pub fn deserialize<'de, D: Deserializer<'de>>(
            d: D,
        ) -> Result<Option<Vec<Option<Family>>>, D::Error> {
            let named = Option::<Vec<Named>>::deserialize(d)?;
            Ok(named.map(|v| v.into_iter().map(|n| n.0).collect()))
        }
    }

    /// An `Option<Option<Family>>` whose outer `None` is JSON's `null` (a
    /// verdict that was not given).
    pub mod or_null {
        use super::*;

        pub fn serialize<S: Serializer>(
            value: &Option<Option<Family>>,
            s: S,
        ) -> Result<S::Ok, S::Error> {
            value.map(Named).serialize(s)
        }

        pub fn deserialize<'de, D: Deserializer<'de>>(
            d: D,
        ) -> Result<Option<Option<Family>>, D::Error> {
            Ok(Option::<Named>::deserialize(d)?.map(|n| n.0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Serialize, serde::Deserialize)]
    struct Holder {
        #[serde(with = "or_none")]
        fault: Option<Family>,
    }

    #[test]
    fn a_name_reads_back_and_is_the_display() {
        for f in Family::ALL {
            assert_eq!(Family::from_name(f.name()), Some(f));
            assert_eq!(f.to_string(), f.name());
        }
    }

    #[test]
    fn none_and_every_family_round_trip_and_a_typo_names_the_choices() {
        for fault in FAULTS_OR_NONE {
            let text = toml::to_string(&Holder { fault }).unwrap();
            assert_eq!(text.trim(), format!("fault = \"{}\"", fault_name(fault)));
            assert_eq!(toml::from_str::<Holder>(&text).unwrap().fault, fault);
        }
        let err = toml::from_str::<Holder>("fault = \"outr\"").unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("outr") && msg.contains("`none`, `outer`, `inner`, `roller`"),
            "{msg}"
        );
    }

    #[test]
    fn a_roller_line_depends_on_the_kinematics_the_races_do_not() {
        let o = CharacteristicOrders {
            ftf: 0.4,
            bpfo: 7.0,
            bpfi: 10.0,
            bsf: 2.9,
        };
        assert_eq!(FaultLine::Outer.order(&o), 7.0);
        assert_eq!(FaultLine::Inner.order(&o), 10.0);
        assert_eq!(FaultLine::RollerSpin.order(&o), 2.9);
        assert_eq!(FaultLine::RollerBothRaces.order(&o), 5.8);
        assert_eq!(FaultLine::RollerBothRaces.family(), Family::Roller);
    }
}
