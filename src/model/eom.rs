//! The equations of motion (Eqs. 1–4 with the contact of Eqs. 5–16) as an
//! [`OdeSystem<24>`].

use crate::solver::OdeSystem;
use crate::speed::{ShaftState, SpeedProfile};

use super::contact::{bearing_forces, ContactLaw, DepthRule};
use super::fault::{FaultGeometry, ROLLER_INNER_CONTACT_RAD};
use super::roller_loop::{InstructionSet, RollerSet};
use super::variant::{FaultKinematics, LoadPath, ShaftCoupling, Unbalance};
use super::{Fault, FaultKind, ModelError, ModelParams, ModelRules, Side, Variant, STATE_LEN};
use crate::speed::trig::sin_cos;

/// How the fault's angular reference moves, resolved once at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
enum FaultMotion {
    /// Healthy.
    None,
    /// Race fault at a fixed angle (outer; inner under the paper's rule).
    FixedRace { cos_centre: f64, sin_centre: f64 },
    /// Inner-race fault turning with the shaft: θ_c(t) = θ_c0 + φ(t).
    TurningRace { cos_centre0: f64, sin_centre0: f64 },
    /// Paper's roller rule: the defect direction γ + ψ0, with γ roller 1's
    /// position, tested against the contact phases π/2 and 3π/2 (Eq. 14).
    RollerPosition { cos_phase0: f64, sin_phase0: f64 },
    /// Physical roller rule: spin angle ψ = ψ0 + BSF·φ tested against both
    /// contact phases.
    RollerSpin { cos_phase0: f64, sin_phase0: f64 },
}

/// The 12-DOF shaft + two bearings + two resonators model, ready to integrate.
///
/// Construction validates everything and precomputes every constant, so
/// [`OdeSystem::rhs`] does no setup and allocates nothing.
#[derive(Debug, Clone)]
pub struct BearingModel {
    params: ModelParams,
    fault: Fault,
    fault_geometry: FaultGeometry,
    rules: ModelRules,
    speed: SpeedProfile,
    pub(crate) rollers: RollerSet,
    pub(crate) law: ContactLaw,
    /// Roller 1's angle is `roller_ratio`·φ (Eq. 5 with γ = k·φ).
    pub(crate) roller_ratio: f64,
    /// Roller spin per shaft radian relative to the cage (Eq. 15).
    spin_ratio: f64,
    motion: FaultMotion,
    /// cos(α − β): contact force into the inner ring (Eqs. 2–3).
    cos_inner: f64,
    /// cos(α + β): contact force into the outer ring (Eqs. 2–3).
    cos_outer: f64,
    /// m_c·e, kg·m; zero disables the unbalance term.
    unbalance_kg_m: f64,
    /// Shaft-to-inner-ring stiffness felt by the rings: K or 0 (one-way).
    ring_coupling_n_per_m: f64,
    /// Load on each inner ring (down), N: F or 0.
    inner_load_n: f64,
    /// Load on each outer ring (up), N: F·cos(α + β) or 0.
    outer_load_n: f64,
    /// Whether φ's sine and cosine are needed (exact unbalance or turning fault).
    needs_shaft_trig: bool,
    /// 1/m of the shaft, inner ring, outer ring and resonator, 1/kg: twelve
    /// divisions per call were a fifth of the RHS body's time.
    inverse_mass_per_kg: InverseMasses,
    /// Whose accelerations the per-sample derivative computes.
    sampled: SampledBearings,
}

/// The bearings whose channels an output sample needs.
///
/// The integrator always steps the whole model; this only decides how much
/// of the derivative [`OdeSystem::sample_rhs`] computes for the sink: a
/// replication run that analyses one right-bearing channel need not pay
/// for the left bearing's contact forces at every one of 3.84 M samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SampledBearings {
    /// The full derivative (every channel).
    #[default]
    Both,
    /// Only the right bearing's outer-ring and resonator accelerations
    /// (`dydt` of the right outer ring x, y and resonator y); every other
    /// component of the sample's derivative is NaN. Those three are the same
    /// bits as the full derivative's.
    RightOnly,
}

