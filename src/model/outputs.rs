//! What a run gives besides the state: sensor channels, per-roller contact
//! diagnostics, and the ground-truth times of fault passages.

use std::f64::consts::{PI, TAU};

use super::contact::DepthRule;
use super::fault::FaultKind;
use super::variant::FaultKinematics;
use super::{pow_10_9, BearingModel, Side, MAX_ROLLERS, STATE_LEN};
use crate::speed::RAD_S_PER_RPM;

/// The channels of one bearing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BearingAcceleration {
    /// Outer ring horizontal acceleration ẍ_2, m/s².
    pub outer_x_m_per_s2: f64,
    /// Outer ring vertical acceleration ÿ_2, m/s².
    pub outer_y_m_per_s2: f64,
    /// Resonator vertical acceleration ÿ_b, m/s².
    pub resonator_y_m_per_s2: f64,
    /// Outer ring horizontal displacement x_2, m.
    pub outer_x_m: f64,
    /// Outer ring vertical displacement y_2, m.
    pub outer_y_m: f64,
}

/// Sensor channels at one instant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SensorOutputs {
    /// Right bearing (Eq. 2).
    pub right: BearingAcceleration,
    /// Left bearing (Eq. 3).
    pub left: BearingAcceleration,
    /// Shaft speed from the profile, rpm.
    pub shaft_speed_rpm: f64,
    /// Exact shaft angle φ = ∫ω dt from the profile, rad.
    pub shaft_angle_rad: f64,
}

/// Per-roller contact state of one bearing (diagnostics; not the hot loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingContacts {
    /// Number of rollers N0; entries past it are zero.
    pub count: usize,
    /// Roller angle θ_i, rad (Eq. 5).
    pub angle_rad: [f64; MAX_ROLLERS],
    /// Approach δ_i, m (Eq. 16; negative means no contact).
    pub deflection_m: [f64; MAX_ROLLERS],
    /// Fault depth c_change subtracted from roller i, m.
    pub fault_depth_m: [f64; MAX_ROLLERS],
    /// Contact load P_i, N (Eq. 7).
    pub load_n: [f64; MAX_ROLLERS],
    /// Resultant F_x, F_y on the outer ring before the cos(α ± β)
    /// projections, N (Eq. 8).
    pub force_x_n: f64,
    pub force_y_n: f64,
}

impl BearingContacts {
    /// Σ P_i, N: the scalar sum of the roller loads.
    pub fn total_load_n(&self) -> f64 {
        self.load_n[..self.count].iter().sum()
    }
    /// Rollers with δ_i > 0.
    pub fn loaded_rollers(&self) -> usize {
        self.load_n[..self.count]
            .iter()
            .filter(|&&p| p > 0.0)
            .count()
    }
}

/// Which race a fault event involves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PassageContact {
    /// A roller centre over an outer-race fault, or a roller defect at its
    /// outer-race contact (spin phase 3π/2).
    OuterRace,
    /// A roller centre over an inner-race fault, or a roller defect at its
    /// inner-race contact (spin phase π/2).
    InnerRace,
}

/// One passage of the fault centre (ground truth for the analysis).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FaultPassage {
    /// When, s.
    pub time_s: f64,
    /// Shaft angle φ then, rad.
    pub shaft_angle_rad: f64,
    /// Which roller (1-based, as in Eq. 5).
    pub roller: usize,
    /// Which race.
    pub contact: PassageContact,
}

/// Bisection stops when the bracket is this narrow, s (well below one
/// sample at 512 kHz, ~2e-6 s).
const PASSAGE_TIME_TOL_S: f64 = 1e-12;
/// Upper bound on bisection steps (a 10⁴ s span reaches 1e-12 s in ~53).
const PASSAGE_MAX_BISECTIONS: usize = 200;

impl BearingModel {
    /// Sensor channels from the state `y` and its derivative `dydt` at `t_s`
    /// (accelerations from the equations of motion, i.e. from `dydt`).
    pub fn outputs(
        &self,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &[f64; STATE_LEN],
    ) -> SensorOutputs {
        let channels = |side: Side| {
            let d = side.dofs();
            BearingAcceleration {
                outer_x_m_per_s2: dydt[d.outer_x.velocity()],
                outer_y_m_per_s2: dydt[d.outer_y.velocity()],
                resonator_y_m_per_s2: dydt[d.resonator_y.velocity()],
                outer_x_m: y[d.outer_x.position()],
                outer_y_m: y[d.outer_y.position()],
            }
        };
        let shaft = self.speed().state(t_s);
        SensorOutputs {
            right: channels(Side::Right),
            left: channels(Side::Left),
            shaft_speed_rpm: shaft.speed_rad_s / RAD_S_PER_RPM,
            shaft_angle_rad: shaft.angle_rad,
        }
    }

