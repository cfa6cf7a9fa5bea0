//! The model's switches: the instants a roller reaches a fault edge, where
//! its drop, and so the contact force, jumps (Eqs. 10, 12, 14). The solver
//! ends its steps on them ([`crate::solver::OdeSystem::piece`]).

use std::f64::consts::{PI, TAU};

use super::contact::DepthRule;
use super::eom::FaultMotion;
use super::BearingModel;

/// How often the speed is read to find its maximum over an integration, Hz.
/// Between two reads a smooth profile can rise above the larger by about
/// (π·f·Δt)²/2 of its swing, under 0.05 % for a 10 Hz oscillation; the
/// solver's step keeps a 10 % margin below the bound
/// (`solver::switch::PIECE_STEP_FRACTION`).
const MAX_SPEED_SCAN_HZ: f64 = 1000.0;

impl BearingModel {
    /// Whether the model has fault edges: any fault (a validated fault has a
    /// positive depth).
    pub(crate) fn has_fault_edges(&self) -> bool {
        self.fault().family.is_some()
    }

    /// Which rollers of the faulty bearing are over the fault at `t_s`, as a
    /// bit mask (bit i: roller i + 1 over a race fault; bit 0: roller 1's
    /// defect at a race).
    ///
    /// It takes the shaft state, the roller directions and the fault test
    /// through the very functions the right-hand side calls, with the same
    /// operations in the same order, so at every instant the mask and the
    /// contact forces agree on which side of an edge the instant lies.
    ///
    /// A race test runs only for the rollers near the fault: the solver asks
    /// at every trial step, and a fault arc is narrower than the roller
    /// pitch, so the other rollers are too far off for rounding to matter.
    pub(crate) fn fault_edge_piece(&self, t_s: f64) -> u64 {
        let at = self.instant(t_s);
        let (shaft, set) = (at.shaft, at.set);
        let rule = at.rule(self.fault().bearing);
        match rule {
            DepthRule::Healthy => 0,
            DepthRule::FirstRoller { depth_m } => u64::from(depth_m != 0.0),
            DepthRule::Race { geometry, .. } => {
                let (race, _) = rule.drops();
                let n = self.rollers.count;
                let pitch_rad = TAU / n as f64;
                // Roller i sits at γ + i·pitch; the nearest to θ_c is within
                // half a pitch of it, roller nearest ± k at least k − ½
                // pitches off, so past ½·arc/pitch + ½ none can be over.
                // One more on each side absorbs the index's rounding.
                // `as` truncates: the floor of a positive number, without
                // the libm call `floor` is on baseline x86-64.
                let reach = (0.5 * geometry.arc_rad / pitch_rad + 0.5) as usize + 1;
                let test = |mask: u64, i: usize| {
                    let (c, s) = self.rollers.direction(i, set.0, set.1);
                    mask | (u64::from(race.covers(c, s)) << i)
                };
                match self.race_centre_rad(&shaft) {
                    Some(centre_rad) if 2 * reach + 1 < n => {
                        let offset = (centre_rad - self.roller_set_angle_rad(&shaft)) / pitch_rad;
                        // Rounded as `speed::trig` rounds its quadrant and
                        // wrapped in integers (`round` and f64's remainder
                        // are libm calls).
                        let rounded = (offset + 0.5f64.copysign(offset)) as i64;
                        let nearest = rounded.rem_euclid(n as i64) as usize;
                        (0..=2 * reach).fold(0, |mask, k| test(mask, (nearest + n + k - reach) % n))
                    }
                    _ => (0..n).fold(0, test),
                }
            }
        }
    }

