//! Localised faults: where they are, how wide, and the depth and angular
//! extent they give (Eqs. 10, 12, 14).
//!
//! A fault of size L0 (its width along the race) is a groove a roller drops into by
//! c = r_g − √(r_g² − (L0/2)²) (the same for all three kinds), over an arc
//! θ_ca = 2·asin(L0/2R) of the outer race (Eq. 10), 2·asin(L0/2r) of the
//! inner race (Eq. 12) or θ_rc = 2·asin(L0/2r0) of the roller, r0 = d/2
//! (Eq. 14). A roller is over the fault when cos(θ_i − θ_c) > cos(arc/2).

use std::f64::consts::{FRAC_PI_2, PI};

use super::{FaultKinematics, ModelError, ModelParams, Side};
use crate::bearing::{Family, FaultLine};

/// Angle of the load-zone centre, rad: the bottom of the bearing, θ = 3π/2,
/// for the paper's sign convention (outer ring pushed up by F, δ from Eq. 6;
/// `docs/paper-notes.md`, "Fault kinematics").
pub const LOAD_ZONE_CENTRE_RAD: f64 = 3.0 * FRAC_PI_2;

/// A fault: family, size, which bearing, and its angular position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// Where the fault is; `None` for a healthy bearing.
    pub family: Option<Family>,
    /// Fault size L0 (the groove's width along the race), m; ignored for a
    /// healthy bearing. A simulation's `fault_size_mm`.
    pub size_m: f64,
    /// Which bearing carries it.
    pub bearing: Side,
    /// Ring faults: the fault centre θ_c (inner: its angle at t = 0), rad.
    /// Roller faults: the defect's spin angle at t = 0 in the roller frame,
    /// rad (the paper's "initial angle of the fault area", 0).
    pub centre_angle_rad: f64,
}

impl Fault {
    /// A healthy bearing.
    pub fn healthy() -> Self {
        Self {
            family: None,
            size_m: 0.0,
            bearing: Side::Right,
            centre_angle_rad: LOAD_ZONE_CENTRE_RAD,
        }
    }

    /// A fault of `family` (a [`Family`], or an `Option` of one: `None` is
    /// a healthy bearing) and size `size_m` on the right bearing at the
    /// default angle: the load-zone centre for ring faults, 0 for a roller
    /// (Sec. 2.3.3).
    pub fn new(family: impl Into<Option<Family>>, size_m: f64) -> Self {
        let family = family.into();
        Self {
            family,
            size_m,
            bearing: Side::Right,
            centre_angle_rad: Self::default_centre_angle_rad(family),
        }
    }

    /// Default θ_c of each family (and of a healthy bearing).
    pub fn default_centre_angle_rad(family: Option<Family>) -> f64 {
        match family {
            Some(Family::Roller) => 0.0,
            _ => LOAD_ZONE_CENTRE_RAD,
        }
    }

    /// The same fault on the other `bearing`.
    pub fn on(self, bearing: Side) -> Self {
        Self { bearing, ..self }
    }

    /// The same fault at another centre angle.
    pub fn at_angle(self, centre_angle_rad: f64) -> Self {
        Self {
            centre_angle_rad,
            ..self
        }
    }

