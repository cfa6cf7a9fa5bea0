//! One task of a sweep: its parameters, its stable id and its seed.
//!
//! The id is the first [`ID_HEX_DIGITS`] hex digits of the SHA-256 of the
//! task's key: text this module defines, one `name=value` line per
//! parameter in a fixed order, numbers in Rust's shortest round-trip form
//! (the same on every platform). The id therefore depends on the task's
//! parameters only, not on the machine, the shard layout or the position
//! of the task in the file. A task's noise seed is the first 8 bytes
//! (little-endian) of the SHA-256 of the sweep seed and the id, unless the
//! sweep lists its seeds (`axes.seeds`), which are then used as given.

use crate::bearing::fault_name;
use crate::bearing::Family;
use crate::model::{Side, Variant};
use crate::simulation::SimulationSpec;
use crate::speed::{BelowZero, SpeedSpec};

use super::digest::{sha256_hex, sha256_u64};

/// Hex digits of a task id: 64 bits, so that even a million tasks collide
/// with a chance below 3e-8 (and a collision is refused, not overwritten).
pub const ID_HEX_DIGITS: usize = 16;

/// First line of every task key: names the scheme, so that a change of it
/// changes every id instead of silently reusing them.
const KEY_SCHEME: &str = "axlebox-sweep-task-v1";
/// First line of the text a derived seed is hashed from.
const SEED_SCHEME: &str = "axlebox-sweep-seed-v1";

/// The parameters that tell one task of a sweep from another, as written
/// in its record and in the manifest.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskParams {
    /// Bearing preset or file.
    pub bearing: String,
    /// Model variant.
    pub variant: Variant,
    /// Speed profile, in the command-line form (`poly:500,1500`).
    pub speed: String,
    /// Fault family, or `"none"`.
    #[serde(with = "crate::bearing::or_none")]
    pub fault: Option<Family>,
    /// Fault width L0, mm; `None` for a healthy bearing.
    pub fault_size_mm: Option<f64>,
    /// Bearing with the fault; `None` for a healthy bearing.
    pub fault_bearing: Option<Side>,
    /// Measurement-noise SNR, dB; `None` for a clean record.
    pub snr_db: Option<f64>,
    /// Replicate number (0-based) when seeds are derived; `None` when the
    /// sweep lists its seeds.
    pub replicate: Option<u32>,
    /// The noise seed the record was simulated with.
    pub seed: u64,
}

/// A task: position in plan order, id, parameters, and the complete
/// simulation it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// 0-based position in plan order.
    pub index: usize,
    /// Stable id (see the module documentation).
    pub id: String,
    /// Parameters.
    pub params: TaskParams,
    /// The simulation, seed included.
    pub spec: SimulationSpec,
}

/// Where a task's seed comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Replica {
    /// Replicate `r`: the seed is derived from the sweep seed and the id.
    Derived(u32),
    /// A seed the sweep lists, used as given.
    Listed(u64),
}

/// The key of a task whose simulation is `spec` (its seed aside) and whose
/// seed comes from `replica`.
pub fn task_key(spec: &SimulationSpec, replica: Replica) -> String {
    let mut lines = vec![
        KEY_SCHEME.to_string(),
        format!("bearing={}", spec.bearing),
        format!("variant={}", serde_name(&spec.variant)),
        format!("speed={}", speed_label(&spec.speed)),
        format!("fault={}", fault_name(spec.fault)),
    ];
    if spec.fault.is_some() {
        lines.push(format!("fault_size_mm={}", spec.fault_size_mm));
        lines.push(format!("fault_bearing={}", serde_name(&spec.fault_bearing)));
        if let Some(angle) = spec.fault_angle_deg {
            lines.push(format!("fault_angle_deg={angle}"));
        }
    }
    lines.push(format!("duration_s={}", spec.duration_s));
    lines.push(format!("fs_hz={}", spec.fs_hz));
    match &spec.noise {
        Some(noise) => {
            lines.push(format!("snr_db={}", noise.snr_db));
            lines.push(format!("noise_envelope={}", serde_name(&noise.envelope)));
        }
        None => lines.push("snr_db=none".into()),
    }
    match replica {
        Replica::Derived(r) => lines.push(format!("replicate={r}")),
        Replica::Listed(seed) => lines.push(format!("seed={seed}")),
    }
    lines.join("\n") + "\n"
}

/// The id of a task key.
pub fn task_id(key: &str) -> String {
    sha256_hex(key.as_bytes())[..ID_HEX_DIGITS].to_string()
}

/// The seed of task `id` in a sweep whose seed is `sweep_seed`.
pub fn derived_seed(sweep_seed: u64, id: &str) -> u64 {
    sha256_u64(format!("{SEED_SCHEME}\n{sweep_seed}\n{id}\n").as_bytes())
}

/// Whether `text` has the shape of a task id.
pub fn looks_like_id(text: &str) -> bool {
    text.len() == ID_HEX_DIGITS && text.bytes().all(|b| b.is_ascii_hexdigit())
}

/// The name serde gives a unit variant (`"paper"`, `"follows-speed"`).
pub(crate) fn serde_name<T: serde::Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => String::new(),
    }
}

