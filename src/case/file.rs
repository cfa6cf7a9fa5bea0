//! The case file format and its loader.

use std::path::{Path, PathBuf};

use super::{CaseError, Check, SpeedSources};
use crate::io::{parse_toml, read_text};
use crate::model::Variant;
use crate::signal::OrderMethod;
use crate::simulation::SimulationSpec;

/// A simulated channel to analyse (the right outer ring's vertical
/// acceleration where a file does not say).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AnalysedChannel {
    /// Right bearing, outer ring, vertical acceleration.
    #[default]
    RightOuterY,
    /// Right bearing, outer ring, horizontal acceleration.
    RightOuterX,
    /// Right bearing, unit resonator acceleration.
    RightResonator,
    /// Left bearing, outer ring, vertical acceleration.
    LeftOuterY,
}

impl AnalysedChannel {
    /// The simulated record's column this channel is (its name in WAV
    /// sidecars, CSV headers and reports, with its unit).
    pub const fn column(self) -> &'static str {
        match self {
            AnalysedChannel::RightOuterY => "right_outer_y_m_s2",
            AnalysedChannel::RightOuterX => "right_outer_x_m_s2",
            AnalysedChannel::RightResonator => "right_resonator_y_m_s2",
            AnalysedChannel::LeftOuterY => "left_outer_y_m_s2",
        }
    }
}

/// What to do after the first analysis (nothing where a file does not say).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Refit {
    /// Nothing.
    #[default]
    None,
    /// The paper's loop (Sec. 4.2): fit a polynomial to the estimated speed,
    /// re-simulate with it, and check the orders again.
    ResimulateWithFit,
}

/// The `[analysis]` table.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// Channel analysed (default: right outer ring, vertical).
    #[serde(default)]
    pub channel: AnalysedChannel,
    /// Speed source, or several (`["true", "estimated"]`): each run is then
    /// analysed once per source, from one simulation.
    pub speed: SpeedSources,
    /// Spectrum method (default computed order tracking).
    #[serde(default)]
    pub method: OrderMethod,
    /// Fixed demodulation band, Hz (default: chosen by the kurtogram).
    pub band_hz: Option<[f64; 2]>,
    /// Degree of the polynomial fitted to an estimated speed (the paper: 4).
    pub fit_degree: Option<usize>,
    /// The paper's re-simulation loop.
    #[serde(default)]
    pub refit: Refit,
    /// Half-width of the order and absence checks' search windows,
    /// relative to k × theory (a check's own `window` overrides it).
    pub search_window: Option<f64>,
    /// The verdict's level gate from a healthy control run in the same
    /// replication: a fault is named only when the band level exceeds the
    /// control's level in the same band by `margin_db`. Peak positions
    /// alone cannot tell a fault from health (`docs/paper-notes.md`, "A healthy bearing shows BPFO too");
    /// level can.
    pub healthy_control: Option<HealthyControl>,
    /// A fixed level gate, m/s² of band RMS, for cases without a healthy
    /// control (the case file says how it was derived).
    pub healthy_band_rms_m_s2: Option<f64>,
}

/// `[analysis] healthy_control`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HealthyControl {
    /// Id of the healthy case (same model and speed, no fault).
    pub case: String,
    /// How far above the control's band level a fault must be, dB
    /// (20·log10 of the RMS ratio).
    pub margin_db: f64,
}

/// The optional `[sweep]` table: one run per variant × fault size.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Model variants to run (default: the `[simulation]` variant).
    #[serde(default)]
    pub variants: Vec<Variant>,
    /// Fault widths L0, mm (default: the `[simulation]` size).
    #[serde(default)]
    pub fault_sizes_mm: Vec<f64>,
}

/// Which part of the paper a case replicates: it decides which of the
/// paper's printed values the case's rows quote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CaseKind {
    /// Sec. 3.3: the model under the Eq. 25 profile; its 1× order rows
    /// quote the simulated orders the paper prints (`reference.rs`).
    Simulation,
    /// Sec. 4.2: the model under the experiment's fitted speed.
    Experiment,
    /// Not a figure of the paper (the default): no paper value is quoted.
    #[default]
    Other,
}

impl CaseKind {
    /// The name used in case files and reports.
    pub const fn name(self) -> &'static str {
        match self {
            CaseKind::Simulation => "simulation",
            CaseKind::Experiment => "experiment",
            CaseKind::Other => "other",
        }
    }
}

