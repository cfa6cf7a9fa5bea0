//! The model's switches: the instants a roller reaches a fault edge, where
//! its drop, and so the contact force, jumps (Eqs. 10, 12, 14). The solver
//! ends its steps on them ([`crate::solver::OdeSystem::piece`]).

use std::f64::consts::TAU;

use super::contact::DepthRule;
use super::{BearingModel, FaultKind};

impl BearingModel {
    /// Whether the model has fault edges: any fault (a validated fault has a
    /// positive depth).
    pub(crate) fn has_fault_edges(&self) -> bool {
        self.fault().kind != FaultKind::None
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
}

#[cfg(test)]
mod tests {
    use super::*;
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
            for kind in [FaultKind::Outer, FaultKind::Inner] {
                // The sweeps' smallest and largest widths, on either bearing,
                // at the load-zone centre and at an arbitrary angle.
                for (width_m, side, angle_rad) in [
                    (2e-4, Side::Right, None),
                    (2e-3, Side::Left, Some(1.234)),
                    (1e-3, Side::Right, Some(-0.3)),
                ] {
                    let mut fault = Fault::new(kind, width_m).on(side);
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
                        assert_eq!(mask, full_mask(&m, t_s), "{variant:?} {kind:?} {t_s}");
                        covered += usize::from(mask != 0);
                    }
                    assert!(covered > 0, "{variant:?} {kind:?}: never over the fault");
                }
            }
        }
    }
}
