//! `replicate all` end to end, reports included, on every core: the
//! target is ≤ 60 s wall on the 2-core build machine. Each sample is one
//! whole run (50–75 s there, depending on how busy the shared machine is),
//! so this takes about ten minutes: `cargo bench --bench replicate`. Peak
//! memory is not a criterion figure; measure it with
//! `/usr/bin/time -v cargo run --release -- replicate all`.

use std::path::Path;
use std::time::Duration;

use axlebox::replication::{replicate, select_cases, Progress, RunOptions};
use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};

/// Criterion's smallest sample count.
const SAMPLES: usize = 10;
/// Below one run's length, so flat sampling takes exactly one run per
/// sample (criterion then notes that ten runs exceed it; that is the
/// point). A target above the runs' length would make it double them.
const MEASUREMENT: Duration = Duration::from_secs(10);

fn bench(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    let cases = select_cases(&dir, "all").expect("the repository's cases load");
    let jobs = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let opts = RunOptions {
        jobs,
        progress: Progress::Hidden,
    };
    let out = tempfile::tempdir().expect("a temporary report directory");
    let mut group = c.benchmark_group("replicate");
    group
        .sample_size(SAMPLES)
        .sampling_mode(SamplingMode::Flat)
        // One warm-up run is all a minute-long iteration needs.
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(MEASUREMENT);
    group.bench_function("all", |b| {
        b.iter(|| {
            let (summary, _) = replicate(&cases, &opts, out.path()).expect("replicates");
            assert!(summary.passed, "a gated check failed");
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
