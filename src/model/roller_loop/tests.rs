use super::*;
use crate::model::contact::pow_10_9;
use crate::solver::CodePath;

#[test]
fn roller_directions_are_unit_and_evenly_spaced() {
    let set = RollerSet::new(17);
    let (s, c) = 0.3f64.sin_cos();
    for i in 0..17 {
        let (ci, si) = set.direction(i, c, s);
        let theta = 0.3 + std::f64::consts::TAU * i as f64 / 17.0;
        assert!((ci - theta.cos()).abs() < 1e-15 && (si - theta.sin()).abs() < 1e-15);
    }
}

/// The branchy one-roller-at-a-time sum of one bearing, the obvious form
/// of Eqs. 8 and 16 that the packed loop must agree with.
fn reference_sum(
    set: &RollerSet,
    law: &ContactLaw,
    direction: (f64, f64),
    side: &SideLoad,
) -> (f64, f64) {
    let (mut fx, mut fy) = (0.0, 0.0);
    for i in 0..set.count {
        let (c, s) = set.direction(i, direction.0, direction.1);
        let mut delta = side.approach_m.0 * c + side.approach_m.1 * s - law.clearance_m;
        let r = side.race;
        if c * r.cos_centre + s * r.sin_centre > r.cos_half_arc {
            delta -= r.depth_m;
        }
        if i == 0 {
            delta -= side.first_roller_depth_m;
        }
        if delta > 0.0 {
            let p = law.stiffness_n_per_m_10_9 * pow_10_9(delta);
            fx += p * c;
            fy += p * s;
        }
    }
    (fx, fy)
}

const LAW: ContactLaw = ContactLaw {
    stiffness_n_per_m_10_9: 1.55e10,
    clearance_m: 2e-6,
};

/// Two bearings' loads over many roller angles, approaches and fault
/// settings: the first bearing with a race fault every third instant and a
/// roller defect every third, the second healthy or with its own race fault
/// (which, like a preload, can touch all rollers: approach beyond the
/// clearance everywhere).
pub(super) fn loads() -> Vec<RollerLoad<2>> {
    let mut out = Vec::new();
    for k in 0..200 {
        let angle = 0.0317 * k as f64;
        let (s, c) = angle.sin_cos();
        let race = RaceFault {
            cos_centre: 0.0,
            sin_centre: -1.0,
            cos_half_arc: 0.99,
            depth_m: 4e-6,
        };
        let first = SideLoad {
            approach_m: (3e-6 * (1.7 * angle).cos(), -2e-5 + 1e-6 * angle.sin()),
            race: if k % 3 == 0 { race } else { NO_RACE },
            first_roller_depth_m: if k % 3 == 1 { 5e-6 } else { 0.0 },
        };
        let second = SideLoad {
            approach_m: (
                -1e-6 + 2e-6 * (0.9 * angle).sin(),
                -1.5e-5 * (1.0 + angle.cos()),
            ),
            race: if k % 4 == 0 { race } else { NO_RACE },
            first_roller_depth_m: 0.0,
        };
        out.push(RollerLoad {
            law: LAW,
            direction: (c, s),
            sides: [first, second],
        });
    }
    out
}

/// Relative force agreement with the one-roller-at-a-time reference:
/// the two differ only in summation order (≤ 64 terms of one sign per
/// axis), a few ulp.
const SUM_ORDER_REL_TOL: f64 = 1e-13;

fn assert_close(found: (f64, f64), reference: (f64, f64), what: &str) {
    let scale = reference.0.hypot(reference.1).max(1e-300);
    assert!(
        (found.0 - reference.0).abs() <= SUM_ORDER_REL_TOL * scale
            && (found.1 - reference.1).abs() <= SUM_ORDER_REL_TOL * scale,
        "{what}: {found:?} vs {reference:?}"
    );
}

#[test]
fn packed_loop_matches_the_roller_by_roller_sum() {
    for count in [3, 8, 9, 17, 64] {
        let set = RollerSet::new(count);
        for load in loads() {
            let both = set.forces(&load);
            for (b, side) in load.sides.iter().enumerate() {
                let reference = reference_sum(&set, &load.law, load.direction, side);
                assert_close(both[b], reference, &format!("N0 = {count}, bearing {b}"));
                let alone = set.forces(&RollerLoad {
                    law: load.law,
                    direction: load.direction,
                    sides: [*side],
                });
                assert_close(
                    alone[0],
                    reference,
                    &format!("N0 = {count}, bearing {b} alone"),
                );
            }
        }
    }
}

#[test]
fn a_bearing_out_of_contact_gives_exactly_zero() {
    let set = RollerSet::new(17);
    let loose = SideLoad {
        approach_m: (0.0, 0.0),
        race: NO_RACE,
        first_roller_depth_m: 0.0,
    };
    let load = RollerLoad {
        law: LAW,
        direction: (1.0, 0.0),
        sides: [loose, loose],
    };
    assert_eq!(set.forces(&load), [(0.0, 0.0); 2]);
}

#[test]
fn every_code_path_gives_the_same_bits() {
    let paths = CodePath::available();
    if paths.len() == 1 {
        // Said, not silent: on such a CPU only the reference runs.
        println!("skipped: this CPU runs only the portable roller loop");
    }
    for count in [3, 17, 64] {
        let baseline = RollerSet::with_path(count, CodePath::Portable);
        for &path in &paths[1..] {
            let isa = path.name();
            let set = RollerSet::with_path(count, path);
            for load in loads() {
                assert_eq!(
                    baseline.forces(&load),
                    set.forces(&load),
                    "{isa}, N0 = {count}"
                );
                let one = RollerLoad {
                    law: load.law,
                    direction: load.direction,
                    sides: [load.sides[1]],
                };
                assert_eq!(
                    baseline.forces(&one),
                    set.forces(&one),
                    "{isa}, N0 = {count}, one bearing"
                );
            }
        }
    }
    let names: Vec<_> = paths.iter().map(|p| p.name()).collect();
    println!("code paths compared: {}", names.join(", "));
}
