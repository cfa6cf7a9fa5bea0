//! The roller loop across output samples: one lane per sample time,
//! [`BATCH`] samples at once, for the derivatives the sink reads between
//! step ends.
//!
//! The single-instant loop (`mod.rs`) runs its lanes across rollers and
//! packs the touching ones. Across samples of one batch, a few
//! microseconds apart, the cage has turned by ~10⁻³ rad, so nearly always
//! every roller touches at all the samples or at none: then each touching
//! roller is one vector of loads, and the scalar work of a call (the
//! profile, the roller directions, the ring equations) is shared out over
//! eight samples.
//!
//! The batch must give the bits of the single-instant loop at each sample.
//! That loop sums packed entry k into lane k mod 8 of its bearing's
//! accumulator, in order, then adds the lanes in [`lane_total`]'s order;
//! when the touching rollers are the same at every sample, entry k is the
//! same roller at every sample, so the batch can keep the eight
//! accumulators of each sample and add each roller's load to accumulator
//! k mod 8, in the same order. When they differ (a roller starting or
//! ending contact, or crossing a fault edge, inside the batch), the batch
//! declines, and the caller evaluates those samples one at a time.
//!
//! The code is lane-wise loops on arrays, which the compiler turns into
//! vector instructions of the code path it is compiled for; element-wise
//! IEEE operations give the same bits on every path.

use super::{lane_total, RaceFault, RollerSet, SideLoad, LANES};
use crate::model::contact::{pow_10_9_normal, ContactLaw};
use crate::solver::SAMPLE_BATCH;

/// Samples per batch.
pub(crate) const BATCH: usize = SAMPLE_BATCH;

/// One bearing's share of a batch, lane l being sample l.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BatchSide {
    /// Inner-ring minus outer-ring displacement, x then y, m.
    pub approach_m: [[f64; BATCH]; 2],
    /// The race fault at each sample ([`super::NO_RACE`] if none), field by
    /// field, so that a field of all samples is one vector load.
    pub race: BatchRace,
    /// Drop of roller 1 by its own defect at each sample, m (Eq. 14).
    pub first_roller_depth_m: [f64; BATCH],
}

impl BatchSide {
    /// Lane `l` as the single-instant loop's input.
    #[inline(always)]
    fn lane(&self, l: usize) -> SideLoad {
        SideLoad {
            approach_m: (self.approach_m[0][l], self.approach_m[1][l]),
            race: RaceFault {
                cos_centre: self.race.cos_centre[l],
                sin_centre: self.race.sin_centre[l],
                cos_half_arc: self.race.cos_half_arc[l],
                depth_m: self.race.depth_m[l],
            },
            first_roller_depth_m: self.first_roller_depth_m[l],
        }
    }
}

/// [`RaceFault`]'s fields at each sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BatchRace {
    pub cos_centre: [f64; BATCH],
    pub sin_centre: [f64; BATCH],
    pub cos_half_arc: [f64; BATCH],
    pub depth_m: [f64; BATCH],
}

impl BatchRace {
    /// Sets lane `l` to `race`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, race: RaceFault) {
        self.cos_centre[l] = race.cos_centre;
        self.sin_centre[l] = race.sin_centre;
        self.cos_half_arc[l] = race.cos_half_arc;
        self.depth_m[l] = race.depth_m;
    }
}

/// Everything `S` bearings' force sums need at a batch of instants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BatchLoad<const S: usize> {
    pub law: ContactLaw,
    /// cos, then sin, of roller 1's angle at each sample.
    pub direction: [[f64; BATCH]; 2],
    pub sides: [BatchSide; S],
}

/// Σ P_i cos θ_i and Σ P_i sin θ_i of one bearing at each sample, N.
pub(crate) type BatchForce = [[f64; BATCH]; 2];

