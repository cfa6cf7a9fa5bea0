//! A case that checks an Eq. 25 fault record for a family it does not
//! carry fails every such gated order check, and `replicate` exits 1: for
//! each of the six (record, family) pairs, both model variants, k = 1..3.
//!
//! The case files are the shipped `eq25-outer`, `eq25-inner` and
//! `eq25-roller` (same model, rate, integrator and window), shortened to
//! their first 3 s (the ramp and the sine up to 2000 rpm; 47 revolutions,
//! a 0.021-order resolution against the full run's 0.0076) and stripped of
//! the checks that need the healthy control. At that length the seeded
//! family's own order checks still pass, so the records still carry what
//! the full ones do. The full-length records are checked for the absence
//! of the other families by `replicate all` itself (`absent` checks).

use std::path::Path;

use crate::common::{json, replicate};

const FAMILIES: [&str; 3] = ["outer", "inner", "roller"];
const DURATION_S: &str = "3.0";

fn order(variant: &str, family: &str, k: u32) -> String {
    format!(
        "\n[[checks]]\ncheck = \"order\"\nkind = \"gated\"\nvariant = \"{variant}\"\n\
         family = \"{family}\"\nk = {k}\nbound = 0.001\n"
    )
}

/// The shipped case of `fault`, shortened, with its own family's order
/// checks and every other family's.
fn case_text(fault: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(format!("eq25-{fault}.toml"));
    let shipped = std::fs::read_to_string(path).expect("shipped case");
    let head = shipped.split("\n[[checks]]").next().expect("a head");
    assert!(
        head.contains("duration_s = 7.5"),
        "the shipped run is 7.5 s"
    );
    let mut text: String = head
        .replace("duration_s = 7.5", &format!("duration_s = {DURATION_S}"))
        .lines()
        .filter(|l| !l.starts_with("healthy_control"))
        .map(|l| format!("{l}\n"))
        .collect();
    for variant in ["paper", "consistent"] {
        // A roller defect striking both races has no line at BSF or 3 BSF.
        let own: &[u32] = if fault == "roller" && variant == "consistent" {
            &[2]
        } else {
            &[1, 2, 3]
        };
        for &k in own {
            text += &order(variant, fault, k);
        }
        for other in FAMILIES.iter().filter(|f| **f != fault) {
            for k in 1..=3 {
                text += &order(variant, other, k);
            }
        }
    }
    text
}

#[test]
fn every_order_check_of_a_family_the_record_does_not_carry_fails() {
    let cases = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    for fault in FAMILIES {
        std::fs::write(
            cases.path().join(format!("eq25-{fault}.toml")),
            case_text(fault),
        )
        .unwrap();
    }
    replicate("all", cases.path(), Some(out.path())).code(1);
    let summary = json(&out.path().join("summary.json"));
    let (mut wrong, mut own) = (0, 0);
    for case in summary["cases"].as_array().unwrap() {
        let id = case["id"].as_str().unwrap();
        let fault = id.trim_start_matches("eq25-");
        for check in case["checks"].as_array().unwrap() {
            let name = check["name"].as_str().unwrap();
            let passed = check["passed"].as_bool().unwrap();
            if name.starts_with(fault) {
                own += 1;
                assert!(passed, "{id}: {check}");
            } else {
                wrong += 1;
                assert!(!passed, "{id}: {check}");
                let why = check["failure"].as_str().unwrap();
                assert!(
                    ["absent", "not significant", "outside bound", "no main line"].contains(&why)
                        || why.starts_with("explained by"),
                    "{id}: {check}"
                );
            }
        }
    }
    // Three records × two other families × three harmonics × two variants.
    assert_eq!(wrong, 36);
    assert_eq!(own, 3 + 3 + 3 + 3 + 3 + 1);
}
