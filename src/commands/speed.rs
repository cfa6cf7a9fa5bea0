//! `axlebox speed`: shaft speed estimated from a vibration recording
//! (tacholess), optionally checked against a tacho channel or a speed CSV.

use super::read_options;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use axlebox::bearing::resolve_bearing;
use axlebox::io::{read_recording, write_json, AtomicFile};
use axlebox::report::write_png;
use axlebox::speed::{SpeedProfile, Tabulated};
use axlebox::tracker::chart::{confidence_png, speed_png, Reference};
use axlebox::tracker::{tacho_speed, track, Family, SpeedTrack, TrackerOptions};

use crate::cli::{KnownFaultArg, SpeedArgs, TrackerArgs};

/// File names of the charts inside `--report DIR`: the speed, and the
/// confidence of each row.
const REPORT_SPEED_PNG: &str = "speed.png";
const REPORT_CONFIDENCE_PNG: &str = "confidence.png";

pub fn run(args: &SpeedArgs) -> Result<ExitCode, axlebox::Error> {
    let bearing = resolve_bearing(&args.recording.bearing)?;
    let orders = bearing.geometry.orders();
    let rec = read_recording(&args.recording.input, &read_options(&args.recording, None))?;
    let opts = TrackerOptions {
        fit_degree: args.fit_degree,
        ..tracker_options(&args.tracker)
    };
    let est = track(&rec.samples, rec.fs_hz, &orders, &opts)?;

    // A reference to check the estimate against: tacho channel or CSV.
    let reference = reference_curve(args)?;
    let comparison = reference
        .as_ref()
        .map(|(kind, profile, pts)| compare(&est, profile, kind, pts.len()));

    write_csv(&args.out, &est)?;
    if let Some(path) = &args.json {
        let summary = Summary::new(
            args,
            &rec.channel,
            rec.fs_hz,
            &bearing.name,
            &est,
            &opts,
            comparison.as_ref(),
        );
        write_json(path, &summary)?;
    }
    if let Some(dir) = &args.report {
        std::fs::create_dir_all(dir).map_err(|source| {
            axlebox::Error::Usage(format!(
                "{}: cannot create report directory: {source}",
                dir.display()
            ))
        })?;
        let reference = reference.as_ref().map(|(kind, _, pts)| Reference {
            points: pts,
            label: kind,
        });
        match speed_png(&est, reference)? {
            Some(png) => write_png(&dir.join(REPORT_SPEED_PNG), &png)?,
            None => eprintln!(
                "axlebox speed: warning: no row has a speed estimate; {} not drawn",
                REPORT_SPEED_PNG
            ),
        }
        write_png(&dir.join(REPORT_CONFIDENCE_PNG), &confidence_png(&est)?)?;
    }

    for w in &est.warnings {
        eprintln!("axlebox speed: warning: {}", flag_words(w));
    }
    println!(
        "{}: {} rows ({:.0} rows/s), {:.1} % confident, envelope band {:.0}–{:.0} Hz, strongest family {}",
        args.out.display(),
        est.time_s.len(),
        opts.output_rate_hz,
        100.0 * est.confident_fraction(),
        est.diagnostics.envelope_band.lo_hz,
        est.diagnostics.envelope_band.hi_hz,
        est.diagnostics.dominant_family
    );
    for j in &est.jumps {
        println!(
            "speed jump at {:.3} s: {:.0} -> {:.0} rpm",
            j.time_s, j.before_rpm, j.after_rpm
        );
    }
    if let Some(fit) = &est.fit {
        println!("fitted speed (rpm, t in s): {}", fit.formula());
    }
    if let Some(c) = &comparison {
        match c.rel_rms_error {
            Some(rel) => println!(
                "against {}: relative RMS error {:.3} % over {} confident rows",
                c.reference,
                100.0 * rel,
                c.rows_compared
            ),
            None => println!(
                "against {}: no confident row to compare (no error can be stated)",
                c.reference
            ),
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// (label, profile, (time_s, speed_rpm) points) of a reference speed.
type ReferenceCurve = (String, SpeedProfile, Vec<(f64, f64)>);

/// The reference speed, if any was given.
fn reference_curve(args: &SpeedArgs) -> Result<Option<ReferenceCurve>, axlebox::Error> {
    if let Some(channel) = &args.tacho_channel {
        let tacho_read = read_options(&args.recording, Some(channel));
        let rec = read_recording(&args.recording.input, &tacho_read)?;
        let tacho = tacho_speed(&rec.samples, rec.fs_hz, args.pulses_per_rev)?;
        let pts = tacho
            .time_s
            .iter()
            .copied()
            .zip(tacho.speed_rpm.iter().copied())
            .collect();
        return Ok(Some(("tacho".to_string(), tacho.to_profile()?, pts)));
    }
    if let Some(path) = &args.truth_csv {
        let table = Tabulated::from_csv(path)?;
        let (t, w) = table.knots();
        let pts = t.iter().copied().zip(w.iter().copied()).collect();
        return Ok(Some((
            "truth".to_string(),
            SpeedProfile::Tabulated(table),
            pts,
        )));
    }
    Ok(None)
}

/// The estimate against a reference, over the confident rows.
#[derive(Debug, serde::Serialize)]
struct Comparison {
    reference: String,
    /// `None` (JSON null) when no row is confident: there is nothing to
    /// state an error of, and a zero would read as a perfect estimate.
    rel_rms_error: Option<f64>,
    rms_error_rpm: Option<f64>,
    rows_compared: usize,
    reference_points: usize,
}

fn compare(est: &SpeedTrack, reference: &SpeedProfile, kind: &str, points: usize) -> Comparison {
    let (mut rel, mut abs, mut n) = (0.0, 0.0, 0usize);
    for ((&t, &w), f) in est.time_s.iter().zip(&est.speed_rpm).zip(&est.flags) {
        let truth = reference.speed_rpm(t);
        if *f != axlebox::tracker::RowFlag::Confident || truth <= 0.0 {
            continue;
        }
        rel += ((w - truth) / truth).powi(2);
        abs += (w - truth).powi(2);
        n += 1;
    }
    let rms = |sum: f64| (n > 0).then(|| (sum / n as f64).sqrt());
    Comparison {
        reference: kind.to_string(),
        rel_rms_error: rms(rel),
        rms_error_rpm: rms(abs),
        rows_compared: n,
        reference_points: points,
    }
}

/// `time_s,speed_rpm,confidence[,fitted_rpm]`, one row per track row.
fn write_csv(path: &Path, est: &SpeedTrack) -> Result<(), axlebox::Error> {
    let mut file = AtomicFile::create(path)?;
    let mut text = String::with_capacity(40 * est.time_s.len());
    text.push_str("time_s,speed_rpm,confidence");
    if est.fit.is_some() {
        text.push_str(",fitted_rpm");
    }
    text.push('\n');
    for i in 0..est.time_s.len() {
        let t = est.time_s[i];
        text.push_str(&format!("{},{},{}", t, est.speed_rpm[i], est.confidence[i]));
        if let Some(fit) = &est.fit {
            text.push_str(&format!(",{}", fit.eval(t)));
        }
        text.push('\n');
    }
    file.write_all(text.as_bytes())
        .map_err(|source| axlebox::io::WriteError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    file.commit()?;
    Ok(())
}

/// The `--json` document.
#[derive(Debug, serde::Serialize)]
struct Summary<'a> {
    source: &'static str,
    input: String,
    channel: &'a str,
    fs_hz: f64,
    bearing: &'a str,
    options: &'a TrackerOptions,
    rows: usize,
    rows_per_s: f64,
    confident_fraction: f64,
    speed_rpm: Stats,
    flagged_intervals: Vec<Flagged>,
    /// Speed jumps found (time_s, before_rpm, after_rpm).
    jumps: &'a [axlebox::tracker::Jump],
    warnings: &'a [String],
    envelope_band: axlebox::tracker::Band,
    dominant_family: axlebox::tracker::Family,
    refinement_orders: &'a [f64],
    fit: Option<FitSummary>,
    comparison: Option<&'a Comparison>,
}

#[derive(Debug, serde::Serialize)]
struct Stats {
    min: f64,
    max: f64,
    mean: f64,
}

#[derive(Debug, serde::Serialize)]
struct Flagged {
    start_s: f64,
    end_s: f64,
    reason: axlebox::tracker::RowFlag,
}

#[derive(Debug, serde::Serialize)]
struct FitSummary {
    degree: usize,
    /// Highest power first, rpm/s^k, the paper's order.
    coefficients_rpm: Vec<f64>,
    formula: String,
    rms_residual_rpm: f64,
    points: usize,
}

impl<'a> Summary<'a> {
    fn new(
        args: &SpeedArgs,
        channel: &'a str,
        fs_hz: f64,
        bearing: &'a str,
        est: &'a SpeedTrack,
        opts: &'a TrackerOptions,
        comparison: Option<&'a Comparison>,
    ) -> Self {
        let confident: Vec<f64> = est
            .speed_rpm
            .iter()
            .zip(&est.flags)
            .filter(|(_, f)| **f == axlebox::tracker::RowFlag::Confident)
            .map(|(w, _)| *w)
            .collect();
        let speed_rpm = if confident.is_empty() {
            Stats {
                min: 0.0,
                max: 0.0,
                mean: 0.0,
            }
        } else {
            Stats {
                min: confident.iter().copied().fold(f64::INFINITY, f64::min),
                max: confident.iter().copied().fold(0.0, f64::max),
                mean: confident.iter().sum::<f64>() / confident.len() as f64,
            }
        };
        Self {
            source: "estimated",
            input: args.recording.input.display().to_string(),
            channel,
            fs_hz,
            bearing,
            options: opts,
            rows: est.time_s.len(),
            rows_per_s: opts.output_rate_hz,
            confident_fraction: est.confident_fraction(),
            speed_rpm,
            flagged_intervals: est
                .flagged_intervals()
                .into_iter()
                .map(|(start_s, end_s, reason)| Flagged {
                    start_s,
                    end_s,
                    reason,
                })
                .collect(),
            jumps: &est.jumps,
            warnings: &est.warnings,
            envelope_band: est.diagnostics.envelope_band,
            dominant_family: est.diagnostics.dominant_family,
            refinement_orders: &est.diagnostics.refinement_orders,
            fit: est.fit.as_ref().map(|f| FitSummary {
                degree: f.degree(),
                coefficients_rpm: f.coefficients_rpm.clone(),
                formula: f.formula(),
                rms_residual_rpm: f.rms_residual_rpm,
                points: f.points,
            }),
            comparison,
        }
    }
}

/// The tracker's options from the shared command-line flags.
pub(super) fn tracker_options(args: &TrackerArgs) -> TrackerOptions {
    TrackerOptions {
        min_rpm: args.min_rpm,
        max_rpm: args.max_rpm,
        max_accel_rpm_per_s: args.max_accel_rpm_per_s,
        known_fault: args.known_fault.map(|k| match k {
            KnownFaultArg::Outer => Family::Outer,
            KnownFaultArg::Inner => Family::Inner,
            KnownFaultArg::Roller => Family::RollerBothRaces,
            KnownFaultArg::RollerSpin => Family::RollerSpin,
        }),
        ..TrackerOptions::default()
    }
}

/// A tracker message in the command line's words: the options it names
/// become the flags that set them.
pub(super) fn flag_words(message: &str) -> String {
    [
        ("`min_rpm`", "--min-rpm"),
        ("`max_rpm`", "--max-rpm"),
        ("`max_accel_rpm_per_s`", "--max-accel"),
        ("`known_fault`", "--known-fault"),
    ]
    .iter()
    .fold(message.to_string(), |m, (field, flag)| {
        m.replace(field, flag)
    })
}
