//! Parameters of the dynamic model, in SI units, and their validation.
//!
//! Every field carries its unit in its name. The bearing file holds the same
//! quantities under the same names in the paper's units (mm, degrees), table
//! by table (`[rings]`, `[shaft]`, `[resonator]`, `[contact]`, `[load]`);
//! [`ModelParams::from_bearing_file`] converts and validates them. Validation
//! errors name the bearing-file key (`table.key`), whichever way the
//! parameters were built.

use crate::bearing::file::{ContactTable, LoadTable, ResonatorTable, RingsTable, ShaftTable};
use crate::bearing::{Bearing, BearingFile, Geometry, Preset};
use crate::rule::{self, ensure, Broken};

use super::ModelError;

/// Most rollers per row the model's fixed-size arrays hold: the right-hand
/// side keeps per-roller offsets on the stack, never in a `Vec`.
pub const MAX_ROLLERS: usize = 64;

/// Metres per millimetre (file lengths are in mm).
const MM: f64 = 1e-3;

/// Inner and outer ring of each bearing (Tables 1–2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RingParams {
    /// Inner ring mass m1, kg.
    pub inner_ring_mass_kg: f64,
    /// Inner ring radius r, m (inner-fault arc, Eq. 12).
    pub inner_ring_radius_m: f64,
    /// Mass m2 of the outer-ring DOF, kg (Table 1 calls it "total bearing mass").
    pub outer_ring_mass_kg: f64,
    /// Outer ring radius R, m (outer-fault arc, Eq. 10).
    pub outer_ring_radius_m: f64,
    /// Roller section radius at the centre of mass r_g, m (fault depth, Eq. 10).
    pub roller_section_radius_m: f64,
    /// Inner ring support stiffness K1, N/m.
    pub inner_ring_stiffness_n_per_m: f64,
    /// Inner ring support damping C1, N·s/m.
    pub inner_ring_damping_n_s_per_m: f64,
    /// Outer ring support stiffness K2, N/m.
    pub outer_ring_stiffness_n_per_m: f64,
    /// Outer ring support damping C2, N·s/m.
    pub outer_ring_damping_n_s_per_m: f64,
}

/// The shaft reduced to its centre (Table 2, Eq. 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShaftParams {
    /// Equivalent mass m_c, kg.
    pub shaft_mass_kg: f64,
    /// Bending stiffness K to each inner ring, N/m.
    pub shaft_stiffness_n_per_m: f64,
    /// Bending damping C, N·s/m (acts on the absolute shaft velocity, Eq. 1).
    pub shaft_damping_n_s_per_m: f64,
    /// Mass eccentricity e, m.
    pub shaft_eccentricity_m: f64,
}

/// The unit resonator on each outer ring (Table 3, Eq. 4).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ResonatorParams {
    /// m_b, kg.
    pub resonator_mass_kg: f64,
    /// K_b, N/m.
    pub resonator_stiffness_n_per_m: f64,
    /// C_b, N·s/m.
    pub resonator_damping_n_s_per_m: f64,
}

/// Roller–race contact (Eqs. 6–8).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactParams {
    /// K_t of P = K_t·δ^(10/9), N/m^(10/9).
    pub contact_stiffness_n_per_m_10_9: f64,
    /// Radial clearance c0, m.
    pub radial_clearance_m: f64,
    /// Half-cone angle β, rad (contact forces enter the rings with
    /// cos(α − β) and cos(α + β), Eqs. 2–3).
    pub half_cone_angle_rad: f64,
}

/// External loads (Table 1, Eq. 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LoadParams {
    /// Axle load F on each bearing, N.
    pub axle_load_n: f64,
    /// Gravity g acting on the shaft mass, m/s².
    pub gravity_m_per_s2: f64,
}

/// Everything the 12-DOF model needs besides the fault, the variant and the
/// speed profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModelParams {
    /// N0, d, D, α.
    pub geometry: Geometry,
    pub rings: RingParams,
    pub shaft: ShaftParams,
    pub resonator: ResonatorParams,
    pub contact: ContactParams,
    pub load: LoadParams,
}

fn positive(value: f64, field: &'static str) -> Result<(), Broken> {
    ensure(
        rule::positive(value),
        field,
        format_args!("must be a positive number (got {value})"),
    )
}

