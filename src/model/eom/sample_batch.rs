//! The sink's derivatives at a batch of output samples
//! ([`crate::solver::OdeSystem::sample_rhs_batch`]).

use crate::solver::SampleBatch;
use crate::speed::trig::sin_cos_lanes;

use super::super::roller_loop::{BatchForce, BatchLoad, BatchRace, BatchSide, BATCH, NO_RACE};
use super::derivative::{approach_m, Instant, Part};
use super::BearingModel;
use crate::model::{Side, STATE_LEN};
use crate::solver::CodePath;

impl BearingModel {
    /// Derivative `part` at every sample of `batch`: the same bits as
    /// [`Self::derivative`] sample by sample. The contact forces come from
    /// the roller loop across samples when the rollers in contact are the
    /// same at all of them, else sample by sample (on `path`).
    #[inline(always)]
    pub(super) fn derivative_batch(
        &self,
        path: CodePath,
        part: Part,
        batch: &mut SampleBatch<STATE_LEN>,
    ) {
        let at = self.batch_instants(&batch.t_s);
        let forces = match part {
            Part::Full | Part::BothSample => {
                let load = self.batch_load(&at, batch, [Side::Right, Side::Left]);
                self.rollers.batch_forces(&load)
            }
            Part::RightSample => {
                let load = self.batch_load(&at, batch, [Side::Right]);
                // Not `Option::map`: its closure would be compiled without
                // the caller's target features.
                #[allow(clippy::manual_map)]
                match self.rollers.batch_forces(&load) {
                    Some([right]) => Some([right, [[f64::NAN; BATCH]; 2]]),
                    None => None,
                }
            }
        };
        let Some([right, left]) = forces else {
            for i in 0..batch.len {
                self.derivative(path, part, batch.t_s[i], &batch.y[i], &mut batch.dydt[i]);
            }
            return;
        };
        let unbalance = match part {
            Part::Full => self.batch_unbalance(&batch.t_s, &at),
            Part::BothSample | Part::RightSample => [(0.0, 0.0); BATCH],
        };
        let samples = batch.y.iter().zip(&mut batch.dydt).zip(unbalance);
        for (i, ((y, dydt), unbalance_n)) in samples.enumerate().take(batch.len) {
            match part {
                Part::Full => {
                    self.assemble_full(y, [lane(&right, i), lane(&left, i)], unbalance_n, dydt)
                }
                Part::BothSample => self.assemble_sampled(
                    [Side::Right, Side::Left],
                    y,
                    [lane(&right, i), lane(&left, i)],
                    dydt,
                ),
                Part::RightSample => {
                    self.assemble_sampled([Side::Right], y, [lane(&right, i)], dydt)
                }
            }
        }
    }

    /// [`Self::instant`] at each of `t_s`, the roller set's and the shaft's
    /// sines and cosines across the samples. (Entries past a batch's `len`
    /// are its padding: copies of the last.)
    #[inline(always)]
    fn batch_instants(&self, t_s: &[f64; BATCH]) -> [Instant; BATCH] {
        let shaft = self.speed.states(t_s);
        let mut set_rad = [0.0; BATCH];
        let mut shaft_rad = [0.0; BATCH];
        for l in 0..BATCH {
            set_rad[l] = self.roller_set_angle_rad(&shaft[l]);
            shaft_rad[l] = shaft[l].angle_rad;
        }
        let (set_sin, set_cos) = sin_cos_lanes(&set_rad);
        let (shaft_sin, shaft_cos) = if self.needs_shaft_trig {
            sin_cos_lanes(&shaft_rad)
        } else {
            ([0.0; BATCH], [0.0; BATCH])
        };
        // Loops, not closures: a closure is compiled without the caller's
        // target features.
        let mut at = [self.instant_from(
            shaft[0],
            (set_cos[0], set_sin[0]),
            (shaft_cos[0], shaft_sin[0]),
        ); BATCH];
        for l in 1..BATCH {
            at[l] = self.instant_from(
                shaft[l],
                (set_cos[l], set_sin[l]),
                (shaft_cos[l], shaft_sin[l]),
            );
        }
        at
    }

    /// [`BearingModel::unbalance_from`] at each instant, the paper's phase
    /// sines across the samples.
    #[inline(always)]
    fn batch_unbalance(&self, t_s: &[f64; BATCH], at: &[Instant; BATCH]) -> [(f64, f64); BATCH] {
        let mut phase_rad = [0.0; BATCH];
        let mut any = false;
        for l in 0..BATCH {
            if let Some(phase) = self.unbalance_phase_rad(t_s[l], &at[l].shaft) {
                phase_rad[l] = phase;
                any = true;
            }
        }
        let (sin, cos) = if any {
            sin_cos_lanes(&phase_rad)
        } else {
            ([0.0; BATCH], [0.0; BATCH])
        };
        let mut out = [(0.0, 0.0); BATCH];
        for l in 0..BATCH {
            out[l] = self.unbalance_from(&at[l].shaft, at[l].trig, (sin[l], cos[l]));
        }
        out
    }

    /// The roller loop's input for `sides` at the batch's instants `at`.
    #[inline(always)]
    fn batch_load<const S: usize>(
        &self,
        at: &[Instant; BATCH],
        batch: &SampleBatch<STATE_LEN>,
        sides: [Side; S],
    ) -> BatchLoad<S> {
        let empty = BatchSide {
            approach_m: [[0.0; BATCH]; 2],
            race: BatchRace {
                cos_centre: [NO_RACE.cos_centre; BATCH],
                sin_centre: [NO_RACE.sin_centre; BATCH],
                cos_half_arc: [NO_RACE.cos_half_arc; BATCH],
                depth_m: [NO_RACE.depth_m; BATCH],
            },
            first_roller_depth_m: [0.0; BATCH],
        };
        let mut load = BatchLoad {
            law: self.law,
            direction: [[0.0; BATCH]; 2],
            sides: [empty; S],
        };
        for (l, at) in at.iter().enumerate() {
            load.direction[0][l] = at.set.0;
            load.direction[1][l] = at.set.1;
            for (side, &which) in load.sides.iter_mut().zip(&sides) {
                let (race, first_roller_depth_m) = at.rule(which).drops();
                let (dx, dy) = approach_m(which, &batch.y[l]);
                side.approach_m[0][l] = dx;
                side.approach_m[1][l] = dy;
                side.race.set(l, race);
                side.first_roller_depth_m[l] = first_roller_depth_m;
            }
        }
        load
    }
}

/// Sample `i`'s force of one bearing.
#[inline(always)]
fn lane(force: &BatchForce, i: usize) -> (f64, f64) {
    (force[0][i], force[1][i])
}
