//! Model parameters: the preset, the bearing-file tables, and validation
//! errors that name the field.

use std::io::Write;

use axlebox::bearing::Family;
use axlebox::bearing::{load_bearing_file, resolve_bearing};
use axlebox::model::{
    BearingModel, Fault, ModelError, ModelParams, Side, Variant, LOAD_ZONE_CENTRE_RAD,
};
use axlebox::speed::SpeedProfile;

const EXAMPLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/docs/examples/crh-axlebox.toml"
);

fn write(text: &str) -> tempfile::NamedTempFile {
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    f.write_all(text.as_bytes()).unwrap();
    f
}

fn example_with(from: &str, to: &str) -> tempfile::NamedTempFile {
    let text = std::fs::read_to_string(EXAMPLE).unwrap();
    assert!(text.contains(from), "example lacks `{from}`");
    write(&text.replacen(from, to, 1))
}

fn build(params: ModelParams, fault: Fault) -> Result<BearingModel, ModelError> {
    BearingModel::new(
        params,
        fault,
        Variant::Paper,
        SpeedProfile::Constant { speed_rpm: 0.0 },
    )
}

#[test]
fn example_file_equals_the_preset() {
    let file = load_bearing_file(std::path::Path::new(EXAMPLE)).unwrap();
    assert_eq!(
        ModelParams::from_bearing_file(&file).unwrap(),
        ModelParams::crh_axlebox()
    );
    // And through the CLI's resolver.
    let bearing = resolve_bearing(EXAMPLE).unwrap();
    assert_eq!(
        ModelParams::from_bearing(&bearing).unwrap(),
        ModelParams::crh_axlebox()
    );
}

#[test]
fn preset_carries_the_notes_corrections() {
    let p = ModelParams::crh_axlebox();
    assert_eq!(p.rings.inner_ring_radius_m, 65.0e-3); // not 6.5 mm
    assert_eq!(
        p.rings.roller_section_radius_m,
        0.5 * p.geometry.roller_diameter_m
    );
    assert_eq!(p.contact.radial_clearance_m, 0.0);
    assert!((p.shaft.shaft_eccentricity_m - 1e-8).abs() < 1e-22);
    assert_eq!(p.contact.contact_stiffness_n_per_m_10_9, 1.55e10);
    assert_eq!(p.load.axle_load_n, 20250.0);
    assert_eq!(p.geometry.rollers, 17);
    assert_eq!(p.contact.half_cone_angle_rad, 1.7f64.to_radians());
    assert_eq!(p.geometry.contact_angle_rad, 10f64.to_radians());
    assert_eq!(p.resonator.resonator_stiffness_n_per_m, 8.8826e9);
}

#[test]
fn preset_only_for_crh() {
    let b = resolve_bearing("crh-axlebox").unwrap();
    assert_eq!(
        ModelParams::from_bearing(&b).unwrap(),
        ModelParams::crh_axlebox()
    );
    let b = resolve_bearing("skf-6205").unwrap();
    let err = ModelParams::from_bearing(&b).unwrap_err().to_string();
    assert!(err.contains("skf-6205"), "{err}");
}

#[test]
fn geometry_only_file_names_the_missing_table() {
    let f = write(
        "[geometry]\nrollers = 9\nroller_diameter_mm = 7.94\n\
         pitch_diameter_mm = 39.04\ncontact_angle_deg = 0.0\n",
    );
    let file = load_bearing_file(f.path()).unwrap();
    assert!(file.geometry().is_ok(), "orders still accepts it");
    let err = ModelParams::from_bearing_file(&file).unwrap_err();
    assert!(
        matches!(err, ModelError::MissingTable { table: "rings", .. }),
        "{err}"
    );
}

#[test]
fn bad_file_value_names_file_and_key() {
    let f = example_with("inner_ring_mass_kg = 4.63", "inner_ring_mass_kg = -4.63");
    let file = load_bearing_file(f.path()).unwrap();
    let msg = ModelParams::from_bearing_file(&file)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("rings.inner_ring_mass_kg") && msg.contains(&f.path().display().to_string()),
        "{msg}"
    );
}

#[test]
fn unknown_key_in_model_table_names_line_and_key() {
    let f = example_with(
        "shaft_mass_kg = 274.0",
        "shaft_mass_kg = 274.0\nshaft_mass_lb = 604.0",
    );
    let msg = load_bearing_file(f.path()).unwrap_err().to_string();
    assert!(
        msg.contains("shaft_mass_lb") && msg.contains("line "),
        "{msg}"
    );
}

