//! The gate bites: each kind of gated check, given a wrong speed, a wrong
//! bearing, a family the record does not carry or a healthy record, fails,
//! and says why; given the truth, it passes.
//!
//! One outer-fault and one healthy record of the shipped Eq. 25 cases
//! (paper variant, 512 kHz), shortened to their first 3 s (the ramp to
//! 1600 rpm and the sine up to 2000 rpm; 47 revolutions analysed, a
//! resolution of 0.021 orders against the full run's 0.0076), simulated
//! once for the whole binary. The checks are evaluated by the same
//! functions `replicate` uses, on analyses made as it makes them.

use std::path::Path;
use std::sync::OnceLock;

use axlebox::analysis::analyze;
use axlebox::bearing::CharacteristicOrders;
use axlebox::case::{load_case, AnalysedChannel, Case, SpeedSource};
use axlebox::reference::paper_values;
use axlebox::replication::{
    analysis_options, apply_level_gates, evaluate, simulate_channel, CheckOutcome, Results,
    RunOutcome, RunRole, SourcedAnalysis,
};
use axlebox::speed::{SpeedProfile, Tabulated};
use indicatif::ProgressBar;

/// Shortened record length, s (see the module comment).
const DURATION_S: f64 = 3.0;

/// A simulated record: the analysed channel, its rate, true speed and orders.
struct Record {
    x: Vec<f64>,
    fs_hz: f64,
    speed: SpeedProfile,
    orders: CharacteristicOrders,
}

fn shipped(name: &str) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(format!("{name}.toml"));
    load_case(&path).expect("shipped case")
}

fn simulate(name: &str) -> Record {
    let mut spec = shipped(name).simulation;
    spec.duration_s = DURATION_S;
    let (x, sim) = simulate_channel(&spec, AnalysedChannel::RightOuterY, &ProgressBar::hidden())
        .expect("simulation");
    Record {
        x,
        fs_hz: spec.fs_hz,
        speed: sim.speed().clone(),
        orders: sim.orders(),
    }
}

fn outer_record() -> &'static Record {
    static R: OnceLock<Record> = OnceLock::new();
    R.get_or_init(|| simulate("eq25-outer"))
}

fn healthy_record() -> &'static Record {
    static R: OnceLock<Record> = OnceLock::new();
    R.get_or_init(|| simulate("eq25-healthy"))
}