/// A speed profile in the command-line form of `--speed`.
pub fn speed_label(speed: &SpeedSpec) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    match speed {
        SpeedSpec::Eq25 => "eq25".into(),
        SpeedSpec::Eq25Continuous => "eq25-continuous".into(),
        SpeedSpec::Constant { speed_rpm } => format!("const:{speed_rpm}"),
        SpeedSpec::Polynomial {
            coefficients_rpm,
            below_zero,
        } => match below_zero {
            BelowZero::Reject => format!("poly:{}", list(coefficients_rpm)),
            BelowZero::HoldAtRest => format!("poly:{}:hold-at-rest", list(coefficients_rpm)),
        },
        SpeedSpec::Table { path } => format!("csv:{}", path.display()),
        SpeedSpec::Sinusoid {
            mean_rpm,
            amplitude_rpm,
            frequency_hz,
            phase_deg,
        } => {
            let mut s = format!("sine:{mean_rpm},{amplitude_rpm},{frequency_hz}");
            if *phase_deg != 0.0 {
                s.push_str(&format!(",{phase_deg}"));
            }
            s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::{default_integrator, NoiseEnvelope, NoiseSpec};

    fn spec() -> SimulationSpec {
        SimulationSpec {
            speed: SpeedSpec::Polynomial {
                coefficients_rpm: vec![500.0, 1500.0],
                below_zero: BelowZero::Reject,
            },
            duration_s: 2.0,
            fs_hz: 51200.0,
            integrator: default_integrator(),
            noise: Some(NoiseSpec {
                snr_db: 10.0,
                envelope: NoiseEnvelope::FollowsSpeed,
            }),
            seed: 99,
            ..SimulationSpec::default()
        }
    }

    #[test]
    fn the_key_is_the_documented_text() {
        assert_eq!(
            task_key(&spec(), Replica::Derived(2)),
            "axlebox-sweep-task-v1\nbearing=crh-axlebox\nvariant=paper\n\
             speed=poly:500,1500\nfault=outer\nfault_size_mm=1\nfault_bearing=right\n\
             duration_s=2\nfs_hz=51200\nsnr_db=10\nnoise_envelope=follows-speed\n\
             replicate=2\n"
        );
    }

    /// Golden values from an independent implementation, Python's hashlib:
    /// `hashlib.sha256(key.encode()).hexdigest()[:16]` for the key above,
    /// and `int.from_bytes(hashlib.sha256(f"axlebox-sweep-seed-v1\n2024\n{id}\n"
    /// .encode()).digest()[:8], "little")` for the seed.
    #[test]
    fn ids_and_seeds_match_an_independent_implementation() {
        let id = task_id(&task_key(&spec(), Replica::Derived(2)));
        assert_eq!(id, GOLDEN_ID);
        assert_eq!(derived_seed(2024, &id), GOLDEN_SEED);
        assert!(looks_like_id(&id));
    }
    const GOLDEN_ID: &str = "fa54af87cfc418c6";
    const GOLDEN_SEED: u64 = 17454666290637863432;

    #[test]
    fn the_seed_and_everything_a_healthy_bearing_ignores_stay_out_of_the_key() {
        let mut other_seed = spec();
        other_seed.seed = 7;
        assert_eq!(
            task_key(&spec(), Replica::Derived(0)),
            task_key(&other_seed, Replica::Derived(0))
        );
        let mut healthy = spec();
        healthy.fault = None;
        let mut healthy_other_size = healthy.clone();
        healthy_other_size.fault_size_mm = 3.0;
        healthy_other_size.fault_bearing = Side::Left;
        let key = task_key(&healthy, Replica::Derived(0));
        assert_eq!(key, task_key(&healthy_other_size, Replica::Derived(0)));
        assert!(!key.contains("fault_size_mm"), "{key}");
    }

    #[test]
    fn every_parameter_changes_the_id() {
        let base = task_id(&task_key(&spec(), Replica::Derived(0)));
        let mut changed: Vec<SimulationSpec> = Vec::new();
        let mut s = spec();
        s.bearing = "bearing.toml".into();
        changed.push(s);
        let mut s = spec();
        s.variant = Variant::Consistent;
        changed.push(s);
        let mut s = spec();
        s.speed = SpeedSpec::Eq25;
        changed.push(s);
        let mut s = spec();
        s.fault = Some(Family::Inner);
        changed.push(s);
        let mut s = spec();
        s.fault_size_mm = 0.5;
        changed.push(s);
        let mut s = spec();
        s.fault_bearing = Side::Left;
        changed.push(s);
        let mut s = spec();
        s.duration_s = 2.5;
        changed.push(s);
        let mut s = spec();
        s.fs_hz = 102400.0;
        changed.push(s);
        let mut s = spec();
        s.noise = None;
        changed.push(s);
        let mut ids: Vec<String> = changed
            .iter()
            .map(|s| task_id(&task_key(s, Replica::Derived(0))))
            .collect();
        ids.push(task_id(&task_key(&spec(), Replica::Derived(1))));
        ids.push(task_id(&task_key(&spec(), Replica::Listed(0))));
        for id in &ids {
            assert_ne!(*id, base);
        }
        let mut unique = ids.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), ids.len());
    }

    #[test]
    fn speed_labels_are_the_command_line_forms() {
        for text in [
            "eq25",
            "eq25-continuous",
            "const:1800",
            "poly:-0.002,0.2535,1.5",
            "csv:speeds/run.csv",
            "sine:1500,300,0.5",
            "sine:1500,300,0.5,90",
        ] {
            assert_eq!(speed_label(&SpeedSpec::parse(text).unwrap()), text);
        }
    }
}
