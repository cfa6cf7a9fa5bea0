//! The top level of `replicate`: choose cases, run, check, write results.

use std::path::{Path, PathBuf};

use super::checks::{evaluate, Results};
use super::outcome::{CaseOutcome, SummaryCheck};
use super::runner::{run_all, RunOptions};
use super::ReplicationError;
use crate::case::{list_cases, load_case, Case, CaseError, CheckKind};
use crate::io::{write_json, InputFileError};
use crate::reference::paper_values;

/// `summary.json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Summary {
    /// Every gated check of every case passed.
    pub passed: bool,
    /// One entry per case, in id order.
    pub cases: Vec<SummaryCase>,
}

/// A case in `summary.json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SummaryCase {
    /// Case id.
    pub id: String,
    /// Every gated check passed.
    pub passed: bool,
    /// Summed wall time of the case's runs, s.
    pub wall_s: f64,
    /// Paper section and figure.
    pub paper: String,
    /// Checks, gated and claim.
    pub checks: Vec<SummaryCheck>,
}

/// The cases `name` selects in `dir` ("all", an id, or a path), plus every
/// case their checks compare against.
pub fn select_cases(dir: &Path, name: &str) -> Result<Vec<Case>, ReplicationError> {
    let known = || -> Result<String, ReplicationError> {
        Ok(list_cases(dir)?
            .iter()
            .filter_map(|p| p.file_stem().and_then(|s| s.to_str()).map(String::from))
            .collect::<Vec<_>>()
            .join(", "))
    };
    let mut cases = if name == "all" {
        list_cases(dir)?
            .iter()
            .map(|p| load_case(p))
            .collect::<Result<Vec<_>, _>>()?
    } else {
        let as_path = PathBuf::from(name);
        let path = if as_path.extension().is_some_and(|e| e == "toml") && as_path.exists() {
            as_path
        } else {
            dir.join(format!("{name}.toml"))
        };
        if !path.exists() {
            return Err(CaseError::Unknown {
                name: name.to_string(),
                known: known()?,
            }
            .into());
        }
        vec![load_case(&path)?]
    };
    let mut i = 0;
    while i < cases.len() {
        let deps: Vec<String> = cases[i]
            .dependencies()
            .into_iter()
            .map(String::from)
            .collect();
        for dep in deps {
            if !cases.iter().any(|c| c.id == dep) {
                let path = dir.join(format!("{dep}.toml"));
                if !path.exists() {
                    let rule = format!("refers to case `{dep}`, which does not exist");
                    let e = InputFileError::invalid(&cases[i].path, "checks", rule);
                    return Err(CaseError::from(e).into());
                }
                cases.push(load_case(&path)?);
            }
        }
        i += 1;
    }
    cases.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(cases)
}

/// Runs `cases`, evaluates their checks, writes `out_dir/<case>/result.json`
/// and `out_dir/summary.json`, and returns the summary and every outcome.
pub fn replicate(
    cases: &[Case],
    opts: &RunOptions,
    out_dir: &Path,
) -> Result<(Summary, Vec<CaseOutcome>), ReplicationError> {
    // Each case's directory is made before the runs, so an output place
    // that cannot be written fails at once, not after every simulation.
    for case in cases {
        let dir = out_dir.join(&case.id);
        std::fs::create_dir_all(&dir).map_err(|source| crate::io::WriteError::Create {
            path: dir.clone(),
            source,
        })?;
    }
    let mut grouped = run_all(cases, opts)?;
    super::level::apply_level_gates(cases, &mut grouped);
    let results = Results {
        cases: cases
            .iter()
            .zip(grouped.iter().map(Vec::as_slice))
            .collect(),
    };
    let paper = paper_values();
    let mut outcomes = Vec::new();
    for (case, runs) in cases.iter().zip(&grouped) {
        let checks = evaluate(case, runs, &results, &paper);
        let passed = checks
            .iter()
            .all(|c| c.summary.kind == CheckKind::Claim || c.summary.passed);
        outcomes.push(CaseOutcome {
            id: case.id.clone(),
            title: case.title.clone(),
            paper: case.paper.clone(),
            notes: case.notes.clone(),
            passed,
            wall_s: runs.iter().map(|r| r.wall_s).sum(),
            checks,
            runs: runs.clone(),
        });
    }
    for o in &outcomes {
        write_json(&out_dir.join(&o.id).join("result.json"), o)?;
    }
    let summary = Summary {
        passed: outcomes.iter().all(|o| o.passed),
        cases: outcomes
            .iter()
            .map(|o| SummaryCase {
                id: o.id.clone(),
                passed: o.passed,
                wall_s: o.wall_s,
                paper: o.paper.clone(),
                checks: o.checks.iter().map(|c| c.summary.clone()).collect(),
            })
            .collect(),
    };
    write_json(&out_dir.join("summary.json"), &summary)?;
    super::pages::write_pages(cases, &outcomes, out_dir)?;
    Ok((summary, outcomes))
}
