//! What a run gives besides the state: sensor channels, per-roller contact
//! diagnostics, and the ground-truth times of fault passages.

use std::f64::consts::{PI, TAU};

use super::contact::{roller_load, ContactLaw};
use super::eom::approach_m;
use super::variant::FaultKinematics;
use super::{BearingModel, Side, MAX_ROLLERS, STATE_LEN};
use crate::bearing::Family;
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
    /// projections, N (Eq. 8): the right-hand side's, bit for bit (its
    /// order of summation, so not exactly Σ `load_n`·cos θ_i in roller
    /// order).
    pub force_x_n: f64,
    pub force_y_n: f64,
}

impl BearingContacts {
    /// Σ P_i, N: the scalar sum of the roller loads.
    pub fn total_load_n(&self) -> f64 {
        self.load_n[..self.count].iter().sum()
    }
    /// Rollers carrying a load (δ_i > 0).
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

    /// Roller angles, approaches, fault depths and loads of `side` at
    /// (`t_s`, `y`), and the resultant: the right-hand side's own terms
    /// ([`Self::instant`]), deflection (`SideLoad::deflection_m`) and
    /// contact law ([`ContactLaw`]), and the resultant from the roller
    /// loop itself, both bearings at once as the right-hand side calls it.
    /// So they are the forces integrated, bit for bit.
    pub fn contacts(&self, t_s: f64, y: &[f64; STATE_LEN], side: Side) -> BearingContacts {
        let at = self.instant(t_s);
        let load = roller_load(
            &self.law,
            [&at.rule_r, &at.rule_l],
            at.set,
            [approach_m(Side::Right, y), approach_m(Side::Left, y)],
        );
        let b = match side {
            Side::Right => 0,
            Side::Left => 1,
        };
        let (force_x_n, force_y_n) = self.rollers.forces(&load)[b];
        let mut out = BearingContacts {
            count: self.rollers.count,
            angle_rad: [0.0; MAX_ROLLERS],
            deflection_m: [0.0; MAX_ROLLERS],
            fault_depth_m: [0.0; MAX_ROLLERS],
            load_n: [0.0; MAX_ROLLERS],
            force_x_n,
            force_y_n,
        };
        let (set, bearing) = (&self.rollers, &load.sides[b]);
        let gamma = self.roller_set_angle_rad(&at.shaft);
        for i in 0..set.count {
            let (c, s) = set.direction(i, at.set.0, at.set.1);
            let (own, race) = bearing.drops_m(c, s, set.first[i]);
            let delta = bearing.deflection_m(&self.law, c, s, set.gap_m[i], set.first[i]);
            out.angle_rad[i] = gamma + TAU * i as f64 / set.count as f64;
            out.deflection_m[i] = delta;
            out.fault_depth_m[i] = own + race;
            if ContactLaw::touches(delta) {
                out.load_n[i] = self.law.touching_load_n(delta);
            }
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
        let (k, base, spacing) = match fault.family {
            None => return Vec::new(),
            Some(Family::Outer) => (orders.ftf, fault.centre_angle_rad, step),
            Some(Family::Inner) if physical => {
                (orders.inner_relative(), -fault.centre_angle_rad, step)
            }
            Some(Family::Inner) => (orders.inner_relative(), fault.centre_angle_rad, step),
            Some(Family::Roller) => (orders.bsf, 0.5 * PI - fault.centre_angle_rad, PI),
        };
        let label = |n: i64| -> (usize, PassageContact) {
            match fault.family {
                Some(Family::Roller) if n.rem_euclid(2) == 0 => (1, PassageContact::InnerRace),
                Some(Family::Roller) => (1, PassageContact::OuterRace),
                Some(Family::Inner) if physical => (
                    n.rem_euclid(n0 as i64) as usize + 1,
                    PassageContact::InnerRace,
                ),
                Some(Family::Inner) => (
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
