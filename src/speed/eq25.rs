//! The paper's Eq. 25 speed profile (rev/min, t in s).
//!
//! ```text
//!          ⎧ 640 t                        0.2 < t ≤ 2.5
//! w0(t) =  ⎨ 1600 + 400 sin(π (t − 2.5))  2.5 < t ≤ 5
//!          ⎩ 4800 − 640 t                 5   < t ≤ 7.5
//! ```
//! Eq. 25 is in rpm, not rad/s (`docs/paper-notes.md`, "Units and inputs"). It leaves
//! 0 ≤ t ≤ 0.2 s undefined, which we hold at zero speed, and jumps from 2000
//! to 1600 rpm at t = 5 s (sin 2.5π = 1): the literal variant keeps the jump;
//! the continuous variant uses sin(0.8π (t − 2.5)), which is back at 1600 rpm
//! at t = 5 s. After 7.5 s the shaft is at rest.

use super::trig::{sin_cos, sin_cos_lanes};

/// Which reading of Eq. 25.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Eq25Variant {
    /// As printed, with the 2000 → 1600 rpm jump at t = 5 s.
    Literal,
    /// sin(0.8π (t − 2.5)) in the middle stage: no jump.
    Continuous,
}

/// Eq. 25.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq25 {
    variant: Eq25Variant,
    /// Angular rate of the middle stage's sine, rad/s of argument.
    k: f64,
    /// ∫ w0 dt at the end of each stage, rpm·s.
    area_at_2_5: f64,
    area_at_5: f64,
    area_at_7_5: f64,
}

/// Start of the ramp: Eq. 25 is defined for t > 0.2 s only.
const RAMP_START_S: f64 = 0.2;
/// Ramp slope of the first and last stages, rpm/s.
const RAMP_RPM_PER_S: f64 = 640.0;
/// Mean and amplitude of the middle stage, rpm.
const MID_MEAN_RPM: f64 = 1600.0;
const MID_AMPLITUDE_RPM: f64 = 400.0;
/// Stage boundaries, s.
const STAGE2_START_S: f64 = 2.5;
const STAGE3_START_S: f64 = 5.0;
/// End of the profile, s: 4800 − 640·7.5 = 0.
pub const EQ25_END_S: f64 = 7.5;

impl Eq25 {
    /// Builds the profile.
    pub fn new(variant: Eq25Variant) -> Self {
        let k = match variant {
            Eq25Variant::Literal => std::f64::consts::PI,
            Eq25Variant::Continuous => 0.8 * std::f64::consts::PI,
        };
        let half = 0.5 * RAMP_RPM_PER_S;
        let area_at_2_5 = half * (STAGE2_START_S.powi(2) - RAMP_START_S.powi(2));
        let mid_len = STAGE3_START_S - STAGE2_START_S;
        let area_at_5 = area_at_2_5
            + MID_MEAN_RPM * mid_len
            + MID_AMPLITUDE_RPM / k * (1.0 - (k * mid_len).cos());
        let area_at_7_5 = area_at_5 + Self::stage3_area(EQ25_END_S);
        Self {
            variant,
            k,
            area_at_2_5,
            area_at_5,
            area_at_7_5,
        }
    }

    /// Which reading this is.
    pub fn variant(&self) -> Eq25Variant {
        self.variant
    }

    fn stage3_area(t: f64) -> f64 {
        // ∫₅ᵗ (4800 − 640 τ) dτ
        4800.0 * (t - STAGE3_START_S) - 0.5 * RAMP_RPM_PER_S * (t * t - STAGE3_START_S.powi(2))
    }

    /// (rpm, rpm/s, ∫ rpm dt in rpm·s) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        // The portable sin_cos: the RHS evaluates this at every stage, and
        // libm's last bit depends on the CPU.
        let sin_cos = if in_middle(t) {
            sin_cos(self.middle_argument(t))
        } else {
            (0.0, 0.0)
        };
        self.eval_given(t, sin_cos)
    }

    /// [`Self::eval`] at `L` times, the same bits lane by lane: when any
    /// lane is in the middle stage, the sines are one [`sin_cos_lanes`]
    /// (the output samples of a batch, a few µs apart, nearly always share
    /// a stage).
    #[inline(always)]
    pub fn eval_lanes<const L: usize>(&self, t: &[f64; L]) -> [(f64, f64, f64); L] {
        let mut argument = [0.0; L];
        let mut any_middle = false;
        for l in 0..L {
            argument[l] = self.middle_argument(t[l]);
            any_middle |= in_middle(t[l]);
        }
        let (sin, cos) = if any_middle {
            sin_cos_lanes(&argument)
        } else {
            ([0.0; L], [0.0; L])
        };
        // A loop, not `map`: a closure is compiled without the caller's
        // target features.
        let mut out = [(0.0, 0.0, 0.0); L];
        for l in 0..L {
            out[l] = self.eval_given(t[l], (sin[l], cos[l]));
        }
        out
    }

    /// The middle stage's sine argument k·(t − 2.5), rad.
    #[inline(always)]
    fn middle_argument(&self, t: f64) -> f64 {
        self.k * (t - STAGE2_START_S)
    }

    /// [`Self::eval`] given (sin, cos) of [`Self::middle_argument`] (read
    /// only in the middle stage).
    #[inline(always)]
    fn eval_given(&self, t: f64, (s, c): (f64, f64)) -> (f64, f64, f64) {
        if t <= RAMP_START_S {
            (0.0, 0.0, 0.0)
        } else if t <= STAGE2_START_S {
            let area = 0.5 * RAMP_RPM_PER_S * (t * t - RAMP_START_S.powi(2));
            (RAMP_RPM_PER_S * t, RAMP_RPM_PER_S, area)
        } else if t <= STAGE3_START_S {
            let u = t - STAGE2_START_S;
            let rpm = MID_MEAN_RPM + MID_AMPLITUDE_RPM * s;
            let accel = MID_AMPLITUDE_RPM * self.k * c;
            let area = self.area_at_2_5 + MID_MEAN_RPM * u + MID_AMPLITUDE_RPM / self.k * (1.0 - c);
            (rpm, accel, area)
        } else if t <= EQ25_END_S {
            let rpm = 4800.0 - RAMP_RPM_PER_S * t;
            (rpm, -RAMP_RPM_PER_S, self.area_at_5 + Self::stage3_area(t))
        } else {
            (0.0, 0.0, self.area_at_7_5)
        }
    }
}

/// Whether `t` is in the middle (sinusoidal) stage, 2.5 < t ≤ 5 s.
#[inline(always)]
fn in_middle(t: f64) -> bool {
    t > STAGE2_START_S && t <= STAGE3_START_S
}
