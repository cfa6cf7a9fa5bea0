//! The rules a parsed case must keep before anything runs.

use std::path::Path;

use super::{Case, CaseError, Check, LineCheck};
use crate::io::InputFileError;

/// A search window must be at least this many times its bound on each
/// side: a window no wider than the bound cannot hold a failing value, so
/// its check could not fail; three bounds leave room for a wrong line to
/// be found, measured and reported outside the bound.
pub const MIN_WINDOW_OVER_BOUND: f64 = 3.0;

/// Relative slack on that rule for decimal fractions such as 0.003 against
/// 3 × 0.001, which differ in the last binary digit.
const WINDOW_RULE_SLACK: f64 = 1e-9;

/// Widest search window, relative: beyond ±20 % a window around one
/// family's line holds the next family's (BPFO and BPFI differ by 40 % on
/// common bearings).
pub const MAX_WINDOW: f64 = 0.2;

fn percent(v: f64) -> String {
    format!("{:.2} %", 100.0 * v)
}

/// How a line check reads in an error: "outer 2x, paper".
fn line_label(line: &LineCheck) -> String {
    format!(
        "{} {}x, {}",
        line.family.name(),
        line.k,
        line.variant.name()
    )
}

/// Checks `case` (read from `path`) against every rule of the format.
pub(super) fn check(case: &Case, path: &Path) -> Result<(), CaseError> {
    let invalid =
        |key: String, rule: String| CaseError::from(InputFileError::invalid(path, key, rule));
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    if case.id != stem {
        return Err(invalid(
            "id".into(),
            format!("is `{}` but the file is `{stem}.toml`", case.id),
        ));
    }
    if case
        .sweep
        .fault_sizes_mm
        .iter()
        .any(|s| !(s.is_finite() && *s > 0.0))
    {
        return Err(invalid(
            "sweep.fault_sizes_mm".into(),
            "must all be positive".into(),
        ));
    }
    let analysis = &case.analysis;
    if let Some(w) = analysis.search_window {
        if !(w > 0.0 && w <= MAX_WINDOW) {
            return Err(invalid(
                "analysis.search_window".into(),
                format!("is {w}; must lie in (0, {MAX_WINDOW}]"),
            ));
        }
    }
    if let Some(limit) = analysis.healthy_band_rms_m_s2 {
        if !(limit.is_finite() && limit > 0.0) {
            return Err(invalid(
                "analysis.healthy_band_rms_m_s2".into(),
                format!("is {limit}; must be positive"),
            ));
        }
    }
    if let Some(control) = &analysis.healthy_control {
        if analysis.healthy_band_rms_m_s2.is_some() {
            return Err(invalid(
                "analysis.healthy_control".into(),
                "and `healthy_band_rms_m_s2` are two level gates; give one".into(),
            ));
        }
        if control.case == case.id {
            return Err(invalid(
                "analysis.healthy_control.case".into(),
                "names this case; a control is another, healthy case".into(),
            ));
        }
        if !(control.margin_db.is_finite() && control.margin_db >= 0.0) {
            return Err(invalid(
                "analysis.healthy_control.margin_db".into(),
                format!("is {}; must be a non-negative number", control.margin_db),
            ));
        }
    }
    let runs = case.runs();
    for (i, check) in case.checks.iter().enumerate() {
        let key = |field: &str| format!("checks[{i}].{field}");
        let variant = check.variant();
        if !runs.iter().any(|run| run.variant == variant) {
            return Err(invalid(
                key("variant"),
                format!("`{}` is not among the case's variants", variant.name()),
            ));
        }
        if let Some(source) = check.speed() {
            if !analysis.speed.contains(source) {
                return Err(invalid(
                    key("speed"),
                    format!(
                        "reads the {} speed, which `[analysis] speed` does not list",
                        source.name()
                    ),
                ));
            }
        }
        match check {
            Check::Order(line) | Check::Absent(line) => {
                if !(1..=3).contains(&line.k) {
                    return Err(invalid(
                        key("k"),
                        format!("is {}; must be 1, 2 or 3", line.k),
                    ));
                }
                bound_rule(line.bound).map_err(|rule| invalid(key("bound"), rule))?;
                let window = line.window.or(analysis.search_window).ok_or_else(|| {
                    invalid(
                        key("window"),
                        format!(
                            "is not given for {}: set it, or `[analysis] search_window`",
                            line_label(line)
                        ),
                    )
                })?;
                if !(window > 0.0 && window <= MAX_WINDOW) {
                    return Err(invalid(
                        key("window"),
                        format!(
                            "is {window} for {}; must lie in (0, {MAX_WINDOW}]",
                            line_label(line)
                        ),
                    ));
                }
                if window < MIN_WINDOW_OVER_BOUND * line.bound * (1.0 - WINDOW_RULE_SLACK) {
                    return Err(invalid(
                        key("window"),
                        format!(
                            "of {}: ±{} is narrower than {MIN_WINDOW_OVER_BOUND} × its bound \
                             (±{}); a window that cannot hold a failing value makes a check \
                             that cannot fail",
                            line_label(line),
                            percent(window),
                            percent(line.bound)
                        ),
                    ));
                }
            }
            Check::SpeedEstimate { bound, .. } | Check::SpeedFit { bound, .. } => {
                bound_rule(*bound).map_err(|rule| invalid(key("bound"), rule))?;
            }
            Check::Diagnosis { expected, .. } => {
                let gated =
                    analysis.healthy_control.is_some() || analysis.healthy_band_rms_m_s2.is_some();
                if let (Some(family), false) = (expected, gated) {
                    return Err(invalid(
                        key("expected"),
                        format!(
                            "names a `{}` fault, but the case has no level gate: a healthy \
                             bearing's spectrum shows BPFO too (varying compliance), so set \
                             `[analysis] healthy_control` or `healthy_band_rms_m_s2`",
                            family.name()
                        ),
                    ));
                }
            }
            Check::BeatsControl { .. } | Check::AboveOther { .. } | Check::GrowsWithSize { .. } => {
            }
        }
    }
    Ok(())
}

