//! The roller loop of the contact force (Eqs. 6, 8, 16) laid out for SIMD.
//!
//! It is the hot loop of the whole simulator: every right-hand-side call
//! runs it for both bearings at once. It works in two passes:
//!
//! 1. **Deflections.** For each bearing in turn, every roller's approach
//!    δ_i (Eq. 16, fault drops included) is computed without a branch,
//!    eight rollers at a time (the set is padded to whole [`LANES`]; a
//!    padding lane never touches). The rollers that touch (δ_i ≥ the
//!    smallest normal f64) are packed, in roller order, bearing after
//!    bearing, into one list.
//! 2. **Loads.** The power law P = K_t·δ^(10/9) runs over the packed list
//!    only, eight entries at a time, and each load goes into its bearing's
//!    sum.
//!
//! About half of a bearing's rollers are in the load zone (8 or 9 of the
//! paper's 17), so packing both bearings' contacts before the power, its
//! costly part, takes three vectors of eight instead of the five or six
//! that the rollers' chunks straddle.
//!
//! On a CPU with AVX2 ([`CodePath`]) the passes use 256-bit vectors
//! (`avx2.rs`, written with `pulp`'s safe vector operations); elsewhere
//! the same operations run lane by lane
//! ([`RollerSet::forces_portable`], the reference every fast path is
//! tested against). Every path does the same IEEE operations in the same
//! order: packed entry k goes to lane k mod 8 of its bearing's
//! accumulator, and the lanes are added in a fixed order ([`lane_total`]).
//! So all paths give the same bits (tested).

use std::mem::MaybeUninit;

use super::contact::ContactLaw;
use super::MAX_ROLLERS;
use crate::solver::CodePath;

pub(crate) use batch::{BatchForce, BatchLoad, BatchRace, BatchSide, BATCH};

#[cfg(target_arch = "x86_64")]
mod avx2;
mod batch;
#[cfg(test)]
mod tests;

/// Rollers (and packed contacts) evaluated side by side: two AVX2 vectors
/// of four f64.
pub(crate) const LANES: usize = 8;

/// Bearings one call handles at most (the model has two).
pub(crate) const MAX_SIDES: usize = 2;

/// Length of each packed list: every roller of both bearings, plus one
/// vector of slack, because entries are written a whole vector at a time.
const PACK_LEN: usize = MAX_SIDES * MAX_ROLLERS + LANES;

/// Extra gap given to the padding lanes, m: far beyond any deflection the
/// solver's runaway bound allows, so a padding lane never touches.
const PADDING_GAP_M: f64 = 1.0;

/// A race fault as the loop tests it: a roller at direction (c, s) drops by
/// `depth_m` when c·cos θ_c + s·sin θ_c > `cos_half_arc` (Eqs. 10, 12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RaceFault {
    pub cos_centre: f64,
    pub sin_centre: f64,
    pub cos_half_arc: f64,
    pub depth_m: f64,
}

/// A race test no roller passes (healthy bearing or roller defect): the
/// projection of a unit direction never exceeds 2.
pub(crate) const NO_RACE: RaceFault = RaceFault {
    cos_centre: 0.0,
    sin_centre: 0.0,
    cos_half_arc: 2.0,
    depth_m: 0.0,
};

impl RaceFault {
    /// Whether a roller at direction (c, s) is over the fault: the one copy
    /// of the test that the deflections and the solver's fault-edge
    /// location ([`crate::solver::OdeSystem::piece`]) share, so both put
    /// every instant on the same side of an edge.
    #[inline(always)]
    pub fn covers(&self, c: f64, s: f64) -> bool {
        c * self.cos_centre + s * self.sin_centre > self.cos_half_arc
    }
}

/// One bearing's share of a force evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SideLoad {
    /// Inner-ring minus outer-ring displacement (dx, dy), m.
    pub approach_m: (f64, f64),
    /// The race fault of this bearing ([`NO_RACE`] if none).
    pub race: RaceFault,
    /// Drop of roller 1 by its own defect at this instant, m (Eq. 14).
    pub first_roller_depth_m: f64,
}

