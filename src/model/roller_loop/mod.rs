//! The roller loop of the contact force (Eqs. 6, 8, 16) laid out for SIMD.
//!
//! It is the hot loop of the whole simulator: every right-hand-side call
//! runs it for both bearings. The rollers are padded to a multiple of
//! [`LANES`] and every lane is computed without a branch (contact or not,
//! over the fault or not become selects). On x86-64 with AVX2 (detected at
//! run time, [`InstructionSet`]) the lanes are one 256-bit vector
//! (`avx2.rs`); elsewhere the same operations run lane by lane. Both paths
//! do the same IEEE operations in the same order, lane accumulators
//! included, so they give bit-identical forces (tested).

use super::contact::{pow_10_9_normal, ContactLaw};
use super::MAX_ROLLERS;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;

/// Rollers evaluated side by side: one AVX-512 vector of eight f64, or two
/// AVX2 vectors of four. Every path accumulates lane l over rollers l,
/// l + 8, … and adds the lanes in the same order ([`lane_total`]), which is
/// what makes them agree bit for bit.
pub(crate) const LANES: usize = 8;

/// Extra gap given to the padding lanes, m: far beyond any deflection the
/// solver's runaway bound allows, so a padding lane never touches.
const PADDING_GAP_M: f64 = 1.0;

/// The code path the roller loop runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum InstructionSet {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2, detected at run time.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX-512F, detected at run time.
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl InstructionSet {
    /// The widest one this CPU supports.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Self::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Self::Avx2;
            }
        }
        Self::Baseline
    }
}

/// A race fault as the loop tests it: a roller at direction (c, s) drops by
/// `depth_m` when c·cos θ_c + s·sin θ_c > `cos_half_arc` (Eqs. 10, 12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RaceFault {
    pub cos_centre: f64,
    pub sin_centre: f64,
    pub cos_half_arc: f64,
    pub depth_m: f64,
}

/// Everything one bearing's force sum needs at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RollerLoad {
    pub law: ContactLaw,
    /// (cos, sin) of roller 1's angle.
    pub direction: (f64, f64),
    /// Inner-ring minus outer-ring displacement (dx, dy), m.
    pub approach_m: (f64, f64),
    /// A race fault in this bearing, if any.
    pub race: Option<RaceFault>,
    /// Drop of roller 1 by its own defect at this instant, m (Eq. 14).
    pub first_roller_depth_m: f64,
}

/// Per-roller constants of a roller set: cos and sin of the pitch offsets
/// 2π(i − 1)/N0 (Eq. 5), padded to whole [`LANES`] in fixed-size arrays so
/// the sum allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RollerSet {
    pub count: usize,
    /// `count` rounded up to a multiple of [`LANES`].
    pub(super) padded: usize,
    pub offset_cos: [f64; MAX_ROLLERS],
    pub offset_sin: [f64; MAX_ROLLERS],
    /// 0 for a roller, [`PADDING_GAP_M`] for a padding lane.
    pub(super) gap_m: [f64; MAX_ROLLERS],
    /// 1 for roller 1 (the one a roller defect is on), 0 elsewhere.
    pub(super) first: [f64; MAX_ROLLERS],
    isa: InstructionSet,
}

impl RollerSet {
    /// `count` ≤ [`MAX_ROLLERS`] (checked by parameter validation).
    pub fn new(count: usize) -> Self {
        Self::with_isa(count, InstructionSet::detect())
    }

    /// As [`Self::new`], on a chosen code path.
    pub fn with_isa(count: usize, isa: InstructionSet) -> Self {
        let count = count.min(MAX_ROLLERS);
        let padded = count.div_ceil(LANES) * LANES;
        let mut offset_cos = [0.0; MAX_ROLLERS];
        let mut offset_sin = [0.0; MAX_ROLLERS];
        let mut gap_m = [PADDING_GAP_M; MAX_ROLLERS];
        let mut first = [0.0; MAX_ROLLERS];
        first[0] = 1.0;
        for i in 0..count {
            let (s, c) = (std::f64::consts::TAU * i as f64 / count as f64).sin_cos();
            offset_cos[i] = c;
            offset_sin[i] = s;
            gap_m[i] = 0.0;
        }
        Self {
            count,
            padded,
            offset_cos,
            offset_sin,
            gap_m,
            first,
            isa,
        }
    }