fn non_negative(value: f64, field: &'static str) -> Result<(), Broken> {
    ensure(
        value.is_finite() && value >= 0.0,
        field,
        format_args!("must be zero or positive (got {value})"),
    )
}

impl ModelParams {
    /// Checks every physical rule; the error names the bearing-file key.
    ///
    /// Rules: masses, stiffnesses and radii positive; dampings, eccentricity,
    /// clearance, load and gravity zero or positive; at most [`MAX_ROLLERS`]
    /// rollers; r < R; r_g no larger than the roller radius d/2 (it is a
    /// section radius of that roller); β ≥ 0 with α + β < 90° so both contact
    /// projections cos(α ± β) stay positive.
    pub fn validate(&self) -> Result<(), ModelError> {
        let g = &self.geometry;
        // Re-run the geometry rules: the fields are public.
        Geometry::new(
            g.rollers,
            g.roller_diameter_m,
            g.pitch_diameter_m,
            g.contact_angle_rad,
        )?;
        ensure(
            g.rollers <= MAX_ROLLERS,
            "geometry.rollers",
            format_args!("must be at most {MAX_ROLLERS} (got {})", g.rollers),
        )?;
        let r = &self.rings;
        positive(r.inner_ring_mass_kg, "rings.inner_ring_mass_kg")?;
        positive(r.inner_ring_radius_m, "rings.inner_ring_radius_mm")?;
        positive(r.outer_ring_mass_kg, "rings.outer_ring_mass_kg")?;
        positive(r.outer_ring_radius_m, "rings.outer_ring_radius_mm")?;
        positive(r.roller_section_radius_m, "rings.roller_section_radius_mm")?;
        positive(
            r.inner_ring_stiffness_n_per_m,
            "rings.inner_ring_stiffness_n_per_m",
        )?;
        non_negative(
            r.inner_ring_damping_n_s_per_m,
            "rings.inner_ring_damping_n_s_per_m",
        )?;
        positive(
            r.outer_ring_stiffness_n_per_m,
            "rings.outer_ring_stiffness_n_per_m",
        )?;
        non_negative(
            r.outer_ring_damping_n_s_per_m,
            "rings.outer_ring_damping_n_s_per_m",
        )?;
        ensure(
            r.inner_ring_radius_m < r.outer_ring_radius_m,
            "rings.inner_ring_radius_mm",
            "must be smaller than outer_ring_radius_mm",
        )?;
        // Slack for mm → m rounding when r_g is given as exactly d/2.
        const SECTION_RADIUS_REL_SLACK: f64 = 1e-12;
        ensure(
            r.roller_section_radius_m
                <= 0.5 * g.roller_diameter_m * (1.0 + SECTION_RADIUS_REL_SLACK),
            "rings.roller_section_radius_mm",
            "must not exceed the roller radius (geometry.roller_diameter_mm / 2)",
        )?;
        let s = &self.shaft;
        positive(s.shaft_mass_kg, "shaft.shaft_mass_kg")?;
        positive(s.shaft_stiffness_n_per_m, "shaft.shaft_stiffness_n_per_m")?;
        non_negative(s.shaft_damping_n_s_per_m, "shaft.shaft_damping_n_s_per_m")?;
        non_negative(s.shaft_eccentricity_m, "shaft.shaft_eccentricity_mm")?;
        let b = &self.resonator;
        positive(b.resonator_mass_kg, "resonator.resonator_mass_kg")?;
        positive(
            b.resonator_stiffness_n_per_m,
            "resonator.resonator_stiffness_n_per_m",
        )?;
        non_negative(
            b.resonator_damping_n_s_per_m,
            "resonator.resonator_damping_n_s_per_m",
        )?;
        let c = &self.contact;
        positive(
            c.contact_stiffness_n_per_m_10_9,
            "contact.contact_stiffness_n_per_m_10_9",
        )?;
        non_negative(c.radial_clearance_m, "contact.radial_clearance_mm")?;
        non_negative(c.half_cone_angle_rad, "contact.half_cone_angle_deg")?;
        ensure(
            g.contact_angle_rad + c.half_cone_angle_rad < std::f64::consts::FRAC_PI_2,
            "contact.half_cone_angle_deg",
            "plus geometry.contact_angle_deg must stay below 90 degrees",
        )?;
        let l = &self.load;
        non_negative(l.axle_load_n, "load.axle_load_n")?;
        non_negative(l.gravity_m_per_s2, "load.gravity_m_per_s2")?;
        Ok(())
    }

