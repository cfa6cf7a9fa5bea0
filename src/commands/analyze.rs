//! `axlebox analyze`: order-ratio spectrum of a recording and a verdict.

use super::read_options;
use std::path::Path;
use std::process::ExitCode;

use axlebox::analysis::{analyze, spectrum_png, Analysis, AnalysisOptions};
use axlebox::bearing::fault_name;
use axlebox::bearing::{resolve_bearing, CharacteristicOrders};
use axlebox::io::{read_recording, write_json, Recording};
use axlebox::report::write_png;
use axlebox::signal::{AnalysisError, BandSelection, OrderMethod};
use axlebox::speed::{SpeedProfile, SpeedSpec, Tabulated};
use axlebox::tracker::track;
use serde_json::json;

use crate::cli::{AnalyzeArgs, MethodArg};

fn parse_band(text: &str) -> Result<BandSelection, AnalysisError> {
    let bad = |rule: &str| AnalysisError::Option {
        field: "band_hz",
        rule: format!("`{text}`: {rule}"),
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [lo, hi] = parts.as_slice() else {
        return Err(bad("expected LO,HI in Hz"));
    };
    let num = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| bad(&format!("`{s}` is not a number")))
    };
    Ok(BandSelection::Fixed {
        lo_hz: num(lo)?,
        hi_hz: num(hi)?,
    })
}

/// The shaft speed an analysis runs under, and how it was obtained.
struct Speed {
    profile: SpeedProfile,
    /// `constant`, `polynomial`, `csv`, `channel` or `estimated`.
    source: &'static str,
    /// For an estimate: the fraction of its rows that are confident.
    confident_fraction: Option<f64>,
    /// For an estimate: the tracker's warnings about it.
    warnings: Vec<String>,
}

impl Speed {
    fn given(profile: SpeedProfile, source: &'static str) -> Self {
        Self {
            profile,
            source,
            confident_fraction: None,
            warnings: Vec::new(),
        }
    }
}

/// The speed profile and its source; without a speed option, the
/// tacholess estimate from the vibration itself, which must have at least
/// one confident row (an order spectrum under a curve that follows noise
/// would be a verdict about nothing).
fn speed(
    args: &AnalyzeArgs,
    rec: &Recording,
    orders: &CharacteristicOrders,
) -> Result<Speed, axlebox::Error> {
    let duration_s = rec.samples.len() as f64 / rec.fs_hz;
    if let Some(rpm) = args.speed_rpm {
        let p = SpeedSpec::Constant { speed_rpm: rpm }.build(duration_s)?;
        return Ok(Speed::given(p, "constant"));
    }
    if let Some(poly) = &args.speed_poly {
        let p = SpeedSpec::parse(&format!("poly:{poly}"))?.build(duration_s)?;
        return Ok(Speed::given(p, "polynomial"));
    }
    if let Some(csv) = &args.speed_csv {
        let p = SpeedSpec::Table { path: csv.clone() }.build(duration_s)?;
        return Ok(Speed::given(p, "csv"));
    }
    if let Some(channel) = &args.speed_channel {
        return Ok(Speed::given(speed_channel(args, channel)?, "channel"));
    }
    let estimate = track(
        &rec.samples,
        rec.fs_hz,
        orders,
        &super::speed::tracker_options(&args.tracker),
    )?;
    // The library names the options; the command line names its flags.
    let estimate = estimate.require_confident().map_err(|e| {
        axlebox::Error::Usage(format!(
            "{e}; check --min-rpm/--max-rpm, or give the speed instead \
             (--speed-rpm, --speed-poly or --speed-csv)"
        ))
    })?;
    Ok(Speed {
        profile: estimate.to_profile(),
        source: "estimated",
        confident_fraction: Some(estimate.confident_fraction()),
        warnings: estimate.warnings.clone(),
    })
}

/// The speed recorded in `channel` of the input file, which must have the
/// vibration's sample rate (it is the same file) and, where the file states
/// a unit, be in rpm.
fn speed_channel(args: &AnalyzeArgs, channel: &str) -> Result<SpeedProfile, axlebox::Error> {
    let rec = read_recording(
        &args.recording.input,
        &read_options(&args.recording, Some(channel)),
    )?;
    if let Some(unit) = rec
        .unit
        .as_deref()
        .filter(|u| !u.eq_ignore_ascii_case("rpm"))
    {
        return Err(axlebox::Error::Usage(format!(
            "{}: --speed-channel {channel} is in {unit}; a speed channel must be in rpm",
            rec.path.display()
        )));
    }
    let table = Tabulated::from_channel(&rec.samples, rec.fs_hz)?;
    Ok(SpeedProfile::Tabulated(table))
}