/// Each rule breaks with an error naming its key.
#[test]
fn validation_names_the_field() {
    type Edit = fn(&mut ModelParams);
    let cases: [(&str, Edit); 12] = [
        ("rings.inner_ring_mass_kg", |p| {
            p.rings.inner_ring_mass_kg = 0.0
        }),
        ("rings.outer_ring_stiffness_n_per_m", |p| {
            p.rings.outer_ring_stiffness_n_per_m = -1.0
        }),
        ("rings.inner_ring_damping_n_s_per_m", |p| {
            p.rings.inner_ring_damping_n_s_per_m = f64::NAN
        }),
        ("rings.inner_ring_radius_mm", |p| {
            p.rings.inner_ring_radius_m = 0.2
        }),
        ("rings.roller_section_radius_mm", |p| {
            p.rings.roller_section_radius_m = 0.02
        }),
        ("shaft.shaft_stiffness_n_per_m", |p| {
            p.shaft.shaft_stiffness_n_per_m = 0.0
        }),
        ("shaft.shaft_eccentricity_mm", |p| {
            p.shaft.shaft_eccentricity_m = -1e-8
        }),
        ("resonator.resonator_mass_kg", |p| {
            p.resonator.resonator_mass_kg = 0.0
        }),
        ("contact.contact_stiffness_n_per_m_10_9", |p| {
            p.contact.contact_stiffness_n_per_m_10_9 = 0.0
        }),
        ("contact.radial_clearance_mm", |p| {
            p.contact.radial_clearance_m = -1e-6
        }),
        ("contact.half_cone_angle_deg", |p| {
            p.contact.half_cone_angle_rad = 1.5
        }),
        ("load.axle_load_n", |p| p.load.axle_load_n = -1.0),
    ];
    for (field, edit) in cases {
        let mut p = ModelParams::crh_axlebox();
        edit(&mut p);
        let msg = build(p, Fault::healthy()).unwrap_err().to_string();
        assert!(msg.contains(field), "{field}: {msg}");
    }
}

#[test]
fn too_many_rollers_is_rejected() {
    let mut p = ModelParams::crh_axlebox();
    // 65 rollers of 2 mm fit a 156 mm pitch circle but not the fixed arrays.
    p.geometry.rollers = 65;
    p.geometry.roller_diameter_m = 2e-3;
    p.rings.roller_section_radius_m = 1e-3;
    let msg = build(p, Fault::healthy()).unwrap_err().to_string();
    assert!(
        msg.contains("geometry.rollers") && msg.contains("64"),
        "{msg}"
    );
    p.geometry.rollers = 64;
    assert!(build(p, Fault::healthy()).is_ok());
}

#[test]
fn fault_size_must_be_positive_and_smaller_than_the_roller() {
    let p = ModelParams::crh_axlebox();
    for size_m in [0.0, -1e-3, 26.5e-3, 30e-3, f64::NAN] {
        let msg = build(p, Fault::new(Some(Family::Outer), size_m))
            .unwrap_err()
            .to_string();
        // The key a user writes, in a case file or as `--fault-size-mm`.
        assert!(msg.contains("`fault_size_mm`"), "{size_m}: {msg}");
    }
    let msg = build(p, Fault::new(Some(Family::Outer), 1e-3).at_angle(f64::NAN))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("`fault_angle_deg`"), "{msg}");
    assert!(build(p, Fault::new(Some(Family::Roller), 26.4e-3)).is_ok());
    // Healthy ignores the size.
    assert!(build(
        p,
        Fault {
            size_m: -1.0,
            ..Fault::healthy()
        }
    )
    .is_ok());
}

#[test]
fn a_fault_defaults_to_the_right_bearing_and_its_kinds_centre() {
    let f = Fault::new(Some(Family::Inner), 1e-3);
    assert_eq!((f.family, f.bearing), (Some(Family::Inner), Side::Right));
    assert_eq!(f.centre_angle_rad, LOAD_ZONE_CENTRE_RAD);
    assert_eq!(f.size_m, 1e-3);
    let f = Fault::new(Some(Family::Roller), 1e-3).on(Side::Left);
    assert_eq!((f.centre_angle_rad, f.bearing), (0.0, Side::Left));
    assert_eq!(Fault::healthy().family, None);
}