fn bound_rule(bound: f64) -> Result<(), String> {
    if bound.is_finite() && bound > 0.0 {
        Ok(())
    } else {
        Err(format!("is {bound}; must be positive"))
    }
}

#[cfg(test)]
mod tests {
    use super::super::load_case;
    use std::path::Path;

    /// Loads the shipped eq25-outer with `from` replaced by `to` and
    /// returns the loader's error.
    fn refused(from: &str, to: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
        let src = std::fs::read_to_string(cases.join("eq25-outer.toml")).unwrap();
        assert!(src.contains(from), "{from}");
        let path = dir.path().join("eq25-outer.toml");
        std::fs::write(&path, src.replacen(from, to, 1)).unwrap();
        match load_case(&path) {
            Ok(_) => panic!("{to:?} was accepted"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn level_gates_windows_and_sources_keep_their_rules() {
        let control = "healthy_control = { case = \"eq25-healthy\", margin_db = 20.0 }";
        for (to, named) in [
            // Two level gates at once.
            (
                format!("{control}\nhealthy_band_rms_m_s2 = 0.05"),
                "two level gates",
            ),
            // A control that is the case itself.
            (
                control.replace("eq25-healthy", "eq25-outer"),
                "names this case",
            ),
            (control.replace("20.0", "-1.0"), "margin_db"),
            // A fault verdict with no level gate at all.
            (String::new(), "no level gate"),
        ] {
            let err = refused(control, &to);
            assert!(err.contains(named), "{to}: {err}");
            assert_eq!(err.lines().count(), 1, "{err}");
        }
        for (to, named) in [
            ("search_window = 0.5", "analysis.search_window"),
            ("search_window = 0.0029", "cannot fail"),
        ] {
            let err = refused("search_window = 0.003", to);
            assert!(err.contains(named), "{to}: {err}");
        }
        // A check reading a speed source the analysis does not list.
        let err = refused("speed = [\"true\", \"estimated\"]", "speed = \"true\"");
        assert!(err.contains(".speed"), "{err}");
        let err = refused(
            "k = 1\nbound = 0.001",
            "k = 1\nbound = 0.001\nwindow = 0.25",
        );
        assert!(err.contains("checks[0].window"), "{err}");
    }
}
