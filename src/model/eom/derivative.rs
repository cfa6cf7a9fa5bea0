//! The derivative f(t, y) of the equations of motion (Eqs. 1–4 with the
//! contact of Eqs. 5–16), compiled once per code path of the roller loop.

use crate::solver::{OdeSystem, SampleBatch};
use crate::speed::trig::sin_cos_lanes;
use crate::speed::ShaftState;

use super::super::contact::{bearing_forces, DepthRule};
use super::{BearingModel, SampledBearings};
use crate::model::{Side, STATE_LEN};
#[cfg(target_arch = "x86_64")]
use crate::solver::Avx2;
use crate::solver::CodePath;

impl OdeSystem<STATE_LEN> for BearingModel {
    #[inline]
    fn rhs(&self, t_s: f64, y: &[f64; STATE_LEN], dydt: &mut [f64; STATE_LEN]) {
        self.on_fastest_path(Call::One {
            part: Part::Full,
            t_s,
            y,
            dydt,
        })
    }

    #[inline]
    fn sample_rhs(&self, t_s: f64, y: &[f64; STATE_LEN], dydt: &mut [f64; STATE_LEN]) {
        self.on_fastest_path(Call::One {
            part: self.sample_part(),
            t_s,
            y,
            dydt,
        })
    }

    #[inline]
    fn sample_rhs_batch(&self, batch: &mut SampleBatch<STATE_LEN>) {
        self.on_fastest_path(Call::Batch {
            part: self.sample_part(),
            batch,
        })
    }

    fn has_switches(&self) -> bool {
        self.has_fault_edges()
    }

    #[inline]
    fn piece(&self, t_s: f64) -> u64 {
        self.fault_edge_piece(t_s)
    }

    fn shortest_piece_s(&self, t0_s: f64, t1_s: f64) -> f64 {
        self.shortest_fault_passage_between_s(t0_s, t1_s)
            .unwrap_or(f64::INFINITY)
    }
}

/// Which derivative a call computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Part {
    /// All 24 components (Eqs. 1–4).
    Full,
    /// [`SampledBearings::Both`]'s six.
    BothSample,
    /// [`SampledBearings::RightOnly`]'s three.
    RightSample,
}

/// One request for derivatives.
pub(super) enum Call<'a> {
    /// At one instant.
    One {
        part: Part,
        t_s: f64,
        y: &'a [f64; STATE_LEN],
        dydt: &'a mut [f64; STATE_LEN],
    },
    /// At a batch of output samples.
    Batch {
        part: Part,
        batch: &'a mut SampleBatch<STATE_LEN>,
    },
}

/// What every term of the derivative at one instant shares: the shaft's
/// motion, roller 1's direction, (cos φ, sin φ) where needed, and each
/// bearing's depth rule.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Instant {
    pub shaft: ShaftState,
    pub set: (f64, f64),
    pub trig: (f64, f64),
    pub rule_r: DepthRule,
    pub rule_l: DepthRule,
}

impl Instant {
    /// The depth rule of `side`.
    #[inline(always)]
    pub fn rule(&self, side: Side) -> DepthRule {
        match side {
            Side::Right => self.rule_r,
            Side::Left => self.rule_l,
        }
    }
}

impl BearingModel {
    fn sample_part(&self) -> Part {
        match self.sampled {
            SampledBearings::Full => Part::Full,
            SampledBearings::Both => Part::BothSample,
            SampledBearings::RightOnly => Part::RightSample,
        }
    }

    /// Runs `call` on this CPU's code path.
    ///
    /// The whole derivative is compiled once per code path of the roller
    /// loop, so that the loop inlines into it: called across a
    /// target-feature boundary it received its inputs through memory
    /// written a scalar at a time and read a vector at a time, a
    /// store-forwarding stall on every call. (Not through a closure: a
    /// closure is compiled without its caller's target features.) No path
    /// fuses a multiply and an add (Rust never contracts), so all give the
    /// same bits.
    #[inline(always)]
    fn on_fastest_path(&self, call: Call<'_>) {
        match self.rollers.path() {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: a `CodePath::Avx2` exists only on a CPU with AVX2.
            CodePath::Avx2(cpu) => unsafe { self.on_avx2(cpu, call) },
            CodePath::Portable => self.run(CodePath::Portable, call),
        }
    }

