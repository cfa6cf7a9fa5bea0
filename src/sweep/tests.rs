//! Tests of the sweep file: how axes multiply, what they refuse, and what
//! the fingerprint covers.

use std::path::Path;

use super::*;
use crate::bearing::Family;

const BASE: &str = r#"
id = "t"
title = "test"

[simulation]
bearing = "crh-axlebox"
fault = "none"
speed = { profile = "constant", speed_rpm = 1800.0 }
duration_s = 0.5
fs_hz = 51200.0
seed = 11
"#;

fn sweep(extra: &str) -> Result<Sweep, SweepError> {
    let file: SweepFile = toml::from_str(&format!("{BASE}{extra}")).map_err(|e| {
        SweepError::from(crate::io::InputFileError::Parse {
            path: "t.toml".into(),
            message: e.message().to_string(),
        })
    })?;
    Sweep::new(file, Path::new("t.toml"), None)
}

fn rule(extra: &str) -> String {
    sweep(extra).unwrap_err().to_string()
}

#[test]
fn axes_multiply_in_the_documented_order_and_healthy_tasks_do_not_multiply_by_size() {
    let s = sweep(
        "[axes]\nfault = [\"none\", \"outer\"]\nfault_size_mm = [0.5, 1.0]\n\
         snr_db = [10.0, \"none\"]\nreplicates = 2\n",
    )
    .unwrap();
    // none: 2 SNRs × 2 replicates; outer: 2 sizes × 2 SNRs × 2 replicates.
    assert_eq!(s.tasks.len(), 4 + 8);
    let first = &s.tasks[0].params;
    assert_eq!(first.fault, None);
    assert_eq!(first.fault_size_mm, None);
    assert_eq!((first.snr_db, first.replicate), (Some(10.0), Some(0)));
    assert_eq!(s.tasks[1].params.replicate, Some(1));
    assert_eq!(s.tasks[2].params.snr_db, None);
    let outer: Vec<_> = s.tasks[4..].iter().map(|t| &t.params).collect();
    assert!(outer.iter().all(|p| p.fault == Some(Family::Outer)));
    assert_eq!(outer[0].fault_size_mm, Some(0.5));
    assert_eq!(outer[4].fault_size_mm, Some(1.0));
    for (i, t) in s.tasks.iter().enumerate() {
        assert_eq!(t.index, i);
        assert_eq!(t.spec.seed, t.params.seed);
        assert_eq!(t.spec.noise.map(|n| n.snr_db), t.params.snr_db);
    }
    let mut ids: Vec<&str> = s.tasks.iter().map(|t| t.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), s.tasks.len());
}

#[test]
fn the_same_file_gives_the_same_tasks_and_the_seed_changes_only_the_seeds() {
    let axes = "[axes]\nfault = [\"outer\", \"inner\"]\nreplicates = 3\n";
    let a = sweep(axes).unwrap();
    let b = sweep(axes).unwrap();
    assert_eq!(a.tasks, b.tasks);
    assert_eq!(a.fingerprint, b.fingerprint);
    let mut file = sweep(axes).unwrap().file;
    file.simulation.seed = 12;
    let reseeded = Sweep::new(file, Path::new("t.toml"), None).unwrap();
    for (x, y) in a.tasks.iter().zip(&reseeded.tasks) {
        assert_eq!(x.id, y.id);
        assert_ne!(x.params.seed, y.params.seed);
    }
    assert_ne!(a.fingerprint, reseeded.fingerprint);
}

#[test]
fn listed_seeds_are_used_as_given() {
    let s = sweep("[axes]\nseeds = [7, 3]\n").unwrap();
    let seeds: Vec<u64> = s.tasks.iter().map(|t| t.spec.seed).collect();
    assert_eq!(seeds, [7, 3]);
    assert!(s.tasks.iter().all(|t| t.params.replicate.is_none()));
}

#[test]
fn bad_axes_are_refused_naming_the_key() {
    for (extra, key, says) in [
        ("[axes]\nsnr_db = []\n", "axes.snr_db", "is empty"),
        (
            "[axes]\nfault = [\"outer\", \"outer\"]\n",
            "axes.fault",
            "lists `outer` twice",
        ),
        ("[axes]\nreplicates = 0\n", "axes.replicates", "at least 1"),
        (
            "[axes]\nreplicates = 2\nseeds = [1]\n",
            "axes.seeds",
            "not both",
        ),
        (
            "[analysis]\norders = \"estimated-speed\"\ntracker = \"off\"\n",
            "analysis.tracker",
            "estimated",
        ),
        (
            "[analysis]\norders = \"off\"\n",
            "analysis.orders",
            "runs nothing",
        ),
        (
            "[analysis]\nmin_rpm = -5.0\n",
            "analysis.min_rpm",
            "positive",
        ),
    ] {
        let err = rule(extra);
        assert!(
            err.starts_with(&format!("t.toml: `{key}` ")),
            "{extra}: {err}"
        );
        assert!(err.contains(says), "{extra}: {err}");
    }
}

#[test]
fn unknown_keys_and_bad_values_are_parse_errors() {
    for (extra, says) in [
        ("[axes]\nsnr = [1.0]\n", "unknown field `snr`"),
        ("[axes]\nsnr_db = [\"loud\"]\n", "\"none\""),
        ("[analysis]\nverdict = true\n", "unknown field `verdict`"),
        ("[extra]\n", "unknown field `extra`"),
    ] {
        let err = rule(extra);
        assert!(err.contains(says), "{extra}: {err}");
    }
}

#[test]
fn the_fingerprint_covers_what_changes_a_record_and_not_the_title() {
    let base = sweep("").unwrap().fingerprint;
    let mut retitled = sweep("").unwrap().file;
    retitled.title = "another title".into();
    let retitled = Sweep::new(retitled, Path::new("t.toml"), None).unwrap();
    assert_eq!(retitled.fingerprint, base);
    for extra in [
        "[axes]\nreplicates = 2\n",
        "[analysis]\norders = \"true-speed\"\n",
    ] {
        assert_ne!(sweep(extra).unwrap().fingerprint, base, "{extra}");
    }
}

#[test]
fn axes_parse_by_every_name_they_go_by() {
    assert_eq!(Axis::parse("snr_db"), Some(Axis::Snr));
    assert_eq!(Axis::parse("replicates"), Some(Axis::Replicate));
    assert_eq!(Axis::parse("seeds"), Some(Axis::Replicate));
    assert_eq!(Axis::parse("fault_size_mm"), Some(Axis::FaultSize));
    assert_eq!(Axis::parse("speed_rpm"), None);
    for a in Axis::ALL {
        assert_eq!(Axis::parse(a.name()), Some(a));
    }
}

#[test]
fn the_maps_default_to_the_last_two_varied_axes_and_refuse_one_axis_twice() {
    let s = sweep("[axes]\nfault = [\"none\", \"outer\"]\nsnr_db = [10.0, 0.0]\nreplicates = 3\n")
        .unwrap();
    let axes = choose_axes(&s, None, None).unwrap();
    assert_eq!((axes.x, axes.y), (Axis::Snr, Axis::Fault));
    let axes = choose_axes(&s, Some("replicates"), None).unwrap();
    assert_eq!((axes.x, axes.y), (Axis::Replicate, Axis::Fault));
    let err = choose_axes(&s, Some("snr_db"), Some("snr_db")).unwrap_err();
    assert!(err.to_string().starts_with("y snr_db: "), "{err}");
    let err = choose_axes(&s, Some("rpm"), None).unwrap_err();
    assert!(
        err.to_string()
            .contains("not an axis; the axes are bearing"),
        "{err}"
    );
}
