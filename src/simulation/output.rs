//! Writing a simulation to disk: float32 WAV or CSV, with optional noise,
//! streamed so memory does not grow with the record.
//!
//! Noise is specified by an SNR over the whole record, which is known only
//! after the run; so a noisy record is written in two passes: the clean frames
//! go to a scratch WAV beside the output while the channel powers are summed,
//! then the scratch file is read back frame by frame, noise added, and the
//! final file written. Memory stays constant either way.

use std::path::{Path, PathBuf};

use indicatif::ProgressBar;

use super::channels::{ACCELERATION_CHANNELS, CHANNELS, CHANNEL_COUNT};
use super::noise::{NoisePlan, PowerTally};
use super::{Simulation, SimulationError};
use crate::io::{CsvColumn, CsvSink, WavSink, WriteError};
use crate::solver::Stats;

/// File format of a simulated record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordFormat {
    /// Multi-channel IEEE float32 WAV (format tag 3).
    Wav,
    /// CSV with `time_s` and one column per channel.
    Csv,
}

/// What writing a record did.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSummary {
    /// Integrator statistics.
    pub stats: Stats,
    /// Noise standard deviation at full speed per acceleration channel,
    /// m/s² (empty when the record is clean).
    pub noise_rms_at_max_speed_m_s2: Vec<f64>,
}

enum Sink {
    Wav(WavSink),
    Csv(CsvSink),
}

impl Sink {
    /// A sink for `frames` frames at `fs_hz`, refused before the run when a
    /// WAV could not hold them all.
    fn create(
        path: &Path,
        format: RecordFormat,
        fs_hz: f64,
        frames: usize,
    ) -> Result<Self, SimulationError> {
        Ok(match format {
            RecordFormat::Wav => {
                let max_frames = WavSink::max_frames(CHANNEL_COUNT);
                if frames as u64 > max_frames {
                    return Err(SimulationError::Invalid {
                        field: "duration_s",
                        rule: format!(
                            "gives {frames} frames at fs_hz; a WAV of {CHANNEL_COUNT} float32 \
                             channels holds at most {max_frames} (the 4 GiB RIFF limit): \
                             shorten the run or lower fs_hz"
                        ),
                    });
                }
                let rate = fs_hz.round();
                if (rate - fs_hz).abs() > 0.0 || rate > u32::MAX as f64 {
                    return Err(SimulationError::Invalid {
                        field: "fs_hz",
                        rule: format!("is {fs_hz}; a WAV file needs a whole number of Hz"),
                    });
                }
                Sink::Wav(WavSink::create(path, rate as u32, CHANNEL_COUNT)?)
            }
            RecordFormat::Csv => {
                let mut columns = vec![CsvColumn::new("time", "s")];
                columns.extend(
                    CHANNELS
                        .iter()
                        .map(|c| CsvColumn::new(c.quantity, c.unit_id)),
                );
                Sink::Csv(CsvSink::create(path, &columns)?)
            }
        })
    }

    fn write(&mut self, t_s: f64, frame: &[f64; CHANNEL_COUNT]) -> Result<(), WriteError> {
        match self {
            Sink::Wav(w) => {
                let mut f32s = [0f32; CHANNEL_COUNT];
                for (o, v) in f32s.iter_mut().zip(frame) {
                    *o = *v as f32;
                }
                w.write_frame(&f32s)
            }
            Sink::Csv(c) => {
                let mut row = [0.0; CHANNEL_COUNT + 1];
                row[0] = t_s;
                row[1..].copy_from_slice(frame);
                c.write_row(&row)
            }
        }
    }

    fn finish(self) -> Result<(), WriteError> {
        match self {
            Sink::Wav(w) => w.finish(),
            Sink::Csv(c) => c.finish(),
        }
    }
}

/// Runs `sim` and writes its record to `path`.
pub fn write_record(
    sim: &Simulation,
    path: &Path,
    format: RecordFormat,
    progress: &ProgressBar,
) -> Result<RecordSummary, SimulationError> {
    let fs_hz = sim.spec().fs_hz;
    let time = |i: usize| i as f64 / fs_hz;
    let Some(noise) = sim.spec().noise else {
        let mut sink = Sink::create(path, format, fs_hz, sim.n_samples())?;
        let stats = sim.run(progress, |i, frame| sink.write(time(i), frame))?;
        sink.finish()?;
        return Ok(RecordSummary {
            stats,
            noise_rms_at_max_speed_m_s2: Vec::new(),
        });
    };

    // Pass 1: clean frames to a scratch WAV, powers summed.
    let scratch = scratch_path(path);
    let mut clean = Sink::create(&scratch, RecordFormat::Wav, fs_hz.round(), sim.n_samples())?;
    let mut tally = PowerTally::default();
    let stats = sim.run(progress, |i, frame| {
        tally.add(frame);
        clean.write(time(i), frame)
    });
    let stats = match stats.and_then(|s| clean.finish().map(|()| s).map_err(Into::into)) {
        Ok(s) => s,
        Err(e) => {
            let _ = std::fs::remove_file(&scratch);
            return Err(e);
        }
    };
    let result = (|| {
        let plan = NoisePlan::new(&noise, sim.spec().seed, &tally)?;
        let mut reader = hound::WavReader::open(&scratch).map_err(|e| WriteError::Io {
            path: scratch.clone(),
            source: std::io::Error::other(e.to_string()),
        })?;
        let mut sink = Sink::create(path, format, fs_hz, sim.n_samples())?;
        let mut samples = reader.samples::<f32>();
        let mut frame = [0.0; CHANNEL_COUNT];
        let mut streams = plan.streams();
        for i in 0..sim.n_samples() {
            for v in frame.iter_mut() {
                *v = samples
                    .next()
                    .and_then(Result::ok)
                    .map_or(f64::NAN, f64::from);
            }
            let gain = plan.envelope_gain(frame[CHANNELS.len() - 2]);
            for (c, v) in frame.iter_mut().take(ACCELERATION_CHANNELS).enumerate() {
                *v += plan.sigma_at_max_speed(c) * gain * streams[c].next_normal();
            }
            sink.write(time(i), &frame)?;
        }
        sink.finish()?;
        Ok::<_, SimulationError>(plan.sigmas().to_vec())
    })();
    let _ = std::fs::remove_file(&scratch);
    Ok(RecordSummary {
        stats,
        noise_rms_at_max_speed_m_s2: result?,
    })
}

fn scratch_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("record");
    path.with_file_name(format!(".{name}.clean-{}.wav", std::process::id()))
}