    /// SI parameters of a bearing file's tables, validated. Every table must
    /// be present; errors name the file and the key.
    pub fn from_bearing_file(file: &BearingFile) -> Result<Self, ModelError> {
        let in_file = |e: ModelError| ModelError::InFile {
            path: file.path.clone(),
            source: Box::new(e),
        };
        let missing = |table| ModelError::MissingTable {
            path: file.path.clone(),
            table,
        };
        let geometry = file.geometry().map_err(ModelError::Bearing)?;
        let rings = file.rings.as_ref().ok_or_else(|| missing("rings"))?;
        let shaft = file.shaft.as_ref().ok_or_else(|| missing("shaft"))?;
        let resonator = file
            .resonator
            .as_ref()
            .ok_or_else(|| missing("resonator"))?;
        let contact = file.contact.as_ref().ok_or_else(|| missing("contact"))?;
        let load = file.load.as_ref().ok_or_else(|| missing("load"))?;
        let params = Self {
            geometry,
            rings: rings_from_table(rings),
            shaft: shaft_from_table(shaft),
            resonator: resonator_from_table(resonator),
            contact: contact_from_table(contact),
            load: load_from_table(load),
        };
        params.validate().map_err(in_file)?;
        Ok(params)
    }

    /// Parameters of a resolved bearing: its file's tables, or the preset's
    /// parameters when it has them (only `crh-axlebox` does).
    pub fn from_bearing(bearing: &Bearing) -> Result<Self, ModelError> {
        match (&bearing.file, Preset::from_name(&bearing.name)) {
            (Some(file), _) => Self::from_bearing_file(file),
            (None, Some(Preset::CrhAxlebox)) => Ok(Self::crh_axlebox()),
            _ => Err(ModelError::NoDynamics {
                name: bearing.name.clone(),
            }),
        }
    }
}

pub(crate) fn rings_from_table(t: &RingsTable) -> RingParams {
    RingParams {
        inner_ring_mass_kg: t.inner_ring_mass_kg,
        inner_ring_radius_m: t.inner_ring_radius_mm * MM,
        outer_ring_mass_kg: t.outer_ring_mass_kg,
        outer_ring_radius_m: t.outer_ring_radius_mm * MM,
        roller_section_radius_m: t.roller_section_radius_mm * MM,
        inner_ring_stiffness_n_per_m: t.inner_ring_stiffness_n_per_m,
        inner_ring_damping_n_s_per_m: t.inner_ring_damping_n_s_per_m,
        outer_ring_stiffness_n_per_m: t.outer_ring_stiffness_n_per_m,
        outer_ring_damping_n_s_per_m: t.outer_ring_damping_n_s_per_m,
    }
}

pub(crate) fn shaft_from_table(t: &ShaftTable) -> ShaftParams {
    ShaftParams {
        shaft_mass_kg: t.shaft_mass_kg,
        shaft_stiffness_n_per_m: t.shaft_stiffness_n_per_m,
        shaft_damping_n_s_per_m: t.shaft_damping_n_s_per_m,
        shaft_eccentricity_m: t.shaft_eccentricity_mm * MM,
    }
}

pub(crate) fn resonator_from_table(t: &ResonatorTable) -> ResonatorParams {
    ResonatorParams {
        resonator_mass_kg: t.resonator_mass_kg,
        resonator_stiffness_n_per_m: t.resonator_stiffness_n_per_m,
        resonator_damping_n_s_per_m: t.resonator_damping_n_s_per_m,
    }
}

pub(crate) fn contact_from_table(t: &ContactTable) -> ContactParams {
    ContactParams {
        contact_stiffness_n_per_m_10_9: t.contact_stiffness_n_per_m_10_9,
        radial_clearance_m: t.radial_clearance_mm * MM,
        half_cone_angle_rad: t.half_cone_angle_deg.to_radians(),
    }
}

pub(crate) fn load_from_table(t: &LoadTable) -> LoadParams {
    LoadParams {
        axle_load_n: t.axle_load_n,
        gravity_m_per_s2: t.gravity_m_per_s2,
    }
}
