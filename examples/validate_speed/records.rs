//! The records scored: every run of every shipped case (simulated, with its
//! truth), the Eq. 25 fault records again at 51.2 kHz with 0 dB of noise,
//! and every vibration file of `../shared/realdata`.
//!
//! Simulated records are written to `target/validate_speed/<record>.wav`
//! (two float32 channels: the case's analysed channel and
//! `shaft_speed_rpm`), where the comparison script reads them; a record
//! whose `<record>.spec.json` still matches its simulation is read back
//! instead of simulated again. The tracker gets the float32 samples, the
//! same ones the comparison tracker reads.

use std::path::{Path, PathBuf};

use axlebox::bearing::{self, CharacteristicOrders};
use axlebox::case::{list_cases, load_case, AnalysedChannel, Case};
use axlebox::io::{read_recording, ChannelSelector, ReadOptions, WavSink};
use axlebox::replication::simulate_channel;
use axlebox::simulation::{NoiseEnvelope, NoiseSpec, Simulation, SimulationSpec};
use axlebox::tracker::Family;
use indicatif::ProgressBar;

use crate::realdata;
use crate::score::TruthCurve;

/// Rate of the second set of Eq. 25 fault records, Hz: the rig's (Sec. 4.1).
const LOW_RATE_HZ: f64 = 51_200.0;
/// Their noise: 0 dB, amplitude following the speed (the 60 s cases' site
/// noise, Sec. 4.2).
const LOW_RATE_NOISE: NoiseSpec = NoiseSpec {
    snr_db: 0.0,
    envelope: NoiseEnvelope::FollowsSpeed,
};
/// The Eq. 25 cases re-run at [`LOW_RATE_HZ`] with [`LOW_RATE_NOISE`].
const LOW_RATE_CASES: [&str; 3] = ["eq25-outer", "eq25-inner", "eq25-roller"];

/// How a record is produced.
pub enum Source {
    /// A case run, simulated.
    Simulated {
        spec: Box<SimulationSpec>,
        channel: AnalysedChannel,
    },
    /// A file of `../shared/realdata` with its manifest row.
    Real(Box<realdata::Case>),
}

/// One record to score.
pub struct RecordPlan {
    /// Name in the tables.
    pub name: String,
    /// The fault family the record is known to carry, if any.
    pub known: Option<Family>,
    pub source: Source,
}

/// A record in memory.
pub struct Record {
    pub samples: Vec<f64>,
    pub fs_hz: f64,
    pub truth: TruthCurve,
    /// What the truth is, for the table: "truth channel", "stated 1797 rpm"…
    pub reference: String,
    pub orders: CharacteristicOrders,
    /// The WAV the comparison script reads, relative to the repository.
    pub wav: PathBuf,
    /// Channel of `wav` holding the vibration, and the truth's (None: the
    /// truth is the constant `reference_rpm`).
    pub channel: usize,
    pub truth_channel: Option<usize>,
    pub reference_rpm: Option<f64>,
    /// Whether the record was simulated in this run (false: read back).
    pub simulated_now: bool,
}

/// A real file's family: a ball defect strikes both races (2×BSF).
fn real_family(family: Option<bearing::Family>) -> Option<Family> {
    family.map(|f| match f {
        bearing::Family::Outer => Family::Outer,
        bearing::Family::Inner => Family::Inner,
        bearing::Family::Roller => Family::RollerBothRaces,
    })
}

/// The family's fundamental order (the comparison tracker's comb).
pub fn family_order(f: Family, o: &CharacteristicOrders) -> f64 {
    match f {
        Family::Shaft | Family::ShaftEnvelope => 1.0,
        Family::Outer => o.bpfo,
        Family::Inner => o.bpfi,
        Family::RollerBothRaces => 2.0 * o.bsf,
        Family::RollerSpin => o.bsf,
    }
}

/// Every case run, then the low-rate Eq. 25 records, then the real files
/// (when `realdata` is given).
pub fn plans(cases_dir: &Path, realdata: Option<&Path>) -> Result<Vec<RecordPlan>, String> {
    let mut out = Vec::new();
    let mut cases: Vec<Case> = Vec::new();
    for path in list_cases(cases_dir).map_err(|e| e.to_string())? {
        cases.push(load_case(&path).map_err(|e| e.to_string())?);
    }
    for case in &cases {
        let several_sizes = case.sweep.fault_sizes_mm.len() > 1;
        for spec in case.runs() {
            let mut name = format!("{} {}", case.id, spec.variant.name());
            if several_sizes {
                name.push_str(&format!(" {} mm", spec.fault_size_mm));
            }
            out.push(simulated(name, spec, case.analysis.channel));
        }
    }
    for id in LOW_RATE_CASES {
        let Some(case) = cases.iter().find(|c| c.id == id) else {
            return Err(format!("{}: no case {id}", cases_dir.display()));
        };
        for mut spec in case.runs() {
            spec.fs_hz = LOW_RATE_HZ;
            spec.noise = Some(LOW_RATE_NOISE);
            let name = format!("{id} {} 51.2 kHz 0 dB", spec.variant.name());
            out.push(simulated(name, spec, case.analysis.channel));
        }
    }
    if let Some(dir) = realdata {
        for case in realdata::cases(dir)? {
            let stem = Path::new(&case.converted)
                .file_stem()
                .map_or(case.converted.clone(), |s| s.to_string_lossy().into_owned());
            let stem = stem
                .trim_start_matches("12k_Drive_End_")
                .trim_end_matches("_DE");
            out.push(RecordPlan {
                name: format!("{} {stem}", case.set.to_lowercase()),
                known: real_family(case.expected),
                source: Source::Real(Box::new(case)),
            });
        }
    }
    Ok(out)
}