/// A case file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Identifier; must equal the file name without `.toml`.
    pub id: String,
    /// One-line title.
    pub title: String,
    /// Paper section and figure replicated, e.g. "Sec. 3.3, Fig. 8" (shown
    /// in the report; nothing depends on its wording).
    pub paper: String,
    /// Which part of the paper the case replicates (default `other`).
    #[serde(default)]
    pub kind: CaseKind,
    /// What the reader should know (shown in the report).
    pub notes: Option<String>,
    /// The base simulation.
    pub simulation: SimulationSpec,
    /// Variants and sizes to run.
    #[serde(default)]
    pub sweep: SweepSpec,
    /// How to analyse each run.
    pub analysis: AnalysisSpec,
    /// What to verify.
    #[serde(default, rename = "checks")]
    pub checks: Vec<Check>,
    /// Where the file was read from.
    #[serde(skip)]
    pub path: PathBuf,
}

impl Case {
    /// Other cases whose runs this case's checks and level gate read.
    pub fn dependencies(&self) -> Vec<&str> {
        let mut deps: Vec<&str> = self.checks.iter().filter_map(Check::depends_on).collect();
        if let Some(c) = &self.analysis.healthy_control {
            deps.push(&c.case);
        }
        deps.sort_unstable();
        deps.dedup();
        deps
    }

    /// The simulation of every run: `[simulation]` under each variant and
    /// fault size of `[sweep]`, variants outermost, in file order.
    pub fn runs(&self) -> Vec<SimulationSpec> {
        let base = &self.simulation;
        let variants = if self.sweep.variants.is_empty() {
            vec![base.variant]
        } else {
            self.sweep.variants.clone()
        };
        let sizes = if self.sweep.fault_sizes_mm.is_empty() {
            vec![base.fault_size_mm]
        } else {
            self.sweep.fault_sizes_mm.clone()
        };
        variants
            .iter()
            .flat_map(|&variant| {
                sizes.iter().map(move |&fault_size_mm| SimulationSpec {
                    variant,
                    fault_size_mm,
                    ..base.clone()
                })
            })
            .collect()
    }
}

/// Reads, parses and checks a case file.
pub fn load_case(path: &Path) -> Result<Case, CaseError> {
    let text = read_text(path, "case file")?;
    let mut case: Case = parse_toml(path, &text)?;
    case.path = path.to_path_buf();
    super::rules::check(&case, path)?;
    Ok(case)
}

/// The case files shipped in `cases/`, sorted by id.
pub fn list_cases(dir: &Path) -> Result<Vec<PathBuf>, CaseError> {
    let entries = std::fs::read_dir(dir).map_err(|source| CaseError::ReadDir {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cases_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases")
    }

    #[test]
    fn every_shipped_case_loads() {
        let paths = list_cases(&cases_dir()).unwrap();
        assert!(paths.len() >= 8, "{paths:?}");
        for p in paths {
            let case = load_case(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(!case.runs().is_empty());
            for dep in case.dependencies() {
                assert!(cases_dir().join(format!("{dep}.toml")).exists(), "{dep}");
            }
        }
    }

    #[test]
    fn unknown_key_is_named_with_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let src = std::fs::read_to_string(cases_dir().join("eq25-outer.toml")).unwrap();
        let bad = src.replace("duration_s = 7.5", "duration_s = 7.5\ndurashun_s = 1");
        let path = dir.path().join("eq25-outer.toml");
        std::fs::write(&path, bad).unwrap();
        let msg = load_case(&path).unwrap_err().to_string();
        assert!(msg.contains("durashun_s") && msg.contains("line"), "{msg}");
    }

    #[test]
    fn id_must_match_the_file_name() {
        let dir = tempfile::tempdir().unwrap();
        let src = std::fs::read_to_string(cases_dir().join("eq25-outer.toml")).unwrap();
        let path = dir.path().join("renamed.toml");
        std::fs::write(&path, src).unwrap();
        let msg = load_case(&path).unwrap_err().to_string();
        assert!(msg.contains("`id`"), "{msg}");
    }

    #[test]
    fn kind_is_a_typed_field_named_as_written() {
        let dir = tempfile::tempdir().unwrap();
        let src = std::fs::read_to_string(cases_dir().join("eq25-outer.toml")).unwrap();
        assert!(src.contains("\nkind = \"simulation\"\n"));
        let path = dir.path().join("eq25-outer.toml");
        std::fs::write(
            &path,
            src.replace("kind = \"simulation\"", "kind = \"sec-3.3\""),
        )
        .unwrap();
        let msg = load_case(&path).unwrap_err().to_string();
        assert!(
            msg.contains("sec-3.3") && msg.contains("simulation"),
            "{msg}"
        );
        // The title of the paper's section decides nothing.
        std::fs::write(&path, src.replace("\nkind = \"simulation\"", "")).unwrap();
        assert_eq!(load_case(&path).unwrap().kind, CaseKind::Other);
    }

    #[test]
    fn shipped_cases_run_the_documented_default_integrator() {
        for p in list_cases(&cases_dir()).unwrap() {
            let case = load_case(&p).unwrap();
            assert_eq!(
                case.simulation.integrator,
                crate::simulation::default_integrator(),
                "{}",
                p.display()
            );
        }
    }
}
