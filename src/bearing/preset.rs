//! Named bearings: the paper's axle-box bearing and those of the public data
//! sets in `shared/realdata` (geometry as listed in its README).

use std::path::Path;

use super::{load_bearing_file, BearingError, BearingFile, Geometry};

/// A bearing we know by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// The paper's CRH axle-box double-row tapered roller bearing, Table 1.
    CrhAxlebox,
    /// SKF 6205-2RS JEM, drive end of the CWRU rig.
    Skf6205,
    /// NICE bearing of the MFPT rig.
    NiceMfpt,
    /// Rexnord ZA-2115 double row (per row), IMS run-to-failure rig.
    RexnordZa2115,
    /// NSK/MB ER-16K, University of Ottawa variable-speed rig.
    Er16k,
}

/// A bearing, from a preset or a file, with the name it was asked for by.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bearing {
    /// Preset name or file path, as given.
    pub name: String,
    /// Kinematic geometry.
    pub geometry: Geometry,
    /// The whole bearing file when it came from one (dynamic-model tables
    /// included), `None` for a preset.
    #[serde(skip)]
    pub file: Option<BearingFile>,
}

impl Preset {
    /// Every preset, in the order `--help` lists them.
    pub const ALL: [Preset; 5] = [
        Preset::CrhAxlebox,
        Preset::Skf6205,
        Preset::NiceMfpt,
        Preset::RexnordZa2115,
        Preset::Er16k,
    ];

    /// The name used on the command line and in case files.
    pub fn name(self) -> &'static str {
        match self {
            Preset::CrhAxlebox => "crh-axlebox",
            Preset::Skf6205 => "skf-6205",
            Preset::NiceMfpt => "nice-mfpt",
            Preset::RexnordZa2115 => "rexnord-za2115",
            Preset::Er16k => "er16k",
        }
    }

    /// Looks a preset up by its name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The preset's geometry (rollers, d, D, α).
    pub fn geometry(self) -> Geometry {
        const MM: f64 = 1e-3;
        let (n, d_mm, pitch_mm, alpha_deg) = match self {
            // Table 1: N0 = 17, d = 26.5 mm, D = 156.25 mm, α = 10°.
            Preset::CrhAxlebox => (17, 26.5, 156.25, 10.0),
            // CWRU Bearing Data Center: 0.3126 in / 1.537 in.
            Preset::Skf6205 => (9, 7.94, 39.04, 0.0),
            // MFPT data set documentation: 0.235 in / 1.245 in.
            Preset::NiceMfpt => (8, 5.969, 31.623, 0.0),
            // Qiu et al., J. Sound Vib. 289 (2006): 0.331 in / 2.815 in, 15.17°.
            Preset::RexnordZa2115 => (16, 8.407, 71.50, 15.17),
            // Ottawa / Curtin ER-16K readme.
            Preset::Er16k => (9, 7.9375, 38.50, 0.0),
        };
        Geometry::new(n, d_mm * MM, pitch_mm * MM, f64::to_radians(alpha_deg))
            .expect("preset geometries satisfy the geometry rules")
    }

    /// Comma-separated list of every preset name, for messages.
    pub fn known_names() -> String {
        Self::ALL.map(Preset::name).join(", ")
    }
}

/// Resolves `--bearing`: a preset name, else a path to a bearing file.
pub fn resolve_bearing(name_or_path: &str) -> Result<Bearing, BearingError> {
    if let Some(preset) = Preset::from_name(name_or_path) {
        return Ok(Bearing {
            name: preset.name().to_string(),
            geometry: preset.geometry(),
            file: None,
        });
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(BearingError::Unknown {
            name: name_or_path.to_string(),
            known: Preset::known_names(),
        });
    }
    let file = load_bearing_file(path)?;
    let geometry = file.geometry()?;
    Ok(Bearing {
        name: name_or_path.to_string(),
        geometry,
        file: Some(file),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_round_trips_its_name() {
        for p in Preset::ALL {
            assert_eq!(Preset::from_name(p.name()), Some(p));
            assert!(p.geometry().rollers >= 3);
        }
    }

    #[test]
    fn unknown_name_lists_the_presets() {
        let err = resolve_bearing("no-such-bearing").unwrap_err().to_string();
        assert!(
            err.contains("no-such-bearing") && err.contains("crh-axlebox"),
            "{err}"
        );
    }
}
