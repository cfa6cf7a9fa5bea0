//! Shared by `examples/validate_realdata` and the real-data tests
//! (`tests/{analyze,io,tracker}_realdata.rs`):
//! runs the analysis on every vibration file of `shared/realdata` with its
//! manifest rpm and bearing orders.

// Each includer (the example, the test) uses a different part of it.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use axlebox::analysis::{analyze, Analysis, AnalysisOptions};
use axlebox::bearing::CharacteristicOrders;
use axlebox::bearing::Family;
use axlebox::io::{read_recording, ReadOptions};
use axlebox::speed::SpeedProfile;

/// The README's "clearly visible" mark: env score ≥ 20.
pub const CLEAR_ENV_SCORE: f64 = 20.0;

/// Bound on the 1× order error for clearly visible faults: 1 %, the 60 s
/// cases' bound (real bearings slip by 1–2 %, so the windows are wider).
pub const CLEAR_ORDER_REL_TOL: f64 = 0.01;

/// `../shared/realdata` next to the repository, or `$AXLEBOX_REALDATA`
/// when set (for checkouts that live elsewhere, e.g. git worktrees).
pub fn realdata_dir() -> PathBuf {
    match std::env::var_os("AXLEBOX_REALDATA") {
        Some(dir) => PathBuf::from(dir),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/realdata"),
    }
}

/// One manifest row we analyse.
#[derive(Debug, Clone)]
pub struct Case {
    pub converted: String,
    pub set: String,
    pub fault: String,
    /// The family the file's fault belongs to (`None`: healthy).
    pub expected: Option<Family>,
    pub rpm: f64,
    pub orders: CharacteristicOrders,
    /// README env score for the file's own fault line (None: healthy).
    pub env: Option<f64>,
}

/// Result of one case.
pub struct Outcome {
    pub case: Case,
    pub analysis: Result<Analysis, String>,
}

impl Outcome {
    /// Verdict found (the outer `None` on error).
    pub fn found(&self) -> Option<Option<Family>> {
        self.analysis.as_ref().ok().map(|a| a.diagnosis.kind)
    }

    /// The expected family's main line: k = 1, or k = 2 (2×BSF) for a
    /// roller fault. (order rel. error, snr dB).
    pub fn main_line(&self) -> Option<(usize, f64, f64)> {
        let a = self.analysis.as_ref().ok()?;
        let family = self.case.expected?;
        let k = axlebox::diagnosis::main_harmonics(family);
        let f = a.faults.iter().find(|f| f.kind == family)?;
        let h = f.harmonics.iter().find(|h| h.k == k)?;
        Some((k, h.rel_error, h.snr_db))
    }

    /// Whether the file must pass (a clearly visible CWRU or MFPT fault).
    pub fn required(&self) -> bool {
        self.case.set != "IMS" && self.case.env.is_some_and(|e| e >= CLEAR_ENV_SCORE)
    }

    /// Right verdict with the main line within tolerance.
    pub fn passes(&self) -> bool {
        self.found() == Some(self.case.expected)
            && self
                .main_line()
                .is_none_or(|(_, e, _)| e.abs() <= CLEAR_ORDER_REL_TOL)
    }
}

fn expected_family(fault: &str) -> Option<Family> {
    if fault.starts_with("inner") {
        Some(Family::Inner)
    } else if fault.starts_with("outer") {
        Some(Family::Outer)
    } else if fault.starts_with("ball") {
        Some(Family::Roller)
    } else {
        None
    }
}

/// env scores from the README: "`converted/…wav`: … env BPFO a / BPFI b / 2BSF c".
fn env_scores(readme: &str) -> HashMap<String, (f64, f64, f64)> {
    let mut out = HashMap::new();
    for line in readme.lines() {
        let Some(start) = line.find("`converted/") else {
            continue;
        };
        let rest = &line[start + 1..];
        let Some(end) = rest.find('`') else { continue };
        let name = rest[..end].to_string();
        let Some(env_at) = line.find("env ") else {
            continue;
        };
        let mut nums = HashMap::new();
        let words: Vec<&str> = line[env_at + 4..].split_whitespace().collect();
        for w in words.windows(2) {
            if let Ok(v) = w[1].trim_end_matches(['.', ',']).parse::<f64>() {
                nums.insert(w[0].to_string(), v);
            }
        }
        let get = |k: &str| nums.get(k).copied().unwrap_or(f64::NAN);
        out.insert(name, (get("BPFO"), get("BPFI"), get("2BSF")));
    }
    out
}