/// Reciprocal masses, 1/kg (see [`BearingModel::rhs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct InverseMasses {
    shaft: f64,
    inner_ring: f64,
    outer_ring: f64,
    resonator: f64,
}

impl BearingModel {
    /// A model of one of the two named variants.
    pub fn new(
        params: ModelParams,
        fault: Fault,
        variant: Variant,
        speed: SpeedProfile,
    ) -> Result<Self, ModelError> {
        Self::with_rules(params, fault, variant.rules(), speed)
    }

    /// A model with any combination of the four variant rules.
    pub fn with_rules(
        params: ModelParams,
        fault: Fault,
        rules: ModelRules,
        speed: SpeedProfile,
    ) -> Result<Self, ModelError> {
        params.validate()?;
        let fault_geometry = fault.geometry(&params)?;
        let orders = params.geometry.orders();
        let alpha = params.geometry.contact_angle_rad;
        let beta = params.contact.half_cone_angle_rad;
        let (sin_c, cos_c) = fault.centre_angle_rad.sin_cos();
        let paper = rules.kinematics == FaultKinematics::Paper;
        // Eqs. 11, 13, 15 as the ratio of roller 1's angle to the shaft angle.
        let roller_ratio = match (fault.kind, paper) {
            (FaultKind::Inner, true) => orders.inner_relative(),
            (FaultKind::Roller, true) => orders.bsf,
            _ => orders.ftf,
        };
        let motion = match (fault.kind, paper) {
            (FaultKind::None, _) => FaultMotion::None,
            (FaultKind::Outer, _) | (FaultKind::Inner, true) => FaultMotion::FixedRace {
                cos_centre: cos_c,
                sin_centre: sin_c,
            },
            (FaultKind::Inner, false) => FaultMotion::TurningRace {
                cos_centre0: cos_c,
                sin_centre0: sin_c,
            },
            (FaultKind::Roller, true) => FaultMotion::RollerPosition {
                cos_phase0: cos_c,
                sin_phase0: sin_c,
            },
            (FaultKind::Roller, false) => FaultMotion::RollerSpin {
                cos_phase0: cos_c,
                sin_phase0: sin_c,
            },
        };
        let force = params.load.axle_load_n;
        let unbalance_kg_m = params.shaft.shaft_mass_kg * params.shaft.shaft_eccentricity_m;
        Ok(Self {
            rollers: RollerSet::new(params.geometry.rollers),
            law: ContactLaw {
                stiffness_n_per_m_10_9: params.contact.contact_stiffness_n_per_m_10_9,
                clearance_m: params.contact.radial_clearance_m,
            },
            roller_ratio,
            spin_ratio: orders.bsf,
            motion,
            cos_inner: (alpha - beta).cos(),
            cos_outer: (alpha + beta).cos(),
            unbalance_kg_m,
            ring_coupling_n_per_m: match rules.coupling {
                ShaftCoupling::OneWay => 0.0,
                ShaftCoupling::Reciprocal => params.shaft.shaft_stiffness_n_per_m,
            },
            inner_load_n: match rules.load_path {
                LoadPath::OuterRing => 0.0,
                LoadPath::InnerRing => force,
            },
            outer_load_n: match rules.load_path {
                LoadPath::OuterRing => force * (alpha + beta).cos(),
                LoadPath::InnerRing => 0.0,
            },
            needs_shaft_trig: (rules.unbalance == Unbalance::ExactAngle && unbalance_kg_m > 0.0)
                || matches!(motion, FaultMotion::TurningRace { .. }),
            inverse_mass_per_kg: InverseMasses {
                shaft: 1.0 / params.shaft.shaft_mass_kg,
                inner_ring: 1.0 / params.rings.inner_ring_mass_kg,
                outer_ring: 1.0 / params.rings.outer_ring_mass_kg,
                resonator: 1.0 / params.resonator.resonator_mass_kg,
            },
            sampled: SampledBearings::Both,
            params,
            fault,
            fault_geometry,
            rules,
            speed,
        })
    }

