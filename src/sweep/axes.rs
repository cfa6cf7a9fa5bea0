//! The `[axes]` table: lists of values that multiply out into tasks.
//!
//! Axes multiply in this fixed order, the last varying fastest: bearing,
//! variant, speed, fault, fault_size_mm, fault_bearing, snr_db, then the
//! replicates (`replicates = N`, or the listed `seeds`). A healthy bearing
//! has no fault size or faulty side, so those two axes do not multiply the
//! healthy tasks: "none" plus three faults over two sizes is seven
//! simulations per noise level and replicate, not eight.

use std::collections::{HashMap, HashSet};

use crate::bearing::{fault_name, Family};
use crate::model::{Side, Variant};
use crate::simulation::{NoiseEnvelope, NoiseSpec, SimulationSpec};
use crate::speed::SpeedSpec;

use super::task::{derived_seed, serde_name, speed_label, task_id, task_key, Replica};
use super::{Task, TaskParams};

/// The `[axes]` table. An absent axis keeps the `[simulation]` value; a
/// present one must list at least one value, each once.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axes {
    /// Bearing presets or files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing: Option<Vec<String>>,
    /// Model variants.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<Vec<Variant>>,
    /// Speed profiles, as in a case file (`{ profile = "eq25" }`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<Vec<SpeedSpec>>,
    /// Fault kinds (`"none"` is the healthy bearing).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "crate::bearing::or_none::list"
    )]
    pub fault: Option<Vec<Option<Family>>>,
    /// Fault widths L0, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fault_size_mm: Option<Vec<f64>>,
    /// Bearings carrying the fault.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fault_bearing: Option<Vec<Side>>,
    /// Noise SNRs, dB, or `"none"` for a clean record; the noise envelope
    /// is `[simulation].noise`'s, else follows-speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snr_db: Option<Vec<Snr>>,
    /// Replicates per parameter set, each with a seed derived from the
    /// sweep seed (`[simulation].seed`) and the task id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicates: Option<u32>,
    /// Noise seeds used as given, instead of `replicates`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<Vec<u64>>,
}

/// A value of the SNR axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Snr {
    /// No noise.
    Clean,
    /// Noise at this SNR, dB.
    Db(f64),
}

impl serde::Serialize for Snr {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Snr::Clean => s.serialize_str("none"),
            Snr::Db(db) => s.serialize_f64(*db),
        }
    }
}