/// A case file `id` over `fault` with `analysis` lines and `checks`, loaded
/// through the loader's rules.
fn case(dir: &Path, id: &str, fault: &str, analysis: &str, checks: &str) -> Case {
    let text = format!(
        r#"id = "{id}"
title = "gate test"
paper = "Sec. 3.3, Fig. 8"
kind = "simulation"

[simulation]
bearing = "crh-axlebox"
fault = "{fault}"
speed = {{ profile = "eq25" }}
duration_s = {DURATION_S}
fs_hz = 512000.0

[analysis]
speed = "true"
{analysis}
{checks}"#
    );
    let path = dir.join(format!("{id}.toml"));
    std::fs::write(&path, text).expect("case file");
    load_case(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `[[checks]]` blocks of `check` for `family`, k = 1..=3.
fn lines(check: &str, family: &str) -> String {
    (1..=3)
        .map(|k| {
            format!(
                "[[checks]]\ncheck = \"{check}\"\nkind = \"gated\"\nvariant = \"paper\"\n\
                 family = \"{family}\"\nk = {k}\nbound = 0.001\n\n"
            )
        })
        .collect()
}

/// The run `case` makes of `record`, analysed under `speed` for `orders`.
fn run(
    case: &Case,
    record: &Record,
    speed: &SpeedProfile,
    orders: &CharacteristicOrders,
) -> RunOutcome {
    run_as(case, record, (speed, orders), RunRole::Other)
}

/// The same, for a run in `role` (a control keeps its level spectrum).
fn run_as(
    case: &Case,
    record: &Record,
    (speed, orders): (&SpeedProfile, &CharacteristicOrders),
    role: RunRole,
) -> RunOutcome {
    let analysis = analyze(
        &record.x,
        record.fs_hz,
        speed,
        orders,
        &analysis_options(case),
    )
    .expect("analysis");
    let sourced = SourcedAnalysis {
        speed_source: SpeedSource::True,
        analysis,
        refit_analysis: None,
        speed: None,
        level_gate: None,
    };
    RunOutcome::new(
        case.simulation.variant,
        1.0,
        (&record.x, record.fs_hz),
        vec![sourced],
        role,
    )
}

fn rows(case: &Case, run: &RunOutcome) -> Vec<CheckOutcome> {
    let runs = std::slice::from_ref(run);
    let all = Results {
        cases: vec![(case, runs)],
    };
    evaluate(case, runs, &all, &paper_values())
}

fn show(rows: &[CheckOutcome]) -> String {
    rows.iter()
        .map(|r| {
            format!(
                "{}: passed {}, {:?}, rel {:.5}, SNR {:?}",
                r.summary.name,
                r.summary.passed,
                r.summary.failure,
                r.summary.rel_error,
                r.summary.snr_db
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every one of the three rows failed, for `why`, `rel_error` off (±0.05 %).
fn all_fail(rows: &[CheckOutcome], why: &str, rel_error: f64) {
    assert_eq!(rows.len(), 3, "{}", show(rows));
    for r in rows {
        assert!(!r.summary.passed, "{}", show(rows));
        assert_eq!(r.summary.failure.as_deref(), Some(why), "{}", show(rows));
        assert!(
            (r.summary.rel_error - rel_error).abs() < 5e-4,
            "{}",
            show(rows)
        );
    }
}

/// The true speed scaled by `factor`, tabulated every 0.1 ms.
fn scaled_speed(truth: &SpeedProfile, factor: f64) -> SpeedProfile {
    let t: Vec<f64> = (0..=(DURATION_S * 1e4) as usize)
        .map(|i| i as f64 * 1e-4)
        .collect();
    let rpm = t.iter().map(|&s| factor * truth.speed_rpm(s)).collect();
    SpeedProfile::Tabulated(Tabulated::new(t, rpm).expect("tabulated speed"))
}

#[test]
fn a_speed_one_percent_off_fails_every_order_check_at_one_percent() {
    let dir = tempfile::tempdir().unwrap();
    let rec = outer_record();
    // A window of ±2 % holds a line 1 % off, so the check can measure it.
    let wide = case(
        dir.path(),
        "wide",
        "outer",
        "search_window = 0.02",
        &lines("order", "outer"),
    );
    let truth = rows(&wide, &run(&wide, rec, &rec.speed, &rec.orders));
    assert!(truth.iter().all(|r| r.summary.passed), "{}", show(&truth));
    // An analysis that thinks the shaft turns 1 % slower finds every line
    // 1 % high: 1/0.99 − 1 = +1.010 %.
    let slow = scaled_speed(&rec.speed, 0.99);
    let off = rows(&wide, &run(&wide, rec, &slow, &rec.orders));
    all_fail(&off, "outside bound", 0.0101);
    // 1 % faster puts the lines 0.990 % low, at 7.010, 14.02 and 21.03:
    // within 1.5 bins of whole orders, so they read as shaft lines (BPFO
    // is 7.08), which fails them too.
    let fast = scaled_speed(&rec.speed, 1.01);
    let off = rows(&wide, &run(&wide, rec, &fast, &rec.orders));
    all_fail(&off, "explained by a shaft line", 0.0099);
    // With the shipped ±0.3 % window (here ±3 bins, 0.9 % at 1x) the line
    // is not in the window at all: the check still fails, for want of a
    // significant line there.
    let shipped_window = case(
        dir.path(),
        "narrow",
        "outer",
        "search_window = 0.003",
        &lines("order", "outer"),
    );
    let off = rows(
        &shipped_window,
        &run(&shipped_window, rec, &slow, &rec.orders),
    );
    for r in &off {
        assert!(!r.summary.passed, "{}", show(&off));
        let why = r.summary.failure.as_deref();
        assert!(
            matches!(why, Some("absent" | "not significant")),
            "{}",
            show(&off)
        );
    }
}

#[test]
fn a_bearing_whose_orders_differ_by_two_percent_fails() {
    let dir = tempfile::tempdir().unwrap();
    let rec = outer_record();
    let c = case(
        dir.path(),
        "bearing",
        "outer",
        "search_window = 0.03",
        &lines("order", "outer"),
    );
    let o = rec.orders;
    let other = CharacteristicOrders {
        ftf: 1.02 * o.ftf,
        bpfo: 1.02 * o.bpfo,
        bpfi: 1.02 * o.bpfi,
        bsf: 1.02 * o.bsf,
    };
    // The record's lines sit at 1/1.02 of the wrong bearing's orders.
    let wrong = rows(&c, &run(&c, rec, &rec.speed, &other));
    all_fail(&wrong, "outside bound", 0.0196);
}

#[test]
fn a_family_the_record_does_not_carry_fails_its_order_checks_and_passes_absent() {
    let dir = tempfile::tempdir().unwrap();
    let rec = outer_record();
    let checks = [
        lines("order", "inner"),
        lines("order", "roller"),
        lines("absent", "inner"),
        lines("absent", "roller"),
        lines("absent", "outer"),
    ]
    .concat();
    let c = case(
        dir.path(),
        "families",
        "outer",
        "search_window = 0.003",
        &checks,
    );
    let out = rows(&c, &run(&c, rec, &rec.speed, &rec.orders));
    assert_eq!(out.len(), 15);
    let (orders, absent) = out.split_at(6);
    for r in orders {
        assert!(!r.summary.passed, "{}", show(&out));
        let why = r.summary.failure.as_deref().unwrap_or("");
        assert!(
            ["absent", "not significant", "outside bound", "no main line"].contains(&why)
                || why.starts_with("explained by"),
            "{}",
            show(&out)
        );
    }
    let (others, seeded) = absent.split_at(6);
    assert!(others.iter().all(|r| r.summary.passed), "{}", show(&out));
    for r in seeded {
        assert!(!r.summary.passed, "{}", show(&out));
        assert_eq!(
            r.summary.failure.as_deref(),
            Some("present"),
            "{}",
            show(&out)
        );
        assert!(r.summary.snr_db.unwrap() > r.summary.threshold_snr_db.unwrap());
    }
}

#[test]
fn the_healthy_control_checked_as_a_fault_case_fails_its_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let (healthy, faulty) = (healthy_record(), outer_record());
    let gate = "healthy_control = { case = \"control\", margin_db = 20.0 }";
    let verdict = "[[checks]]\ncheck = \"diagnosis\"\nkind = \"gated\"\nvariant = \"paper\"\n\
                   expected = \"outer\"\n";
    let cases = [
        case(dir.path(), "control", "none", "", ""),
        case(dir.path(), "as-fault", "outer", gate, verdict),
        case(dir.path(), "fault", "outer", gate, verdict),
    ];
    let mut grouped = vec![
        vec![run_as(
            &cases[0],
            healthy,
            (&healthy.speed, &healthy.orders),
            RunRole::Control,
        )],
        vec![run(&cases[1], healthy, &healthy.speed, &healthy.orders)],
        vec![run(&cases[2], faulty, &faulty.speed, &faulty.orders)],
    ];
    // Without a level gate the healthy record's spectrum alone names the
    // outer race: its BPFO line from varying compliance is significant.
    assert_eq!(
        grouped[1][0].first().analysis.diagnosis.kind,
        Some(axlebox::bearing::Family::Outer)
    );
    apply_level_gates(&cases, &mut grouped);
    let verdict_of = |i: usize| {
        let out = rows(&cases[i], &grouped[i][0]);
        assert_eq!(out.len(), 1);
        out.into_iter().next().unwrap()
    };
    let as_fault = verdict_of(1);
    assert!(
        !as_fault.summary.passed,
        "{}",
        show(std::slice::from_ref(&as_fault))
    );
    assert_eq!(as_fault.summary.failure.as_deref(), Some("verdict `none`"));
    assert!(
        as_fault.evidence.contains("below the healthy limit"),
        "{}",
        as_fault.evidence
    );
    // Its level is its own, 20 dB under the limit: 21.3 dB here, because
    // the shortened record stops at full speed and the step at its end
    // counts fully in the control's level spectrum but half in the filtered
    // record (`replication/level.rs`); the shipped records end at rest.
    let below_db = 20.0 * (as_fault.summary.expected / as_fault.summary.found).log10();
    assert!(
        (below_db - 20.0).abs() < 1.5,
        "{below_db} dB: {}",
        as_fault.evidence
    );
    let fault = verdict_of(2);
    assert!(
        fault.summary.passed,
        "{}",
        show(std::slice::from_ref(&fault))
    );
    assert!(
        fault.summary.found > 100.0 * fault.summary.expected,
        "{}",
        fault.evidence
    );
}
