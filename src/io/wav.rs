//! WAV input through hound, one channel at a time.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use hound::{SampleFormat, WavReader};

use super::recording::{reconcile_rate, STORED_RATE_REL_TOL};
use super::{ChannelSelector, ReadOptions, Recording, RecordingError};

type Reader = WavReader<BufReader<File>>;

fn open(path: &Path) -> Result<Reader, RecordingError> {
    let file = File::open(path).map_err(|source| RecordingError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    WavReader::new(BufReader::new(file)).map_err(|e| wav_error(path, e))
}

fn wav_error(path: &Path, e: hound::Error) -> RecordingError {
    let reason = match e {
        hound::Error::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            "file ends inside the header".to_string()
        }
        hound::Error::IoError(io) => io.to_string(),
        hound::Error::Unsupported => {
            "unsupported encoding (hound reads PCM 8/16/24/32-bit integer and 32-bit float)".into()
        }
        other => other.to_string(),
    };
    RecordingError::Wav {
        path: path.to_path_buf(),
        reason,
    }
}

/// Names and units of a WAV's channels from the JSON sidecar `axlebox
/// simulate` writes beside it (`sim.wav` → `sim.json`, its `channels` list),
/// if there is one with exactly one entry per channel. A missing or
/// unreadable sidecar only means the channels go by index.
fn sidecar_channels(path: &Path, channels: u16) -> Option<Vec<(String, Option<String>)>> {
    #[derive(serde::Deserialize)]
    struct Channel {
        name: String,
        unit: Option<String>,
    }
    #[derive(serde::Deserialize)]
    struct Sidecar {
        channels: Vec<Channel>,
    }
    let text = std::fs::read_to_string(path.with_extension("json")).ok()?;
    let sidecar: Sidecar = serde_json::from_str(&text).ok()?;
    (sidecar.channels.len() == usize::from(channels)).then(|| {
        sidecar
            .channels
            .into_iter()
            .map(|c| (c.name, c.unit))
            .collect()
    })
}

fn names(path: &Path, channels: u16) -> Vec<String> {
    match sidecar_channels(path, channels) {
        Some(named) => named.into_iter().map(|(n, _)| n).collect(),
        None => (0..channels).map(|c| c.to_string()).collect(),
    }
}

/// Channel indices `0..n` as text.
pub(super) fn channels(path: &Path) -> Result<Vec<String>, RecordingError> {
    Ok(names(path, open(path)?.spec().channels))
}

/// Read the selected channel (default 0), streaming the interleaved data.
pub(super) fn read(path: &Path, opts: &ReadOptions) -> Result<Recording, RecordingError> {
    let mut reader = open(path)?;
    let spec = reader.spec();
    let n_channels = usize::from(spec.channels);
    let named = sidecar_channels(path, spec.channels);
    let by_name = match &opts.channel {
        Some(ChannelSelector::Name(n)) => named
            .as_ref()
            .and_then(|list| list.iter().position(|(name, _)| name == n)),
        _ => None,
    };
    let channel = match (&opts.channel, by_name) {
        (None, _) => 0,
        (Some(ChannelSelector::Index(i)), _) if *i < n_channels => *i,
        (Some(ChannelSelector::Name(_)), Some(i)) => i,
        (Some(sel), _) => {
            return Err(RecordingError::UnknownChannel {
                path: path.to_path_buf(),
                requested: sel.to_string(),
                available: match &named {
                    Some(list) => format!(
                        "0..={} or {}",
                        n_channels - 1,
                        list.iter()
                            .map(|(n, _)| n.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    None => format!(
                        "0..={} (no sidecar {} names them)",
                        n_channels - 1,
                        path.with_extension("json").display()
                    ),
                },
            })
        }
    };
    let fs_hz = reconcile_rate(
        path,
        Some((f64::from(spec.sample_rate), "WAV header rate")),
        opts.fs_hz,
        STORED_RATE_REL_TOL,
        String::new,
    )?;
    let declared_frames = u64::from(reader.duration());
    if declared_frames == 0 {
        return Err(RecordingError::Empty {
            path: path.to_path_buf(),
            what: "the data chunk is empty",
        });
    }
    // The header may claim more than the file holds (truncation, or a
    // hostile length field); reserve no more than the file could contain.
    let file_len = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    let bytes_per_frame = (u64::from(spec.bits_per_sample).div_ceil(8) * n_channels as u64).max(1);
    let capacity = declared_frames.min(file_len / bytes_per_frame) as usize;
    let mut samples = Vec::with_capacity(capacity);

    let truncated = |k: usize| RecordingError::Truncated {
        path: path.to_path_buf(),
        declared_frames,
        complete_frames: (k / n_channels) as u64,
    };
    // hound reports a data chunk that ends early as `UnexpectedEof` at a
    // sample boundary and as `Other` ("Failed to read enough bytes") inside
    // a sample; a file opened for reading fails in no other `Other` way.
    let sample_error = |k: usize, e: hound::Error| match e {
        hound::Error::IoError(io)
            if matches!(
                io.kind(),
                std::io::ErrorKind::UnexpectedEof | std::io::ErrorKind::Other
            ) =>
        {
            truncated(k)
        }
        other => wav_error(path, other),
    };
    match spec.sample_format {
        SampleFormat::Float => {
            for (k, s) in reader.samples::<f32>().enumerate() {
                let s = s.map_err(|e| sample_error(k, e))?;
                if k % n_channels == channel {
                    if !s.is_finite() {
                        return Err(non_finite(path, k / n_channels, channel, f64::from(s)));
                    }
                    samples.push(f64::from(s));
                }
            }
        }
        SampleFormat::Int => {
            // Full scale of a signed `bits`-bit integer: 2^(bits-1).
            let scale = 1.0 / f64::from(spec.bits_per_sample.saturating_sub(1)).exp2();
            for (k, s) in reader.samples::<i32>().enumerate() {
                let s = s.map_err(|e| sample_error(k, e))?;
                if k % n_channels == channel {
                    samples.push(f64::from(s) * scale);
                }
            }
        }
    }
    if (samples.len() as u64) < declared_frames {
        // hound stops quietly if the data chunk is shorter than declared
        // only in corner cases; make sure no frame went missing.
        return Err(truncated(samples.len() * n_channels));
    }
    let (channel_name, unit) = match named {
        Some(mut list) => list.swap_remove(channel),
        None => (channel.to_string(), None),
    };
    Ok(Recording {
        path: path.to_path_buf(),
        channel: channel_name,
        fs_hz,
        samples,
        unit,
    })
}

fn non_finite(path: &Path, frame: usize, channel: usize, value: f64) -> RecordingError {
    RecordingError::NonFinite {
        path: path.to_path_buf(),
        location: format!("frame {frame} (0-based), channel {channel}"),
        value,
    }
}
