//! Rolling-element bearing geometry, in SI units.

use super::BearingError;
use crate::rule::{ensure, positive};

/// The geometry that fixes a bearing's kinematics.
///
/// All lengths in metres, angles in radians. Construct it through
/// [`Geometry::new`], which checks the physical rules.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Geometry {
    /// Number of rolling elements per row, N0 (Table 1: 17).
    pub rollers: usize,
    /// Rolling-element diameter d, m (Table 1: 26.5 mm).
    pub roller_diameter_m: f64,
    /// Pitch diameter D, m (Table 1: 156.25 mm).
    pub pitch_diameter_m: f64,
    /// Contact angle α, rad (Table 1: 10°).
    pub contact_angle_rad: f64,
}

/// Fewest rolling elements for which "the load zone" and a cage make sense;
/// the dynamic model also needs at least three to carry a load in any direction.
pub const MIN_ROLLERS: usize = 3;

impl Geometry {
    /// Checks and builds a geometry.
    ///
    /// Rules: at least [`MIN_ROLLERS`] rollers; diameters finite and positive;
    /// the roller smaller than the pitch diameter; the rollers fit around the
    /// pitch circle without overlapping; contact angle in [0°, 90°).
    pub fn new(
        rollers: usize,
        roller_diameter_m: f64,
        pitch_diameter_m: f64,
        contact_angle_rad: f64,
    ) -> Result<Self, BearingError> {
        ensure(rollers >= MIN_ROLLERS, "rollers", "must be at least 3")?;
        ensure(
            positive(roller_diameter_m),
            "roller_diameter_mm",
            "must be a positive number",
        )?;
        ensure(
            positive(pitch_diameter_m),
            "pitch_diameter_mm",
            "must be a positive number",
        )?;
        ensure(
            roller_diameter_m < pitch_diameter_m,
            "roller_diameter_mm",
            "must be smaller than pitch_diameter_mm",
        )?;
        // Neighbouring roller centres are 2·(D/2)·sin(π/N0) apart; closer than
        // one roller diameter and they would overlap.
        let spacing_m = pitch_diameter_m * (std::f64::consts::PI / rollers as f64).sin();
        ensure(
            roller_diameter_m <= spacing_m,
            "rollers",
            format_args!(
                "{rollers} rollers of {:.3} mm do not fit on a {:.3} mm pitch circle",
                roller_diameter_m * 1e3,
                pitch_diameter_m * 1e3
            ),
        )?;
        ensure(
            contact_angle_rad.is_finite()
                && (0.0..std::f64::consts::FRAC_PI_2).contains(&contact_angle_rad),
            "contact_angle_deg",
            "must be in [0, 90) degrees",
        )?;
        Ok(Self {
            rollers,
            roller_diameter_m,
            pitch_diameter_m,
            contact_angle_rad,
        })
    }

    /// The ratio (d/D)·cos α that every characteristic order depends on.
    pub fn diameter_ratio(&self) -> f64 {
        self.roller_diameter_m / self.pitch_diameter_m * self.contact_angle_rad.cos()
    }
}