    /// `run` compiled for AVX2. The path is rebuilt from the token (a
    /// zero-sized value), so that it is a constant here and the roller
    /// loop's match on it folds away.
    ///
    /// # Safety
    /// The CPU must support AVX2 (`cpu` is the evidence).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn on_avx2(&self, cpu: Avx2, call: Call<'_>) {
        self.run(CodePath::Avx2(cpu), call)
    }

    #[inline(always)]
    fn run(&self, path: CodePath, call: Call<'_>) {
        match call {
            Call::One { part, t_s, y, dydt } => self.derivative(path, part, t_s, y, dydt),
            Call::Batch { part, batch } => self.derivative_batch(path, part, batch),
        }
    }

    /// Derivative `part` at (`t_s`, `y`) on the code path `path`.
    #[inline(always)]
    pub(super) fn derivative(
        &self,
        path: CodePath,
        part: Part,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        let (at, phase) = self.instant_with_phase(t_s);
        match part {
            Part::Full | Part::BothSample => {
                let [force_r, force_l] = bearing_forces(
                    path,
                    &self.rollers,
                    &self.law,
                    [&at.rule_r, &at.rule_l],
                    at.set,
                    [approach_m(Side::Right, y), approach_m(Side::Left, y)],
                );
                if part == Part::Full {
                    let unbalance_n = self.unbalance_from(&at.shaft, at.trig, phase);
                    self.assemble_full(y, [force_r, force_l], unbalance_n, dydt);
                } else {
                    self.assemble_sampled([Side::Right, Side::Left], y, [force_r, force_l], dydt);
                }
            }
            Part::RightSample => {
                // The right bearing is the first of the pair, so its packed
                // contacts and their lanes are the same alone: the same bits
                // as `Full`'s right channels.
                let [force_r] = bearing_forces(
                    path,
                    &self.rollers,
                    &self.law,
                    [&at.rule_r],
                    at.set,
                    [approach_m(Side::Right, y)],
                );
                self.assemble_sampled([Side::Right], y, [force_r], dydt);
            }
        }
    }

    /// The shared terms at `t_s`: the one computation of them that the
    /// derivative and the fault-edge label (`switches.rs`) both use.
    #[inline(always)]
    pub(crate) fn instant(&self, t_s: f64) -> Instant {
        self.instant_with_phase(t_s).0
    }

    /// [`Self::instant`], and (sin, cos) of the paper's unbalance phase
    /// ([`Self::unbalance_phase_rad`]; zeros where it has none).
    ///
    /// The roller set's, the shaft's and the phase's sines are one
    /// four-lane [`sin_cos_lanes`], the scalar `sin_cos`'s bits lane by
    /// lane: the three are independent, and the vector costs what one of
    /// them did (they were an eighth of a step's derivative).
    #[inline(always)]
    pub(crate) fn instant_with_phase(&self, t_s: f64) -> (Instant, (f64, f64)) {
        let shaft = self.speed.state(t_s);
        let phase_rad = self.unbalance_phase_rad(t_s, &shaft);
        let angles_rad = [
            self.roller_set_angle_rad(&shaft),
            shaft.angle_rad,
            phase_rad.unwrap_or(0.0),
            0.0,
        ];
        let (sin, cos) = sin_cos_lanes(&angles_rad);
        let trig = if self.needs_shaft_trig {
            (cos[1], sin[1])
        } else {
            (0.0, 0.0)
        };
        let phase = match phase_rad {
            Some(_) => (sin[2], cos[2]),
            None => (0.0, 0.0),
        };
        (self.instant_from(shaft, (cos[0], sin[0]), trig), phase)
    }

    /// [`Instant`] from the shaft's motion, roller 1's direction and
    /// (cos φ, sin φ) (zeros unless [`Self::needs_shaft_trig`]).
    #[inline(always)]
    pub(super) fn instant_from(
        &self,
        shaft: ShaftState,
        set: (f64, f64),
        trig: (f64, f64),
    ) -> Instant {
        Instant {
            shaft,
            set,
            trig,
            rule_r: self.depth_rule(Side::Right, &shaft, trig, set),
            rule_l: self.depth_rule(Side::Left, &shaft, trig, set),
        }
    }

    /// Writes the accelerations of `side`'s outer ring (x, y) and resonator
    /// (y) under the contact force `force_n` (Eq. 2's or Eq. 3's outer-ring
    /// lines and Eq. 4), m/s², into their places in `dydt`: the one copy of
    /// these equations both derivatives use.
    #[inline(always)]
    fn outer_accelerations(
        &self,
        side: Side,
        y: &[f64; STATE_LEN],
        force_n: (f64, f64),
        dydt: &mut [f64; STATE_LEN],
    ) {
        let p = &self.params;
        let (k2, c2) = (
            p.rings.outer_ring_stiffness_n_per_m,
            p.rings.outer_ring_damping_n_s_per_m,
        );
        let (kb, cb) = (
            p.resonator.resonator_stiffness_n_per_m,
            p.resonator.resonator_damping_n_s_per_m,
        );
        let (inv_m2, inv_mb) = (
            self.inverse_mass_per_kg.outer_ring,
            self.inverse_mass_per_kg.resonator,
        );
        let (co, f_out) = (self.cos_outer, self.outer_load_n);
        let d = side.dofs();
        let (x2, y2, yb) = (
            y[d.outer_x.position()],
            y[d.outer_y.position()],
            y[d.resonator_y.position()],
        );
        let (vx2, vy2, vb) = (
            y[d.outer_x.velocity()],
            y[d.outer_y.velocity()],
            y[d.resonator_y.velocity()],
        );
        let (fx, fy) = force_n;
        dydt[d.outer_x.velocity()] = (-c2 * vx2 - k2 * x2 + fx * co) * inv_m2;
        dydt[d.outer_y.velocity()] =
            (-(c2 + cb) * vy2 - (k2 + kb) * y2 + kb * yb + cb * vb + fy * co + f_out) * inv_m2;
        dydt[d.resonator_y.velocity()] = (-cb * (vb - vy2) - kb * (yb - y2)) * inv_mb;
    }

    /// A sampled part's derivative ([`SampledBearings::Both`] or
    /// [`SampledBearings::RightOnly`]) from the contact forces of `sides`:
    /// their outer rings' and resonators' accelerations, every other
    /// component NaN.
    #[inline(always)]
    pub(super) fn assemble_sampled<const S: usize>(
        &self,
        sides: [Side; S],
        y: &[f64; STATE_LEN],
        forces_n: [(f64, f64); S],
        dydt: &mut [f64; STATE_LEN],
    ) {
        dydt.fill(f64::NAN);
        for (side, force_n) in sides.into_iter().zip(forces_n) {
            self.outer_accelerations(side, y, force_n, dydt);
        }
    }

    /// Eqs. 1–4 given both bearings' contact forces (Eqs. 5–16) and the
    /// unbalance force, N.
    #[inline(always)]
    pub(super) fn assemble_full(
        &self,
        y: &[f64; STATE_LEN],
        [(fxr, fyr), (fxl, fyl)]: [(f64, f64); 2],
        (fx_u, fy_u): (f64, f64),
        dydt: &mut [f64; STATE_LEN],
    ) {
        // The outer rings and resonators are read by `outer_accelerations`.
        let [xc, yc, xr1, yr1, _, _, _, xl1, yl1, _, _, _, vxc, vyc, vxr1, vyr1, _, _, _, vxl1, vyl1, _, _, _] =
            *y;
        let p = &self.params;
        let (inv_mc, inv_m1) = (
            self.inverse_mass_per_kg.shaft,
            self.inverse_mass_per_kg.inner_ring,
        );
        let (k, c) = (
            p.shaft.shaft_stiffness_n_per_m,
            p.shaft.shaft_damping_n_s_per_m,
        );
        let (k1, c1) = (
            p.rings.inner_ring_stiffness_n_per_m,
            p.rings.inner_ring_damping_n_s_per_m,
        );
        let kr = self.ring_coupling_n_per_m;
        let ci = self.cos_inner;
        let f_in = self.inner_load_n;

        dydt[..12].copy_from_slice(&y[12..]);
        // Eq. 1: shaft centre.
        dydt[12] = (-c * vxc - k * (xc - xr1) - k * (xc - xl1) + fx_u) * inv_mc;
        dydt[13] =
            (-c * vyc - k * (yc - yr1) - k * (yc - yl1) + fy_u) * inv_mc - p.load.gravity_m_per_s2;
        // Eq. 2: right bearing, inner ring then outer ring.
        dydt[14] = (-c1 * vxr1 - k1 * xr1 + kr * (xc - xr1) - fxr * ci) * inv_m1;
        dydt[15] = (-c1 * vyr1 - k1 * yr1 + kr * (yc - yr1) - fyr * ci - f_in) * inv_m1;
        // Eq. 2's outer ring and Eq. 4, first line: right resonator.
        self.outer_accelerations(Side::Right, y, (fxr, fyr), dydt);
        // Eq. 3: left bearing.
        dydt[19] = (-c1 * vxl1 - k1 * xl1 + kr * (xc - xl1) - fxl * ci) * inv_m1;
        dydt[20] = (-c1 * vyl1 - k1 * yl1 + kr * (yc - yl1) - fyl * ci - f_in) * inv_m1;
        // Eq. 3's outer ring and Eq. 4, second line (its typo ẏ_rb → ẏ_lb
        // corrected: the left resonator moves against the left ring).
        self.outer_accelerations(Side::Left, y, (fxl, fyl), dydt);
    }
}

/// Inner-ring minus outer-ring displacement (dx, dy) of `side`, m (Eq. 16).
#[inline(always)]
pub(crate) fn approach_m(side: Side, y: &[f64; STATE_LEN]) -> (f64, f64) {
    let d = side.dofs();
    (
        y[d.inner_x.position()] - y[d.outer_x.position()],
        y[d.inner_y.position()] - y[d.outer_y.position()],
    )
}
