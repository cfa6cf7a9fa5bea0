//! `axlebox simulate`: run the model, write the record and its sidecar.

use std::process::ExitCode;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use axlebox::bearing::Family;
use axlebox::case::load_case;
use axlebox::model::{Side, Variant};
use axlebox::simulation::{
    default_integrator, write_record, NoiseEnvelope, NoiseSpec, RecordFormat, Sidecar, Simulation,
    SimulationSpec,
};
use axlebox::solver::{Atol, Method};
use axlebox::speed::SpeedSpec;

use crate::cli::{FaultArg, IntegratorArg, NoiseEnvelopeArg, SideArg, SimulateArgs, VariantArg};

/// Defaults of a bare `axlebox simulate`: the paper's Sec. 3.3 outer-fault run.
fn default_spec() -> SimulationSpec {
    SimulationSpec {
        bearing: "crh-axlebox".into(),
        variant: Variant::Paper,
        fault: Some(Family::Outer),
        fault_size_mm: 1.0,
        fault_bearing: Side::Right,
        fault_angle_deg: None,
        speed: SpeedSpec::Eq25,
        duration_s: 7.5,
        fs_hz: axlebox::simulation::PAPER_FS_HZ,
        integrator: default_integrator(),
        noise: None,
        seed: 0,
    }
}

fn spec_from_args(args: &SimulateArgs) -> Result<SimulationSpec, axlebox::Error> {
    let mut spec = match &args.case {
        Some(path) => load_case(path)?.simulation,
        None => default_spec(),
    };
    if let Some(b) = &args.bearing {
        spec.bearing = b.clone();
    }
    if let Some(f) = args.fault {
        spec.fault = match f {
            FaultArg::None => None,
            FaultArg::Outer => Some(Family::Outer),
            FaultArg::Inner => Some(Family::Inner),
            FaultArg::Roller => Some(Family::Roller),
        };
    }
    if let Some(s) = args.fault_size_mm {
        spec.fault_size_mm = s;
    }
    if let Some(side) = args.fault_bearing {
        spec.fault_bearing = match side {
            SideArg::Right => Side::Right,
            SideArg::Left => Side::Left,
        };
    }
    if args.fault_angle_deg.is_some() {
        spec.fault_angle_deg = args.fault_angle_deg;
    }
    if let Some(text) = &args.speed {
        spec.speed = SpeedSpec::parse(text)?;
    }
    if let Some(d) = args.duration_s {
        spec.duration_s = d;
    }
    if let Some(fs) = args.fs_hz {
        spec.fs_hz = fs;
    }
    if let Some(v) = args.variant {
        spec.variant = match v {
            VariantArg::Paper => Variant::Paper,
            VariantArg::Consistent => Variant::Consistent,
        };
    }
    spec.integrator = integrator_from_args(args, spec.integrator)?;
    if let Some(snr_db) = args.snr_db {
        let envelope = match args.noise_envelope {
            Some(NoiseEnvelopeArg::Constant) => NoiseEnvelope::Constant,
            Some(NoiseEnvelopeArg::FollowsSpeed) | None => NoiseEnvelope::FollowsSpeed,
        };
        spec.noise = Some(NoiseSpec { snr_db, envelope });
    }
    if let Some(seed) = args.seed {
        spec.seed = seed;
    }
    Ok(spec)
}

/// The run's integrator: `--integrator` picks the method (with its
/// defaults), otherwise the case's or the default one is kept; then the
/// method's own flags override its settings. A flag of the other method is
/// refused rather than ignored.
fn integrator_from_args(args: &SimulateArgs, from_case: Method) -> Result<Method, axlebox::Error> {
    let mut method = match args.integrator {
        Some(IntegratorArg::Rk4) => Method::default(),
        Some(IntegratorArg::Dopri5) => default_integrator(),
        None => from_case,
    };
    let misplaced = |flag: &str, wants: &str, has: &str| {
        axlebox::Error::Usage(format!(
            "{flag} applies to the {wants} integrator, but this run's is {has} \
             (choose it with --integrator {wants})"
        ))
    };
    match &mut method {
        Method::Rk4 { step_s, .. } => {
            if args.rtol.is_some() || args.atol.is_some() {
                let flag = if args.rtol.is_some() {
                    "--rtol"
                } else {
                    "--atol"
                };
                return Err(misplaced(flag, "dopri5", "rk4"));
            }
            if let Some(step) = args.step_s {
                *step_s = step;
            }
        }
        Method::DormandPrince { rtol, atol, .. } => {
            if args.step_s.is_some() {
                return Err(misplaced("--step-s", "rk4", "dopri5"));
            }
            if let Some(r) = args.rtol {
                *rtol = r;
            }
            if let Some(a) = args.atol {
                *atol = Atol::Scalar(a);
            }
        }
    }
    Ok(method)
}

pub fn run(args: &SimulateArgs) -> Result<ExitCode, axlebox::Error> {
    let spec = spec_from_args(args)?;
    let sidecar_path = args.out.with_extension("json");
    if sidecar_path == args.out {
        return Err(axlebox::Error::Usage(format!(
            "{}: the record cannot be a .json file (the sidecar takes that name)",
            args.out.display()
        )));
    }
    let started = Instant::now();
    let sim = Simulation::new(&spec)?;
    let progress = if args.quiet {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::with_draw_target(
            Some(sim.n_samples() as u64),
            ProgressDrawTarget::stderr(),
        );
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {percent:>3}% {elapsed_precise} eta {eta}")
                .expect("static template"),
        );
        bar
    };
    let format = if args.csv {
        RecordFormat::Csv
    } else {
        RecordFormat::Wav
    };
    let summary = write_record(&sim, &args.out, format, &progress)?;
    progress.finish_and_clear();
    axlebox::io::write_json(&sidecar_path, &Sidecar::new(&sim, &summary))
        .map_err(axlebox::simulation::SimulationError::from)?;
    eprintln!(
        "wrote {} ({} samples x 8 channels at {} Hz) and {} in {:.2} s",
        args.out.display(),
        sim.n_samples(),
        spec.fs_hz,
        sidecar_path.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
