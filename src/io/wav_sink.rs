//! Streaming IEEE-float32 WAV output.

use std::io::{Seek, SeekFrom, Write};
use std::path::Path;

use super::record_check::{check_record, RecordPlace};
use super::{AtomicFile, WriteError};

/// `WAVE_FORMAT_IEEE_FLOAT` (mmreg.h).
const FORMAT_IEEE_FLOAT: u16 = 3;
/// Bytes per float32 sample.
const SAMPLE_BYTES: u32 = 4;
/// Header bytes before the sample data: RIFF/WAVE (12) + fmt chunk (8 + 18)
/// + fact chunk (8 + 4) + data chunk header (8).
const HEADER_BYTES: u32 = 58;
/// Frames are collected into a block of about this many bytes before it is
/// handed to the file: a 32-byte write per frame was a library `memcpy`
/// call and a buffer check each, 3.84 M times in a 7.5 s record at 512 kHz,
/// and 2.9 % of `simulate`; 64 KiB is a few hundred microseconds of frames.
const BLOCK_BYTES: usize = 64 << 10;
/// Offsets of the length fields patched by [`WavSink::finish`].
const RIFF_LEN_OFFSET: u64 = 4;
const FACT_FRAMES_OFFSET: u64 = 46;
const DATA_LEN_OFFSET: u64 = 54;

/// Writes a multi-channel float32 WAV file frame by frame.
///
/// The header is the plain `WAVEFORMATEX` form with format tag 3 (IEEE
/// float) and a `fact` chunk, which the specification requires for every
/// non-PCM format. hound is used to *read* WAVs, but it writes float32 as
/// `WAVE_FORMAT_EXTENSIBLE` (tag 0xFFFE), which some tools mishandle, so the
/// 58-byte header is written here. Samples are not scaled or clipped (the
/// values are physical quantities, |x| may exceed 1). Memory use is constant:
/// frames go, a block at a time, into an [`AtomicFile`], and the file
/// appears at its path only when [`finish`](Self::finish) succeeds.
///
/// # References
/// - Microsoft, "WAVEFORMATEX structure" (mmreg.h), Win32 documentation.
/// - P. Kabal, "Audio File Format Specifications: WAVE", McGill University
///   (fact chunk required for non-PCM data).
#[derive(Debug)]
pub struct WavSink {
    file: AtomicFile,
    channels: usize,
    frames: u64,
    /// Largest frame count whose data still fits the 32-bit RIFF lengths.
    max_frames: u64,
    /// Frames not yet handed to the file (see [`BLOCK_BYTES`]): the first
    /// `filled` bytes of room for a block and one more frame.
    block: Vec<u8>,
    filled: usize,
}

impl WavSink {
    /// Largest frame count of `channels` float32 channels whose data still
    /// fits the 32-bit RIFF lengths (4 GiB): what a caller can check before
    /// computing a record too long for one file.
    pub fn max_frames(channels: usize) -> u64 {
        let max_data_bytes = u64::from(u32::MAX - (HEADER_BYTES - 8));
        max_data_bytes / (channels.max(1) as u64 * u64::from(SAMPLE_BYTES))
    }