    /// Restricts the per-sample derivative to `sampled` (see
    /// [`SampledBearings`]); the integration itself is unchanged.
    pub fn with_sampled_bearings(mut self, sampled: SampledBearings) -> Self {
        self.sampled = sampled;
        self
    }

    /// Whose accelerations the per-sample derivative computes.
    pub fn sampled_bearings(&self) -> SampledBearings {
        self.sampled
    }

    /// The parameters.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }
    /// The fault.
    pub fn fault(&self) -> &Fault {
        &self.fault
    }
    /// Depth and arc of the fault ([`FaultGeometry::NONE`] when healthy).
    pub fn fault_geometry(&self) -> &FaultGeometry {
        &self.fault_geometry
    }
    /// The rules in force.
    pub fn rules(&self) -> ModelRules {
        self.rules
    }
    /// The named variant, if the rules are exactly one.
    pub fn variant(&self) -> Option<Variant> {
        self.rules.variant()
    }
    /// The speed profile.
    pub fn speed(&self) -> &SpeedProfile {
        &self.speed
    }
    /// Roller 1's angle per shaft radian, k of γ = k·φ.
    pub fn roller_ratio(&self) -> f64 {
        self.roller_ratio
    }
    /// cos(α − β) and cos(α + β): the projections of the contact force onto
    /// the inner and the outer ring (Eqs. 2–3).
    pub fn contact_projections(&self) -> (f64, f64) {
        (self.cos_inner, self.cos_outer)
    }

    /// (cos, sin) of roller 1's angle γ = k·φ.
    #[inline(always)]
    pub(crate) fn roller_set_direction(&self, shaft: &ShaftState) -> (f64, f64) {
        let (s, c) = sin_cos(self.roller_ratio * shaft.angle_rad);
        (c, s)
    }

    /// The depth rule of `side` at this instant. `shaft_trig` is (cos φ, sin φ)
    /// when [`Self::needs_shaft_trig`], and `set` roller 1's direction.
    #[inline(always)]
    pub(crate) fn depth_rule(
        &self,
        side: Side,
        shaft: &ShaftState,
        shaft_trig: (f64, f64),
        set: (f64, f64),
    ) -> DepthRule {
        if side != self.fault.bearing {
            return DepthRule::Healthy;
        }
        let g = self.fault_geometry;
        match self.motion {
            FaultMotion::None => DepthRule::Healthy,
            FaultMotion::FixedRace {
                cos_centre,
                sin_centre,
            } => DepthRule::Race {
                cos_centre,
                sin_centre,
                geometry: g,
            },
            FaultMotion::TurningRace {
                cos_centre0,
                sin_centre0,
            } => {
                let (c, s) = shaft_trig;
                DepthRule::Race {
                    cos_centre: cos_centre0 * c - sin_centre0 * s,
                    sin_centre: sin_centre0 * c + cos_centre0 * s,
                    geometry: g,
                }
            }
            FaultMotion::RollerPosition {
                cos_phase0,
                sin_phase0,
            } => {
                // sin(γ + ψ0): cos of the offset from π/2 (and minus that from 3π/2).
                let s = set.1 * cos_phase0 + set.0 * sin_phase0;
                roller_depth(s, &g)
            }
            FaultMotion::RollerSpin {
                cos_phase0,
                sin_phase0,
            } => {
                let (s_spin, c_spin) = sin_cos(self.spin_ratio * shaft.angle_rad);
                let s = s_spin * cos_phase0 + c_spin * sin_phase0;
                roller_depth(s, &g)
            }
        }
    }

