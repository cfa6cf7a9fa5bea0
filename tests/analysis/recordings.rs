//! Real recordings (`../shared/realdata`, skipped when absent): every CWRU
//! and MFPT file whose fault line the README marks clearly visible
//! (env ≥ 20) gets the right verdict with its main line within 1 %.

#[path = "../../examples/validate_realdata/realdata.rs"]
mod realdata;

/// The one required file whose line lies outside 1 % of theory at its
/// stated rpm: MFPT OuterRaceFault_vload_1 shows BPFO at −1.29 % with 2× and
/// 3× at exactly −1.29 % too. Its 1500 rpm is nominal ("25 Hz input
/// shaft"): the recording's own shaft line is at ≈ 1490 rpm, and against
/// that speed the line must be within 1 % like every other file.
const OFF_NOMINAL_SPEED: &[&str] = &["OuterRaceFault_vload_1.wav"];

#[test]
fn clearly_visible_faults_get_the_right_verdict_within_one_percent() {
    let dir = realdata::realdata_dir();
    if !dir.join("manifest.csv").exists() {
        println!("skipped: {} not found", dir.display());
        return;
    }
    let cases = realdata::cases(&dir).unwrap();
    let mut required = 0;
    for case in cases.iter().filter(|c| c.set != "IMS") {
        let o = realdata::run(&dir, case);
        if !o.required() {
            continue;
        }
        required += 1;
        assert_eq!(o.found(), Some(case.expected), "{}", case.converted);
        let (_, err, _) = o.main_line().unwrap();
        if OFF_NOMINAL_SPEED
            .iter()
            .any(|n| case.converted.ends_with(n))
        {
            let rpm = realdata::measured_shaft_rpm(&dir, case).unwrap();
            let measured = realdata::Case {
                rpm,
                ..case.clone()
            };
            let m = realdata::run(&dir, &measured);
            assert_eq!(m.found(), Some(case.expected), "{}", case.converted);
            let (_, err_measured, _) = m.main_line().unwrap();
            println!(
                "{}: main line {:+.3} % at the nominal {} rpm, {:+.3} % at the \
                 recording's own shaft line, {rpm:.1} rpm",
                case.converted,
                100.0 * err,
                case.rpm,
                100.0 * err_measured
            );
            assert!(
                err_measured.abs() <= realdata::CLEAR_ORDER_REL_TOL,
                "{}: {err_measured} at {rpm} rpm",
                case.converted
            );
            continue;
        }
        assert!(
            err.abs() <= realdata::CLEAR_ORDER_REL_TOL,
            "{}: {err}",
            case.converted
        );
    }
    assert_eq!(
        required, 15,
        "the README marks 9 CWRU and 6 MFPT files env ≥ 20"
    );
}

#[test]
fn healthy_ims_channels_give_none() {
    let dir = realdata::realdata_dir();
    if !dir.join("manifest.csv").exists() {
        println!("skipped: {} not found", dir.display());
        return;
    }
    for case in realdata::cases(&dir)
        .unwrap()
        .iter()
        .filter(|c| c.set == "IMS")
    {
        let o = realdata::run(&dir, case);
        assert_eq!(o.found(), Some(None), "{}", case.converted);
    }
}