impl<'de> serde::Deserialize<'de> for Snr {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Snr;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an SNR in dB or \"none\" (no noise)")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Snr, E> {
                Ok(Snr::Db(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Snr, E> {
                Ok(Snr::Db(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Snr, E> {
                Ok(Snr::Db(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Snr, E> {
                match v {
                    "none" => Ok(Snr::Clean),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// An axis of a sweep, as named in `[axes]`, on the command line (`--x`)
/// and in the manifest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    Bearing,
    Variant,
    Speed,
    Fault,
    FaultSize,
    FaultBearing,
    Snr,
    Replicate,
}

impl Axis {
    /// Every axis, in multiplication order.
    pub const ALL: [Axis; 8] = [
        Axis::Bearing,
        Axis::Variant,
        Axis::Speed,
        Axis::Fault,
        Axis::FaultSize,
        Axis::FaultBearing,
        Axis::Snr,
        Axis::Replicate,
    ];

    /// The name as written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Axis::Bearing => "bearing",
            Axis::Variant => "variant",
            Axis::Speed => "speed",
            Axis::Fault => "fault",
            Axis::FaultSize => "fault_size_mm",
            Axis::FaultBearing => "fault_bearing",
            Axis::Snr => "snr_db",
            Axis::Replicate => "replicate",
        }
    }

    /// The axis called `name` (`seeds` and `replicates` are `replicate`).
    pub fn parse(name: &str) -> Option<Axis> {
        match name {
            "seeds" | "seed" | "replicates" => Some(Axis::Replicate),
            _ => Axis::ALL.into_iter().find(|a| a.name() == name),
        }
    }

    /// A task's value on this axis as text (`healthy` where a fault size or
    /// side does not apply, `clean` for a record without noise).
    pub fn label(self, p: &TaskParams) -> String {
        match self {
            Axis::Bearing => p.bearing.clone(),
            Axis::Variant => serde_name(&p.variant),
            Axis::Speed => p.speed.clone(),
            Axis::Fault => fault_name(p.fault).to_string(),
            Axis::FaultSize => p
                .fault_size_mm
                .map_or_else(|| "healthy".into(), |s| s.to_string()),
            Axis::FaultBearing => p
                .fault_bearing
                .map_or_else(|| "healthy".into(), |s| serde_name(&s)),
            Axis::Snr => p.snr_db.map_or_else(|| "clean".into(), |s| s.to_string()),
            Axis::Replicate => match p.replicate {
                Some(r) => r.to_string(),
                None => format!("seed {}", p.seed),
            },
        }
    }
}

/// A rule an `[axes]` value breaks: the key and the rule.
pub type AxisError = (String, String);

impl Axes {
    /// The axes that list more than one value, in multiplication order.
    pub fn varied(&self) -> Vec<Axis> {
        let many = |n: Option<usize>| n.is_some_and(|n| n > 1);
        Axis::ALL
            .into_iter()
            .filter(|a| match a {
                Axis::Bearing => many(self.bearing.as_ref().map(Vec::len)),
                Axis::Variant => many(self.variant.as_ref().map(Vec::len)),
                Axis::Speed => many(self.speed.as_ref().map(Vec::len)),
                Axis::Fault => many(self.fault.as_ref().map(Vec::len)),
                Axis::FaultSize => many(self.fault_size_mm.as_ref().map(Vec::len)),
                Axis::FaultBearing => many(self.fault_bearing.as_ref().map(Vec::len)),
                Axis::Snr => many(self.snr_db.as_ref().map(Vec::len)),
                Axis::Replicate => {
                    self.replicates.is_some_and(|r| r > 1)
                        || many(self.seeds.as_ref().map(Vec::len))
                }
            })
            .collect()
    }

    /// Every task of the sweep over `base`, in plan order.
    pub fn expand(&self, base: &SimulationSpec) -> Result<Vec<Task>, AxisError> {
        let bearings = listed("bearing", &self.bearing, &base.bearing, |b| b.clone())?;
        let variants = listed("variant", &self.variant, &base.variant, serde_name)?;
        let speeds = listed("speed", &self.speed, &base.speed, speed_label)?;
        let faults = listed("fault", &self.fault, &base.fault, |f| {
            fault_name(*f).to_string()
        })?;
        let sizes = listed(
            "fault_size_mm",
            &self.fault_size_mm,
            &base.fault_size_mm,
            |s| s.to_string(),
        )?;
        let sides = listed(
            "fault_bearing",
            &self.fault_bearing,
            &base.fault_bearing,
            serde_name,
        )?;
        let base_snr = base.noise.map_or(Snr::Clean, |n| Snr::Db(n.snr_db));
        let snrs = listed("snr_db", &self.snr_db, &base_snr, |s| match s {
            Snr::Clean => "none".into(),
            Snr::Db(db) => db.to_string(),
        })?;
        let replicas = self.replicas()?;
        let envelope = base
            .noise
            .map_or(NoiseEnvelope::FollowsSpeed, |n| n.envelope);

        let dims = [
            bearings.len(),
            variants.len(),
            speeds.len(),
            faults.len(),
            sizes.len(),
            sides.len(),
            snrs.len(),
            replicas.len(),
        ];
        let total: usize = dims.iter().product();
        let mut tasks = Vec::new();
        let mut keys: HashMap<String, String> = HashMap::new();
        let mut digits = [0usize; 8];
        for flat in 0..total {
            let mut rest = flat;
            for (d, n) in digits.iter_mut().zip(dims).rev() {
                *d = rest % n;
                rest /= n;
            }
            let fault = faults[digits[3]];
            let healthy = fault.is_none();
            let mut spec = base.clone();
            spec.bearing = bearings[digits[0]].clone();
            spec.variant = variants[digits[1]];
            spec.speed = speeds[digits[2]].clone();
            spec.fault = fault;
            if !healthy {
                spec.fault_size_mm = sizes[digits[4]];
                spec.fault_bearing = sides[digits[5]];
            }
            spec.noise = match snrs[digits[6]] {
                Snr::Clean => None,
                Snr::Db(snr_db) => Some(NoiseSpec { snr_db, envelope }),
            };
            let replica = replicas[digits[7]];
            let key = task_key(&spec, replica);
            let id = task_id(&key);
            match keys.get(&id) {
                // The same healthy simulation under another fault size or side.
                Some(seen) if *seen == key => continue,
                Some(_) => {
                    return Err((
                        "axes".into(),
                        format!(
                            "give two different tasks the same id {id} (a SHA-256 prefix \
                             collision): change any value of the sweep"
                        ),
                    ))
                }
                None => {
                    keys.insert(id.clone(), key);
                }
            }
            let (replicate, seed) = match replica {
                Replica::Derived(r) => (Some(r), derived_seed(base.seed, &id)),
                Replica::Listed(seed) => (None, seed),
            };
            spec.seed = seed;
            let params = TaskParams {
                bearing: spec.bearing.clone(),
                variant: spec.variant,
                speed: speed_label(&spec.speed),
                fault,
                fault_size_mm: (!healthy).then_some(spec.fault_size_mm),
                fault_bearing: (!healthy).then_some(spec.fault_bearing),
                snr_db: spec.noise.map(|n| n.snr_db),
                replicate,
                seed,
            };
            tasks.push(Task {
                index: tasks.len(),
                id,
                params,
                spec,
            });
        }
        Ok(tasks)
    }

    fn replicas(&self) -> Result<Vec<Replica>, AxisError> {
        match (self.replicates, &self.seeds) {
            (Some(_), Some(_)) => Err((
                "axes.seeds".into(),
                "and `axes.replicates` both set: list the seeds, or give a replicate count \
                 whose seeds are derived from the sweep seed, not both"
                    .into(),
            )),
            (Some(0), None) => Err(("axes.replicates".into(), "must be at least 1".into())),
            (Some(n), None) => Ok((0..n).map(Replica::Derived).collect()),
            (None, Some(seeds)) => {
                let seeds = listed("seeds", &Some(seeds.clone()), &0, |s| s.to_string())?;
                Ok(seeds.into_iter().map(Replica::Listed).collect())
            }
            (None, None) => Ok(vec![Replica::Derived(0)]),
        }
    }
}

/// The values of axis `name`: the listed ones, each once, or the base's.
fn listed<T: Clone>(
    name: &str,
    values: &Option<Vec<T>>,
    base: &T,
    text: impl Fn(&T) -> String,
) -> Result<Vec<T>, AxisError> {
    let Some(values) = values else {
        return Ok(vec![base.clone()]);
    };
    let key = format!("axes.{name}");
    if values.is_empty() {
        return Err((
            key,
            "is empty: list at least one value, or leave the axis out to keep the \
             [simulation] value"
                .into(),
        ));
    }
    let mut seen = HashSet::new();
    for v in values {
        let t = text(v);
        if !seen.insert(t.clone()) {
            return Err((key, format!("lists `{t}` twice")));
        }
    }
    Ok(values.clone())
}
