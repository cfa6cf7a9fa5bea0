//! `axlebox replicate`: run paper experiments, write reports, gate on checks.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use axlebox::replication::{replicate, select_cases, Progress, RunOptions};

use crate::cli::ReplicateArgs;

/// Where the case files live, relative to the working directory.
const CASE_DIR: &str = "cases";

pub fn run(args: &ReplicateArgs) -> Result<ExitCode, axlebox::Error> {
    let started = Instant::now();
    let dir = args.cases_dir.as_deref().unwrap_or(Path::new(CASE_DIR));
    let cases = select_cases(dir, &args.case)?;
    let jobs = args.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let opts = RunOptions {
        jobs,
        progress: if args.quiet {
            Progress::Hidden
        } else {
            Progress::Bars
        },
    };
    let (summary, _) = replicate(&cases, &opts, &args.out)?;
    for case in &summary.cases {
        let failed: Vec<&str> = case
            .checks
            .iter()
            .filter(|c| c.kind == axlebox::case::CheckKind::Gated && !c.passed)
            .map(|c| c.name.as_str())
            .collect();
        let claims = case
            .checks
            .iter()
            .filter(|c| c.kind == axlebox::case::CheckKind::Claim);
        let (reproduced, claim_count) =
            claims.fold((0, 0), |(r, n), c| (r + usize::from(c.passed), n + 1));
        println!(
            "{:<22} {:<4} {:>6.1} s  {} gated checks{}{}",
            case.id,
            if case.passed { "PASS" } else { "FAIL" },
            case.wall_s,
            case.checks.len() - claim_count,
            if claim_count > 0 {
                format!(", claims reproduced {reproduced}/{claim_count}")
            } else {
                String::new()
            },
            if failed.is_empty() {
                String::new()
            } else {
                format!("; failed: {}", failed.join("; "))
            },
        );
    }
    println!(
        "{} in {:.1} s; reports in {}",
        if summary.passed {
            "all gated checks passed"
        } else {
            "SOME GATED CHECKS FAILED"
        },
        started.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(if summary.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
