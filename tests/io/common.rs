//! Helpers shared by the `read_*` modules.

use std::path::{Path, PathBuf};

use axlebox::io::{ChannelSelector, ReadOptions, RecordingError};

pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/io/fixtures")
        .join(name)
}

pub fn opts(channel: Option<&str>, var: Option<&str>, fs_hz: Option<f64>) -> ReadOptions {
    ReadOptions {
        channel: channel.map(ChannelSelector::parse),
        var: var.map(str::to_string),
        fs_hz,
    }
}

/// Every error is one line naming the file.
pub fn check_message(err: &RecordingError, path: &Path) -> String {
    let msg = err.to_string();
    assert!(!msg.contains('\n'), "multi-line error: {msg}");
    let name = path.file_name().unwrap().to_string_lossy();
    assert!(
        msg.contains(name.as_ref()),
        "error does not name {name}: {msg}"
    );
    msg
}

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
