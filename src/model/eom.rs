//! The equations of motion (Eqs. 1–4 with the contact of Eqs. 5–16) as an
//! [`crate::solver::OdeSystem<24>`] (the derivative itself is in
//! `eom/derivative.rs`, its batched form in `eom/sample_batch.rs`).

mod derivative;
mod sample_batch;

pub(crate) use derivative::approach_m;

use crate::bearing::Family;
use crate::speed::{ShaftState, SpeedProfile};

use super::contact::{ContactLaw, DepthRule};
use super::fault::{FaultGeometry, ROLLER_INNER_CONTACT_RAD};
use super::roller_loop::RollerSet;
use super::variant::{FaultKinematics, LoadPath, ShaftCoupling, Unbalance};
use super::{Fault, ModelError, ModelParams, ModelRules, Side, Variant};
use crate::speed::trig::sin_cos;

/// How the fault's angular reference moves, resolved once at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FaultMotion {
    /// Healthy.
    None,
    /// Race fault at a fixed angle (outer; inner under the paper's rule).
    FixedRace { cos_centre: f64, sin_centre: f64 },
    /// Inner-race fault turning with the shaft: θ_c(t) = θ_c0 + φ(t).
    TurningRace { cos_centre0: f64, sin_centre0: f64 },
    /// Paper's roller rule: the defect direction γ + ψ0, with γ roller 1's
    /// position, tested against the contact phases π/2 and 3π/2 (Eq. 14).
    RollerPosition { cos_phase0: f64, sin_phase0: f64 },
    /// Physical roller rule: spin angle ψ = ψ0 + BSF·φ tested against both
    /// contact phases.
    RollerSpin { cos_phase0: f64, sin_phase0: f64 },
}

/// The 12-DOF shaft + two bearings + two resonators model, ready to integrate.
///
/// Construction validates everything and precomputes every constant, so
/// [`OdeSystem::rhs`] does no setup and allocates nothing.
#[derive(Debug, Clone)]
pub struct BearingModel {
    params: ModelParams,
    fault: Fault,
    pub(crate) fault_geometry: FaultGeometry,
    rules: ModelRules,
    speed: SpeedProfile,
    pub(crate) rollers: RollerSet,
    pub(crate) law: ContactLaw,
    /// Roller 1's angle is `roller_ratio`·φ (Eq. 5 with γ = k·φ).
    pub(crate) roller_ratio: f64,
    /// Roller spin per shaft radian relative to the cage (Eq. 15).
    pub(crate) spin_ratio: f64,
    pub(crate) motion: FaultMotion,
    /// cos(α − β): contact force into the inner ring (Eqs. 2–3).
    cos_inner: f64,
    /// cos(α + β): contact force into the outer ring (Eqs. 2–3).
    cos_outer: f64,
    /// m_c·e, kg·m; zero disables the unbalance term.
    unbalance_kg_m: f64,
    /// Shaft-to-inner-ring stiffness felt by the rings: K or 0 (one-way).
    ring_coupling_n_per_m: f64,
    /// Load on each inner ring (down), N: F or 0.
    inner_load_n: f64,
    /// Load on each outer ring (up), N: F·cos(α + β) or 0.
    outer_load_n: f64,
    /// Whether φ's sine and cosine are needed (exact unbalance or turning fault).
    needs_shaft_trig: bool,
    /// 1/m of the shaft, inner ring, outer ring and resonator, 1/kg: twelve
    /// divisions per call were a fifth of the RHS body's time.
    inverse_mass_per_kg: InverseMasses,
    /// Whose accelerations the per-sample derivative computes.
    sampled: SampledBearings,
}

/// The bearings whose channels an output sample needs.
///
/// The integrator always steps the whole model; this only decides how much
/// of the derivative [`OdeSystem::sample_rhs`] computes for the sink: the
/// sensor channels read only the outer rings' and resonators'
/// accelerations, so a sample need not pay for the shaft's, the inner
/// rings' or the unbalance, and a replication run that analyses one
/// right-bearing channel need not pay for the left bearing's contact forces
/// either, at every one of 3.84 M samples. The components kept are the same
/// bits as the full derivative's; every other one is NaN.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SampledBearings {
    /// The full derivative, every component: for a sink of its own that
    /// reads more than the sensor channels.
    Full,
    /// Both bearings' outer-ring x, y and resonator y accelerations (every
    /// sensor channel of Eqs. 2–4).
    #[default]
    Both,
    /// Only the right bearing's outer-ring x, y and resonator y
    /// accelerations.
    RightOnly,
}

/// Reciprocal masses, 1/kg (see [`BearingModel::rhs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct InverseMasses {
    shaft: f64,
    inner_ring: f64,
    outer_ring: f64,
    resonator: f64,
}