    /// The shortest time between two fault edges at shaft speeds up to
    /// `max_speed_rad_s`, s; `None` for a healthy bearing or a shaft at
    /// rest.
    ///
    /// Every edge belongs to one passage: a roller over a race fault, or the
    /// roller defect at one of its two contact phases (π/2, 3π/2). In the
    /// angle the edge test reads, a passage is the fault's arc wide, and the
    /// gap to the same bit's next passage is the rest of the turn (for a
    /// roller defect, π less the arc); that angle turns at a fixed multiple
    /// of the shaft angle (`rate` below). A solver step no longer than this
    /// time cannot hold a whole passage, or a whole gap, between its ends,
    /// so the piece label ([`Self::fault_edge_piece`]) differs across every
    /// step that crosses an edge: the model's
    /// [`OdeSystem::shortest_piece_s`](crate::solver::OdeSystem::shortest_piece_s).
    pub fn shortest_fault_passage_s(&self, max_speed_rad_s: f64) -> Option<f64> {
        let arc_rad = self.fault_geometry.arc_rad;
        // Radians of the tested angle per shaft radian, and the shortest
        // stretch of it between two edges of the same bit.
        let (rate, stretch_rad) = match self.motion {
            FaultMotion::None => return None,
            // The roller directions turn with the cage past a fixed centre.
            FaultMotion::FixedRace { .. } => (self.roller_ratio, arc_rad.min(TAU - arc_rad)),
            // The centre turns with the shaft, the rollers with the cage.
            FaultMotion::TurningRace { .. } => {
                (1.0 - self.roller_ratio, arc_rad.min(TAU - arc_rad))
            }
            // The defect's direction, tested against two phases π apart.
            FaultMotion::RollerPosition { .. } => (self.roller_ratio, arc_rad.min(PI - arc_rad)),
            FaultMotion::RollerSpin { .. } => (self.spin_ratio, arc_rad.min(PI - arc_rad)),
        };
        let angular_rate = rate.abs() * max_speed_rad_s;
        (angular_rate > 0.0).then(|| stretch_rad / angular_rate)
    }

    /// [`Self::shortest_fault_passage_s`] at the profile's fastest speed
    /// in [`t0_s`, `t1_s`], read every 1/[`MAX_SPEED_SCAN_HZ`] and at both
    /// ends.
    pub(crate) fn shortest_fault_passage_between_s(&self, t0_s: f64, t1_s: f64) -> Option<f64> {
        self.shortest_fault_passage_s(self.top_speed_rad_s(t0_s, t1_s))
    }

