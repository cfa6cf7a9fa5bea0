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
//!
//! `[geometry]` is all that `orders` needs. The dynamic model
//! ([`crate::model`]) also needs the optional tables `[rings]`, `[shaft]`,
//! `[resonator]`, `[contact]` and `[load]` (Tables 1–3 of the paper; see
//! `docs/examples/crh-axlebox.toml` for a complete file). They are parsed here
//! and validated into SI by `crate::model::ModelParams::from_bearing_file`.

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

/// The `[rings]` table: inner and outer ring of each bearing (Tables 1–2).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct RingsTable {
    /// Inner ring mass m1, kg.
    pub inner_ring_mass_kg: f64,
    /// Inner ring radius r, mm (sets the inner-fault arc, Eq. 12).
    pub inner_ring_radius_mm: f64,
    /// Mass m2 of the outer-ring DOF ("total bearing mass"), kg.
    pub outer_ring_mass_kg: f64,
    /// Outer ring radius R, mm (sets the outer-fault arc, Eq. 10).
    pub outer_ring_radius_mm: f64,
    /// Roller section radius at its centre of mass r_g, mm (fault depth, Eq. 10).
    pub roller_section_radius_mm: f64,
    /// Inner ring support stiffness K1, N/m.
    pub inner_ring_stiffness_n_per_m: f64,
    /// Inner ring support damping C1, N·s/m.
    pub inner_ring_damping_n_s_per_m: f64,
    /// Outer ring support stiffness K2, N/m.
    pub outer_ring_stiffness_n_per_m: f64,
    /// Outer ring support damping C2, N·s/m.
    pub outer_ring_damping_n_s_per_m: f64,
}

/// The `[shaft]` table: the axle reduced to its centre (Table 2, Eq. 1).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftTable {
    /// Equivalent mass at the shaft centre m_c, kg.
    pub shaft_mass_kg: f64,
    /// Bending stiffness K between the shaft centre and each inner ring, N/m.
    pub shaft_stiffness_n_per_m: f64,
    /// Bending damping C of the shaft centre, N·s/m.
    pub shaft_damping_n_s_per_m: f64,
    /// Mass eccentricity e of the shaft section, mm.
    pub shaft_eccentricity_mm: f64,
}

/// The `[resonator]` table: the unit resonator on each outer ring (Table 3).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ResonatorTable {
    /// Resonator mass m_b, kg.
    pub resonator_mass_kg: f64,
    /// Resonator stiffness K_b, N/m.
    pub resonator_stiffness_n_per_m: f64,
    /// Resonator damping C_b, N·s/m.
    pub resonator_damping_n_s_per_m: f64,
}

/// The `[contact]` table: roller–race contact (Eqs. 6–8, Table 1–2).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ContactTable {
    /// Contact stiffness K_t of P = K_t·δ^(10/9), N/m^(10/9).
    pub contact_stiffness_n_per_m_10_9: f64,
    /// Radial clearance c0, mm.
    pub radial_clearance_mm: f64,
    /// Half-cone angle β of the tapered roller, degrees.
    pub half_cone_angle_deg: f64,
}

/// The `[load]` table: external loads (Table 1, Eq. 1).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoadTable {
    /// Axle load F on each bearing, N.
    pub axle_load_n: f64,
    /// Gravitational acceleration g on the shaft mass, m/s² (the paper gives
    /// no value; standard gravity when omitted).
    #[serde(default = "standard_gravity_m_per_s2")]
    pub gravity_m_per_s2: f64,
}

/// Standard gravity, m/s² (3rd CGPM, 1901): the paper does not state its g.
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.80665;

fn standard_gravity_m_per_s2() -> f64 {
    STANDARD_GRAVITY_M_PER_S2
}

/// A whole bearing file.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct BearingFile {
    /// Kinematic geometry (required).
    pub geometry: GeometryTable,
    /// Rings of the dynamic model (optional; the model needs it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rings: Option<RingsTable>,
    /// Shaft of the dynamic model (optional; the model needs it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft: Option<ShaftTable>,
    /// Unit resonator of the dynamic model (optional; the model needs it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resonator: Option<ResonatorTable>,
    /// Roller contact of the dynamic model (optional; the model needs it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactTable>,
    /// Loads of the dynamic model (optional; the model needs it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load: Option<LoadTable>,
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
    let text = crate::io::read_text(path, "bearing file")?;
    let mut file: BearingFile = crate::io::parse_toml(path, &text)?;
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
    fn geometry_only_file_has_no_model_tables() {
        let f = write(
            "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\n\
             pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n",
        );
        let file = load_bearing_file(f.path()).unwrap();
        assert!(file.rings.is_none() && file.shaft.is_none() && file.load.is_none());
    }

    #[test]
    fn unknown_key_in_a_model_table_is_rejected() {
        let f = write(
            "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\n\
             pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n\
             [load]\naxle_load_n = 1.0\naxle_load_kn = 2.0\n",
        );
        let msg = load_bearing_file(f.path()).unwrap_err().to_string();
        assert!(
            msg.contains("line 8") && msg.contains("axle_load_kn"),
            "{msg}"
        );
    }

    #[test]
    fn gravity_defaults_to_standard_gravity() {
        let f = write(
            "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\n\
             pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n[load]\naxle_load_n = 1.0\n",
        );
        let load = load_bearing_file(f.path()).unwrap().load.unwrap();
        assert_eq!(load.gravity_m_per_s2, STANDARD_GRAVITY_M_PER_S2);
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