impl BearingModel {
    /// A model of one of the two named variants.
    pub fn new(
        params: ModelParams,
        fault: Fault,
        variant: Variant,
        speed: SpeedProfile,
    ) -> Result<Self, ModelError> {
        Self::with_rules(params, fault, variant.rules(), speed)
    }

    /// A model with any combination of the four variant rules.
    pub fn with_rules(
        params: ModelParams,
        fault: Fault,
        rules: ModelRules,
        speed: SpeedProfile,
    ) -> Result<Self, ModelError> {
        params.validate()?;
        let fault_geometry = fault.geometry(&params)?;
        let orders = params.geometry.orders();
        let alpha = params.geometry.contact_angle_rad;
        let beta = params.contact.half_cone_angle_rad;
        let (sin_c, cos_c) = fault.centre_angle_rad.sin_cos();
        let paper = rules.kinematics == FaultKinematics::Paper;
        // Eqs. 11, 13, 15 as the ratio of roller 1's angle to the shaft angle.
        let roller_ratio = match (fault.family, paper) {
            (Some(Family::Inner), true) => orders.inner_relative(),
            (Some(Family::Roller), true) => orders.bsf,
            _ => orders.ftf,
        };
        let motion = match (fault.family, paper) {
            (None, _) => FaultMotion::None,
            (Some(Family::Outer), _) | (Some(Family::Inner), true) => FaultMotion::FixedRace {
                cos_centre: cos_c,
                sin_centre: sin_c,
            },
            (Some(Family::Inner), false) => FaultMotion::TurningRace {
                cos_centre0: cos_c,
                sin_centre0: sin_c,
            },
            (Some(Family::Roller), true) => FaultMotion::RollerPosition {
                cos_phase0: cos_c,
                sin_phase0: sin_c,
            },
            (Some(Family::Roller), false) => FaultMotion::RollerSpin {
                cos_phase0: cos_c,
                sin_phase0: sin_c,
            },
        };
        let force = params.load.axle_load_n;
        let unbalance_kg_m = params.shaft.shaft_mass_kg * params.shaft.shaft_eccentricity_m;
        Ok(Self {
            rollers: RollerSet::new(params.geometry.rollers),
            law: ContactLaw {
                stiffness_n_per_m_10_9: params.contact.contact_stiffness_n_per_m_10_9,
                clearance_m: params.contact.radial_clearance_m,
            },
            roller_ratio,
            spin_ratio: orders.bsf,
            motion,
            cos_inner: (alpha - beta).cos(),
            cos_outer: (alpha + beta).cos(),
            unbalance_kg_m,
            ring_coupling_n_per_m: match rules.coupling {
                ShaftCoupling::OneWay => 0.0,
                ShaftCoupling::Reciprocal => params.shaft.shaft_stiffness_n_per_m,
            },
            inner_load_n: match rules.load_path {
                LoadPath::OuterRing => 0.0,
                LoadPath::InnerRing => force,
            },
            outer_load_n: match rules.load_path {
                LoadPath::OuterRing => force * (alpha + beta).cos(),
                LoadPath::InnerRing => 0.0,
            },
            needs_shaft_trig: (rules.unbalance == Unbalance::ExactAngle && unbalance_kg_m > 0.0)
                || matches!(motion, FaultMotion::TurningRace { .. }),
            inverse_mass_per_kg: InverseMasses {
                shaft: 1.0 / params.shaft.shaft_mass_kg,
                inner_ring: 1.0 / params.rings.inner_ring_mass_kg,
                outer_ring: 1.0 / params.rings.outer_ring_mass_kg,
                resonator: 1.0 / params.resonator.resonator_mass_kg,
            },
            sampled: SampledBearings::Both,
            params,
            fault,
            fault_geometry,
            rules,
            speed,
        })
    }

    /// Restricts the per-sample derivative to `sampled` (see
    /// [`SampledBearings`]); the integration itself is unchanged.
    pub fn with_sampled_bearings(mut self, sampled: SampledBearings) -> Self {
        self.sampled = sampled;
        self
    }

    /// Whose accelerations the per-sample derivative computes.
    pub fn sampled_bearings(&self) -> SampledBearings {
        self.sampled
    }

    /// The parameters.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }
    /// The fault.
    pub fn fault(&self) -> &Fault {
        &self.fault
    }
    /// Depth and arc of the fault ([`FaultGeometry::NONE`] when healthy).
    pub fn fault_geometry(&self) -> &FaultGeometry {
        &self.fault_geometry
    }
    /// The rules in force.
    pub fn rules(&self) -> ModelRules {
        self.rules
    }
    /// The named variant, if the rules are exactly one.
    pub fn variant(&self) -> Option<Variant> {
        self.rules.variant()
    }
    /// The speed profile.
    pub fn speed(&self) -> &SpeedProfile {
        &self.speed
    }
    /// Roller 1's angle per shaft radian, k of γ = k·φ.
    pub fn roller_ratio(&self) -> f64 {
        self.roller_ratio
    }
    /// cos(α − β) and cos(α + β): the projections of the contact force onto
    /// the inner and the outer ring (Eqs. 2–3).
    pub fn contact_projections(&self) -> (f64, f64) {
        (self.cos_inner, self.cos_outer)
    }

