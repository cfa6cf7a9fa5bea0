//! The sample loop hands the model its output samples eight at a time
//! ([`OdeSystem::sample_rhs_batch`]); the model runs its roller loop across
//! them. That must not change a record by one bit: a run through the
//! batched derivative and one through the one-sample-at-a-time default give
//! the same samples, for every fault kind, both variants and both sets of
//! sampled bearings; and the batches are in fact full.

use std::cell::RefCell;
use std::path::Path;

use crate::common::{eq25_model, FAULT_SETUPS};
use axlebox::case::load_case;
use axlebox::model::{BearingModel, SampledBearings, Variant};
use axlebox::solver::{integrate_sampled, OdeSystem, Sample, SampleBatch, SAMPLE_BATCH};

/// The paper's output rate, Hz (Sec. 3.3).
const FS_HZ: f64 = 512_000.0;
/// Start inside Eq. 25's oscillating stage, s, from the static equilibrium.
const T0_S: f64 = 3.3;
/// Samples per run: 0.06 s, a few roller passes over the fault at the
/// shaft's ~2800 rpm there, and one that is not a whole number of batches.
const SAMPLES: usize = 30_723;

/// The model with the trait's default batch: one sample at a time.
struct OneAtATime<'a>(&'a BearingModel);

impl OdeSystem<24> for OneAtATime<'_> {
    fn rhs(&self, t_s: f64, y: &[f64; 24], dydt: &mut [f64; 24]) {
        self.0.rhs(t_s, y, dydt)
    }
    fn sample_rhs(&self, t_s: f64, y: &[f64; 24], dydt: &mut [f64; 24]) {
        self.0.sample_rhs(t_s, y, dydt)
    }
    fn has_switches(&self) -> bool {
        self.0.has_switches()
    }
    fn piece(&self, t_s: f64) -> u64 {
        self.0.piece(t_s)
    }
}

/// The model as it is, noting the length of every batch it is given.
struct Counting<'a> {
    model: &'a BearingModel,
    lengths: RefCell<[u64; SAMPLE_BATCH + 1]>,
}

impl OdeSystem<24> for Counting<'_> {
    fn rhs(&self, t_s: f64, y: &[f64; 24], dydt: &mut [f64; 24]) {
        self.model.rhs(t_s, y, dydt)
    }
    fn sample_rhs(&self, t_s: f64, y: &[f64; 24], dydt: &mut [f64; 24]) {
        self.model.sample_rhs(t_s, y, dydt)
    }
    fn sample_rhs_batch(&self, batch: &mut SampleBatch<24>) {
        self.lengths.borrow_mut()[batch.len] += 1;
        self.model.sample_rhs_batch(batch)
    }
    fn has_switches(&self) -> bool {
        self.model.has_switches()
    }
    fn piece(&self, t_s: f64) -> u64 {
        self.model.piece(t_s)
    }
}

/// Every sample's index, time and derivative, as bits (NaN included).
fn record<S: OdeSystem<24>>(system: &S, y0: [f64; 24]) -> Vec<(usize, u64, [u64; 24])> {
    // The cases' integrator, from the case file itself.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/eq25-outer.toml");
    let method = load_case(&path)
        .expect("the shipped case loads")
        .simulation
        .integrator;
    let mut out = Vec::with_capacity(SAMPLES);
    integrate_sampled(
        system,
        &method,
        y0,
        T0_S,
        FS_HZ,
        SAMPLES,
        |s: Sample<'_, 24>| {
            out.push((s.index, s.t_s.to_bits(), s.dydt.map(f64::to_bits)));
            Ok::<(), ()>(())
        },
    )
    .expect("integrates");
    out
}

#[test]
fn batched_samples_give_the_one_at_a_time_bits() {
    for variant in Variant::BOTH {
        for (kind, bearing) in FAULT_SETUPS {
            let model = eq25_model(variant, kind, bearing);
            let y0 = model.equilibrium(T0_S).expect("equilibrium");
            for sampled in [
                SampledBearings::Full,
                SampledBearings::Both,
                SampledBearings::RightOnly,
            ] {
                let model = model.clone().with_sampled_bearings(sampled);
                let counting = Counting {
                    model: &model,
                    lengths: RefCell::new([0; SAMPLE_BATCH + 1]),
                };
                let batched = record(&counting, y0);
                let single = record(&OneAtATime(&model), y0);
                let what = format!("{variant:?} {kind:?} {bearing:?} {sampled:?}");
                assert_eq!(batched.len(), SAMPLES, "{what}");
                assert!(
                    batched.iter().enumerate().all(|(k, s)| s.0 == k),
                    "{what}: samples out of order"
                );
                if let Some(k) = (0..SAMPLES).find(|&k| batched[k] != single[k]) {
                    panic!("{what}: sample {k} differs");
                }
                let lengths = counting.lengths.into_inner();
                let batches: u64 = lengths.iter().sum();
                let full = lengths[SAMPLE_BATCH];
                // Only a step ending exactly on a sample time, and the
                // record's end, cut a batch short.
                assert!(
                    full * 100 >= batches * 99,
                    "{what}: {full} of {batches} batches full ({lengths:?})"
                );
            }
        }
    }
}
