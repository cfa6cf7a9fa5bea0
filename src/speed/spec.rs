//! A speed profile as written by a user: `--speed` text or a case file's
//! `[speed]` table. [`SpeedSpec::build`] validates it into a [`SpeedProfile`].

use crate::rule::ensure;
use std::path::PathBuf;

use super::{
    BelowZero, Eq25, Eq25Variant, Polynomial, Sinusoid, SpeedError, SpeedProfile, Tabulated,
};

/// A speed profile description, in the paper's units (rpm, s).
///
/// Command-line forms: `eq25`, `eq25-continuous`, `const:RPM`,
/// `poly:c_n,…,c_1,c_0` (highest power first, rpm, t in s),
/// `csv:FILE` (`time_s,speed_rpm`), `sine:MEAN_RPM,AMPLITUDE_RPM,FREQ_HZ[,PHASE_DEG]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "profile", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SpeedSpec {
    /// Eq. 25 as printed (jump at 5 s included).
    Eq25,
    /// Eq. 25 with sin(0.8π(t − 2.5)): continuous at 5 s.
    Eq25Continuous,
    /// Constant speed.
    Constant {
        /// Shaft speed, rpm.
        speed_rpm: f64,
    },
    /// Polynomial in t.
    Polynomial {
        /// Coefficients, highest power first, rpm (t in s).
        coefficients_rpm: Vec<f64>,
        /// What a stretch below zero means (default: an error, beyond the
        /// round-off dip of the paper's printed quartics).
        #[serde(default)]
        below_zero: BelowZero,
    },
    /// Tabulated CSV, `time_s,speed_rpm`.
    Table {
        /// Path of the CSV file.
        path: PathBuf,
    },
    /// Sinusoidal oscillation about a mean.
    Sinusoid {
        /// Mean speed, rpm.
        mean_rpm: f64,
        /// Amplitude, rpm (≤ mean).
        amplitude_rpm: f64,
        /// Oscillation frequency, Hz.
        frequency_hz: f64,
        /// Phase at t = 0, degrees.
        #[serde(default)]
        phase_deg: f64,
    },
}

impl SpeedSpec {
    /// Parses the command-line form.
    pub fn parse(text: &str) -> Result<Self, SpeedError> {
        let err = |rule: &str| SpeedError::Spec {
            text: text.to_string(),
            rule: rule.to_string(),
        };
        let numbers = |list: &str| -> Result<Vec<f64>, SpeedError> {
            list.split(',')
                .map(|s| {
                    s.trim()
                        .parse::<f64>()
                        .map_err(|_| err(&format!("`{s}` is not a number")))
                })
                .collect()
        };
        let (kind, rest) = text.split_once(':').unwrap_or((text, ""));
        match kind {
            "eq25" if rest.is_empty() => Ok(SpeedSpec::Eq25),
            "eq25-continuous" if rest.is_empty() => Ok(SpeedSpec::Eq25Continuous),
            "const" => match numbers(rest)?.as_slice() {
                [rpm] => Ok(SpeedSpec::Constant { speed_rpm: *rpm }),
                _ => Err(err("expected const:RPM")),
            },
            "poly" => Ok(SpeedSpec::Polynomial {
                coefficients_rpm: numbers(rest)?,
                below_zero: BelowZero::Reject,
            }),
            "csv" if !rest.is_empty() => Ok(SpeedSpec::Table {
                path: PathBuf::from(rest),
            }),
            "sine" => match numbers(rest)?.as_slice() {
                [mean, amp, f] => Ok(SpeedSpec::Sinusoid {
                    mean_rpm: *mean,
                    amplitude_rpm: *amp,
                    frequency_hz: *f,
                    phase_deg: 0.0,
                }),
                [mean, amp, f, ph] => Ok(SpeedSpec::Sinusoid {
                    mean_rpm: *mean,
                    amplitude_rpm: *amp,
                    frequency_hz: *f,
                    phase_deg: *ph,
                }),
                _ => Err(err("expected sine:MEAN_RPM,AMPLITUDE_RPM,FREQ_HZ[,PHASE_DEG]")),
            },
            _ => Err(err(
                "expected eq25, eq25-continuous, const:RPM, poly:c_n,…,c_0, csv:FILE or sine:MEAN,AMP,FREQ_HZ",
            )),
        }
    }

    /// Validates the description into a profile usable on `0 ≤ t ≤ duration_s`.
    pub fn build(&self, duration_s: f64) -> Result<SpeedProfile, SpeedError> {
        Ok(match self {
            SpeedSpec::Eq25 => SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal)),
            SpeedSpec::Eq25Continuous => SpeedProfile::Eq25(Eq25::new(Eq25Variant::Continuous)),
            SpeedSpec::Constant { speed_rpm } => {
                ensure(
                    speed_rpm.is_finite(),
                    "speed_rpm",
                    "must be a finite number",
                )?;
                if *speed_rpm < 0.0 {
                    return Err(SpeedError::Negative {
                        time_s: 0.0,
                        speed_rpm: *speed_rpm,
                    });
                }
                SpeedProfile::Constant {
                    speed_rpm: *speed_rpm,
                }
            }
            SpeedSpec::Polynomial {
                coefficients_rpm,
                below_zero,
            } => SpeedProfile::Polynomial(Polynomial::with_policy(
                coefficients_rpm.clone(),
                duration_s,
                *below_zero,
            )?),
            SpeedSpec::Table { path } => SpeedProfile::Tabulated(Tabulated::from_csv(path)?),
            SpeedSpec::Sinusoid {
                mean_rpm,
                amplitude_rpm,
                frequency_hz,
                phase_deg,
            } => SpeedProfile::Sinusoid(Sinusoid::new(
                *mean_rpm,
                *amplitude_rpm,
                *frequency_hz,
                phase_deg.to_radians(),
            )?),
        })
    }

    /// The Sec. 4.2 quartic fitted to the outer-ring-fault experiment, as printed.
    pub fn paper_outer_quartic() -> Self {
        SpeedSpec::Polynomial {
            coefficients_rpm: vec![-0.002, 0.2535, -11.7572, 232.4658, -2.0618e-4],
            below_zero: BelowZero::Reject,
        }
    }

    /// The Sec. 4.2 quartic fitted to the inner-ring-fault experiment, as printed.
    pub fn paper_inner_quartic() -> Self {
        SpeedSpec::Polynomial {
            coefficients_rpm: vec![-0.0028, 0.3423, -14.3913, 251.987, -6.0213e-4],
            below_zero: BelowZero::Reject,
        }
    }
}