    /// The race fault's centre θ_c at this instant, rad: fixed, or turning
    /// with the shaft; `None` for a roller defect or a healthy bearing.
    pub(crate) fn race_centre_rad(&self, shaft: &ShaftState) -> Option<f64> {
        match self.motion {
            FaultMotion::FixedRace { .. } => Some(self.fault.centre_angle_rad),
            FaultMotion::TurningRace { .. } => Some(self.fault.centre_angle_rad + shaft.angle_rad),
            FaultMotion::None
            | FaultMotion::RollerPosition { .. }
            | FaultMotion::RollerSpin { .. } => None,
        }
    }

    /// (cos φ, sin φ) if any term needs it, else zeros.
    #[inline(always)]
    pub(crate) fn shaft_trig(&self, shaft: &ShaftState) -> (f64, f64) {
        if self.needs_shaft_trig {
            let (s, c) = sin_cos(shaft.angle_rad);
            (c, s)
        } else {
            (0.0, 0.0)
        }
    }

    /// Unbalance force on the shaft (x, y), N (Eq. 1).
    #[inline(always)]
    fn unbalance_n(&self, t_s: f64, shaft: &ShaftState, shaft_trig: (f64, f64)) -> (f64, f64) {
        if self.unbalance_kg_m == 0.0 {
            return (0.0, 0.0);
        }
        let me = self.unbalance_kg_m;
        let w = shaft.speed_rad_s;
        match self.rules.unbalance {
            Unbalance::PaperPhase => {
                let (s, c) = sin_cos(w * t_s);
                (me * w * w * c, me * w * w * s)
            }
            Unbalance::ExactAngle => {
                let (c, s) = shaft_trig;
                let a = shaft.accel_rad_s2;
                (me * (w * w * c + a * s), me * (w * w * s - a * c))
            }
        }
    }
}

/// Roller-defect depth when the defect direction's offset from π/2 has
/// cosine `sin_phase` (and from 3π/2 cosine −`sin_phase`), Eq. 14.
#[inline(always)]
fn roller_depth(sin_phase: f64, g: &FaultGeometry) -> DepthRule {
    debug_assert!(ROLLER_INNER_CONTACT_RAD.sin() == 1.0);
    let over = sin_phase > g.cos_half_arc || -sin_phase > g.cos_half_arc;
    DepthRule::FirstRoller {
        depth_m: if over { g.depth_m } else { 0.0 },
    }
}

impl OdeSystem<STATE_LEN> for BearingModel {
    #[inline]
    fn rhs(&self, t_s: f64, y: &[f64; STATE_LEN], dydt: &mut [f64; STATE_LEN]) {
        self.on_fastest_path(Part::Full, t_s, y, dydt)
    }

    #[inline]
    fn sample_rhs(&self, t_s: f64, y: &[f64; STATE_LEN], dydt: &mut [f64; STATE_LEN]) {
        let part = match self.sampled {
            SampledBearings::Both => Part::Full,
            SampledBearings::RightOnly => Part::RightSample,
        };
        self.on_fastest_path(part, t_s, y, dydt)
    }

    fn has_switches(&self) -> bool {
        self.has_fault_edges()
    }

    #[inline]
    fn piece(&self, t_s: f64) -> u64 {
        self.fault_edge_piece(t_s)
    }
}

/// Which derivative a call computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Part {
    /// All 24 components (Eqs. 1–4).
    Full,
    /// [`SampledBearings::RightOnly`]'s three.
    RightSample,
}