impl SideLoad {
    /// The two fault drops of a roller at direction (c, s), m (c_change of
    /// Eq. 16): its own defect's (`first` is 1 for roller 1, else 0) and
    /// the race fault's. At most one is non-zero (a bearing has one fault).
    #[inline(always)]
    pub fn drops_m(&self, c: f64, s: f64, first: f64) -> (f64, f64) {
        let own = first * self.first_roller_depth_m;
        let race = if self.race.covers(c, s) {
            self.race.depth_m
        } else {
            0.0
        };
        (own, race)
    }

    /// Approach δ of a roller at direction (c, s), m (Eq. 16), in the
    /// operation order every path uses: projection, clearance, padding
    /// gap (`gap`, zero for a roller), roller-1 defect, then the race
    /// fault.
    #[inline(always)]
    pub fn deflection_m(&self, law: &ContactLaw, c: f64, s: f64, gap: f64, first: f64) -> f64 {
        let (dx, dy) = self.approach_m;
        let (own, race) = self.drops_m(c, s, first);
        let mut delta = dx * c + dy * s - law.clearance_m - gap - own;
        delta -= race;
        delta
    }
}

/// Everything `S` bearings' force sums need at one instant. The bearings
/// share the contact law and the roller set's direction (one cage angle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RollerLoad<const S: usize> {
    pub law: ContactLaw,
    /// (cos, sin) of roller 1's angle.
    pub direction: (f64, f64),
    pub sides: [SideLoad; S],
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
    pub gap_m: [f64; MAX_ROLLERS],
    /// 1 for roller 1 (the one a roller defect is on), 0 elsewhere.
    pub first: [f64; MAX_ROLLERS],
    path: CodePath,
}

impl RollerSet {
    /// `count` ≤ [`MAX_ROLLERS`] (checked by parameter validation).
    pub fn new(count: usize) -> Self {
        Self::with_path(count, CodePath::fastest())
    }

    /// As [`Self::new`], on a chosen code path (one this CPU runs: a
    /// [`CodePath`] exists only for those).
    pub fn with_path(count: usize, path: CodePath) -> Self {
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
            path,
        }
    }

    /// The code path this set runs on.
    #[inline(always)]
    pub fn path(&self) -> CodePath {
        self.path
    }

    /// cos θ_i, sin θ_i of roller `i` (0-based) when roller 1 is at the angle
    /// whose cosine and sine are `cos_set`, `sin_set`.
    #[inline(always)]
    pub fn direction(&self, i: usize, cos_set: f64, sin_set: f64) -> (f64, f64) {
        let (oc, os) = (self.offset_cos[i], self.offset_sin[i]);
        (cos_set * oc - sin_set * os, sin_set * oc + cos_set * os)
    }

    /// Σ P_i (cos θ_i, sin θ_i), N, of each of the `S` ≤ [`MAX_SIDES`]
    /// bearings, on this set's code path, out of line: for the per-roller
    /// diagnostics and the tests (the right-hand side, compiled per path,
    /// calls [`Self::forces_on`]).
    pub fn forces<const S: usize>(&self, load: &RollerLoad<S>) -> [(f64, f64); S] {
        const { assert!(S >= 1 && S <= MAX_SIDES) };
        match self.path {
            #[cfg(target_arch = "x86_64")]
            CodePath::Avx2(cpu) => avx2::forces(cpu.simd(), self, load),
            CodePath::Portable => self.forces_portable(load),
        }
    }

    /// [`Self::forces`] on the code path `path`, inlined into the caller:
    /// for a caller compiled for that path (the right-hand side's copies),
    /// where `path` is a constant and the match folds away.
    #[inline(always)]
    pub fn forces_on<const S: usize>(
        &self,
        path: CodePath,
        load: &RollerLoad<S>,
    ) -> [(f64, f64); S] {
        const { assert!(S >= 1 && S <= MAX_SIDES) };
        match path {
            #[cfg(target_arch = "x86_64")]
            CodePath::Avx2(cpu) => avx2::forces_inline(cpu.simd(), self, load),
            CodePath::Portable => self.forces_portable(load),
        }
    }

    /// The reference path, one lane at a time: the operations every SIMD
    /// path reproduces.
    pub(super) fn forces_portable<const S: usize>(&self, load: &RollerLoad<S>) -> [(f64, f64); S] {
        let mut pack = Pack::new();
        let (cos_set, sin_set) = load.direction;
        for (b, side) in load.sides.iter().enumerate() {
            for i in 0..self.padded {
                let (c, s) = self.direction(i, cos_set, sin_set);
                let delta = side.deflection_m(&load.law, c, s, self.gap_m[i], self.first[i]);
                if ContactLaw::touches(delta) {
                    // SAFETY: at most S·padded ≤ PACK_LEN entries are pushed.
                    unsafe { pack.write(pack.len, [delta, c, s]) };
                    pack.len += 1;
                }
            }
            pack.ends[b] = pack.len;
        }
        pack.zero_tail();
        let mut acc = [[[0.0; LANES]; 2]; S];
        let mut start = 0;
        for (b, acc) in acc.iter_mut().enumerate() {
            for k in start..pack.ends[b] {
                // SAFETY: k < len, written above.
                let [delta, c, s] = unsafe { pack.read(k) };
                let p = load.law.touching_load_n(delta);
                acc[0][k % LANES] += p * c;
                acc[1][k % LANES] += p * s;
            }
            start = pack.ends[b];
        }
        acc.map(|[x, y]| (lane_total(&x), lane_total(&y)))
    }
}

