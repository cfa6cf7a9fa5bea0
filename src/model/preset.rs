//! The paper's CRH axle-box bearing with its rotor and resonator (Tables 1–3),
//! with the corrections of `docs/paper-notes.md`.
//!
//! The values are written in the paper's units, as the bearing-file tables,
//! and converted by the same code that reads a file, so
//! `docs/examples/crh-axlebox.toml` loads to exactly this preset.

use crate::bearing::file::{ContactTable, LoadTable, ResonatorTable, RingsTable, ShaftTable};
use crate::bearing::Preset;

use super::params::{
    contact_from_table, load_from_table, resonator_from_table, rings_from_table, shaft_from_table,
};
use super::ModelParams;

/// Tables of the `crh-axlebox` preset in file units, each value with its source.
pub fn crh_axlebox_tables() -> (
    RingsTable,
    ShaftTable,
    ResonatorTable,
    ContactTable,
    LoadTable,
) {
    let rings = RingsTable {
        // Table 1: m1 = 4.63 kg.
        inner_ring_mass_kg: 4.63,
        // Table 1 prints 6.5 mm; a typo for 65 mm (`docs/paper-notes.md`, "Table 1 parameters")
        // (bore radius of a 130 × 240 mm bearing, consistent with D = 156.25 mm).
        inner_ring_radius_mm: 65.0,
        // Table 1: "total bearing mass" m2 = 30 kg, used as the outer-ring DOF (Eq. 2).
        outer_ring_mass_kg: 30.0,
        // Table 1: R = 120 mm.
        outer_ring_radius_mm: 120.0,
        // Not in the paper (`docs/paper-notes.md`): r_g = r0 = d/2 = 13.25 mm (depth 9.44 µm at L0 = 1 mm).
        roller_section_radius_mm: 13.25,
        // Table 2: K1 = 3.05e8 N/m, C1 = 7000 N·s/m.
        inner_ring_stiffness_n_per_m: 3.05e8,
        inner_ring_damping_n_s_per_m: 7000.0,
        // Table 2: K2 = 1.45e10 N/m, C2 = 7000 N·s/m.
        outer_ring_stiffness_n_per_m: 1.45e10,
        outer_ring_damping_n_s_per_m: 7000.0,
    };
    let shaft = ShaftTable {
        // Table 2: m_c = 274 kg, K = 1.48e7 N/m, C = 2e6 N·s/m.
        shaft_mass_kg: 274.0,
        shaft_stiffness_n_per_m: 1.48e7,
        shaft_damping_n_s_per_m: 2.0e6,
        // Table 2: e = 1e-5 mm (= 1e-8 m: ~0.12 N at 2000 rpm, negligible).
        shaft_eccentricity_mm: 1.0e-5,
    };
    let resonator = ResonatorTable {
        // Table 3: m_b = 1 kg, K_b = 8.8826e9 N/m, C_b = 9424.8 N·s/m
        // (15.0 kHz, damping ratio 0.050).
        resonator_mass_kg: 1.0,
        resonator_stiffness_n_per_m: 8.8826e9,
        resonator_damping_n_s_per_m: 9424.8,
    };
    let contact = ContactTable {
        // Table 2: K_t = 1.55e10 (printed "N/m"; with n = 10/9, Eq. 7, the unit is N/m^(10/9)).
        contact_stiffness_n_per_m_10_9: 1.55e10,
        // Not in the paper (`docs/paper-notes.md`): c0 = 0 is effectively forced in the literal
        // model (c0 ≥ 1.37 µm removes all contact).
        radial_clearance_mm: 0.0,
        // Table 1: β = 1.7°.
        half_cone_angle_deg: 1.7,
    };
    let load = LoadTable {
        // Table 1: F = 20250 N.
        axle_load_n: 20250.0,
        // Not in the paper: standard gravity.
        gravity_m_per_s2: crate::bearing::file::STANDARD_GRAVITY_M_PER_S2,
    };
    (rings, shaft, resonator, contact, load)
}

impl ModelParams {
    /// The `crh-axlebox` preset: Tables 1–3 with the corrections of `docs/paper-notes.md`. Geometry
    /// (Table 1: N0 = 17, d = 26.5 mm, D = 156.25 mm, α = 10°) comes from
    /// [`Preset::CrhAxlebox`].
    pub fn crh_axlebox() -> Self {
        let (rings, shaft, resonator, contact, load) = crh_axlebox_tables();
        let params = Self {
            geometry: Preset::CrhAxlebox.geometry(),
            rings: rings_from_table(&rings),
            shaft: shaft_from_table(&shaft),
            resonator: resonator_from_table(&resonator),
            contact: contact_from_table(&contact),
            load: load_from_table(&load),
        };
        debug_assert!(params.validate().is_ok());
        params
    }
}
