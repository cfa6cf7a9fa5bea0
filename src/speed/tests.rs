use super::*;
use approx::assert_relative_eq;
use std::io::Write;

/// Composite Simpson's rule with this many panels integrates the smooth
/// pieces of every profile to ~1e-12 relative; the angle closed forms must
/// agree with it to this tolerance.
const QUADRATURE_PANELS: usize = 20_000;
const ANGLE_REL_TOL: f64 = 1e-9;

fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = QUADRATURE_PANELS;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + h * i as f64);
    }
    s * h / 3.0
}

/// Checks angle(b) − angle(a) against quadrature of the speed, piece by piece
/// (quadrature across the Eq. 25 jump would not converge).
fn check_angle(p: &SpeedProfile, pieces: &[f64]) {
    for w in pieces.windows(2) {
        let (a, b) = (w[0], w[1]);
        // Profiles are right-continuous at their breakpoints: start each
        // piece just inside it so quadrature sees only the smooth part.
        let a = a + 1e-12;
        let exact = p.state(b).angle_rad - p.state(a).angle_rad;
        let quad = simpson(|t| p.state(t).speed_rad_s, a, b);
        assert_relative_eq!(exact, quad, max_relative = ANGLE_REL_TOL, epsilon = 1e-12);
    }
}

/// Central difference of the speed against the analytic acceleration.
fn check_accel(p: &SpeedProfile, times: &[f64]) {
    let h = 1e-6;
    for &t in times {
        let fd = (p.state(t + h).speed_rad_s - p.state(t - h).speed_rad_s) / (2.0 * h);
        assert_relative_eq!(
            p.state(t).accel_rad_s2,
            fd,
            max_relative = 1e-6,
            epsilon = 1e-6
        );
    }
}

#[test]
fn eq25_literal_values_angle_and_jump() {
    let p = SpeedSpec::Eq25.build(7.5).unwrap();
    assert_eq!(p.speed_rpm(0.1), 0.0);
    assert_relative_eq!(p.speed_rpm(1.0), 640.0, max_relative = 1e-12);
    assert_relative_eq!(p.speed_rpm(3.0), 2000.0, max_relative = 1e-12); // sin(π/2)
    assert_relative_eq!(p.speed_rpm(5.0), 2000.0, max_relative = 1e-12); // sin(2.5π) = 1
    assert_relative_eq!(p.speed_rpm(5.0 + 1e-9), 1600.0, max_relative = 1e-6); // the jump
    assert!(p.speed_rpm(7.5).abs() < 1e-9);
    check_angle(&p, &[0.0, 0.2, 2.5, 5.0, 7.5, 8.0]);
    check_accel(&p, &[1.0, 3.3, 4.1, 6.0]);
    // docs/paper-notes.md: about 135 revolutions in the rpm reading.
    assert_relative_eq!(
        p.revolutions(7.5),
        (1987.2 + 4000.0 + 400.0 / std::f64::consts::PI + 2000.0) / 60.0,
        max_relative = 1e-12
    );
}

#[test]
fn eq25_continuous_has_no_jump() {
    let p = SpeedSpec::Eq25Continuous.build(7.5).unwrap();
    assert_relative_eq!(p.speed_rpm(5.0), 1600.0, max_relative = 1e-9);
    assert_relative_eq!(p.speed_rpm(5.0 + 1e-9), 1600.0, max_relative = 1e-6);
    check_angle(&p, &[0.0, 0.2, 2.5, 5.0, 7.5]);
}

#[test]
fn paper_quartics_are_accepted_and_integrate_exactly() {
    for spec in [
        SpeedSpec::paper_outer_quartic(),
        SpeedSpec::paper_inner_quartic(),
    ] {
        let p = spec.build(60.0).unwrap();
        // The printed constant term is a tiny negative: clamped to standstill.
        assert_eq!(p.speed_rpm(0.0), 0.0);
        let peak = (0..600)
            .map(|i| p.speed_rpm(i as f64 * 0.1))
            .fold(0.0, f64::max);
        assert!((1500.0..2000.0).contains(&peak), "peak {peak}");
        check_angle(&p, &[0.0, 1e-5, 10.0, 30.0, 60.0]);
        check_accel(&p, &[5.0, 30.0, 55.0]);
    }
}

