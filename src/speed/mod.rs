//! Shaft speed profiles: speed, acceleration and the exact shaft angle at any
//! time.
//!
//! The paper advances the roller angle by an Euler rule over solver steps
//! ("angle iteration", Sec. 2.3); here every profile integrates its own speed
//! in closed form, so the angle never depends on the integrator's step.

mod eq25;
mod error;
mod polynomial;
mod sinusoid;
mod spec;
mod tabulated;
pub(crate) mod trig;

pub use eq25::{Eq25, Eq25Variant};
pub use error::SpeedError;
pub use polynomial::{BelowZero, Polynomial};
pub use sinusoid::Sinusoid;
pub use spec::SpeedSpec;
pub use tabulated::Tabulated;

/// rad/s per rev/min.
pub const RAD_S_PER_RPM: f64 = std::f64::consts::TAU / 60.0;

/// Shaft kinematics at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftState {
    /// Shaft angular speed ω0, rad/s.
    pub speed_rad_s: f64,
    /// Shaft angular acceleration dω0/dt, rad/s².
    pub accel_rad_s2: f64,
    /// Shaft angle φ = ∫₀ᵗ ω0 dτ, rad (zero at t = 0).
    pub angle_rad: f64,
}

impl ShaftState {
    /// From (rpm, rpm/s, ∫ rpm dt in rpm·s), the profiles' own units.
    #[inline(always)]
    fn from_rpm((rpm, rpm_per_s, rpm_s): (f64, f64, f64)) -> Self {
        Self {
            speed_rad_s: rpm * RAD_S_PER_RPM,
            accel_rad_s2: rpm_per_s * RAD_S_PER_RPM,
            // rpm·s is revolutions·60; the factor is the same.
            angle_rad: rpm_s * RAD_S_PER_RPM,
        }
    }
}

/// A speed profile the simulator and the analysis can evaluate anywhere.
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedProfile {
    /// Constant speed, rpm.
    Constant { speed_rpm: f64 },
    /// The paper's Eq. 25 (rpm), literal or continuous.
    Eq25(Eq25),
    /// Polynomial in t (rpm, t in s), e.g. the quartics of Sec. 4.2.
    Polynomial(Polynomial),
    /// Monotone cubic through tabulated `time_s,speed_rpm`.
    Tabulated(Tabulated),
    /// Sinusoidal oscillation about a mean.
    Sinusoid(Sinusoid),
}

impl SpeedProfile {
    /// Speed, acceleration and angle at `t_s` (seconds from the start).
    #[inline]
    pub fn state(&self, t_s: f64) -> ShaftState {
        ShaftState::from_rpm(match self {
            SpeedProfile::Constant { speed_rpm } => (*speed_rpm, 0.0, speed_rpm * t_s),
            SpeedProfile::Eq25(p) => p.eval(t_s),
            SpeedProfile::Polynomial(p) => p.eval(t_s),
            SpeedProfile::Tabulated(p) => p.eval(t_s),
            SpeedProfile::Sinusoid(p) => p.eval(t_s),
        })
    }

    /// [`Self::state`] at `L` times, the same bits lane by lane (Eq. 25's
    /// sines taken across the lanes).
    #[inline(always)]
    pub fn states<const L: usize>(&self, t_s: &[f64; L]) -> [ShaftState; L] {
        let mut out = [ShaftState::from_rpm((0.0, 0.0, 0.0)); L];
        // Loops, not `map`: a closure is compiled without the caller's
        // target features.
        match self {
            SpeedProfile::Eq25(p) => {
                let rpm = p.eval_lanes(t_s);
                for l in 0..L {
                    out[l] = ShaftState::from_rpm(rpm[l]);
                }
            }
            _ => {
                for l in 0..L {
                    out[l] = self.state(t_s[l]);
                }
            }
        }
        out
    }

    /// Shaft speed at `t_s`, rpm.
    pub fn speed_rpm(&self, t_s: f64) -> f64 {
        self.state(t_s).speed_rad_s / RAD_S_PER_RPM
    }

    /// Revolutions turned between 0 and `t_s`.
    pub fn revolutions(&self, t_s: f64) -> f64 {
        self.state(t_s).angle_rad / std::f64::consts::TAU
    }
}

#[cfg(test)]
mod tests;

/// Bisection halvings for [`SpeedProfile::time_at_angle`]: 60 take any
/// bracket of a record's length below f64 time resolution.
const ANGLE_INVERSION_HALVINGS: usize = 60;

impl SpeedProfile {
    /// The first time in `[t_from_s, t_to_s]` at which the shaft angle reaches
    /// `angle_rad`, or `None` if it does not within the span.
    ///
    /// The angle is non-decreasing (speeds are never negative), so bisection
    /// always converges; where the shaft stands still the earliest time is
    /// returned.
    pub fn time_at_angle(&self, angle_rad: f64, t_from_s: f64, t_to_s: f64) -> Option<f64> {
        let (mut lo, mut hi) = (t_from_s, t_to_s);
        if self.state(hi).angle_rad < angle_rad {
            return None;
        }
        if self.state(lo).angle_rad >= angle_rad {
            return Some(lo);
        }
        for _ in 0..ANGLE_INVERSION_HALVINGS {
            let mid = 0.5 * (lo + hi);
            if self.state(mid).angle_rad < angle_rad {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(hi)
    }
}