/// The packed contacts: deflection, cos and sin of each touching roller,
/// bearing after bearing, and where each bearing's entries end.
///
/// The lists are left uninitialised (the right-hand side must not pay for
/// clearing 3 kB per call); every entry is written before it is read,
/// and [`Pack::zero_tail`] writes the vector after the last entry, so a
/// whole-vector read of the final, partial group touches only written
/// memory.
pub(super) struct Pack {
    lists: [MaybeUninit<[f64; PACK_LEN]>; 3],
    pub len: usize,
    pub ends: [usize; MAX_SIDES],
}

impl Pack {
    #[inline(always)]
    pub fn new() -> Self {
        Self {
            lists: [MaybeUninit::uninit(); 3],
            len: 0,
            ends: [0; MAX_SIDES],
        }
    }

    /// Pointer to entry `k` of list `q` (0 deflection, 1 cos, 2 sin).
    #[inline(always)]
    pub fn ptr(&mut self, q: usize, k: usize) -> *mut f64 {
        debug_assert!(k < PACK_LEN);
        // SAFETY: k < PACK_LEN keeps the pointer inside the list.
        unsafe { (self.lists[q].as_mut_ptr() as *mut f64).add(k) }
    }

    /// # Safety
    /// `k` < [`PACK_LEN`].
    #[inline(always)]
    unsafe fn write(&mut self, k: usize, v: [f64; 3]) {
        for (q, v) in v.into_iter().enumerate() {
            self.ptr(q, k).write(v);
        }
    }

    /// # Safety
    /// Entry `k` must have been written.
    #[inline(always)]
    unsafe fn read(&mut self, k: usize) -> [f64; 3] {
        [0, 1, 2].map(|q| self.ptr(q, k).read())
    }

    /// Writes entries `k`..`k` + 4 of list `q`.
    ///
    /// # Safety
    /// `k` + 4 ≤ [`PACK_LEN`].
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub unsafe fn store4(&mut self, q: usize, k: usize, v: [f64; 4]) {
        debug_assert!(k + 4 <= PACK_LEN);
        self.ptr(q, k).cast::<[f64; 4]>().write_unaligned(v);
    }

    /// Entries `k`..`k` + 4 of list `q`.
    ///
    /// # Safety
    /// `k` + 4 ≤ [`PACK_LEN`], and the entries must have been written.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub unsafe fn load4(&mut self, q: usize, k: usize) -> [f64; 4] {
        debug_assert!(k + 4 <= PACK_LEN);
        self.ptr(q, k).cast::<[f64; 4]>().read_unaligned()
    }

    /// Zeros the [`LANES`] entries after the last one.
    #[inline(always)]
    pub fn zero_tail(&mut self) {
        let len = self.len;
        debug_assert!(len + LANES <= PACK_LEN);
        for q in 0..3 {
            for l in 0..LANES {
                // SAFETY: len + LANES ≤ PACK_LEN (len ≤ S·padded).
                unsafe { self.ptr(q, len + l).write(0.0) };
            }
        }
    }
}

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
