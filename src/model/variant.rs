//! The two readings of the model, and the four rules in which they differ.
//!
//! [`Variant::Paper`] is Eqs. 1–16 as published, with only plain typos
//! corrected; [`Variant::Consistent`] is the physically consistent reading of
//! `docs/paper-notes.md`. They differ in exactly four places, each a [`ModelRules`] field,
//! so a run can also mix them (e.g. to see what one change alone does).
//! `docs/model.md` lists every difference with its equation number.

/// Which reading of the paper.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// The equations as published (typos corrected, exact angle).
    #[default]
    Paper,
    /// Reciprocal coupling, load through the rollers, exact unbalance,
    /// physical fault kinematics.
    Consistent,
}

impl Variant {
    /// Both, paper first.
    pub const BOTH: [Variant; 2] = [Variant::Paper, Variant::Consistent];

    /// The rules this variant is made of.
    pub const fn rules(self) -> ModelRules {
        match self {
            Variant::Paper => ModelRules {
                coupling: ShaftCoupling::OneWay,
                load_path: LoadPath::OuterRing,
                unbalance: Unbalance::PaperPhase,
                kinematics: FaultKinematics::Paper,
            },
            Variant::Consistent => ModelRules {
                coupling: ShaftCoupling::Reciprocal,
                load_path: LoadPath::InnerRing,
                unbalance: Unbalance::ExactAngle,
                kinematics: FaultKinematics::Physical,
            },
        }
    }

    /// Name used in files and reports.
    pub const fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Consistent => "consistent",
        }
    }
}

/// The four independent choices that separate the variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct ModelRules {
    pub coupling: ShaftCoupling,
    pub load_path: LoadPath,
    pub unbalance: Unbalance,
    pub kinematics: FaultKinematics,
}

impl ModelRules {
    /// The variant these rules are, if they are exactly one.
    pub fn variant(&self) -> Option<Variant> {
        Variant::BOTH.into_iter().find(|v| v.rules() == *self)
    }
}

/// How the shaft and the inner rings are coupled (Eqs. 1–3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShaftCoupling {
    /// As printed: the shaft feels K(x_c − x_r1) but Eqs. 2–3 hold only
    /// K1·x_r1, so the rings never feel the shaft.
    OneWay,
    /// The inner rings also feel K(x_c − x_r1) (and y, and left): Newton's
    /// third law, so the springs store and return energy.
    Reciprocal,
}

/// Where the axle load F enters (Eqs. 2–3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadPath {
    /// As printed: +F·cos(α + β) on each outer ring's y equation. The outer
    /// ring is grounded by K2, so the rollers carry only ~2 % of F.
    OuterRing,
    /// −F on each inner ring's y equation (down, like the axle's weight): the
    /// load reaches ground through the rollers, the outer ring and K2. The
    /// load zone stays at θ = 3π/2.
    InnerRing,
}

/// The shaft unbalance force of Eq. 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Unbalance {
    /// As printed, phase ω(t)·t: m e ω² (cos ωt, sin ωt); the y line's
    /// second cos is read as a typo for sin.
    PaperPhase,
    /// The inertial force of the eccentric mass under variable speed, phase
    /// φ = ∫ω dt: m e (ω² cos φ + ω̇ sin φ, ω² sin φ − ω̇ cos φ).
    ExactAngle,
}

/// How rollers and faults move (Eqs. 5, 11, 13–15).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultKinematics {
    /// The paper's rules, with the exact angle: rollers at γ = k·φ with
    /// k = cage ratio (healthy, outer), ½(1 + d/D cos α) with the inner fault
    /// fixed (Eq. 13), or the roller spin ratio (Eq. 15) with Eq. 14's
    /// contact phases tested against roller 1's position γ (+ ψ0).
    Paper,
    /// Rollers always at the cage; an inner fault turns with the shaft;
    /// roller 1 spins at BSF relative to the cage and its defect meets both
    /// races once per spin.
    Physical,
}