impl RollerSet {
    /// The contact forces of each bearing at every sample of the batch, the
    /// same bits as [`RollerSet::forces`] sample by sample; `None` when the
    /// rollers in contact are not the same at every sample.
    #[inline(always)]
    pub(crate) fn batch_forces<const S: usize>(
        &self,
        load: &BatchLoad<S>,
    ) -> Option<[BatchForce; S]> {
        let [cos_set, sin_set] = &load.direction;
        let stiffness = load.law.stiffness_n_per_m_10_9;
        let mut out = [[[0.0; BATCH]; 2]; S];
        // Index of the next packed entry, both bearings in turn.
        let mut entry = 0;
        for (side, out) in load.sides.iter().zip(out.iter_mut()) {
            let mut acc = [[[0.0; BATCH]; 2]; LANES];
            // Touching rollers wait in pairs, and a pair's powers run as one
            // loop of 2·BATCH lanes: the power is a long chain of dependent
            // multiplies, and the compiler interleaves the vectors of one
            // loop, so four chains keep the multipliers busy where two left
            // them waiting. Roller r of the pair is lanes r·BATCH.. .
            let mut held = Held::default();
            let mut count_held = 0;
            for i in 0..self.count {
                let at = count_held * BATCH;
                let mut touching = 0;
                for l in 0..BATCH {
                    let (c, s) = self.direction(i, cos_set[l], sin_set[l]);
                    let delta =
                        side.lane(l)
                            .deflection_m(&load.law, c, s, self.gap_m[i], self.first[i]);
                    (held.delta[at + l], held.cos[at + l], held.sin[at + l]) = (delta, c, s);
                    touching += usize::from(ContactLaw::touches(delta));
                }
                if touching == 0 {
                    continue;
                }
                if touching != BATCH {
                    return None;
                }
                count_held += 1;
                if count_held == 2 {
                    held.add_loads::<2>(stiffness, &mut acc, &mut entry);
                    count_held = 0;
                }
            }
            if count_held == 1 {
                held.add_loads::<1>(stiffness, &mut acc, &mut entry);
            }
            for (axis, out) in out.iter_mut().enumerate() {
                for (l, out) in out.iter_mut().enumerate() {
                    let mut lanes = [0.0; LANES];
                    for (lane, acc) in lanes.iter_mut().zip(&acc) {
                        *lane = acc[axis][l];
                    }
                    *out = lane_total(&lanes);
                }
            }
        }
        Some(out)
    }
}

/// Deflection, cos and sin of up to two touching rollers at every sample
/// of a batch, roller r in lanes r·[`BATCH`]...
#[derive(Default)]
struct Held {
    delta: [f64; 2 * BATCH],
    cos: [f64; 2 * BATCH],
    sin: [f64; 2 * BATCH],
}

