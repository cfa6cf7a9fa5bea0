//! One channel of a vibration recording, read from WAV, delimited text or
//! MATLAB files.

use std::convert::Infallible;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use super::{csv_in, mat, wav, RecordingError};

/// One channel of a recording, as read.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The file it came from.
    pub path: PathBuf,
    /// Which channel: the column or variable name when the file names it
    /// (`accel_g`, `bearing.gs`), else the 0-based index as text.
    pub channel: String,
    /// Sample rate.
    pub fs_hz: f64,
    /// Samples in the file's own units: never normalised or clipped.
    pub samples: Vec<f64>,
    /// Unit, when the file states it separately from the name (a CSV
    /// header cell `accel [g]`); `None` otherwise. Names that follow the
    /// `<quantity>_<unit>` convention keep their unit in `channel`.
    pub unit: Option<String>,
}

/// How to pick and interpret the channel to read.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Channel (WAV channel or text column); default: the first.
    pub channel: Option<ChannelSelector>,
    /// MAT-file variable, `name` or `struct.field` (`X105_DE_time`,
    /// `bearing.gs`).
    pub var: Option<String>,
    /// Sample rate, for files that do not store one; must agree with the
    /// file when it does.
    pub fs_hz: Option<f64>,
}

/// A channel chosen by 0-based index or by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ChannelSelector {
    /// 0-based index. In text files it counts data columns, i.e. a
    /// `time_s` column is not counted.
    Index(usize),
    /// Column name as written in the header.
    Name(String),
}

impl ChannelSelector {
    /// `"0"`, `"12"` … select by index; anything else by name.
    pub fn parse(text: &str) -> Self {
        let t = text.trim();
        match t.parse::<usize>() {
            Ok(i) if t.bytes().all(|b| b.is_ascii_digit()) => Self::Index(i),
            _ => Self::Name(t.to_string()),
        }
    }
}

impl FromStr for ChannelSelector {
    type Err = Infallible;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(Self::parse(s))
    }
}

impl std::fmt::Display for ChannelSelector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Index(i) => write!(f, "{i}"),
            Self::Name(n) => f.write_str(n),
        }
    }
}

/// File formats, chosen by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Wav,
    Text,
    Mat,
}

fn format_of(path: &Path) -> Result<Format, RecordingError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "wav" => Ok(Format::Wav),
        "csv" | "txt" | "tsv" => Ok(Format::Text),
        "mat" => Ok(Format::Mat),
        // No extension we know (IMS snapshots are named by their time
        // stamp, `2003.10.22.12.06.24`): look at the first bytes.
        _ => sniff(path).ok_or_else(|| RecordingError::UnknownFormat {
            path: path.to_path_buf(),
            extension: if ext.is_empty() {
                "(none)".into()
            } else {
                format!(".{ext}")
            },
        }),
    }
}

/// Bytes looked at to recognise a file without a known extension.
const SNIFF_BYTES: usize = 512;

/// The format a file's first bytes show: the RIFF/WAVE magic, the text
/// header every MATLAB level-5 file starts with, or plain text (printable
/// ASCII and whitespace only). `None` if unreadable or none of these.
fn sniff(path: &Path) -> Option<Format> {
    use std::io::Read;
    let mut head = Vec::with_capacity(SNIFF_BYTES);
    std::fs::File::open(path)
        .ok()?
        .take(SNIFF_BYTES as u64)
        .read_to_end(&mut head)
        .ok()?;
    if head.len() >= 12 && &head[..4] == b"RIFF" && &head[8..12] == b"WAVE" {
        return Some(Format::Wav);
    }
    if head.starts_with(b"MATLAB 5.0 MAT-file") {
        return Some(Format::Mat);
    }
    let text = !head.is_empty()
        && head
            .iter()
            .all(|&b| b.is_ascii_graphic() || b.is_ascii_whitespace());
    text.then_some(Format::Text)
}

/// Read one channel of the recording at `path`; the format follows the
/// extension (`.wav`; `.csv`, `.txt`, `.tsv`; `.mat`, case-insensitive), or,
/// for any other name, the file's first bytes (WAV or MAT magic, else text).
///
/// - WAV: integer PCM is scaled by 2^-(bits-1) to ±1, float32 is taken as
///   is; the rate comes from the header. Only the chosen channel is kept
///   in memory while the file is streamed.
/// - Text: delimiter (comma, semicolon, tab or runs of blanks) and header
///   (first row not all numbers) are detected; the rate comes from a
///   uniformly spaced `time_s` column or from `fs_hz`.
/// - MAT (level 5 / v7): a numeric vector, `name` or `struct.field`; the
///   rate from a sibling `sr`/`fs`/`fs_hz` scalar or from `fs_hz`.
///
/// Every sample must be finite.
pub fn read_recording(path: &Path, opts: &ReadOptions) -> Result<Recording, RecordingError> {
    match checked_format(path, opts)? {
        Format::Wav => wav::read(path, opts),
        Format::Text => csv_in::read(path, opts),
        Format::Mat => mat::read(path, opts),
    }
}