    /// Start a WAV file with `channels` interleaved channels at `fs_hz`.
    pub fn create(path: &Path, fs_hz: u32, channels: usize) -> Result<Self, WriteError> {
        let parameter = |rule: String| WriteError::Parameter {
            path: path.to_path_buf(),
            rule,
        };
        if fs_hz == 0 {
            return Err(parameter("sample rate must be > 0 Hz".into()));
        }
        // nBlockAlign is a u16, so at most 65535 / 4 channels fit.
        let block_align = u16::try_from(channels)
            .ok()
            .and_then(|c| c.checked_mul(SAMPLE_BYTES as u16))
            .filter(|_| channels > 0)
            .ok_or_else(|| parameter(format!("channel count {channels} must be 1..=16383")))?;
        let byte_rate = fs_hz.checked_mul(u32::from(block_align)).ok_or_else(|| {
            parameter(format!(
                "{fs_hz} Hz x {channels} channels overflows the WAV byte-rate field"
            ))
        })?;
        let mut file = AtomicFile::create(path)?;
        let mut header = Vec::with_capacity(HEADER_BYTES as usize);
        header.extend_from_slice(b"RIFF");
        header.extend_from_slice(&0u32.to_le_bytes()); // patched by finish
        header.extend_from_slice(b"WAVEfmt ");
        header.extend_from_slice(&18u32.to_le_bytes());
        header.extend_from_slice(&FORMAT_IEEE_FLOAT.to_le_bytes());
        header.extend_from_slice(&(channels as u16).to_le_bytes());
        header.extend_from_slice(&fs_hz.to_le_bytes());
        header.extend_from_slice(&byte_rate.to_le_bytes());
        header.extend_from_slice(&block_align.to_le_bytes());
        header.extend_from_slice(&32u16.to_le_bytes()); // bits per sample
        header.extend_from_slice(&0u16.to_le_bytes()); // cbSize: no extension
        header.extend_from_slice(b"fact");
        header.extend_from_slice(&4u32.to_le_bytes());
        header.extend_from_slice(&0u32.to_le_bytes()); // frames, patched
        header.extend_from_slice(b"data");
        header.extend_from_slice(&0u32.to_le_bytes()); // data bytes, patched
        debug_assert_eq!(header.len(), HEADER_BYTES as usize);
        file.write_all(&header).map_err(|e| file.io_error(e))?;
        Ok(Self {
            file,
            channels,
            frames: 0,
            max_frames: Self::max_frames(channels),
            block: vec![0; BLOCK_BYTES + usize::from(block_align)],
            filled: 0,
        })
    }

    /// Append one frame: one sample per channel, in channel order.
    pub fn write_frame(&mut self, frame: &[f32]) -> Result<(), WriteError> {
        let place = RecordPlace {
            path: self.file.path(),
            what: "frame",
            index: self.frames,
            first_column: 0,
        };
        check_record(place, frame, self.channels)?;
        if self.frames >= self.max_frames {
            return Err(WriteError::TooLarge {
                path: self.file.path().to_path_buf(),
                rule: format!(
                    "more than {} frames of {} channels exceed the 4 GiB RIFF limit",
                    self.max_frames, self.channels
                ),
            });
        }
        let end = self.filled + frame.len() * SAMPLE_BYTES as usize;
        // In bounds: `filled` < BLOCK_BYTES after every frame, and the block
        // has room for one more frame past it.
        let room = &mut self.block[self.filled..end];
        for (bytes, sample) in room.chunks_exact_mut(SAMPLE_BYTES as usize).zip(frame) {
            bytes.copy_from_slice(&sample.to_le_bytes());
        }
        self.filled = end;
        self.frames += 1;
        if self.filled >= BLOCK_BYTES {
            self.write_block()?;
        }
        Ok(())
    }

    /// Hands the collected frames to the file.
    fn write_block(&mut self) -> Result<(), WriteError> {
        if let Err(e) = self.file.write_all(&self.block[..self.filled]) {
            return Err(self.file.io_error(e));
        }
        self.filled = 0;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Fill in the header lengths and move the file into place.
    pub fn finish(mut self) -> Result<(), WriteError> {
        self.write_block()?;
        // Bounded by max_frames, so these fit in u32.
        let data_bytes = (self.frames * self.channels as u64 * u64::from(SAMPLE_BYTES)) as u32;
        let patches = [
            (RIFF_LEN_OFFSET, HEADER_BYTES - 8 + data_bytes),
            (FACT_FRAMES_OFFSET, self.frames as u32),
            (DATA_LEN_OFFSET, data_bytes),
        ];
        for (offset, value) in patches {
            let result = self
                .file
                .seek(SeekFrom::Start(offset))
                .and_then(|_| self.file.write_all(&value.to_le_bytes()));
            if let Err(e) = result {
                return Err(self.file.io_error(e));
            }
        }
        self.file.commit()
    }
}