impl Held {
    /// Adds the loads of the first `R` (1 or 2) held rollers into the
    /// accumulators, the next packed entries from `entry` on: entry k into
    /// accumulator k mod [`LANES`], in order, as the single-instant loop.
    #[inline(always)]
    fn add_loads<const R: usize>(
        &self,
        stiffness: f64,
        acc: &mut [[[f64; BATCH]; 2]; LANES],
        entry: &mut usize,
    ) {
        const { assert!(R >= 1 && R <= 2) };
        let mut power = [0.0; 2 * BATCH];
        for (p, &d) in power.iter_mut().zip(&self.delta).take(R * BATCH) {
            *p = pow_10_9_normal(d);
        }
        for r in 0..R {
            let [acc_x, acc_y] = &mut acc[*entry % LANES];
            *entry += 1;
            for l in 0..BATCH {
                let k = r * BATCH + l;
                let p = stiffness * power[k];
                acc_x[l] += p * self.cos[k];
                acc_y[l] += p * self.sin[k];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::loads;
    use super::super::RollerLoad;
    use super::*;
    use crate::solver::CodePath;

    /// Eight consecutive loads of `loads` as one batch, every angle and
    /// approach moved on by `spread` of the gap between two loads.
    fn batch(loads: &[RollerLoad<2>], spread: f64) -> (BatchLoad<2>, [RollerLoad<2>; BATCH]) {
        let mut lanes = [loads[0]; BATCH];
        let first = loads[0];
        for (l, lane) in lanes.iter_mut().enumerate() {
            let next = loads[1 + l];
            let mix = |a: f64, b: f64| a + spread * (b - a);
            lane.direction = (
                mix(first.direction.0, next.direction.0),
                mix(first.direction.1, next.direction.1),
            );
            for b in 0..2 {
                let (a, n) = (first.sides[b].approach_m, next.sides[b].approach_m);
                lane.sides[b].approach_m = (mix(a.0, n.0), mix(a.1, n.1));
            }
        }
        let side = |b: usize| {
            let mut out = BatchSide {
                approach_m: [[0.0; BATCH]; 2],
                race: BatchRace {
                    cos_centre: [0.0; BATCH],
                    sin_centre: [0.0; BATCH],
                    cos_half_arc: [0.0; BATCH],
                    depth_m: [0.0; BATCH],
                },
                first_roller_depth_m: [0.0; BATCH],
            };
            for (l, lane) in lanes.iter().enumerate() {
                let s = lane.sides[b];
                (out.approach_m[0][l], out.approach_m[1][l]) = s.approach_m;
                out.race.set(l, s.race);
                out.first_roller_depth_m[l] = s.first_roller_depth_m;
            }
            out
        };
        let mut direction = [[0.0; BATCH]; 2];
        for (l, lane) in lanes.iter().enumerate() {
            (direction[0][l], direction[1][l]) = lane.direction;
        }
        let load = BatchLoad {
            law: first.law,
            direction,
            sides: [side(0), side(1)],
        };
        (load, lanes)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn on_avx2(set: &RollerSet, load: &BatchLoad<2>) -> Option<[BatchForce; 2]> {
        set.batch_forces(load)
    }

    /// The batch, compiled for `path`.
    fn forces(set: &RollerSet, path: CodePath, load: &BatchLoad<2>) -> Option<[BatchForce; 2]> {
        match path {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: a `CodePath::Avx2` exists only on a CPU with AVX2.
            CodePath::Avx2(_) => unsafe { on_avx2(set, load) },
            CodePath::Portable => set.batch_forces(load),
        }
    }

    #[test]
    fn a_batch_gives_each_samples_own_bits_or_declines() {
        let paths = CodePath::available();
        let loads = loads();
        // 64 rollers put up to ~40 contacts in a bearing, several per lane
        // of the accumulators, where the order of the sums shows.
        for count in [3, 17, 64] {
            let set = RollerSet::with_path(count, CodePath::Portable);
            let (mut taken, mut declined) = (0, 0);
            for start in 0..loads.len() - BATCH - 1 {
                // Close samples (the sample loop's) and spread ones, whose
                // rollers in contact differ.
                for spread in [1e-3, 1.0] {
                    let (load, lanes) = batch(&loads[start..], spread);
                    let found = forces(&set, CodePath::Portable, &load);
                    for &path in &paths[1..] {
                        let name = path.name();
                        assert_eq!(forces(&set, path, &load), found, "{name}, N0 = {count}");
                    }
                    let Some(found) = found else {
                        declined += 1;
                        continue;
                    };
                    taken += 1;
                    for (l, lane) in lanes.iter().enumerate() {
                        let one = set.forces(lane);
                        for b in 0..2 {
                            let got = (found[b][0][l].to_bits(), found[b][1][l].to_bits());
                            let want = (one[b].0.to_bits(), one[b].1.to_bits());
                            assert_eq!(
                                got, want,
                                "N0 = {count}, start {start}, lane {l}, bearing {b}"
                            );
                        }
                    }
                }
            }
            assert!(
                taken > 0 && declined > 0,
                "N0 = {count}: {taken} taken, {declined} declined"
            );
        }
    }
}
