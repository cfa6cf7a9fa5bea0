//! The families of order lines a bearing can show, and where each is read.

use crate::bearing::CharacteristicOrders;

use super::comb::{FAULT_HARMONICS, SHAFT_HARMONICS};

/// Which sidebands the comb reads around the fault harmonics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sidebands {
    /// The inner race's ±1× only. The time-domain passes weigh every
    /// fault family against every other on the whole speed grid, and cage
    /// sidebands offered there to the roller families let a roller reading
    /// of another family's comb gain on real outer- and inner-race records.
    Shaft,
    /// Also the rollers' ±FTF: the order-domain pass reads one family near
    /// a known speed, where a roller defect's cage sidebands (as strong as
    /// its harmonics in a load zone) are evidence like any other line.
    ShaftAndCage,
}

/// Which signal a line is read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Source {
    /// Low-passed raw vibration.
    Raw,
    /// Squared envelope of the resonance band.
    Envelope,
}

/// A fault (or shaft) family of lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Shaft harmonics of the raw signal.
    Shaft,
    /// Shaft harmonics of the squared envelope.
    ShaftEnvelope,
    /// Outer-race ball pass, BPFO.
    Outer,
    /// Inner-race ball pass, BPFI.
    Inner,
    /// Roller defect striking both races, 2 × BSF.
    RollerBothRaces,
    /// Roller spin order BSF itself (the paper's literal roller rule).
    RollerSpin,
}

impl std::fmt::Display for Family {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Family {
    /// The name used in JSON, reports and `--known-fault` (its serde name;
    /// the fault families' names are those of [`crate::bearing::FaultLine`]).
    pub const fn name(self) -> &'static str {
        match self {
            Family::Shaft => "shaft",
            Family::ShaftEnvelope => "shaft-envelope",
            Family::Outer => "outer",
            Family::Inner => "inner",
            Family::RollerBothRaces => "roller-both-races",
            Family::RollerSpin => "roller-spin",
        }
    }

    /// The family's fundamental order.
    pub(crate) fn order(self, o: &CharacteristicOrders) -> f64 {
        match self {
            Family::Shaft | Family::ShaftEnvelope => 1.0,
            Family::Outer => o.bpfo,
            Family::Inner => o.bpfi,
            Family::RollerBothRaces => 2.0 * o.bsf,
            Family::RollerSpin => o.bsf,
        }
    }

    /// Every family, shaft families first (the comb's line order).
    pub(crate) const ALL: [Family; 6] = [
        Family::Shaft,
        Family::ShaftEnvelope,
        Family::Outer,
        Family::Inner,
        Family::RollerBothRaces,
        Family::RollerSpin,
    ];

    /// Where the family's lines are read.
    pub(crate) fn source(self) -> Source {
        match self {
            Family::Shaft => Source::Raw,
            _ => Source::Envelope,
        }
    }

    /// Spacing of the family's sidebands, orders, where its lines carry
    /// them and the comb reads them (`sidebands`): an inner-race fault
    /// turns with the shaft and passes through the load zone once per
    /// revolution, so each BPFI harmonic is flanked at ±1×; a defective
    /// roller orbits with the cage and passes the load zone once per cage
    /// revolution, so each of its harmonics is flanked at ±FTF.
    pub(crate) fn sideband_order(
        self,
        o: &CharacteristicOrders,
        sidebands: Sidebands,
    ) -> Option<f64> {
        match (self, sidebands) {
            (Family::Inner, _) => Some(1.0),
            (Family::RollerBothRaces | Family::RollerSpin, Sidebands::ShaftAndCage) => Some(o.ftf),
            _ => None,
        }
    }

    /// Whether the family's sidebands are the shaft's own modulation, and
    /// so vouch for the envelope's shaft lines (see the comb).
    pub(crate) fn sidebands_are_shaft(self) -> bool {
        self == Family::Inner
    }

    /// Lookups of the family per candidate speed: its harmonics and the
    /// half orders between them; then, with sidebands, each harmonic's lower
    /// and upper one.
    pub(crate) fn lookups(self, o: &CharacteristicOrders, sidebands: Sidebands) -> usize {
        let own = 2 * self.harmonics();
        match self.sideband_order(o, sidebands) {
            Some(_) => own + 2 * self.harmonics(),
            None => own,
        }
    }

    /// Number of harmonics in the comb.
    pub(crate) fn harmonics(self) -> usize {
        match self {
            Family::Shaft | Family::ShaftEnvelope => SHAFT_HARMONICS,
            _ => FAULT_HARMONICS,
        }
    }
}

/// Highest order read from `source`.
pub(crate) fn max_order(orders: &CharacteristicOrders, source: Source) -> f64 {
    Family::ALL
        .into_iter()
        .filter(|f| f.source() == source)
        .map(|f| f.order(orders) * f.harmonics() as f64)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::FaultLine;

    #[test]
    fn names_are_the_serde_names() {
        for f in Family::ALL {
            let json = serde_json::to_string(&f).unwrap();
            assert_eq!(json, format!("\"{}\"", f.name()));
            assert_eq!(f.to_string(), f.name());
        }
    }

    #[test]
    fn fault_families_are_named_as_their_lines() {
        for (line, family) in [
            (FaultLine::Outer, Family::Outer),
            (FaultLine::Inner, Family::Inner),
            (FaultLine::RollerSpin, Family::RollerSpin),
            (FaultLine::RollerBothRaces, Family::RollerBothRaces),
        ] {
            assert_eq!(line.name(), family.name());
        }
    }
}