/// Names of the channels [`read_recording`] can read from `path`: WAV
/// channel indices, text column names (or indices without a header,
/// `time_s` excluded), MAT numeric vector variables.
pub fn list_channels(path: &Path, opts: &ReadOptions) -> Result<Vec<String>, RecordingError> {
    match checked_format(path, opts)? {
        Format::Wav => wav::channels(path),
        Format::Text => csv_in::channels(path),
        Format::Mat => mat::channels(path),
    }
}

/// The format of `path`, once `opts` is known to make sense for it.
fn checked_format(path: &Path, opts: &ReadOptions) -> Result<Format, RecordingError> {
    let format = format_of(path)?;
    check_option_rate(path, opts)?;
    check_selector(path, format, opts)?;
    Ok(format)
}

/// Refuse the selector a format does not take: MAT files pick a variable,
/// WAV and text files a channel.
fn check_selector(path: &Path, format: Format, opts: &ReadOptions) -> Result<(), RecordingError> {
    let (given, option, name, instead) = match format {
        Format::Wav => (opts.var.is_some(), "var", "WAV", "channel"),
        Format::Text => (opts.var.is_some(), "var", "text", "channel"),
        Format::Mat => (opts.channel.is_some(), "channel", "MAT", "var"),
    };
    if given {
        return Err(RecordingError::OptionNotApplicable {
            path: path.to_path_buf(),
            option,
            format: name,
            instead,
        });
    }
    Ok(())
}

fn check_option_rate(path: &Path, opts: &ReadOptions) -> Result<(), RecordingError> {
    match opts.fs_hz {
        Some(fs_hz) if !(fs_hz.is_finite() && fs_hz > 0.0) => {
            Err(RecordingError::InvalidSampleRate {
                path: path.to_path_buf(),
                fs_hz,
                source_of_rate: "`fs_hz`",
            })
        }
        _ => Ok(()),
    }
}

/// Relative disagreement allowed between `fs_hz` and a rate the file
/// stores. Stored rates are exact (WAV header integer, MAT double), so
/// only floating-point representation noise is tolerated; rates derived
/// from a `time_s` column use [`csv_in`]'s own tolerance.
pub(super) const STORED_RATE_REL_TOL: f64 = 1e-9;

/// The rate to use given the file's own rate (if any) and `fs_hz`.
pub(super) fn reconcile_rate(
    path: &Path,
    stored: Option<(f64, &'static str)>,
    given: Option<f64>,
    rel_tol: f64,
    missing_reason: impl FnOnce() -> String,
) -> Result<f64, RecordingError> {
    match (stored, given) {
        (Some((stored_hz, what)), _) if !(stored_hz.is_finite() && stored_hz > 0.0) => {
            Err(RecordingError::InvalidSampleRate {
                path: path.to_path_buf(),
                fs_hz: stored_hz,
                source_of_rate: what,
            })
        }
        (Some((stored_hz, what)), Some(given_hz)) => {
            if (given_hz - stored_hz).abs() <= rel_tol * stored_hz {
                Ok(stored_hz)
            } else {
                Err(RecordingError::SampleRateConflict {
                    path: path.to_path_buf(),
                    given_hz,
                    stored_hz,
                    stored_what: what,
                })
            }
        }
        (Some((stored_hz, _)), None) => Ok(stored_hz),
        (None, Some(given_hz)) => Ok(given_hz),
        (None, None) => Err(RecordingError::MissingSampleRate {
            path: path.to_path_buf(),
            reason: missing_reason(),
        }),
    }
}

/// Error for the first non-finite sample, `location` naming it.
pub(super) fn first_non_finite(
    path: &Path,
    samples: &[f64],
    location: impl Fn(usize) -> String,
) -> Result<(), RecordingError> {
    match samples.iter().position(|s| !s.is_finite()) {
        Some(i) => Err(RecordingError::NonFinite {
            path: path.to_path_buf(),
            location: location(i),
            value: samples[i],
        }),
        None => Ok(()),
    }
}