    /// Depth and arc of this fault in a bearing with `params`, validated:
    /// the size must be positive and smaller than the roller (L0 < d, and
    /// L0 < 2·r_g so the depth formula is real). Errors name the
    /// simulation's keys, `fault_size_mm` and `fault_angle_deg`.
    pub fn geometry(&self, params: &ModelParams) -> Result<FaultGeometry, ModelError> {
        let invalid = |field, rule: String| ModelError::InvalidFault { field, rule };
        if !self.centre_angle_rad.is_finite() {
            return Err(invalid("fault_angle_deg", "must be a finite angle".into()));
        }
        let Some(family) = self.family else {
            return Ok(FaultGeometry::NONE);
        };
        let l0 = self.size_m;
        let d = params.geometry.roller_diameter_m;
        let rg = params.rings.roller_section_radius_m;
        if !(l0.is_finite() && l0 > 0.0) {
            return Err(invalid(
                "fault_size_mm",
                format!("must be positive (got {} mm)", l0 * 1e3),
            ));
        }
        if l0 >= d || l0 >= 2.0 * rg {
            return Err(invalid(
                "fault_size_mm",
                format!(
                    "must be smaller than the roller: L0 = {} mm, d = {} mm, 2·r_g = {} mm",
                    l0 * 1e3,
                    d * 1e3,
                    2e3 * rg
                ),
            ));
        }
        // The race or roller radius the arc is measured on (Eqs. 10, 12, 14).
        let radius_m = match family {
            Family::Outer => params.rings.outer_ring_radius_m,
            Family::Inner => params.rings.inner_ring_radius_m,
            Family::Roller => 0.5 * d,
        };
        let half = 0.5 * l0;
        let arc_rad = 2.0 * (half / radius_m).asin();
        Ok(FaultGeometry {
            depth_m: fault_depth_m(l0, rg),
            arc_rad,
            cos_half_arc: (0.5 * arc_rad).cos(),
        })
    }
}

/// The line a fault of `family` shows under `kinematics`: a roller defect
/// at its spin order under the paper's rule, at 2 × BSF when it strikes
/// both races (`docs/paper-notes.md`, "Fault kinematics").
pub fn fault_line(family: Family, kinematics: FaultKinematics) -> FaultLine {
    match (family, kinematics) {
        (Family::Outer, _) => FaultLine::Outer,
        (Family::Inner, _) => FaultLine::Inner,
        (Family::Roller, FaultKinematics::Paper) => FaultLine::RollerSpin,
        (Family::Roller, FaultKinematics::Physical) => FaultLine::RollerBothRaces,
    }
}

/// Depth a roller drops into a fault of size `size_m`, m (Eqs. 10/12/14):
/// r_g − √(r_g² − (L0/2)²).
///
/// Written as (L0/2)² / (r_g + √(r_g² − (L0/2)²)), the same value without
/// the cancellation of two nearly equal terms.
pub fn fault_depth_m(size_m: f64, roller_section_radius_m: f64) -> f64 {
    let half_sq = 0.25 * size_m * size_m;
    let rg = roller_section_radius_m;
    half_sq / (rg + (rg * rg - half_sq).sqrt())
}

/// Depth and angular extent of a fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultGeometry {
    /// Drop depth c_outer / c_inner / c_roller, m.
    pub depth_m: f64,
    /// Central angle of the fault arc (θ_ca or θ_rc), rad.
    pub arc_rad: f64,
    /// cos(arc/2): a point at angular distance Δ from the centre is inside
    /// when cos Δ exceeds this.
    pub cos_half_arc: f64,
}

impl FaultGeometry {
    /// No fault: zero depth, and a threshold no cosine exceeds.
    pub const NONE: FaultGeometry = FaultGeometry {
        depth_m: 0.0,
        arc_rad: 0.0,
        cos_half_arc: 2.0,
    };

    /// Depth at angular distance `offset_rad` from the fault centre: the full
    /// depth inside the arc (cos offset > cos(arc/2), strict as in Eq. 10),
    /// else zero.
    pub fn depth_at(&self, offset_rad: f64) -> f64 {
        if offset_rad.cos() > self.cos_half_arc {
            self.depth_m
        } else {
            0.0
        }
    }
}

/// The two race contacts of a roller defect in the roller frame (Eq. 14):
/// the inner race at spin angle π/2 and the outer race at 3π/2.
pub const ROLLER_INNER_CONTACT_RAD: f64 = FRAC_PI_2;
/// See [`ROLLER_INNER_CONTACT_RAD`].
pub const ROLLER_OUTER_CONTACT_RAD: f64 = PI + FRAC_PI_2;
