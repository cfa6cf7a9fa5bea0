//! The bearing file: TOML describing a bearing that is not a preset.
//!
//! ```toml
//! [geometry]
//! rollers = 9
//! roller_diameter_mm = 7.94
//! pitch_diameter_mm = 39.04
//! contact_angle_deg = 0.0
//! ```
//!
//! Units follow the paper (mm, degrees) and are spelled out in every key.
//! Unknown keys are rejected so a typo never silently falls back to a default.

use std::path::{Path, PathBuf};

use super::{BearingError, Geometry};

/// The `[geometry]` table, in the file's units.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryTable {
    /// Number of rolling elements per row.
    pub rollers: usize,
    /// Rolling-element diameter d, mm.
    pub roller_diameter_mm: f64,
    /// Pitch diameter D, mm.
    pub pitch_diameter_mm: f64,
    /// Contact angle α, degrees.
    pub contact_angle_deg: f64,
}

/// A whole bearing file.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct BearingFile {
    /// Kinematic geometry (required).
    pub geometry: GeometryTable,
    /// Where the file was read from, for messages.
    #[serde(skip)]
    pub path: PathBuf,
}

impl BearingFile {
    /// Validated SI geometry of the file.
    pub fn geometry(&self) -> Result<Geometry, BearingError> {
        let g = &self.geometry;
        Geometry::new(
            g.rollers,
            g.roller_diameter_mm * 1e-3,
            g.pitch_diameter_mm * 1e-3,
            g.contact_angle_deg.to_radians(),
        )
        .map_err(|e| BearingError::InFile {
            path: self.path.clone(),
            source: Box::new(e),
        })
    }
}

/// Reads and parses a bearing file; errors name the file, line and key.
pub fn load_bearing_file(path: &Path) -> Result<BearingFile, BearingError> {
    let text = std::fs::read_to_string(path).map_err(|source| BearingError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut file: BearingFile = toml::from_str(&text).map_err(|e| BearingError::Parse {
        path: path.to_path_buf(),
        message: crate::toml_error_message(&text, &e),
    })?;
    file.path = path.to_path_buf();
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn write(text: &str) -> tempfile::NamedTempFile {
        let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        f
    }

    #[test]
    fn reads_the_documented_shape() {
        let f = write(
            "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\n\
             pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n",
        );
        let g = load_bearing_file(f.path()).unwrap().geometry().unwrap();
        assert_eq!(g.rollers, 9);
        assert!((g.roller_diameter_m - 7.94e-3).abs() < 1e-15);
    }

    #[test]
    fn unknown_key_names_line_and_key() {
        let f = write(
            "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\n\
             pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\nrolers = 3\n",
        );
        let msg = load_bearing_file(f.path()).unwrap_err().to_string();
        assert!(msg.contains("line 6") && msg.contains("rolers"), "{msg}");
    }

    #[test]
    fn bad_value_names_the_field() {
        let f = write(
            "[geometry]\nrollers = 9\nroller_diameter_mm = -1\n\
             pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n",
        );
        let msg = load_bearing_file(f.path())
            .unwrap()
            .geometry()
            .unwrap_err()
            .to_string();
        assert!(msg.contains("roller_diameter_mm"), "{msg}");
    }
}