    /// cos θ_i, sin θ_i of roller `i` (0-based) when roller 1 is at the angle
    /// whose cosine and sine are `cos_set`, `sin_set`.
    #[inline(always)]
    pub fn direction(&self, i: usize, cos_set: f64, sin_set: f64) -> (f64, f64) {
        let (oc, os) = (self.offset_cos[i], self.offset_sin[i]);
        (cos_set * oc - sin_set * os, sin_set * oc + cos_set * os)
    }

    /// Σ P_i (cos θ_i, sin θ_i), N, on the fastest code path.
    #[inline(always)]
    pub fn force(&self, load: &RollerLoad) -> (f64, f64) {
        match (self.isa, load.race) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx2` is only chosen when the CPU reports AVX2.
            (InstructionSet::Avx2, Some(race)) => unsafe { self.sum_avx2::<true>(load, race) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            (InstructionSet::Avx2, None) => unsafe { self.sum_avx2::<false>(load, NO_RACE) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx512` is only chosen when the CPU reports AVX-512F.
            (InstructionSet::Avx512, Some(race)) => unsafe {
                avx512::sum::<true>(self, load, race)
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            (InstructionSet::Avx512, None) => unsafe { avx512::sum::<false>(self, load, NO_RACE) },
            (InstructionSet::Baseline, Some(race)) => self.sum::<true>(load, race),
            (InstructionSet::Baseline, None) => self.sum::<false>(load, NO_RACE),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn sum_avx2<const RACE_FAULT: bool>(
        &self,
        load: &RollerLoad,
        race: RaceFault,
    ) -> (f64, f64) {
        avx2::sum::<RACE_FAULT>(self, load, race)
    }

    /// The loop itself, specialised on whether a race fault is tested.
    /// Lane l accumulates rollers l, l + LANES, …; the lanes are added in a
    /// fixed order, so the result does not depend on the code path.
    #[inline(always)]
    fn sum<const RACE_FAULT: bool>(&self, load: &RollerLoad, race: RaceFault) -> (f64, f64) {
        let (cos_set, sin_set) = load.direction;
        let (dx, dy) = load.approach_m;
        let clearance = load.law.clearance_m;
        let stiffness = load.law.stiffness_n_per_m_10_9;
        let first_depth = load.first_roller_depth_m;
        let n = self.padded;
        let mut acc_x = [0.0; LANES];
        let mut acc_y = [0.0; LANES];
        let chunks = self.offset_cos[..n]
            .chunks_exact(LANES)
            .zip(self.offset_sin[..n].chunks_exact(LANES))
            .zip(self.gap_m[..n].chunks_exact(LANES))
            .zip(self.first[..n].chunks_exact(LANES));
        for (((oc, os), gap), first) in chunks {
            for l in 0..LANES {
                let c = cos_set * oc[l] - sin_set * os[l];
                let s = sin_set * oc[l] + cos_set * os[l];
                let mut delta = dx * c + dy * s - clearance - gap[l] - first[l] * first_depth;
                if RACE_FAULT {
                    let over = c * race.cos_centre + s * race.sin_centre > race.cos_half_arc;
                    delta -= if over { race.depth_m } else { 0.0 };
                }
                // A deflection below the smallest normal f64 (2.2e-308 m)
                // carries < 1e-330 N: counted as no contact, so the power
                // only ever sees normal numbers.
                let touching = delta >= f64::MIN_POSITIVE;
                let p = stiffness * pow_10_9_normal(if touching { delta } else { 1.0 });
                let p = if touching { p } else { 0.0 };
                acc_x[l] += p * c;
                acc_y[l] += p * s;
            }
        }
        (lane_total(&acc_x), lane_total(&acc_y))
    }
}

/// A race test no roller passes (healthy bearing or roller defect).
pub(super) const NO_RACE: RaceFault = RaceFault {
    cos_centre: 0.0,
    sin_centre: 0.0,
    cos_half_arc: 2.0,
    depth_m: 0.0,
};

/// Σ of the eight lanes in a fixed order: lanes l and l + 4 first (one
/// vector add of two 4-lane halves on the SIMD paths), then by pairs.
#[inline(always)]
pub(super) fn lane_total(acc: &[f64; LANES]) -> f64 {
    let q = [
        acc[0] + acc[4],
        acc[1] + acc[5],
        acc[2] + acc[6],
        acc[3] + acc[7],
    ];
    quad_total(&q)
}

/// The last step of [`lane_total`], on the four half sums.
#[inline(always)]
pub(super) fn quad_total(q: &[f64; 4]) -> f64 {
    (q[0] + q[2]) + (q[1] + q[3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::pow_10_9;

    #[test]
    fn roller_directions_are_unit_and_evenly_spaced() {
        let set = RollerSet::new(17);
        let (s, c) = 0.3f64.sin_cos();
        for i in 0..17 {
            let (ci, si) = set.direction(i, c, s);
            let theta = 0.3 + std::f64::consts::TAU * i as f64 / 17.0;
            assert!((ci - theta.cos()).abs() < 1e-15 && (si - theta.sin()).abs() < 1e-15);
        }
    }

    /// The branchy one-roller-at-a-time sum the lane loop replaced.
    fn reference_sum(set: &RollerSet, load: &RollerLoad) -> (f64, f64) {
        let (mut fx, mut fy) = (0.0, 0.0);
        for i in 0..set.count {
            let (c, s) = set.direction(i, load.direction.0, load.direction.1);
            let mut delta = load.approach_m.0 * c + load.approach_m.1 * s - load.law.clearance_m;
            if let Some(r) = load.race {
                if c * r.cos_centre + s * r.sin_centre > r.cos_half_arc {
                    delta -= r.depth_m;
                }
            }
            if i == 0 {
                delta -= load.first_roller_depth_m;
            }
            if delta > 0.0 {
                let p = load.law.stiffness_n_per_m_10_9 * pow_10_9(delta);
                fx += p * c;
                fy += p * s;
            }
        }
        (fx, fy)
    }

    /// Loads over many roller angles, approaches and fault settings.
    fn loads() -> Vec<RollerLoad> {
        let law = ContactLaw {
            stiffness_n_per_m_10_9: 1.55e10,
            clearance_m: 2e-6,
        };
        let mut out = Vec::new();
        for k in 0..200 {
            let angle = 0.0317 * k as f64;
            let (s, c) = angle.sin_cos();
            let approach_m = (3e-6 * (1.7 * angle).cos(), -2e-5 + 1e-6 * angle.sin());
            let race = (k % 3 == 0).then_some(RaceFault {
                cos_centre: 0.0,
                sin_centre: -1.0,
                cos_half_arc: 0.99,
                depth_m: 4e-6,
            });
            out.push(RollerLoad {
                law,
                direction: (c, s),
                approach_m,
                race,
                first_roller_depth_m: if k % 3 == 1 { 5e-6 } else { 0.0 },
            });
        }
        out
    }

    /// Relative force agreement with the one-roller-at-a-time reference:
    /// the two differ only in summation order (≤ 17 terms of one sign per
    /// axis), a few ulp.
    const SUM_ORDER_REL_TOL: f64 = 1e-13;

    #[test]
    fn lane_loop_matches_the_roller_by_roller_sum() {
        for count in [3, 8, 9, 17, 64] {
            let set = RollerSet::new(count);
            for load in loads() {
                let (fx, fy) = set.force(&load);
                let (rx, ry) = reference_sum(&set, &load);
                let scale = rx.hypot(ry).max(1e-300);
                assert!(
                    (fx - rx).abs() <= SUM_ORDER_REL_TOL * scale
                        && (fy - ry).abs() <= SUM_ORDER_REL_TOL * scale,
                    "N0 = {count}: ({fx}, {fy}) vs ({rx}, {ry})"
                );
            }
        }
    }

    #[test]
    fn every_code_path_gives_the_same_bits() {
        let mut paths = vec![InstructionSet::Baseline];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                paths.push(InstructionSet::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                paths.push(InstructionSet::Avx512);
            }
        }
        for count in [3, 17, 64] {
            let baseline = RollerSet::with_isa(count, InstructionSet::Baseline);
            for &isa in &paths[1..] {
                let set = RollerSet::with_isa(count, isa);
                for load in loads() {
                    assert_eq!(
                        baseline.force(&load),
                        set.force(&load),
                        "{isa:?}, N0 = {count}"
                    );
                }
            }
        }
        println!("code paths compared: {paths:?}");
    }
}