    /// The profile's fastest |speed| in [`t0_s`, `t1_s`], rad/s, read every
    /// 1/[`MAX_SPEED_SCAN_HZ`] and at both ends.
    pub(crate) fn top_speed_rad_s(&self, t0_s: f64, t1_s: f64) -> f64 {
        let scans = ((t1_s - t0_s) * MAX_SPEED_SCAN_HZ).ceil().max(0.0) as usize;
        (0..=scans)
            .map(|i| (t0_s + i as f64 / MAX_SPEED_SCAN_HZ).min(t1_s))
            .map(|t_s| self.speed().state(t_s).speed_rad_s.abs())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Family;
    use crate::model::{Fault, ModelParams, Side, Variant};
    use crate::speed::{Eq25, Eq25Variant, SpeedProfile};

    /// Every roller tested: the oracle of the windowed mask.
    fn full_mask(m: &BearingModel, t_s: f64) -> u64 {
        let at = m.instant(t_s);
        let set = at.set;
        let (race, _) = at.rule(m.fault().bearing).drops();
        (0..m.rollers.count).fold(0, |mask, i| {
            let (c, s) = m.rollers.direction(i, set.0, set.1);
            mask | (u64::from(race.covers(c, s)) << i)
        })
    }

    #[test]
    fn testing_the_rollers_near_the_fault_gives_the_whole_mask() {
        for variant in Variant::BOTH {
            for kind in [Family::Outer, Family::Inner] {
                // The sweeps' smallest and largest sizes, on either bearing,
                // at the load-zone centre and at an arbitrary angle.
                for (size_m, side, angle_rad) in [
                    (2e-4, Side::Right, None),
                    (2e-3, Side::Left, Some(1.234)),
                    (1e-3, Side::Right, Some(-0.3)),
                ] {
                    let mut fault = Fault::new(kind, size_m).on(side);
                    if let Some(a) = angle_rad {
                        fault = fault.at_angle(a);
                    }
                    let m = BearingModel::new(
                        ModelParams::crh_axlebox(),
                        fault,
                        variant,
                        SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal)),
                    )
                    .expect("model");
                    let mut covered = 0;
                    // 5 µs apart (a quarter of the shortest crossing, 0.2 mm
                    // at 2000 rpm) over 2.5–4.5 s, where the speed is
                    // highest, off any grid.
                    for k in 0..400_000 {
                        let t_s = 2.5 + 5e-6 * k as f64 + 3.7e-8;
                        let mask = m.fault_edge_piece(t_s);
                        assert_eq!(mask, full_mask(&m, t_s), "{} {kind} {t_s}", variant.name());
                        covered += usize::from(mask != 0);
                    }
                    assert!(
                        covered > 0,
                        "{} {kind}: never over the fault",
                        variant.name()
                    );
                }
            }
        }
    }

    /// Scan step of the passage test, s: under 1/300 of the shortest
    /// passage it checks (0.2 mm outer fault at 2000 rpm, 19.1 µs).
    const PASSAGE_SCAN_S: f64 = 5e-8;
    /// Scan length, s: two or more passages of each fault kind at 2000 rpm
    /// (a roller passes an outer fault every 4.2 ms, a roller defect meets
    /// a race every 5.3 ms).
    const PASSAGE_SCAN_SPAN_S: f64 = 0.012;

    #[test]
    fn the_shortest_passage_is_the_shortest_stretch_between_edges_of_a_bit() {
        let speed_rpm = 2000.0;
        let speed_rad_s = speed_rpm * TAU / 60.0;
        for variant in Variant::BOTH {
            for kind in Family::ALL {
                let m = BearingModel::new(
                    ModelParams::crh_axlebox(),
                    Fault::new(kind, 2e-4),
                    variant,
                    SpeedProfile::Constant { speed_rpm },
                )
                .expect("model");
                let predicted_s = m.shortest_fault_passage_s(speed_rad_s).expect("a fault");
                // When each bit of the label last changed, and the shortest
                // stretch between two changes of one bit.
                let mut changed_s = [f64::NAN; 64];
                let mut shortest_s = f64::INFINITY;
                let mut before = m.fault_edge_piece(0.0);
                let scans = (PASSAGE_SCAN_SPAN_S / PASSAGE_SCAN_S) as usize;
                for k in 1..=scans {
                    let t_s = k as f64 * PASSAGE_SCAN_S;
                    let now = m.fault_edge_piece(t_s);
                    let mut flipped = before ^ now;
                    while flipped != 0 {
                        let bit = flipped.trailing_zeros() as usize;
                        flipped &= flipped - 1;
                        // No earlier change: NaN, which `min` ignores.
                        shortest_s = shortest_s.min(t_s - changed_s[bit]);
                        changed_s[bit] = t_s;
                    }
                    before = now;
                }
                let what = format!("{} {kind}", variant.name());
                assert!(shortest_s.is_finite(), "{what}: no whole passage seen");
                assert!(
                    (shortest_s - predicted_s).abs() <= 2.0 * PASSAGE_SCAN_S,
                    "{what}: shortest stretch {shortest_s} s, predicted {predicted_s} s"
                );
            }
        }
    }

    /// A healthy bearing has no passages, nor has a shaft at rest.
    #[test]
    fn no_passage_without_a_fault_or_without_speed() {
        let healthy = BearingModel::new(
            ModelParams::crh_axlebox(),
            Fault::healthy(),
            Variant::Paper,
            SpeedProfile::Constant { speed_rpm: 1000.0 },
        )
        .expect("model");
        assert_eq!(healthy.shortest_fault_passage_s(100.0), None);
        let faulty = BearingModel::new(
            ModelParams::crh_axlebox(),
            Fault::new(Family::Outer, 1e-3),
            Variant::Paper,
            SpeedProfile::Constant { speed_rpm: 1000.0 },
        )
        .expect("model");
        assert_eq!(faulty.shortest_fault_passage_s(0.0), None);
    }
}