#[test]
fn polynomial_that_truly_reverses_is_refused_naming_the_time() {
    let spec = SpeedSpec::parse("poly:-10,100").unwrap(); // 100 − 10 t: negative after 10 s
    let err = spec.build(20.0).unwrap_err().to_string();
    assert!(err.contains("negative") && err.contains("t = 20"), "{err}");
    assert!(spec.build(9.0).is_ok());
}

#[test]
fn sinusoid_angle_and_rules() {
    let p = SpeedSpec::parse("sine:1200,300,0.5,30")
        .unwrap()
        .build(10.0)
        .unwrap();
    check_angle(&p, &[0.0, 3.0, 10.0]);
    check_accel(&p, &[0.3, 2.0, 7.7]);
    assert!(SpeedSpec::parse("sine:100,200,1")
        .unwrap()
        .build(1.0)
        .is_err());
}

#[test]
fn table_interpolates_monotonically_and_exactly_on_lines() {
    // Linear data: PCHIP reproduces it, angle is the trapezoid exactly.
    let t = Tabulated::new(vec![0.0, 1.0, 2.0, 4.0], vec![0.0, 100.0, 200.0, 400.0]).unwrap();
    let p = SpeedProfile::Tabulated(t);
    assert_relative_eq!(p.speed_rpm(3.0), 300.0, max_relative = 1e-12);
    assert_relative_eq!(
        p.state(4.0).angle_rad,
        800.0 * RAD_S_PER_RPM,
        max_relative = 1e-12
    );
    // Rise-hold-fall data: no overshoot above the plateau, none below zero.
    let t = Tabulated::new(
        vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        vec![0.0, 1000.0, 1000.0, 1000.0, 0.0, 0.0],
    )
    .unwrap();
    let p = SpeedProfile::Tabulated(t);
    for i in 0..=500 {
        let w = p.speed_rpm(i as f64 * 0.01);
        assert!((0.0..=1000.0 + 1e-9).contains(&w), "overshoot {w}");
    }
    check_angle(&p, &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}

#[test]
fn table_from_a_channel_follows_a_ramp_exactly_and_refuses_bad_channels() {
    // 300 rpm/s from rest, 2 s at 8 kHz: blocks of 8 samples, each row the
    // block's mean at its centre, which on a line is the line itself.
    let fs_hz = 8000.0;
    let ramp_rpm: Vec<f64> = (0..16_000).map(|i| 300.0 * i as f64 / fs_hz).collect();
    let t = Tabulated::from_channel(&ramp_rpm, fs_hz).unwrap();
    let (times, speeds) = t.knots();
    assert_eq!(times.len(), 2000);
    assert_relative_eq!(times[1] - times[0], 1e-3, max_relative = 1e-12);
    for (&t_s, &w) in times.iter().zip(speeds) {
        assert_relative_eq!(w, 300.0 * t_s, max_relative = 1e-12, epsilon = 1e-9);
    }
    // The angle is the ramp's, ½·a·t², but for the first half-block, where
    // the first row's speed is held from t = 0 (3.5 samples at 0.13 rpm:
    // 2.9e-5 rpm·s, 5e-7 rev).
    let p = SpeedProfile::Tabulated(t);
    let exact_rad = 0.5 * 300.0 * 1.5_f64.powi(2) * RAD_S_PER_RPM;
    assert_relative_eq!(p.state(1.5).angle_rad, exact_rad, max_relative = 1e-6);
    assert!(matches!(
        Tabulated::from_channel(&[100.0, -1.0, 100.0], 1.0),
        Err(SpeedError::Negative { .. })
    ));
    assert!(
        Tabulated::from_channel(&[100.0; 4], fs_hz).is_err(),
        "one row"
    );
    assert!(Tabulated::from_channel(&[100.0; 4], f64::NAN).is_err());
}

fn csv_file(text: &str) -> tempfile::NamedTempFile {
    let mut f = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    f.write_all(text.as_bytes()).unwrap();
    f
}

#[test]
fn table_csv_errors_name_the_line() {
    let cases = [
        ("time_s,speed_rpm\n0,10\n1,-5\n", "line 3"),
        ("time_s,speed_rpm\n0,10\n0,20\n", "line 3"),
        ("time_s,speed_rpm\n0,10\n1,NaN\n", "line 3"),
        ("time_s,speed_rpm\n0,10\n1,abc\n", "line 3"),
        ("time,speed\n0,10\n1,20\n", "time_s"),
        ("time_s,speed_rpm\n0,10\n", "two"),
    ];
    for (text, needle) in cases {
        let f = csv_file(text);
        let err = SpeedSpec::Table {
            path: f.path().into(),
        }
        .build(1.0)
        .unwrap_err()
        .to_string();
        assert!(err.contains(needle), "{text:?}: {err}");
    }
}

#[test]
fn table_csv_reads_the_shared_rpm_alias() {
    let f = csv_file("time_s,rpm\n0.5,100\n1.5,300\n2.5,200\n");
    let p = SpeedSpec::Table {
        path: f.path().into(),
    }
    .build(3.0)
    .unwrap();
    assert_relative_eq!(p.speed_rpm(1.5), 300.0, max_relative = 1e-12);
    assert_relative_eq!(p.speed_rpm(0.0), 100.0, max_relative = 1e-12);
}

#[test]
fn spec_text_round_trips_through_toml() {
    for text in [
        "eq25",
        "eq25-continuous",
        "const:1500",
        "poly:1,2,3",
        "sine:1000,100,2",
    ] {
        let spec = SpeedSpec::parse(text).unwrap();
        #[derive(serde::Serialize, serde::Deserialize)]
        struct Wrap {
            speed: SpeedSpec,
        }
        let toml_text = toml::to_string(&Wrap {
            speed: spec.clone(),
        })
        .unwrap();
        let back: Wrap = toml::from_str(&toml_text).unwrap();
        assert_eq!(back.speed, spec, "{toml_text}");
    }
    assert!(SpeedSpec::parse("warp:9").is_err());
    assert!(SpeedSpec::parse("const:-1").unwrap().build(1.0).is_err());
}

#[test]
fn polynomial_below_zero_is_rejected_or_held_at_rest() {
    // 600·(t − 1) rpm: −600 rpm at t = 0, zero at t = 1 s.
    let c = vec![600.0, -600.0];
    assert!(matches!(
        Polynomial::new(c.clone(), 3.0),
        Err(SpeedError::Negative { .. })
    ));
    let p = SpeedProfile::Polynomial(
        Polynomial::with_policy(c, 3.0, super::BelowZero::HoldAtRest).unwrap(),
    );
    assert_eq!(p.speed_rpm(0.5), 0.0);
    assert_eq!(p.revolutions(1.0), 0.0);
    // ∫₁³ 600(t − 1)/60 dt = 10·(3 − 1)²/2 = 20 revolutions, exactly.
    assert!((p.revolutions(3.0) - 20.0).abs() < 1e-12);
    assert!((p.speed_rpm(2.0) - 600.0).abs() < 1e-12);
}

#[test]
fn states_across_lanes_give_each_times_own_bits() {
    // Groups of eight that straddle every Eq. 25 boundary (0.2, 2.5, 5 and
    // 7.5 s), lie inside a stage, or mix stages; plus a profile without a
    // lane form, which goes time by time.
    let mut times: Vec<f64> = Vec::new();
    for edge in [0.2, 2.5, 5.0, 7.5] {
        for k in -4..4 {
            times.push(edge + k as f64 * 1e-6);
        }
        times.extend([edge.next_down(), edge, edge.next_up(), edge - 0.3]);
        times.extend([edge + 0.3, 0.0, 3.7, 9.0]);
    }
    times.extend((0..64).map(|i| 2.6 + i as f64 * 1.953_125e-6));
    let profiles = [
        SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal)),
        SpeedProfile::Eq25(Eq25::new(Eq25Variant::Continuous)),
        SpeedProfile::Constant { speed_rpm: 1234.5 },
    ];
    for p in &profiles {
        for group in times.chunks_exact(8) {
            let t: [f64; 8] = group.try_into().expect("eight");
            let lanes = p.states(&t);
            for (l, &t_s) in t.iter().enumerate() {
                let one = p.state(t_s);
                let bits =
                    |s: &ShaftState| [s.speed_rad_s, s.accel_rad_s2, s.angle_rad].map(f64::to_bits);
                assert_eq!(bits(&lanes[l]), bits(&one), "{p:?} at t = {t_s} s");
            }
        }
    }
}
