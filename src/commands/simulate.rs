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

fn spec_from_args(args: &SimulateArgs) -> Result<SimulationSpec, axlebox::Error> {
    let mut spec = match &args.case {
        Some(path) => load_case(path)?.simulation,
        // A bare `axlebox simulate` is the paper's Sec. 3.3 outer-fault run.
        None => SimulationSpec::default(),
    };
    override_with(&mut spec.bearing, args.bearing.clone());
    override_with(&mut spec.fault, args.fault.map(fault_family));
    override_with(&mut spec.fault_size_mm, args.fault_size_mm);
    override_with(&mut spec.fault_bearing, args.fault_bearing.map(side));
    override_with(&mut spec.fault_angle_deg, args.fault_angle_deg.map(Some));
    if let Some(text) = &args.speed {
        spec.speed = SpeedSpec::parse(text)?;
    }
    override_with(&mut spec.duration_s, args.duration_s);
    override_with(&mut spec.fs_hz, args.fs_hz);
    override_with(&mut spec.variant, args.variant.map(variant));
    spec.integrator = integrator_from_args(args, spec.integrator)?;
    let envelope = match args.noise_envelope {
        Some(NoiseEnvelopeArg::Constant) => NoiseEnvelope::Constant,
        Some(NoiseEnvelopeArg::FollowsSpeed) | None => NoiseEnvelope::FollowsSpeed,
    };
    let noise = args
        .snr_db
        .map(|snr_db| Some(NoiseSpec { snr_db, envelope }));
    override_with(&mut spec.noise, noise);
    override_with(&mut spec.seed, args.seed);
    Ok(spec)
}

/// Sets `slot` to the flag's value where the flag was given; the case's or
/// the default value stays otherwise.
fn override_with<T>(slot: &mut T, flag: Option<T>) {
    if let Some(value) = flag {
        *slot = value;
    }
}

fn fault_family(fault: FaultArg) -> Option<Family> {
    match fault {
        FaultArg::None => None,
        FaultArg::Outer => Some(Family::Outer),
        FaultArg::Inner => Some(Family::Inner),
        FaultArg::Roller => Some(Family::Roller),
    }
}

fn side(side: SideArg) -> Side {
    match side {
        SideArg::Right => Side::Right,
        SideArg::Left => Side::Left,
    }
}

fn variant(variant: VariantArg) -> Variant {
    match variant {
        VariantArg::Paper => Variant::Paper,
        VariantArg::Consistent => Variant::Consistent,
    }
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
            override_with(step_s, args.step_s);
        }
        Method::DormandPrince { rtol, atol, .. } => {
            if args.step_s.is_some() {
                return Err(misplaced("--step-s", "rk4", "dopri5"));
            }
            override_with(rtol, args.rtol);
            override_with(atol, args.atol.map(Atol::Scalar));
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