impl BearingModel {
    /// The derivative `part` on this CPU's code path.
    ///
    /// The whole derivative is compiled once per code path of the roller
    /// loop, so that the loop inlines into it: called across a
    /// target-feature boundary it received its inputs through memory
    /// written a scalar at a time and read a vector at a time, a
    /// store-forwarding stall on every call. No path fuses a multiply and
    /// an add (Rust never contracts), so all give the same bits.
    #[inline(always)]
    fn on_fastest_path(
        &self,
        part: Part,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        match self.rollers.isa() {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx512` is only chosen when the CPU reports AVX-512F.
            InstructionSet::Avx512 => unsafe { self.on_avx512(part, t_s, y, dydt) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx2` is only chosen when the CPU reports AVX2.
            InstructionSet::Avx2 => unsafe { self.on_avx2(part, t_s, y, dydt) },
            // SAFETY: the baseline runs on every CPU.
            InstructionSet::Baseline => unsafe {
                self.derivative(InstructionSet::Baseline, part, t_s, y, dydt)
            },
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn on_avx512(
        &self,
        part: Part,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        self.derivative(InstructionSet::Avx512, part, t_s, y, dydt)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn on_avx2(
        &self,
        part: Part,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        self.derivative(InstructionSet::Avx2, part, t_s, y, dydt)
    }

    /// # Safety
    /// The CPU must support `path`.
    #[inline(always)]
    unsafe fn derivative(
        &self,
        path: InstructionSet,
        part: Part,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        match part {
            Part::Full => self.rhs_body(path, t_s, y, dydt),
            Part::RightSample => self.right_sample_body(path, t_s, y, dydt),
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

    /// [`SampledBearings::RightOnly`]: the right outer ring's and
    /// resonator's accelerations, the same bits as [`Self::rhs_body`]'s: the
    /// same [`Self::outer_accelerations`], and the right bearing is the first
    /// of the pair, so its packed contacts and their lanes are the same
    /// alone.
    ///
    /// # Safety
    /// The CPU must support `path`.
    #[inline(always)]
    unsafe fn right_sample_body(
        &self,
        path: InstructionSet,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        let shaft = self.speed.state(t_s);
        let set = self.roller_set_direction(&shaft);
        let trig = self.shaft_trig(&shaft);
        let d = Side::Right.dofs();
        let approach_m = (
            y[d.inner_x.position()] - y[d.outer_x.position()],
            y[d.inner_y.position()] - y[d.outer_y.position()],
        );
        let rule_r = self.depth_rule(Side::Right, &shaft, trig, set);
        // SAFETY: the caller's contract.
        let [force_r] =
            bearing_forces(path, &self.rollers, &self.law, [&rule_r], set, [approach_m]);
        dydt.fill(f64::NAN);
        self.outer_accelerations(Side::Right, y, force_r, dydt);
    }

    /// Eqs. 1–4 with the contact forces of Eqs. 5–16, the roller loop on
    /// `path`.
    ///
    /// # Safety
    /// The CPU must support `path`.
    #[inline(always)]
    unsafe fn rhs_body(
        &self,
        path: InstructionSet,
        t_s: f64,
        y: &[f64; STATE_LEN],
        dydt: &mut [f64; STATE_LEN],
    ) {
        let shaft = self.speed.state(t_s);
        let set = self.roller_set_direction(&shaft);
        let trig = self.shaft_trig(&shaft);
        let (fx_u, fy_u) = self.unbalance_n(t_s, &shaft, trig);
        // The outer rings and resonators are read by `outer_accelerations`.
        let [xc, yc, xr1, yr1, xr2, yr2, _, xl1, yl1, xl2, yl2, _, vxc, vyc, vxr1, vyr1, _, _, _, vxl1, vyl1, _, _, _] =
            *y;

        let rule_r = self.depth_rule(Side::Right, &shaft, trig, set);
        let rule_l = self.depth_rule(Side::Left, &shaft, trig, set);
        // SAFETY: the caller's contract.
        let [(fxr, fyr), (fxl, fyl)] = bearing_forces(
            path,
            &self.rollers,
            &self.law,
            [&rule_r, &rule_l],
            set,
            [(xr1 - xr2, yr1 - yr2), (xl1 - xl2, yl1 - yl2)],
        );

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
