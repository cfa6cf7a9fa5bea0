//! The model's switches: the instants a roller reaches a fault edge, where
//! its drop, and so the contact force, jumps (Eqs. 10, 12, 14). The solver
//! ends its steps on them ([`crate::solver::OdeSystem::piece`]).

use super::contact::DepthRule;
use super::{BearingModel, FaultKind};

impl BearingModel {
    /// Whether the model has fault edges: any fault.
    pub(crate) fn has_fault_edges(&self) -> bool {
        self.fault().kind != FaultKind::None && self.fault_geometry().depth_m > 0.0
    }

    /// Which rollers of the faulty bearing are over the fault at `t_s`, as a
    /// bit mask (bit i: roller i + 1 over a race fault; bit 0: roller 1's
    /// defect at a race).
    ///
    /// It takes the shaft state, the roller directions and the fault test
    /// through the very functions the right-hand side calls, with the same
    /// operations in the same order, so at every instant the mask and the
    /// contact forces agree on which side of an edge the instant lies.
    pub(crate) fn fault_edge_piece(&self, t_s: f64) -> u64 {
        let shaft = self.speed().state(t_s);
        let set = self.roller_set_direction(&shaft);
        let trig = self.shaft_trig(&shaft);
        let rule = self.depth_rule(self.fault().bearing, &shaft, trig, set);
        match rule {
            DepthRule::Healthy => 0,
            DepthRule::FirstRoller { depth_m } => u64::from(depth_m != 0.0),
            DepthRule::Race { .. } => {
                let (race, _) = rule.drops();
                (0..self.rollers.count).fold(0, |mask, i| {
                    let (c, s) = self.rollers.direction(i, set.0, set.1);
                    mask | (u64::from(race.covers(c, s)) << i)
                })
            }
        }
    }
}
