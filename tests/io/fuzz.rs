//! Corrupt input never panics: every prefix of small valid files, seeded
//! random byte mutations and pure noise, in every format. Each failure must
//! be a one-line error naming the file.

use std::path::{Path, PathBuf};

use axlebox::io::{list_channels, read_recording, CsvColumn, CsvSink, ReadOptions, WavSink};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Mutated copies per seed file. Counts are kept modest because each case
/// is a file written to disk (milliseconds on a busy machine).
const MUTATIONS_PER_FILE: usize = 40;
/// Noise files per extension.
const NOISE_FILES: usize = 40;
/// Every prefix up to this length is tried (headers live here); beyond
/// it, this many evenly spaced prefixes.
const DENSE_PREFIX_BYTES: usize = 80;
const SPARSE_PREFIXES: usize = 40;
/// Longest noise file, bytes.
const NOISE_MAX_BYTES: u32 = 600;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/io/fixtures")
        .join(name)
}

/// Run both entry points on `bytes` stored as `name`; returns whether the
/// read succeeded.
fn try_read(dir: &Path, name: &str, bytes: &[u8]) -> bool {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    // With and without a rate: formats that store none need one; for the
    // others it conflicts, which must be a clean error as well.
    let variants = [
        ReadOptions::default(),
        ReadOptions {
            fs_hz: Some(7.0),
            ..ReadOptions::default()
        },
    ];
    let mut ok = false;
    for opts in &variants {
        match read_recording(&path, opts) {
            Ok(r) => {
                assert!(r.samples.iter().all(|s| s.is_finite()));
                assert!(r.fs_hz.is_finite() && r.fs_hz > 0.0);
                ok = true;
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(!msg.contains('\n'), "{msg}");
                assert!(msg.contains(name), "{msg}");
            }
        }
        if let Err(e) = list_channels(&path, opts) {
            assert!(!e.to_string().contains('\n'), "{e}");
        }
    }
    ok
}

fn seed_files(dir: &Path) -> Vec<(&'static str, Vec<u8>)> {
    let mut seeds = Vec::new();
    for (name, file) in [
        ("a.wav", "pcm16_stereo_8000hz.wav"),
        ("b.wav", "pcm24_mono_44100hz.wav"),
        ("c.wav", "pcm8_mono_11025hz.wav"),
        ("d.mat", "level5.mat"),
        ("e.mat", "level5_compressed.mat"),
    ] {
        seeds.push((name, std::fs::read(fixture(file)).unwrap()));
    }
    let wav = dir.join("sink.wav");
    let mut sink = WavSink::create(&wav, 1000, 3).unwrap();
    for i in 0..20 {
        sink.write_frame(&[i as f32, 2.5, -7.0]).unwrap();
    }
    sink.finish().unwrap();
    seeds.push(("f.wav", std::fs::read(&wav).unwrap()));
    let csv = dir.join("sink.csv");
    let mut sink = CsvSink::create(
        &csv,
        &[CsvColumn::new("time", "s"), CsvColumn::new("x", "m")],
    )
    .unwrap();
    for i in 0..20 {
        sink.write_row(&[i as f64 * 0.001, i as f64 / 3.0]).unwrap();
    }
    sink.finish().unwrap();
    seeds.push(("g.csv", std::fs::read(&csv).unwrap()));
    seeds.push(("h.tsv", b"1\t2\t3\n4\t5\t6\n7\t8\t9\n".to_vec()));
    seeds
}

#[test]
fn every_prefix_of_valid_files_is_handled() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in seed_files(dir.path()) {
        assert!(
            try_read(dir.path(), name, &bytes),
            "{name} must read intact"
        );
        let dense = 0..DENSE_PREFIX_BYTES.min(bytes.len());
        let rest = bytes.len().saturating_sub(DENSE_PREFIX_BYTES);
        let sparse = (1..SPARSE_PREFIXES).map(|k| DENSE_PREFIX_BYTES + k * rest / SPARSE_PREFIXES);
        for len in dense.chain(sparse.filter(|&l| l < bytes.len())) {
            try_read(dir.path(), name, &bytes[..len]);
        }
    }
}

#[test]
fn random_mutations_are_handled() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed);
    for (name, bytes) in seed_files(dir.path()) {
        for _ in 0..MUTATIONS_PER_FILE {
            let mut m = bytes.clone();
            let edits = 1 + rng.next_u32() % 8;
            for _ in 0..edits {
                let at = rng.next_u32() as usize % m.len();
                m[at] = rng.next_u32() as u8;
            }
            try_read(dir.path(), name, &m);
        }
    }
}

#[test]
fn noise_is_handled_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0x0015);
    for name in ["n.wav", "n.csv", "n.txt", "n.mat"] {
        for _ in 0..NOISE_FILES {
            let len = (rng.next_u32() % NOISE_MAX_BYTES) as usize;
            let mut bytes = vec![0u8; len];
            rng.fill_bytes(&mut bytes);
            // Half the time keep a valid magic so parsing goes deeper.
            if rng.next_u32() % 2 == 0 {
                let magic: &[u8] = match name {
                    "n.wav" => b"RIFF\0\0\0\0WAVEfmt ",
                    "n.mat" => b"MATLAB 5.0 MAT-file, ",
                    _ => b"time_s,x\n",
                };
                let k = magic.len().min(bytes.len());
                bytes[..k].copy_from_slice(&magic[..k]);
            }
            try_read(dir.path(), name, &bytes);
        }
    }
}