fn simulated(name: String, spec: SimulationSpec, channel: AnalysedChannel) -> RecordPlan {
    RecordPlan {
        name,
        // The line the variant produces (BSF under the paper's literal
        // roller rule, 2×BSF with physical kinematics), as the replication's
        // speed checks use.
        known: spec.fault_line().map(Family::from),
        source: Source::Simulated {
            spec: Box::new(spec),
            channel,
        },
    }
}

/// File name of a record: its table name with spaces as `_`.
fn file_stem(name: &str) -> String {
    name.replace(' ', "_")
}

/// Produces the record: simulates it (or reads back a matching earlier
/// run) into `out_dir`, or reads the real file.
pub fn load(plan: &RecordPlan, out_dir: &Path, repo: &Path) -> Result<Record, String> {
    match &plan.source {
        Source::Simulated { spec, channel } => load_simulated(plan, spec, *channel, out_dir, repo),
        Source::Real(case) => load_real(case, repo),
    }
}

fn load_simulated(
    plan: &RecordPlan,
    spec: &SimulationSpec,
    channel: AnalysedChannel,
    out_dir: &Path,
    repo: &Path,
) -> Result<Record, String> {
    let stem = file_stem(&plan.name);
    let wav = out_dir.join(format!("{stem}.wav"));
    let spec_path = out_dir.join(format!("{stem}.spec.json"));
    let spec_text = serde_json::to_string_pretty(&(spec, channel)).map_err(|e| e.to_string())?;
    let fs_hz = spec.fs_hz;
    let cached = wav.exists() && std::fs::read_to_string(&spec_path).is_ok_and(|t| t == spec_text);
    let (samples, truth, simulated_now) = if cached {
        let read = |c: usize| {
            read_recording(
                &wav,
                &ReadOptions {
                    channel: Some(ChannelSelector::Index(c)),
                    ..ReadOptions::default()
                },
            )
            .map(|r| r.samples)
            .map_err(|e| e.to_string())
        };
        let truth: Vec<f32> = read(1)?.into_iter().map(|v| v as f32).collect();
        (read(0)?, truth, false)
    } else {
        let (x, sim): (Vec<f64>, Simulation) =
            simulate_channel(spec, channel, &ProgressBar::hidden()).map_err(|e| e.to_string())?;
        let truth: Vec<f32> = (0..x.len())
            .map(|i| sim.speed().speed_rpm(i as f64 / fs_hz) as f32)
            .collect();
        // The tracker reads what the WAV holds: float32.
        let x: Vec<f64> = x.iter().map(|&v| f64::from(v as f32)).collect();
        let mut sink = WavSink::create(&wav, fs_hz.round() as u32, 2).map_err(|e| e.to_string())?;
        for (&v, &w) in x.iter().zip(&truth) {
            sink.write_frame(&[v as f32, w])
                .map_err(|e| e.to_string())?;
        }
        sink.finish().map_err(|e| e.to_string())?;
        std::fs::write(&spec_path, &spec_text)
            .map_err(|e| format!("{}: {e}", spec_path.display()))?;
        (x, truth, true)
    };
    let orders = Simulation::new(spec).map_err(|e| e.to_string())?.orders();
    Ok(Record {
        samples,
        fs_hz,
        truth: TruthCurve::Sampled {
            speed_rpm: truth,
            fs_hz,
        },
        reference: "truth channel".into(),
        orders,
        wav: wav.strip_prefix(repo).unwrap_or(&wav).to_path_buf(),
        channel: 0,
        truth_channel: Some(1),
        reference_rpm: None,
        simulated_now,
    })
}

fn load_real(case: &realdata::Case, repo: &Path) -> Result<Record, String> {
    let dir = realdata::realdata_dir();
    let path = dir.join(&case.converted);
    let rec = read_recording(&path, &ReadOptions::default()).map_err(|e| e.to_string())?;
    // MFPT's 1500 rpm is nominal ("25 Hz input shaft"): its shaft runs at
    // the line its own spectrum shows (1485–1492 rpm), which is the truth
    // here; CWRU's rpm was measured with the data, IMS's is nominal.
    let (rpm, reference) = if case.set == "MFPT" {
        let rpm = realdata::measured_shaft_rpm(&dir, case)?;
        (rpm, format!("shaft line {rpm:.1} rpm"))
    } else {
        (case.rpm, format!("stated {:.0} rpm", case.rpm))
    };
    let wav = path.canonicalize().unwrap_or(path);
    let repo = repo.canonicalize().unwrap_or(repo.to_path_buf());
    Ok(Record {
        samples: rec.samples,
        fs_hz: rec.fs_hz,
        truth: TruthCurve::Constant { speed_rpm: rpm },
        reference,
        orders: case.orders,
        wav: relative_to(&wav, &repo),
        channel: 0,
        truth_channel: None,
        reference_rpm: Some(rpm),
        simulated_now: false,
    })
}

/// `path` relative to `base` (with `..` steps), for a portable list.
fn relative_to(path: &Path, base: &Path) -> PathBuf {
    let p: Vec<_> = path.components().collect();
    let b: Vec<_> = base.components().collect();
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c);
    }
    out
}