fn summary(a: &Analysis, speed: &Speed) -> String {
    let source = match speed.confident_fraction {
        Some(f) => format!("{}, {:.0} % of rows confident", speed.source, 100.0 * f),
        None => speed.source.to_string(),
    };
    let mut s = format!(
        "speed ({source}) {:.1}–{:.1} rpm, {:.1} revolutions analysed; band {:.0}–{:.0} Hz; {}\n",
        a.signal.speed_range_rpm.0,
        a.signal.speed_range_rpm.1,
        a.signal.revolutions,
        a.signal.band_hz.0,
        a.signal.band_hz.1,
        a.signal.method.name()
    );
    for f in &a.faults {
        let h = &f.harmonics[0];
        s.push_str(&format!(
            "  {:<6} theory {:>8.4}  1x found {:>8.4} ({:+.3} %)  {:>5.1} dB\n",
            f.kind.name(),
            f.theory_order,
            h.found_order,
            100.0 * h.rel_error,
            h.snr_db
        ));
    }
    s.push_str(&format!(
        "diagnosis: {} (confidence {:.2}): {}",
        fault_name(a.diagnosis.kind),
        a.diagnosis.confidence,
        a.diagnosis.reason
    ));
    s
}

pub fn run(args: &AnalyzeArgs) -> Result<ExitCode, axlebox::Error> {
    let bearing = resolve_bearing(&args.recording.bearing)?;
    let rec = read_recording(&args.recording.input, &read_options(&args.recording, None))?;
    let orders = bearing.geometry.orders();
    let speed = speed(args, &rec, &orders)?;
    for w in &speed.warnings {
        eprintln!(
            "axlebox analyze: warning: speed estimate: {}",
            super::speed::flag_words(w)
        );
    }
    let mut opts = AnalysisOptions::default();
    opts.signal.method = match args.method {
        MethodArg::Cot => OrderMethod::ComputedOrderTracking,
        MethodArg::AngleTime => OrderMethod::AngleTime,
    };
    if let Some(band) = &args.band_hz {
        opts.signal.band = parse_band(band)?;
    }
    opts.diagnosis.min_band_rms = args.min_band_rms;
    let a = analyze(&rec.samples, rec.fs_hz, &speed.profile, &orders, &opts)?;
    println!("{}", summary(&a, &speed));
    if let Some(path) = &args.json {
        let doc = json!({
            "input": {
                "path": rec.path.display().to_string(),
                "channel": rec.channel,
                "fs_hz": rec.fs_hz,
                "samples": rec.samples.len(),
                "unit": rec.unit,
            },
            "bearing": bearing.name,
            "speed": {
                "source": speed.source,
                "confident_fraction": speed.confident_fraction,
                "warnings": speed.warnings,
                "min_rpm": a.signal.speed_range_rpm.0,
                "max_rpm": a.signal.speed_range_rpm.1,
                "revolutions": a.signal.revolutions,
                "min_kept_rpm": a.signal.min_kept_speed_rpm,
                "analysed_span_s": [a.signal.analysed_span_s.0, a.signal.analysed_span_s.1],
            },
            "band_hz": [a.signal.band_hz.0, a.signal.band_hz.1],
            "band_source": a.signal.band_source,
            "method": a.signal.method,
            "resolution_orders": a.signal.spectrum.resolution_orders,
            "max_order": a.signal.max_order,
            "evidence": a.signal.evidence,
            "faults": a.faults,
            "diagnosis": a.diagnosis,
        });
        write_json(path, &doc)?;
    }
    if let Some(dir) = &args.report {
        let png = dir.join(format!(
            "{}_order_spectrum.png",
            Path::new(&args.recording.input)
                .file_stem()
                .map_or("recording".into(), |s| s.to_string_lossy())
        ));
        std::fs::create_dir_all(dir).map_err(|source| {
            axlebox::Error::Usage(format!(
                "{}: cannot create report directory: {source}",
                dir.display()
            ))
        })?;
        let title = format!(
            "Envelope order spectrum ({}, band {:.0}-{:.0} Hz), verdict: {}",
            a.signal.method.name(),
            a.signal.band_hz.0,
            a.signal.band_hz.1,
            fault_name(a.diagnosis.kind)
        );
        write_png(&png, &spectrum_png(&a, &orders, &title)?)?;
        println!("wrote {}", png.display());
    }
    Ok(ExitCode::SUCCESS)
}