    /// Roller angles, approaches, fault depths and loads of `side` at (`t_s`, `y`),
    /// by the same rules as the right-hand side.
    pub fn contacts(&self, t_s: f64, y: &[f64; STATE_LEN], side: Side) -> BearingContacts {
        // The right-hand side's own shared terms, so the rules are its.
        let at = self.instant(t_s);
        let (set, rule) = (at.set, at.rule(side));
        let d = side.dofs();
        let dx = y[d.inner_x.position()] - y[d.outer_x.position()];
        let dy = y[d.inner_y.position()] - y[d.outer_y.position()];
        let mut out = BearingContacts {
            count: self.rollers.count,
            angle_rad: [0.0; MAX_ROLLERS],
            deflection_m: [0.0; MAX_ROLLERS],
            fault_depth_m: [0.0; MAX_ROLLERS],
            load_n: [0.0; MAX_ROLLERS],
            force_x_n: 0.0,
            force_y_n: 0.0,
        };
        let gamma = self.roller_set_angle_rad(&at.shaft);
        for i in 0..self.rollers.count {
            let (c, s) = self.rollers.direction(i, set.0, set.1);
            let depth = match rule {
                DepthRule::Healthy => 0.0,
                DepthRule::Race {
                    cos_centre,
                    sin_centre,
                    geometry,
                } if c * cos_centre + s * sin_centre > geometry.cos_half_arc => geometry.depth_m,
                DepthRule::Race { .. } => 0.0,
                DepthRule::FirstRoller { depth_m } if i == 0 => depth_m,
                DepthRule::FirstRoller { .. } => 0.0,
            };
            let delta = dx * c + dy * s - self.law.clearance_m - depth;
            let load = if delta > 0.0 {
                self.law.stiffness_n_per_m_10_9 * pow_10_9(delta)
            } else {
                0.0
            };
            out.angle_rad[i] = gamma + TAU * i as f64 / self.rollers.count as f64;
            out.deflection_m[i] = delta;
            out.fault_depth_m[i] = depth;
            out.load_n[i] = load;
            out.force_x_n += load * c;
            out.force_y_n += load * s;
        }
        out
    }

    /// Every passage of the fault centre in [`t_start_s`, `t_end_s`], in time
    /// order; empty for a healthy bearing.
    ///
    /// Each event is k·φ(t) = a target angle, with k and the targets fixed by
    /// the fault kind and the kinematics rule:
    /// - outer fault: cage angle ftf·φ + 2π(i−1)/N0 = θ_c;
    /// - inner fault, paper: (1 − ftf)·φ + 2π(i−1)/N0 = θ_c (fault fixed);
    /// - inner fault, physical: ftf·φ + 2π(i−1)/N0 = θ_c0 + φ (fault turning);
    /// - roller fault: roller 1's defect phase ψ0 + BSF·φ = π/2 (inner race)
    ///   or 3π/2 (outer race).
    ///
    /// t is found by bisection on the exact, monotone shaft angle, so the
    /// speed profile must not go negative inside the span.
    pub fn fault_passages(&self, t_start_s: f64, t_end_s: f64) -> Vec<FaultPassage> {
        let fault = self.fault();
        let n0 = self.rollers.count;
        let orders = self.params().geometry.orders();
        let step = TAU / n0 as f64;
        let physical = self.rules().kinematics == FaultKinematics::Physical;
        // (k, base, spacing): events at k·φ = base + n·spacing.
        let (k, base, spacing) = match fault.kind {
            FaultKind::None => return Vec::new(),
            FaultKind::Outer => (orders.ftf, fault.centre_angle_rad, step),
            FaultKind::Inner if physical => {
                (orders.inner_relative(), -fault.centre_angle_rad, step)
            }
            FaultKind::Inner => (orders.inner_relative(), fault.centre_angle_rad, step),
            FaultKind::Roller => (orders.bsf, 0.5 * PI - fault.centre_angle_rad, PI),
        };
        let label = |n: i64| -> (usize, PassageContact) {
            match fault.kind {
                FaultKind::Roller if n.rem_euclid(2) == 0 => (1, PassageContact::InnerRace),
                FaultKind::Roller => (1, PassageContact::OuterRace),
                FaultKind::Inner if physical => (
                    n.rem_euclid(n0 as i64) as usize + 1,
                    PassageContact::InnerRace,
                ),
                FaultKind::Inner => (
                    (-n).rem_euclid(n0 as i64) as usize + 1,
                    PassageContact::InnerRace,
                ),
                _ => (
                    (-n).rem_euclid(n0 as i64) as usize + 1,
                    PassageContact::OuterRace,
                ),
            }
        };
        if t_end_s.is_nan() || t_start_s.is_nan() || t_end_s <= t_start_s {
            return Vec::new();
        }
        let angle = |t: f64| self.speed().state(t).angle_rad;
        let (phi0, phi1) = (angle(t_start_s), angle(t_end_s));
        let n_first = ((k * phi0 - base) / spacing).ceil() as i64;
        let n_last = ((k * phi1 - base) / spacing).floor() as i64;
        let mut events = Vec::with_capacity((n_last - n_first + 1).max(0) as usize);
        let mut lo_start = t_start_s;
        for n in n_first..=n_last {
            let target = (base + n as f64 * spacing) / k;
            // Invariant: angle(lo) < target ≤ angle(hi).
            let (mut lo, mut hi) = (lo_start, t_end_s);
            if angle(lo) >= target {
                hi = lo;
            }
            for _ in 0..PASSAGE_MAX_BISECTIONS {
                if hi - lo <= PASSAGE_TIME_TOL_S {
                    break;
                }
                let mid = 0.5 * (lo + hi);
                if angle(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let (roller, contact) = label(n);
            events.push(FaultPassage {
                time_s: hi,
                shaft_angle_rad: angle(hi),
                roller,
                contact,
            });
            lo_start = lo;
        }
        events
    }
}