/// Every vibration case of the manifest (the speed-only SQV row is left out).
pub fn cases(dir: &Path) -> Result<Vec<Case>, String> {
    let readme = std::fs::read_to_string(dir.join("README.md")).map_err(|e| e.to_string())?;
    let env = env_scores(&readme);
    let mut reader = csv::Reader::from_path(dir.join("manifest.csv")).map_err(|e| e.to_string())?;
    let headers = reader.headers().map_err(|e| e.to_string())?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or(format!("no column {name}"))
    };
    let (c_conv, c_kind, c_rpm, c_fault) =
        (col("converted")?, col("kind")?, col("rpm")?, col("fault")?);
    let (c_bpfo, c_bpfi, c_bsf, c_ftf) = (col("BPFO")?, col("BPFI")?, col("BSF")?, col("FTF")?);
    let mut out = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        let kind = &rec[c_kind];
        let set = if kind.starts_with("CWRU") {
            "CWRU"
        } else if kind.starts_with("MFPT") {
            "MFPT"
        } else if kind.starts_with("IMS") {
            "IMS"
        } else {
            continue;
        };
        let num = |c: usize| {
            rec[c]
                .parse::<f64>()
                .map_err(|e| format!("{}: {e}", &rec[c]))
        };
        let fault = rec[c_fault].to_string();
        let expected = expected_family(&fault);
        let converted = rec[c_conv].to_string();
        let env = env.get(&converted).and_then(|&(o, i, b)| match expected {
            Some(Family::Outer) => Some(o),
            Some(Family::Inner) => Some(i),
            Some(Family::Roller) => Some(b),
            None => None,
        });
        out.push(Case {
            set: set.to_string(),
            rpm: num(c_rpm)?,
            orders: CharacteristicOrders {
                ftf: num(c_ftf)?,
                bpfo: num(c_bpfo)?,
                bpfi: num(c_bpfi)?,
                bsf: num(c_bsf)?,
            },
            converted,
            fault,
            expected,
            env,
        });
    }
    Ok(out)
}

/// Analyses one case with default options and the manifest rpm.
pub fn run(dir: &Path, case: &Case) -> Outcome {
    let analysis = (|| {
        let rec = read_recording(&dir.join(&case.converted), &ReadOptions::default())
            .map_err(|e| e.to_string())?;
        let speed = SpeedProfile::Constant {
            speed_rpm: case.rpm,
        };
        analyze(
            &rec.samples,
            rec.fs_hz,
            &speed,
            &case.orders,
            &AnalysisOptions::default(),
        )
        .map_err(|e| e.to_string())
    })();
    Outcome {
        case: case.clone(),
        analysis,
    }
}

/// Analyses one case with the speed estimated from the vibration (the
/// tracker) instead of the manifest rpm.
pub fn run_estimated(dir: &Path, case: &Case) -> Result<Analysis, String> {
    let rec = read_recording(&dir.join(&case.converted), &ReadOptions::default())
        .map_err(|e| e.to_string())?;
    let est = axlebox::tracker::track(
        &rec.samples,
        rec.fs_hz,
        &case.orders,
        &axlebox::tracker::TrackerOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    analyze(
        &rec.samples,
        rec.fs_hz,
        &est.to_profile(),
        &case.orders,
        &AnalysisOptions::default(),
    )
    .map_err(|e| e.to_string())
}

/// Search half-width around the stated shaft rate for its spectral line.
const SHAFT_SEARCH_FRACTION: f64 = 0.03;
/// Frequency points of that search: 0.001 % of the rate apart, far finer
/// than the 1/T resolution (0.33 Hz for MFPT's 3 s), so the peak's position
/// is that of the windowed line, not of a bin.
const SHAFT_SEARCH_POINTS: usize = 601;

/// The shaft speed a recording itself shows, rpm: the peak of its
/// Hann-windowed spectrum within ±3 % of the stated rate (a direct DFT on
/// a fine grid). For MFPT, whose 1500 rpm is nominal ("25 Hz input
/// shaft"), this is the best knowledge of the speed the file has.
pub fn measured_shaft_rpm(dir: &Path, case: &Case) -> Result<f64, String> {
    let rec = read_recording(&dir.join(&case.converted), &ReadOptions::default())
        .map_err(|e| e.to_string())?;
    let n = rec.samples.len();
    let mean = rec.samples.iter().sum::<f64>() / n as f64;
    let windowed: Vec<f64> = rec
        .samples
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / (n - 1) as f64).cos();
            (x - mean) * w
        })
        .collect();
    let f0 = case.rpm / 60.0;
    let mut best = (0.0, f0);
    for k in 0..SHAFT_SEARCH_POINTS {
        let f = f0 * (1.0 - SHAFT_SEARCH_FRACTION)
            + f0 * 2.0 * SHAFT_SEARCH_FRACTION * k as f64 / (SHAFT_SEARCH_POINTS - 1) as f64;
        // Rotate a unit phasor instead of calling sin/cos per sample.
        let (s, c) = (std::f64::consts::TAU * f / rec.fs_hz).sin_cos();
        let (mut pr, mut pi) = (1.0f64, 0.0f64);
        let (mut re, mut im) = (0.0, 0.0);
        for &x in &windowed {
            re += x * pr;
            im -= x * pi;
            let next = pr * c - pi * s;
            pi = pr * s + pi * c;
            pr = next;
        }
        let power = re * re + im * im;
        if power > best.0 {
            best = (power, f);
        }
    }
    Ok(best.1 * 60.0)
}