    /// Roller 1's angle γ = k·φ, rad.
    #[inline(always)]
    pub(crate) fn roller_set_angle_rad(&self, shaft: &ShaftState) -> f64 {
        self.roller_ratio * shaft.angle_rad
    }

    /// The depth rule of `side` at this instant. `shaft_trig` is (cos φ, sin φ)
    /// when [`Self::needs_shaft_trig`], and `set` roller 1's direction.
    #[inline(always)]
    pub(crate) fn depth_rule(
        &self,
        side: Side,
        shaft: &ShaftState,
        shaft_trig: (f64, f64),
        set: (f64, f64),
    ) -> DepthRule {
        if side != self.fault.bearing {
            return DepthRule::Healthy;
        }
        let g = self.fault_geometry;
        match self.motion {
            FaultMotion::None => DepthRule::Healthy,
            FaultMotion::FixedRace {
                cos_centre,
                sin_centre,
            } => DepthRule::Race {
                cos_centre,
                sin_centre,
                geometry: g,
            },
            FaultMotion::TurningRace {
                cos_centre0,
                sin_centre0,
            } => {
                let (c, s) = shaft_trig;
                DepthRule::Race {
                    cos_centre: cos_centre0 * c - sin_centre0 * s,
                    sin_centre: sin_centre0 * c + cos_centre0 * s,
                    geometry: g,
                }
            }
            FaultMotion::RollerPosition {
                cos_phase0,
                sin_phase0,
            } => {
                // sin(γ + ψ0): cos of the offset from π/2 (and minus that from 3π/2).
                let s = set.1 * cos_phase0 + set.0 * sin_phase0;
                roller_depth(s, &g)
            }
            FaultMotion::RollerSpin {
                cos_phase0,
                sin_phase0,
            } => {
                let (s_spin, c_spin) = sin_cos(self.spin_ratio * shaft.angle_rad);
                let s = s_spin * cos_phase0 + c_spin * sin_phase0;
                roller_depth(s, &g)
            }
        }
    }

    /// The race fault's centre θ_c at this instant, rad: fixed, or turning
    /// with the shaft; `None` for a roller defect or a healthy bearing.
    pub(crate) fn race_centre_rad(&self, shaft: &ShaftState) -> Option<f64> {
        match self.motion {
            FaultMotion::FixedRace { .. } => Some(self.fault.centre_angle_rad),
            FaultMotion::TurningRace { .. } => Some(self.fault.centre_angle_rad + shaft.angle_rad),
            FaultMotion::None
            | FaultMotion::RollerPosition { .. }
            | FaultMotion::RollerSpin { .. } => None,
        }
    }

    /// The paper's unbalance phase ω·t, rad, where the unbalance term takes
    /// it (Eq. 1 as printed, with an unbalance).
    #[inline(always)]
    pub(crate) fn unbalance_phase_rad(&self, t_s: f64, shaft: &ShaftState) -> Option<f64> {
        let paper = self.rules.unbalance == Unbalance::PaperPhase;
        (paper && self.unbalance_kg_m != 0.0).then_some(shaft.speed_rad_s * t_s)
    }

    /// Unbalance force on the shaft (x, y), N (Eq. 1), given (sin, cos) of
    /// [`Self::unbalance_phase_rad`] (read only where that is `Some`).
    #[inline(always)]
    pub(crate) fn unbalance_from(
        &self,
        shaft: &ShaftState,
        shaft_trig: (f64, f64),
        (s, c): (f64, f64),
    ) -> (f64, f64) {
        if self.unbalance_kg_m == 0.0 {
            return (0.0, 0.0);
        }
        let me = self.unbalance_kg_m;
        let w = shaft.speed_rad_s;
        match self.rules.unbalance {
            Unbalance::PaperPhase => (me * w * w * c, me * w * w * s),
            Unbalance::ExactAngle => {
                let (c, s) = shaft_trig;
                let a = shaft.accel_rad_s2;
                (me * (w * w * c + a * s), me * (w * w * s - a * c))
            }
        }
    }
}

/// Roller-defect depth when the defect direction's offset from π/2 has
/// cosine `sin_phase` (and from 3π/2 cosine −`sin_phase`), Eq. 14.
#[inline(always)]
fn roller_depth(sin_phase: f64, g: &FaultGeometry) -> DepthRule {
    debug_assert!(ROLLER_INNER_CONTACT_RAD.sin() == 1.0);
    let over = sin_phase > g.cos_half_arc || -sin_phase > g.cos_half_arc;
    DepthRule::FirstRoller {
        depth_m: if over { g.depth_m } else { 0.0 },
    }
}
